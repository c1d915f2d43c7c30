#include "render/render_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/triangulate.h"
#include "shader.h"

namespace sandray::render {
namespace {

const Matrix4 kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

const mi::Statement* find(const mi::Element& e, const char* keyword) { return mi::lastStatement(e, keyword); }

Matrix4 transformOf(const mi::Element& e) {
  const mi::Statement* t = find(e, "transform");
  if (!t || t->args.size() != 16) return kIdentity;
  Matrix4 m;
  for (size_t i = 0; i < 16; ++i) m[i] = static_cast<float>(t->args[i].number);
  return m;
}

}  // namespace

Matrix4 multiply(const Matrix4& a, const Matrix4& b) {
  Matrix4 r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a[size_t(i * 4 + k)] * b[size_t(k * 4 + j)];
      r[size_t(i * 4 + j)] = s;
    }
  return r;
}

RenderScene::RenderScene(Messages& messages, plugins::ElementViews& views)
    : messages_(messages), views_(views), device_(rtcNewDevice(nullptr)) {}

RenderScene::~RenderScene() {
  if (top_) rtcReleaseScene(top_);
  for (auto& [tag, mesh] : meshes_)
    if (mesh->bvh) rtcReleaseScene(mesh->bvh);
  rtcReleaseDevice(device_);
}

size_t RenderScene::triangles() const {
  size_t n = 0;
  for (const auto& [tag, mesh] : meshes_) n += mesh->indices.size() / 3;
  return n;
}

bool RenderScene::buildMesh(const db::Database& db, const mi::Element& object, Mesh& mesh) {
  mesh = Mesh{};
  if (!object.geometry) return true;
  for (const mi::ObjectGroup& g : object.geometry->groups) {
    uint32_t base = static_cast<uint32_t>(mesh.positions.size() / 4);
    std::vector<Point3> points(g.vertexCount);
    bool hasNormals = false, hasUvs = false;
    for (const mi::VertexRun& run : g.vertexRuns) {
      hasNormals = hasNormals || run.layout.normal;
      hasUvs = hasUvs || !run.layout.textures.empty();
    }
    for (size_t r = 0; r < g.vertexRuns.size(); ++r) {
      const mi::VertexRun& run = g.vertexRuns[r];
      uint32_t end = r + 1 < g.vertexRuns.size() ? g.vertexRuns[r + 1].firstVertex : g.vertexCount;
      uint32_t stride = run.layout.intsPerVertex();
      for (uint32_t v = run.firstVertex; v < end; ++v) {
        const uint32_t* d = g.vertexData.data() + run.dataOffset + size_t(v - run.firstVertex) * stride;
        const float* p = g.vectors.data() + size_t(d[0]) * 3;
        points[v] = Point3{p[0], p[1], p[2]};
        mesh.positions.insert(mesh.positions.end(), {p[0], p[1], p[2], 0.0f});
        size_t k = 1;
        if (hasNormals) {
          if (run.layout.normal) {
            const float* n = g.vectors.data() + size_t(d[k++]) * 3;
            mesh.normals.insert(mesh.normals.end(), {n[0], n[1], n[2]});
          } else {
            mesh.normals.insert(mesh.normals.end(), {0.0f, 0.0f, 0.0f});
          }
        }
        k += run.layout.derivs;
        if (hasUvs) {
          if (!run.layout.textures.empty()) {
            const float* t = g.vectors.data() + size_t(d[k]) * 3;
            mesh.uvs.insert(mesh.uvs.end(), {t[0], t[1], t[2]});
          } else {
            mesh.uvs.insert(mesh.uvs.end(), {0.0f, 0.0f, 0.0f});
          }
        }
      }
    }
    std::vector<db::Tag> materialTags;
    for (const std::string& name : g.materialNames) {
      const db::StoredElement* m = db.find(name);
      materialTags.push_back(m ? m->tag : db::kNullTag);
    }
    size_t sizeCursor = 0, holeCursor = 0;
    for (const mi::PolygonRun& run : g.polygonRuns) {
      size_t index = run.firstIndex;
      db::Tag material = !run.labelled && run.material >= 0 ? materialTags[size_t(run.material)] : db::kNullTag;
      for (uint32_t p = 0; p < run.count; ++p) {
        uint32_t polygon = run.firstPolygon + p;
        uint32_t size = run.verticesEach ? run.verticesEach : g.polygonSizes[sizeCursor++];
        std::vector<std::vector<uint32_t>> loops(1);
        for (uint32_t i = 0; i < size; ++i, ++index) {
          while (holeCursor < g.holes.size() && g.holes[holeCursor].polygon == polygon &&
                 g.holes[holeCursor].firstIndex == index) {
            loops.emplace_back();
            ++holeCursor;
          }
          loops.back().push_back(g.indices[index]);
        }
        std::vector<uint32_t> tris;
        if (run.kind == mi::PolygonRun::Kind::Strip) {
          const std::vector<uint32_t>& s = loops[0];
          for (size_t i = 0; i + 2 < s.size(); ++i)
            tris.insert(tris.end(), i % 2 ? std::initializer_list<uint32_t>{s[i + 1], s[i], s[i + 2]}
                                          : std::initializer_list<uint32_t>{s[i], s[i + 1], s[i + 2]});
        } else if (run.kind == mi::PolygonRun::Kind::Fan) {
          triangulatePolygon(points, {loops[0]}, true, tris);
        } else {
          triangulatePolygon(points, loops, run.kind == mi::PolygonRun::Kind::Convex, tris);
        }
        for (uint32_t t : tris) mesh.indices.push_back(base + t);
        mesh.materials.insert(mesh.materials.end(), tris.size() / 3, material);
      }
    }
  }
  for (const mi::TriangleList& t : object.geometry->trilists) {
    uint32_t base = static_cast<uint32_t>(mesh.positions.size() / 4);
    bool normals = t.layout.size() > 1 && t.layout[1] == "n";
    for (uint32_t v = 0; v < t.vertexCount; ++v) {
      const float* f = t.vertices.data() + size_t(v) * t.floatsPerVertex;
      mesh.positions.insert(mesh.positions.end(), {f[0], f[1], f[2], 0.0f});
      if (normals) mesh.normals.insert(mesh.normals.end(), {f[3], f[4], f[5]});
    }
    for (uint32_t i : t.indices) mesh.indices.push_back(base + i);
    mesh.materials.insert(mesh.materials.end(), t.triangleCount, db::kNullTag);
  }
  if (!mesh.normals.empty() && mesh.normals.size() / 3 != mesh.positions.size() / 4) mesh.normals.clear();
  if (!mesh.uvs.empty() && mesh.uvs.size() / 3 != mesh.positions.size() / 4) mesh.uvs.clear();
  if (mesh.indices.empty()) return true;
  mesh.positions.insert(mesh.positions.end(), 4, 0.0f);  // Embree's 16-byte loads may read past the last vertex
  mesh.bvh = rtcNewScene(device_);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.positions.data(), 0,
                             4 * sizeof(float), mesh.positions.size() / 4 - 1);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.indices.data(), 0,
                             3 * sizeof(uint32_t), mesh.indices.size() / 3);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(mesh.bvh, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(mesh.bvh);
  return true;
}

const Mesh* RenderScene::meshFor(const db::Database& db, const db::StoredElement& object) {
  auto& slot = meshes_[object.tag];
  if (slot && slot->version == object.version) return slot.get();
  if (slot && slot->bvh) rtcReleaseScene(slot->bvh);
  slot = std::make_unique<Mesh>();
  buildMesh(db, object.element, *slot);
  slot->version = object.version;
  ++meshesBuilt_;
  return slot.get();
}

const SceneLight* RenderScene::light(db::Tag instance) const {
  for (const SceneLight& l : lights_)
    if (l.instance == instance) return &l;
  return nullptr;
}

void RenderScene::addLight(const db::StoredElement& instance, const db::StoredElement& light, const Matrix4& worldToLocal) {
  Matrix4 localToWorld;
  const auto* view = static_cast<const miLight*>(views_.light(light.tag));
  if (!view || !invert(worldToLocal, localToWorld)) return;
  const miLight& ml = *view;
  auto vec = [](const miVector& v) { return Vec3{v.x, v.y, v.z}; };
  SceneLight l;
  l.instance = instance.tag;
  l.light = light.tag;
  l.kind = ml.type == miLIGHT_SPOT ? LightKind::Spot : ml.type == miLIGHT_DIRECTION ? LightKind::Directional : LightKind::Point;
  l.origin = transformPoint(localToWorld, vec(ml.origin));
  if (l.kind != LightKind::Point) {
    Vec3 d = transformVector(localToWorld, vec(ml.direction));
    float len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    l.direction = len > 0 ? Vec3{d.x / len, d.y / len, d.z / len} : Vec3{0, 0, -1};
  }
  l.spread = ml.spread;
  l.samplesU = ml.samples_u;
  l.samplesV = ml.samples_v;
  switch (ml.area) {
    case miLIGHT_RECTANGLE:
      l.area = AreaShape::Rectangle;
      l.edgeU = transformVector(localToWorld, vec(ml.primitive.rectangle.edge_u));
      l.edgeV = transformVector(localToWorld, vec(ml.primitive.rectangle.edge_v));
      break;
    case miLIGHT_DISC:
      l.area = AreaShape::Disc;
      l.edgeU = transformVector(localToWorld, vec(ml.primitive.disc.normal));
      l.radius = ml.primitive.disc.radius;
      break;
    case miLIGHT_SPHERE:
      l.area = AreaShape::Sphere;
      l.radius = ml.primitive.sphere.radius;
      break;
    case miLIGHT_CYLINDER:
      l.area = AreaShape::Cylinder;
      l.edgeU = transformVector(localToWorld, vec(ml.primitive.cylinder.axis));
      l.radius = ml.primitive.cylinder.radius;
      break;
    default:
      l.area = AreaShape::None;
      l.samplesU = l.samplesV = 1;
      break;
  }
  lights_.push_back(l);
}

int RenderScene::lightListOf(const db::Database& db, const mi::Element& instance, int inherited) {
  const mi::Statement* light = find(instance, "light");
  if (!light) return inherited;
  LightList list;
  for (const mi::Value& v : light->args) {
    if (v.kind == mi::Value::Kind::String && v.text == "exclusive") list.exclusive = true;
    if (v.kind != mi::Value::Kind::Array) continue;
    for (const mi::ValueList& element : v.elements)
      for (const mi::Value& name : element)
        if (const db::StoredElement* e = name.kind == mi::Value::Kind::String ? db.find(name.text) : nullptr)
          list.named.push_back(e->tag);
  }
  lightLists_.push_back(std::move(list));
  return int(lightLists_.size()) - 1;
}

const std::vector<unsigned>* RenderScene::instanceLights(db::Tag instance) const {
  auto it = instanceLightLists_.find(instance);
  return it == instanceLightLists_.end() ? nullptr : &lightLists_[size_t(it->second)].resolved;
}

bool RenderScene::walk(const db::Database& db, const db::StoredElement& group, const Matrix4& worldToGroup,
                       int lightList, int depth) {
  if (depth > 64) {
    messages_.error(Module::Render, group.element.location, "instance groups nested deeper than 64 levels");
    return false;
  }
  for (const std::string& member : group.element.members) {
    const db::StoredElement* inst = db.find(member);
    if (!inst || inst->element.kind != mi::ElementKind::Instance) continue;  // checked by render validation
    if (const mi::Statement* hide = find(inst->element, "hide"))
      if (hide->args.empty() || hide->args[0].boolean) continue;
    Matrix4 worldToLocal = multiply(worldToGroup, transformOf(inst->element));
    const db::StoredElement* item = db.find(inst->element.item);
    if (!item) continue;
    // Light linking: the nearest `light` list on the way down applies.
    int list = lightListOf(db, inst->element, lightList);
    if (item->element.kind == mi::ElementKind::Instgroup) {
      if (!walk(db, *item, worldToLocal, list, depth + 1)) return false;
      continue;
    }
    if (item->element.kind == mi::ElementKind::Light) {
      addLight(*inst, *item, worldToLocal);
      continue;
    }
    if (item->element.kind != mi::ElementKind::Object) continue;  // cameras are read by the renderer
    SceneInstance si;
    si.instance = inst->tag;
    if (const mi::Statement* m = find(inst->element, "material"))
      if (!m->args.empty() && m->args[0].kind == mi::Value::Kind::String)
        if (const db::StoredElement* mat = db.find(m->args[0].text)) si.material = mat->tag;
    if (const mi::Statement* face = find(inst->element, "face"))
      if (!face->args.empty()) si.face = face->args[0].text == "both" ? 'a' : face->args[0].text[0];
    si.worldToLocal = worldToLocal;
    if (!invert(worldToLocal, si.localToWorld)) {
      messages_.error(Module::Render, inst->element.location, "instance \"" + member + "\" has a singular transform");
      return false;
    }
    si.mesh = meshFor(db, *item);
    si.lightList = list;
    if (list >= 0) instanceLightLists_.emplace(si.instance, list);
    instances_.push_back(si);
  }
  return true;
}

bool RenderScene::compile(const db::Database& db, const db::StoredElement& root) {
  meshesBuilt_ = 0;
  instances_.clear();
  lights_.clear();
  lightInstances_.clear();
  lightLists_.clear();
  instanceLightLists_.clear();
  if (top_) rtcReleaseScene(top_);
  top_ = rtcNewScene(device_);
  if (!walk(db, root, kIdentity, -1, 0)) return false;
  for (const SceneLight& l : lights_)
    if (std::find(lightInstances_.begin(), lightInstances_.end(), l.instance) == lightInstances_.end())
      lightInstances_.push_back(l.instance);
  for (LightList& list : lightLists_)
    for (unsigned l : lightInstances_)
      if ((std::find(list.named.begin(), list.named.end(), l) != list.named.end()) != list.exclusive)
        list.resolved.push_back(l);
  for (unsigned id = 0; id < instances_.size(); ++id) {
    const SceneInstance& si = instances_[id];
    if (!si.mesh->bvh) continue;
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, si.mesh->bvh);
    // Our row-vector matrix, read column-major, is Embree's column-vector local-to-world.
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, si.localToWorld.data());
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(top_, g, id);
    rtcReleaseGeometry(g);
  }
  rtcCommitScene(top_);
  return true;
}

}  // namespace sandray::render

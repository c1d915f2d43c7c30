#include "render/render_scene.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>

#include "render/ray_math.h"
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
  for (auto& [tag, bvh] : bvhs_) rtcReleaseScene(bvh);
  rtcReleaseDevice(device_);
}

size_t RenderScene::triangles() const {
  size_t n = 0;
  for (const auto& [tag, mesh] : meshes_) n += mesh->triangles();
  return n;
}

namespace {

// What an object's mesh needs at most: vertices and triangles, from the parsed arrays, and
// the bytes of every per-vertex and per-triangle array it may have.
struct MeshSize {
  size_t vertices = 0, triangles = 0;
  size_t spaces = 0, derivs = 0;
  bool bumps = false, labels = false;
  size_t bytes() const {
    size_t perVertex = 16 + 12 + 12 * spaces + (bumps ? 24 * spaces : 0) + 12 * derivs;
    return (vertices + 1) * perVertex + triangles * (16 + (labels ? 4 : 0)) + 4096;
  }
};

// Where a trilist vertex keeps what it has: float offsets after the position.
struct TrilistLayout {
  int normal = -1;
  int firstDerivs = -1, secondDerivs = -1;  // `d`: dP/du dP/dv; `d2`: d2P/du2 d2P/dv2 d2P/dudv
  uint32_t derivCount = 0;
  std::vector<std::pair<int, int>> textures;  // offset and dimension of each texture space
};

TrilistLayout trilistLayout(const mi::TriangleList& t) {
  TrilistLayout l;
  int offset = 0;
  for (const std::string& entry : t.layout) {
    std::istringstream words(entry);
    std::string kind;
    words >> kind;
    if (kind == "p") {
      offset += 3;
    } else if (kind == "n") {
      l.normal = offset;
      offset += 3;
    } else if (kind == "d") {
      l.firstDerivs = offset;
      l.derivCount = std::max(l.derivCount, 2u);
      offset += 6;
    } else if (kind == "d2") {
      l.secondDerivs = offset;
      l.derivCount = 5;
      offset += 9;
    } else if (kind == "m" || kind == "b") {
      int k = 1;
      words >> k;
      offset += 3 * k;
    } else {  // t or u, each number the dimension of one space
      for (int dims = 0; words >> dims;) {
        if (kind == "t") l.textures.emplace_back(offset, dims);
        offset += dims;
      }
    }
  }
  return l;
}

MeshSize meshSize(const mi::Element& object) {
  MeshSize m;
  if (!object.geometry) return m;
  for (const mi::ObjectGroup& g : object.geometry->groups) {
    m.vertices += g.vertexCount;
    // A polygon of n vertices with h holes gives n - 2 + 2h triangles (a strip of n, n - 2).
    size_t polygons = 0;
    for (const mi::PolygonRun& run : g.polygonRuns) polygons += run.count;
    m.triangles += g.indices.size() + 2 * g.holes.size() - std::min(g.indices.size(), 2 * polygons);
    for (const mi::VertexRun& run : g.vertexRuns) {
      m.spaces = std::max(m.spaces, run.layout.textures.size());
      m.derivs = std::max<size_t>(m.derivs, run.layout.derivs);
      for (uint8_t t : run.layout.textures) m.bumps = m.bumps || t == 3;
    }
  }
  for (const mi::TriangleList& t : object.geometry->trilists) {
    m.vertices += t.vertexCount;
    m.triangles += t.triangleCount;
    m.spaces = std::max(m.spaces, trilistLayout(t).textures.size());
    m.derivs = std::max<size_t>(m.derivs, trilistLayout(t).derivCount);
    m.labels = m.labels || !t.labels.empty();
  }
  m.spaces = std::min<size_t>(m.spaces, kMaxTextureSpaces);
  return m;
}

}  // namespace

bool RenderScene::buildMesh(const db::Database& db, const mi::Element& object, Mesh& mesh) {
  if (!object.geometry) return true;
  // The arrays are sized up front from the parsed ones and filled in place in the arena.
  const MeshSize size = meshSize(object);
  bool hasNormals = false, hasBumps = false, hasLabels = false;
  uint32_t spaces = 0, derivCount = 0;
  for (const mi::ObjectGroup& g : object.geometry->groups)
    for (const mi::VertexRun& run : g.vertexRuns) {
      hasNormals = hasNormals || run.layout.normal;
      spaces = std::max<uint32_t>(spaces, uint32_t(run.layout.textures.size()));
      for (uint8_t t : run.layout.textures) hasBumps = hasBumps || t == 3;
      derivCount = std::max<uint32_t>(derivCount, run.layout.derivs);
    }
  std::vector<TrilistLayout> trilistLayouts;
  for (const mi::TriangleList& t : object.geometry->trilists) {
    trilistLayouts.push_back(trilistLayout(t));
    hasNormals = hasNormals || trilistLayouts.back().normal >= 0;
    spaces = std::max<uint32_t>(spaces, uint32_t(trilistLayouts.back().textures.size()));
    derivCount = std::max<uint32_t>(derivCount, trilistLayouts.back().derivCount);
    for (const mi::TriangleList::LabelRun& run : t.labels) hasLabels = hasLabels || run.label != 0;
  }
  spaces = std::min<uint32_t>(spaces, kMaxTextureSpaces);
  mesh.textureSpaces = spaces;
  mesh.derivCount = derivCount;
  if (const mi::Statement* tag = mi::lastStatement(object, "tag"); tag && !tag->args.empty())
    mesh.label = static_cast<uint32_t>(tag->args[0].number);
  if (!arena_->allocate(mesh.positions, (size.vertices + 1) * 4) ||
      (hasNormals && !arena_->allocate(mesh.normals, size.vertices * 3)) ||
      (spaces && !arena_->allocate(mesh.uvs, size.vertices * 3 * spaces)) ||
      (spaces && hasBumps && !arena_->allocate(mesh.bumps, size.vertices * 6 * spaces)) ||
      (derivCount && !arena_->allocate(mesh.derivs, size.vertices * 3 * derivCount)) ||
      !arena_->allocate(mesh.indices, size.triangles * 3) || !arena_->allocate(mesh.materials, size.triangles) ||
      (hasLabels && !arena_->allocate(mesh.labels, size.triangles)))
    return false;
  size_t vertex = 0, triangle = 0;
  // One vertex: its position and whatever else it has (null: absent, left zero).
  struct VertexData {
    const float* normal = nullptr;
    const float* derivs[5] = {};
    const float* textures[kMaxTextureSpaces] = {};
    int textureDims[kMaxTextureSpaces] = {};  // components given (trilists: 1 to 4; groups: 3)
    const float* bumpU[kMaxTextureSpaces] = {};
    const float* bumpV[kMaxTextureSpaces] = {};
  };
  auto addVertex = [&](const float* p, const VertexData& d) {
    std::copy(p, p + 3, &mesh.positions[vertex * 4]);
    if (hasNormals && d.normal) std::copy(d.normal, d.normal + 3, &mesh.normals[vertex * 3]);
    for (uint32_t k = 0; k < spaces; ++k) {
      if (d.textures[k]) std::copy_n(d.textures[k], std::min(3, d.textureDims[k]), &mesh.uvs[(vertex * spaces + k) * 3]);
      if (hasBumps && d.bumpU[k]) std::copy_n(d.bumpU[k], 3, &mesh.bumps[(vertex * spaces + k) * 6]);
      if (hasBumps && d.bumpV[k]) std::copy_n(d.bumpV[k], 3, &mesh.bumps[(vertex * spaces + k) * 6 + 3]);
    }
    for (uint32_t k = 0; k < derivCount; ++k)
      if (d.derivs[k]) std::copy_n(d.derivs[k], 3, &mesh.derivs[(vertex * derivCount + k) * 3]);
    ++vertex;
  };
  auto addTriangle = [&](uint32_t a, uint32_t b, uint32_t c, db::Tag material, uint32_t label) {
    if (triangle >= size.triangles) return;
    mesh.indices[triangle * 3] = a;
    mesh.indices[triangle * 3 + 1] = b;
    mesh.indices[triangle * 3 + 2] = c;
    mesh.materials[triangle] = material;
    if (hasLabels) mesh.labels[triangle] = label;
    ++triangle;
  };
  for (const mi::ObjectGroup& g : object.geometry->groups) {
    uint32_t base = static_cast<uint32_t>(vertex);
    std::vector<Point3> points(g.vertexCount);
    for (size_t r = 0; r < g.vertexRuns.size(); ++r) {
      const mi::VertexRun& run = g.vertexRuns[r];
      uint32_t end = r + 1 < g.vertexRuns.size() ? g.vertexRuns[r + 1].firstVertex : g.vertexCount;
      uint32_t stride = run.layout.intsPerVertex();
      for (uint32_t v = run.firstVertex; v < end; ++v) {
        // The vertex's vector indices in the order written: v n d... t... (m u follow).
        const uint32_t* idx = g.vertexData.data() + run.dataOffset + size_t(v - run.firstVertex) * stride;
        auto vec = [&](uint32_t i) { return g.vectors.data() + size_t(i) * 3; };
        const float* p = vec(idx[0]);
        points[v] = Point3{p[0], p[1], p[2]};
        VertexData d;
        size_t k = 1;
        if (run.layout.normal) d.normal = vec(idx[k++]);
        for (uint8_t i = 0; i < run.layout.derivs; ++i) d.derivs[i] = vec(idx[k++]);
        for (size_t t = 0; t < run.layout.textures.size(); ++t) {
          bool kept = t < size_t(kMaxTextureSpaces);
          if (kept) {
            d.textures[t] = vec(idx[k]);
            d.textureDims[t] = 3;
          }
          if (run.layout.textures[t] == 3 && kept) {
            d.bumpU[t] = vec(idx[k + 1]);
            d.bumpV[t] = vec(idx[k + 2]);
          }
          k += run.layout.textures[t];
        }
        addVertex(p, d);
      }
    }
    std::vector<db::Tag> materialTags;
    for (const std::string& name : g.materialNames) {
      const db::StoredElement* m = db.find(name);
      materialTags.push_back(m ? m->tag : db::kNullTag);
    }
    size_t sizeCursor = 0, holeCursor = 0;
    std::vector<uint32_t> tris;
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
        tris.clear();
        if (run.kind == mi::PolygonRun::Kind::Strip) {
          const std::vector<uint32_t>& strip = loops[0];
          for (size_t i = 0; i + 2 < strip.size(); ++i)
            tris.insert(tris.end(), i % 2 ? std::initializer_list<uint32_t>{strip[i + 1], strip[i], strip[i + 2]}
                                          : std::initializer_list<uint32_t>{strip[i], strip[i + 1], strip[i + 2]});
        } else if (run.kind == mi::PolygonRun::Kind::Fan) {
          triangulatePolygon(points, {loops[0]}, true, tris);
        } else {
          triangulatePolygon(points, loops, run.kind == mi::PolygonRun::Kind::Convex, tris);
        }
        for (size_t t = 0; t + 2 < tris.size(); t += 3)
          addTriangle(base + tris[t], base + tris[t + 1], base + tris[t + 2], material, 0);
      }
    }
  }
  for (size_t l = 0; l < object.geometry->trilists.size(); ++l) {
    const mi::TriangleList& t = object.geometry->trilists[l];
    const TrilistLayout& layout = trilistLayouts[l];
    uint32_t base = static_cast<uint32_t>(vertex);
    for (uint32_t v = 0; v < t.vertexCount; ++v) {
      const float* f = t.vertices.data() + size_t(v) * t.floatsPerVertex;
      VertexData d;
      if (layout.normal >= 0) d.normal = f + layout.normal;
      for (int i = 0; i < 2 && layout.firstDerivs >= 0; ++i) d.derivs[i] = f + layout.firstDerivs + 3 * i;
      for (int i = 0; i < 3 && layout.secondDerivs >= 0; ++i) d.derivs[2 + i] = f + layout.secondDerivs + 3 * i;
      for (size_t k = 0; k < layout.textures.size() && k < size_t(kMaxTextureSpaces); ++k) {
        d.textures[k] = f + layout.textures[k].first;
        d.textureDims[k] = layout.textures[k].second;
      }
      addVertex(f, d);
    }
    uint32_t labelRun = 0, label = 0;
    for (size_t i = 0; i + 2 < t.indices.size(); i += 3) {
      uint32_t tri = uint32_t(i / 3);
      while (labelRun < t.labels.size() && t.labels[labelRun].firstTriangle <= tri) label = t.labels[labelRun++].label;
      addTriangle(base + t.indices[i], base + t.indices[i + 1], base + t.indices[i + 2], db::kNullTag, label);
    }
  }
  // Degenerate polygons may give fewer triangles than the count allows for.
  mesh.indices.shrink(triangle * 3);
  mesh.materials.shrink(triangle);
  mesh.labels.shrink(triangle);
  return true;
}

void RenderScene::releaseMesh(db::Tag object) {
  if (auto bvh = bvhs_.find(object); bvh != bvhs_.end()) {
    rtcReleaseScene(bvh->second);
    bvhs_.erase(bvh);
  }
  auto slot = meshes_.find(object);
  if (slot == meshes_.end()) return;
  Mesh* mesh = slot->second;
  arena_->release(mesh->positions);
  arena_->release(mesh->normals);
  arena_->release(mesh->uvs);
  arena_->release(mesh->bumps);
  arena_->release(mesh->derivs);
  arena_->release(mesh->indices);
  arena_->release(mesh->materials);
  arena_->release(mesh->labels);
  arena_->destroy(mesh);
  meshes_.erase(slot);
}

const Mesh* RenderScene::meshFor(const db::Database& db, const db::StoredElement& object) {
  if (auto slot = meshes_.find(object.tag); slot != meshes_.end() && slot->second->version == object.version)
    return slot->second;
  releaseMesh(object.tag);
  Mesh* mesh = arena_->create<Mesh>();
  if (!mesh) return nullptr;
  meshes_[object.tag] = mesh;
  mesh->version = object.version;
  ++meshesBuilt_;
  if (!buildMesh(db, object.element, *mesh)) {
    releaseMesh(object.tag);
    return nullptr;
  }
  return mesh;
}

void RenderScene::prepareTracing() {
  if (traceable_) return;
  for (const auto& [tag, mesh] : meshes_)
    if (mesh->triangles() > 0 && !bvhs_.count(tag)) bvhs_[tag] = buildBvh(*mesh);
  if (top_) rtcReleaseScene(top_);
  top_ = rtcNewScene(device_);
  // Robust traversal: rays through the shared edge of two triangles must not slip through
  // (seen as holes in tessellated surfaces viewed along their grid lines).
  rtcSetSceneFlags(top_, RTC_SCENE_FLAG_ROBUST);
  attachInstances();
  traceable_ = true;
}

RTCScene RenderScene::buildBvh(const Mesh& mesh) {
  RTCScene bvh = rtcNewScene(device_);
  rtcSetSceneFlags(bvh, RTC_SCENE_FLAG_ROBUST);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, mesh.positions.data(), 0,
                             4 * sizeof(float), mesh.vertices());
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh.indices.data(), 0,
                             3 * sizeof(uint32_t), mesh.triangles());
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(bvh, geometry);
  rtcReleaseGeometry(geometry);
  auto bvhStart = std::chrono::steady_clock::now();
  rtcCommitScene(bvh);
  bvhSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - bvhStart).count();
  return bvh;
}

bool RenderScene::reserveArena(const db::Database& db, const std::vector<db::Tag>& objects, bool grow,
                               const SourceLocation& at) {
  size_t needed = 1 << 20;  // the tables, and slack for the allocator
  size_t live = 0;
  for (db::Tag tag : objects) {
    const db::StoredElement* object = db.get(tag);
    if (!object) continue;
    auto slot = meshes_.find(tag);
    size_t bytes = meshSize(object->element).bytes();
    if (slot != meshes_.end() && slot->second->version == object->version)
      live += bytes;
    else
      needed += bytes;
  }
  needed += (instances_.size() * sizeof(SceneInstance) + lights_.size() * sizeof(SceneLight)) * 2;
  // Object lights' triangles: about as many bytes as their meshes.
  for (const auto& [light, instance] : objectLights_)
    if (const db::StoredElement* object = db.get(instances_[instance].object)) needed += meshSize(object->element).bytes();
  if (arena_ && !grow && arena_->freeBytes() > needed + needed / 4) return true;
  // A new, larger arena: every mesh is built again in it (their BVHs read the old one).
  size_t bytes = std::max<size_t>(64u << 20, 2 * (live + needed));
  if (grow && arena_) bytes = std::max(bytes, 2 * arena_->size());
  for (auto it = meshes_.begin(); it != meshes_.end();) releaseMesh((it++)->first);
  tables_ = nullptr;
  arena_.reset();
  try {
    arena_ = std::make_unique<SceneArena>(bytes);
  } catch (const std::exception& e) {
    messages_.error(Module::Render, at, e.what());
    return false;
  }
  return true;
}

const SceneLight* RenderScene::light(db::Tag instance) const {
  for (const SceneLight& l : lights())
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
  // `object "instance" [u v]`: the light's samples lie on that instance's triangles.
  if (const mi::Statement* object = find(light.element, "object");
      object && !object->args.empty() && object->args[0].kind == mi::Value::Kind::String) {
    l.area = AreaShape::Object;
    l.samplesU = object->args.size() > 1 ? std::max(1, int(object->args[1].number)) : 1;
    l.samplesV = object->args.size() > 2 ? std::max(1, int(object->args[2].number)) : 1;
    objectLightNames_.emplace_back(lights_.size(), object->args[0].text);
  }
  lights_.push_back(l);
}

void RenderScene::resolveObjectLights(const db::Database& db) {
  objectLights_.clear();
  for (const auto& [light, name] : objectLightNames_) {
    const db::StoredElement* instance = db.find(name);
    auto it = std::find_if(instances_.begin(), instances_.end(),
                           [&](const SceneInstance& si) { return instance && si.instance == instance->tag; });
    if (it != instances_.end()) {
      objectLights_.emplace_back(light, size_t(it - instances_.begin()));
      continue;
    }
    SceneLight& l = lights_[light];
    l.area = AreaShape::None;
    l.samplesU = l.samplesV = 1;
    const db::StoredElement* element = db.get(l.light);
    messages_.warning(Module::Render, element ? element->element.location : SourceLocation{},
                      "light \"" + (element ? element->element.name : std::string()) + "\": its object \"" + name +
                          "\" is not an object instance the render reaches; it shines from its origin, as a point light");
  }
  objectLightNames_.clear();
}

bool RenderScene::publishLightTriangles(const std::vector<SceneInstance>& instances) {
  size_t triangles = 0;
  for (const auto& [light, instance] : objectLights_) triangles += instances[instance].mesh->triangles();
  if (!arena_->allocate(tables_->lightTriangles, triangles * kLightTriangleFloats)) return false;
  size_t at = 0;
  for (const auto& [light, index] : objectLights_) {
    const SceneInstance& si = instances[index];
    const Mesh& mesh = *si.mesh;
    SceneLight& l = tables_->lights[light];
    l.firstTriangle = uint32_t(at / kLightTriangleFloats);
    l.triangleCount = uint32_t(mesh.triangles());
    double total = 0;
    for (size_t t = 0; t < mesh.triangles(); ++t) {
      Vec3 p[3];
      for (int k = 0; k < 3; ++k) {
        const float* v = &mesh.positions[size_t(mesh.indices[3 * t + k]) * 4];
        p[k] = transformPoint(si.localToWorld, Vec3{v[0], v[1], v[2]});
      }
      const Vec3 n = cross(Vec3{p[1].x - p[0].x, p[1].y - p[0].y, p[1].z - p[0].z},
                           Vec3{p[2].x - p[0].x, p[2].y - p[0].y, p[2].z - p[0].z});
      total += 0.5 * std::sqrt(double(dot(n, n)));
      float* out = &tables_->lightTriangles[at];
      for (int k = 0; k < 3; ++k) out[3 * k] = p[k].x, out[3 * k + 1] = p[k].y, out[3 * k + 2] = p[k].z;
      out[9] = float(total);
      at += kLightTriangleFloats;
    }
    // An object without area has nothing to sample: its light shines from its origin.
    if (total <= 0) l.area = AreaShape::None, l.samplesU = l.samplesV = 1, l.triangleCount = 0;
  }
  return true;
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
                       int lightList, db::Tag material, const InheritedVisibility& visibility, int depth) {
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
    // An instance with a geometry shader instances what the shader made (runGeometryShaders).
    const db::StoredElement* item = nullptr;
    if (!inst->element.item.empty()) {
      item = db.find(inst->element.item);
    } else if (const db::GeometryResult* made = db.geometryResult(inst->tag)) {
      item = db.get(made->group);
    }
    if (!item) continue;
    // Light linking: the nearest `light` list on the way down applies; so does a material.
    int list = lightListOf(db, inst->element, lightList);
    db::Tag instanceMaterial = material;
    if (const mi::Statement* m = find(inst->element, "material"))
      if (!m->args.empty() && m->args[0].kind == mi::Value::Kind::String)
        if (const db::StoredElement* mat = db.find(m->args[0].text)) instanceMaterial = mat->tag;
    // The object's and instances' flags: the nearest instance's win, unless one above says `override`.
    const VisibilityFlags own = VisibilityFlags::of(inst->element);
    InheritedVisibility below{own.over(visibility.nearest), visibility.forced};
    if (find(inst->element, "override")) below.forced = visibility.forced.over(own);
    if (item->element.kind == mi::ElementKind::Instgroup) {
      if (!walk(db, *item, worldToLocal, list, instanceMaterial, below, depth + 1)) return false;
      continue;
    }
    if (item->element.kind == mi::ElementKind::Light) {
      addLight(*inst, *item, worldToLocal);
      continue;
    }
    if (item->element.kind != mi::ElementKind::Object) continue;  // cameras are read by the renderer
    SceneInstance si;
    si.instance = inst->tag;
    si.material = instanceMaterial;
    if (const mi::Statement* face = find(inst->element, "face"))
      if (!face->args.empty()) si.face = face->args[0].text == "both" ? 'a' : face->args[0].text[0];
    si.visibility = below.forced.over(below.nearest.over(VisibilityFlags::of(item->element))).resolve();
    si.worldToLocal = worldToLocal;
    if (!invert(worldToLocal, si.localToWorld)) {
      messages_.error(Module::Render, inst->element.location, "instance \"" + member + "\" has a singular transform");
      return false;
    }
    si.object = item->tag;
    si.lightList = list;
    if (list >= 0) instanceLightLists_.emplace(si.instance, list);
    instances_.push_back(si);
  }
  return true;
}

bool RenderScene::compile(const db::Database& db, const db::StoredElement& root) {
  meshesBuilt_ = 0;
  bvhSeconds_ = 0;
  traceable_ = false;
  instances_.clear();
  lights_.clear();
  objectLightNames_.clear();
  objectLights_.clear();
  lightInstances_.clear();
  lightLists_.clear();
  instanceLightLists_.clear();
  if (top_) rtcReleaseScene(top_);
  top_ = nullptr;
  if (!walk(db, root, kIdentity, -1, db::kNullTag, InheritedVisibility{}, 0)) return false;
  resolveObjectLights(db);
  for (const SceneLight& l : lights_)
    if (std::find(lightInstances_.begin(), lightInstances_.end(), l.instance) == lightInstances_.end())
      lightInstances_.push_back(l.instance);
  for (LightList& list : lightLists_)
    for (unsigned l : lightInstances_)
      if ((std::find(list.named.begin(), list.named.end(), l) != list.named.end()) != list.exclusive)
        list.resolved.push_back(l);
  // Meshes: the reachable objects only, each once; unchanged ones are kept, others dropped.
  std::vector<db::Tag> objects;
  for (const SceneInstance& si : instances_) objects.push_back(si.object);
  std::sort(objects.begin(), objects.end());
  objects.erase(std::unique(objects.begin(), objects.end()), objects.end());
  for (auto it = meshes_.begin(); it != meshes_.end();) {
    db::Tag tag = (it++)->first;
    if (!std::binary_search(objects.begin(), objects.end(), tag)) releaseMesh(tag);
  }
  // The estimate leaves room to spare; should the allocator still run out (fragmentation),
  // everything moves once more to an arena twice the size.
  bool placed = false;
  for (int attempt = 0; attempt < 2 && !placed; ++attempt) {
    if (!reserveArena(db, objects, attempt > 0, root.element.location)) return false;
    placed = true;
    for (SceneInstance& si : instances_) {
      const db::StoredElement* object = db.get(si.object);
      si.mesh = object ? meshFor(db, *object) : nullptr;
      placed = placed && si.mesh;
    }
    placed = placed && publishTables(instances_, lights_);
  }
  if (!placed) {
    messages_.error(Module::Render, root.element.location,
                    "the render scene does not fit its shared memory (" + std::to_string(arena_->size() >> 20) + " MiB)");
    return false;
  }
  instances_.clear();
  lights_.clear();
  return true;
}

void RenderScene::attachInstances() {
  for (unsigned id = 0; id < tables_->instances.size(); ++id) {
    const SceneInstance& si = tables_->instances[id];
    auto bvh = bvhs_.find(si.object);
    if (bvh == bvhs_.end()) continue;
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, bvh->second);
    // Our row-vector matrix, read column-major, is Embree's column-vector local-to-world.
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, si.localToWorld.data());
    rtcSetGeometryMask(g, si.visibility.seenBy);
    rtcCommitGeometry(g);
    rtcAttachGeometryByID(top_, g, id);
    rtcReleaseGeometry(g);
  }
  auto bvhStart = std::chrono::steady_clock::now();
  rtcCommitScene(top_);
  bvhSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - bvhStart).count();
}

bool RenderScene::attach(const std::string& arenaName, uint64_t rootHandle) {
  arena_ = SceneArena::openReadOnly(arenaName, rootHandle);
  if (!arena_ || !arena_->root()) {
    messages_.error(Module::Render, SourceLocation{}, "cannot map the render scene \"" + arenaName + "\"");
    return false;
  }
  tables_ = static_cast<SceneTables*>(arena_->root());
  bvhSeconds_ = 0;
  for (const SceneInstance& si : tables_->instances)
    if (si.mesh) meshes_[si.object] = const_cast<Mesh*>(si.mesh.get());  // read-only here: never released or written
  prepareTracing();
  lightInstances_.assign(tables_->lightInstances.begin(), tables_->lightInstances.end());
  const ArenaArray<uint32_t>& starts = tables_->lightListStarts;
  lightLists_.assign(starts.empty() ? 0 : starts.size() - 1, LightList{});
  for (size_t k = 0; k < lightLists_.size(); ++k)
    lightLists_[k].resolved.assign(tables_->lightListMembers.begin() + starts[k],
                                   tables_->lightListMembers.begin() + starts[k + 1]);
  for (const SceneInstance& si : tables_->instances)
    if (si.lightList >= 0 && size_t(si.lightList) < lightLists_.size()) instanceLightLists_.emplace(si.instance, si.lightList);
  return true;
}

bool RenderScene::publishTables(const std::vector<SceneInstance>& instances, const std::vector<SceneLight>& lights) {
  if (!tables_) {
    tables_ = arena_->create<SceneTables>();
    if (!tables_) return false;
    arena_->setRoot(tables_);
  }
  uint64_t compiles = tables_->compiles + 1;
  size_t members = 0;
  for (const LightList& list : lightLists_) members += list.resolved.size();
  if (!arena_->allocate(tables_->instances, instances.size()) || !arena_->allocate(tables_->lights, lights.size()) ||
      !arena_->allocate(tables_->lightInstances, lightInstances_.size()) ||
      !arena_->allocate(tables_->lightListStarts, lightLists_.empty() ? 0 : lightLists_.size() + 1) ||
      !arena_->allocate(tables_->lightListMembers, members))
    return false;
  size_t at = 0;
  for (size_t k = 0; k < lightLists_.size(); ++k) {
    tables_->lightListStarts[k] = uint32_t(at);
    std::copy(lightLists_[k].resolved.begin(), lightLists_[k].resolved.end(), tables_->lightListMembers.begin() + at);
    at += lightLists_[k].resolved.size();
  }
  if (!lightLists_.empty()) tables_->lightListStarts[lightLists_.size()] = uint32_t(at);
  std::copy(instances.begin(), instances.end(), tables_->instances.begin());
  std::copy(lights.begin(), lights.end(), tables_->lights.begin());
  std::copy(lightInstances_.begin(), lightInstances_.end(), tables_->lightInstances.begin());
  if (!publishLightTriangles(instances)) return false;
  tables_->compiles = compiles;
  return true;
}

}  // namespace sandray::render

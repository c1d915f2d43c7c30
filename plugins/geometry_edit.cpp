#include "plugins/geometry_edit.h"

#include <cstring>

namespace sandray::plugins {
namespace {

thread_local GeometryEdit* tActive = nullptr;

void identity(miMatrix m) {
  for (int i = 0; i < 16; ++i) m[i] = i % 5 == 0 ? 1.0f : 0.0f;
}

bool isIdentity(const miMatrix m) {
  for (int i = 0; i < 16; ++i)
    if (m[i] != (i % 5 == 0 ? 1.0f : 0.0f)) return false;
  return true;
}

// The flags a geometry shader set in an object or instance (visible, then the cast and
// receive modes), as the statements that say so; the defaults (on, 3) need none.
void appendVisibility(mi::Element& e, unsigned visible, const unsigned (&modes)[4], const SourceLocation& at) {
  if (!visible) e.statements.push_back(mi::Statement{"visible", {mi::Value::makeBoolean(false)}, {}, at});
  const char* const names[4] = {"shadow", "reflection", "refraction", "transparency"};
  for (int k = 0; k < 4; ++k)
    if ((modes[k] & 3) != 3) e.statements.push_back(mi::Statement{names[k], {mi::Value::makeInteger(modes[k] & 3)}, {}, at});
}
}  // namespace

// The element under construction, with the structures handed out to the shader and the
// vertex and polygon still open.
struct GeometryEdit::Building {
  Kind what;
  mi::Element element;
  miObject object{};
  miInstance instance{};
  miGroup group{};
  bool broken = false;  // a misuse was reported: the element is not defined
  // Object: the group and the vertex and polygon in progress.
  bool inGroup = false;
  mi::ObjectGroup current;
  bool vertexOpen = false;
  uint32_t position = 0;
  int normal = -1;
  int derivs[2] = {-1, -1};
  std::vector<std::vector<uint32_t>> textures;  // per texture space: 1 or 3 vector indices
  bool polygonOpen = false;
  bool convex = true;
  int32_t material = -1;
  uint32_t firstIndex = 0, loopStart = 0;
  bool hasHole = false;
};

GeometryEdit::GeometryEdit(db::Database& db, Messages& messages, std::string scope, SourceLocation at)
    : db_(db), messages_(messages), scope_(std::move(scope)), at_(std::move(at)) {}

GeometryEdit::~GeometryEdit() = default;

GeometryEdit::Scope::Scope(GeometryEdit& edit) : previous_(tActive) { tActive = &edit; }
GeometryEdit::Scope::~Scope() { tActive = previous_; }

GeometryEdit* GeometryEdit::active() { return tActive; }

void GeometryEdit::fail(const std::string& what) {
  messages_.error(Module::Plugins, at_, "geometry shader: " + what);
  if (building_) building_->broken = true;
}

void GeometryEdit::outOfMemory() {
  if (outOfMemory_) return;
  outOfMemory_ = true;
  building_.reset();
  results_.clear();
  messages_.error(Module::Plugins, at_, "geometry shader: out of memory; what it made is dropped");
}

std::string GeometryEdit::nameFor(const char* name, const char* kind) {
  if (name && *name) return scope_ + name;
  return scope_ + kind + std::to_string(++anonymous_);
}

db::Tag GeometryEdit::define(mi::Element&& e) {
  e.location = at_;
  std::string name = e.name;
  db::Tag tag = db_.define(std::move(e), false, messages_);
  defined_.push_back(std::move(name));
  return tag;
}

miObject* GeometryEdit::objectBegin(const char* name) {
  if (!start(Kind::Object, mi::ElementKind::Object, "mi_api_object_begin")) return nullptr;
  building_->element.name = nameFor(name, "object");
  building_->element.geometry = std::make_unique<mi::ObjectGeometry>();
  miObject& o = building_->object;
  o.type = miOBJECT_POLYGONS;
  o.visible = o.shadow = o.reflection = o.refraction = o.transparency = 3;
  o.face = 'a';
  return &o;
}

bool GeometryEdit::start(Kind what, mi::ElementKind kind, const char* call) {
  if (building_) {
    fail(std::string(call) + " inside another element; end that first");
    return false;
  }
  building_ = std::make_unique<Building>();
  building_->what = what;
  building_->element.kind = kind;
  return true;
}

bool GeometryEdit::building(Kind what, const char* failure) {
  if (building_ && building_->what == what) return true;
  fail(failure);
  return false;
}

bool GeometryEdit::inGroup(const char* call) {
  if (building_ && building_->what == Kind::Object && building_->inGroup) return true;
  fail(std::string(call) + " outside mi_api_object_group_begin .. _end");
  return false;
}

bool GeometryEdit::groupBegin(double merge) {
  if (!building_ || building_->what != Kind::Object || building_->inGroup) {
    fail("mi_api_object_group_begin outside an object, or inside another group");
    return false;
  }
  building_->inGroup = true;
  building_->current = mi::ObjectGroup{};
  if (merge > 0) {
    building_->current.hasMerge = true;
    building_->current.merge = merge;
  }
  return true;
}

bool GeometryEdit::addVector(const miVector& v) {
  if (!inGroup("mi_api_vector_xyz_add")) return false;
  mi::ObjectGroup& g = building_->current;
  g.vectors.push_back(v.x);
  g.vectors.push_back(v.y);
  g.vectors.push_back(v.z);
  return true;
}

// The vertex in progress goes into the group with what was added to it, in .mi order.
void GeometryEdit::closeVertex() {
  Building& b = *building_;
  if (!b.vertexOpen) return;
  b.vertexOpen = false;
  mi::VertexLayout layout;
  std::vector<uint32_t> ints{b.position};
  if (b.normal >= 0) {
    layout.normal = 1;
    ints.push_back(uint32_t(b.normal));
  }
  if (b.derivs[0] >= 0) {
    layout.derivs = 2;
    ints.push_back(uint32_t(b.derivs[0]));
    ints.push_back(uint32_t(b.derivs[1]));
  }
  for (const std::vector<uint32_t>& t : b.textures) {
    layout.textures.push_back(uint8_t(t.size()));
    ints.insert(ints.end(), t.begin(), t.end());
  }
  mi::appendVertex(b.current, layout, ints.data(), ints.size());
}

bool GeometryEdit::vertex(int position) {
  if (!inGroup("mi_api_vertex_add")) return false;
  Building& b = *building_;
  if (b.polygonOpen) {
    fail("mi_api_vertex_add inside a polygon; vertices come before the polygons of a group");
    return false;
  }
  const size_t vectors = b.current.vectors.size() / 3;
  if (position < 0 || size_t(position) >= vectors) {
    fail("mi_api_vertex_add: vector " + std::to_string(position) + " does not exist (the group has " +
         std::to_string(vectors) + ")");
    return false;
  }
  closeVertex();
  b.vertexOpen = true;
  b.position = uint32_t(position);
  b.normal = b.derivs[0] = b.derivs[1] = -1;
  b.textures.clear();
  return true;
}

// For a call that adds to the open vertex: is there one, and is `index` one of the group's vectors?
bool GeometryEdit::vertexVector(const char* call, int index) {
  if (!building_->vertexOpen) {
    fail(std::string(call) + " before mi_api_vertex_add");
    return false;
  }
  if (index < 0 || size_t(index) >= building_->current.vectors.size() / 3) {
    fail(std::string(call) + ": vector " + std::to_string(index) + " does not exist");
    return false;
  }
  return true;
}

bool GeometryEdit::vertexNormal(int vector) {
  if (!inGroup("mi_api_vertex_normal_add") || !vertexVector("mi_api_vertex_normal_add", vector)) return false;
  building_->normal = vector;
  return true;
}

bool GeometryEdit::vertexDerivs(int du, int dv) {
  if (!inGroup("mi_api_vertex_deriv_add") || !vertexVector("mi_api_vertex_deriv_add", du) ||
      !vertexVector("mi_api_vertex_deriv_add", dv))
    return false;
  building_->derivs[0] = du;
  building_->derivs[1] = dv;
  return true;
}

bool GeometryEdit::vertexTexture(int space, int bumpU, int bumpV) {
  if (!inGroup("mi_api_vertex_tex_add") || !vertexVector("mi_api_vertex_tex_add", space)) return false;
  std::vector<uint32_t> t{uint32_t(space)};
  if (bumpU >= 0 || bumpV >= 0) {
    if (!vertexVector("mi_api_vertex_tex_add", bumpU) || !vertexVector("mi_api_vertex_tex_add", bumpV)) return false;
    t.push_back(uint32_t(bumpU));
    t.push_back(uint32_t(bumpV));
  }
  if (building_->textures.size() >= 16) {
    fail("mi_api_vertex_tex_add: more than 16 texture spaces on one vertex");
    return false;
  }
  building_->textures.push_back(std::move(t));
  return true;
}

bool GeometryEdit::polygonBegin(bool convex, const std::string& material) {
  if (!inGroup("mi_api_poly_begin")) return false;
  Building& b = *building_;
  if (b.polygonOpen) {
    fail("mi_api_poly_begin inside another polygon");
    return false;
  }
  closeVertex();
  mi::ObjectGroup& g = b.current;
  b.material = -1;
  if (!material.empty()) {
    for (size_t i = 0; i < g.materialNames.size() && b.material < 0; ++i)
      if (g.materialNames[i] == material) b.material = int32_t(i);
    if (b.material < 0) {
      b.material = int32_t(g.materialNames.size());
      g.materialNames.push_back(material);
    }
  }
  b.polygonOpen = true;
  b.convex = convex;
  b.firstIndex = b.loopStart = uint32_t(g.indices.size());
  b.hasHole = false;
  return true;
}

bool GeometryEdit::polygonIndex(int vertex) {
  if (!inGroup("mi_api_poly_index_add")) return false;
  Building& b = *building_;
  if (!b.polygonOpen) {
    fail("mi_api_poly_index_add outside mi_api_poly_begin .. _end");
    return false;
  }
  if (vertex < 0 || uint32_t(vertex) >= b.current.vertexCount) {
    fail("mi_api_poly_index_add: vertex " + std::to_string(vertex) + " does not exist (the group has " +
         std::to_string(b.current.vertexCount) + ")");
    return false;
  }
  b.current.indices.push_back(uint32_t(vertex));
  return true;
}

bool GeometryEdit::polygonHole() {
  if (!inGroup("mi_api_poly_hole_add")) return false;
  Building& b = *building_;
  mi::ObjectGroup& g = b.current;
  if (!b.polygonOpen || g.indices.size() - b.loopStart < 3) {
    fail("mi_api_poly_hole_add needs an open polygon with at least 3 vertices before it");
    return false;
  }
  b.hasHole = true;
  b.loopStart = uint32_t(g.indices.size());
  g.holes.push_back(mi::PolygonHole{g.polygonCount, b.loopStart});
  return true;
}

bool GeometryEdit::polygonEnd() {
  if (!inGroup("mi_api_poly_end")) return false;
  Building& b = *building_;
  mi::ObjectGroup& g = b.current;
  if (!b.polygonOpen) {
    fail("mi_api_poly_end without mi_api_poly_begin");
    return false;
  }
  b.polygonOpen = false;
  if (g.indices.size() - b.loopStart < 3) {
    fail("a polygon needs at least 3 vertices, found " + std::to_string(g.indices.size() - b.loopStart));
    g.indices.resize(b.firstIndex);
    return false;
  }
  mi::appendPolygon(g, b.convex ? mi::PolygonRun::Kind::Convex : mi::PolygonRun::Kind::General, b.material, false,
                    b.firstIndex, b.hasHole);
  return true;
}

bool GeometryEdit::groupEnd() {
  if (!inGroup("mi_api_object_group_end")) return false;
  Building& b = *building_;
  if (b.polygonOpen) fail("mi_api_object_group_end inside a polygon");
  closeVertex();
  b.inGroup = false;
  b.element.geometry->groups.push_back(std::move(b.current));
  return true;
}

db::Tag GeometryEdit::objectEnd() {
  if (!building(Kind::Object, "mi_api_object_end without mi_api_object_begin")) return db::kNullTag;
  if (building_->inGroup) fail("mi_api_object_end inside a group; end it with mi_api_object_group_end");
  std::unique_ptr<Building> b = std::move(building_);
  if (b->broken) return db::kNullTag;
  if (b->object.mtl_is_label) b->element.statements.push_back(mi::Statement{"tagged", {}, {}, at_});
  const miObject& o = b->object;
  appendVisibility(b->element, o.visible, {o.shadow, o.reflection, o.refraction, o.transparency}, at_);
  return define(std::move(b->element));
}

miInstance* GeometryEdit::instanceBegin(const char* name) {
  if (!start(Kind::Instance, mi::ElementKind::Instance, "mi_api_instance_begin")) return nullptr;
  building_->element.name = nameFor(name, "instance");
  miInstance& i = building_->instance;
  identity(i.tf.global_to_local);
  identity(i.tf.local_to_global);
  i.tf.identity = miTRUE;
  i.visible = i.shadow = i.reflection = i.refraction = i.transparency = 3;
  i.face = 'a';
  return &i;
}

db::Tag GeometryEdit::instanceEnd(const char* item, db::Tag itemTag) {
  if (!building(Kind::Instance, "mi_api_instance_end without mi_api_instance_begin")) return db::kNullTag;
  std::unique_ptr<Building> b = std::move(building_);
  const db::StoredElement* target = itemTag ? db_.get(itemTag) : nullptr;
  if (!target && item && *item) {
    target = db_.find(scope_ + item);
    if (!target) target = db_.find(item);
  }
  if (!target) {
    fail("mi_api_instance_end: the item to instance (" + std::string(item && *item ? item : "tag " + std::to_string(itemTag)) +
         ") does not exist");
    return db::kNullTag;
  }
  mi::Element& e = b->element;
  e.item = target->element.name;
  const miInstance& i = b->instance;
  if (!isIdentity(i.tf.global_to_local)) {
    mi::Statement transform{"transform", {}, {}, at_};
    for (float v : i.tf.global_to_local) transform.args.push_back(mi::Value::makeFloat(v));
    e.statements.push_back(std::move(transform));
  }
  if (i.material) {
    const db::StoredElement* m = db_.get(i.material);
    if (m && m->element.kind == mi::ElementKind::Material)
      e.statements.push_back(mi::Statement{"material", {mi::Value::makeString(m->element.name)}, {}, at_});
    else
      fail("mi_api_instance_end: the instance's material (tag " + std::to_string(i.material) + ") is not a material");
  }
  if (i.off) e.statements.push_back(mi::Statement{"hide", {}, {}, at_});
  appendVisibility(e, i.visible, {i.shadow, i.reflection, i.refraction, i.transparency}, at_);
  return define(std::move(e));
}

miGroup* GeometryEdit::instgroupBegin(const char* name) {
  if (!start(Kind::Instgroup, mi::ElementKind::Instgroup, "mi_api_instgroup_begin")) return nullptr;
  building_->element.name = nameFor(name, "group");
  return &building_->group;
}

bool GeometryEdit::instgroupAdd(const char* member) {
  if (!building(Kind::Instgroup, "mi_api_instgroup_additem outside mi_api_instgroup_begin .. _end")) return false;
  const db::StoredElement* e = member ? db_.find(scope_ + member) : nullptr;
  if (!e && member) e = db_.find(member);
  if (!e || e->element.kind != mi::ElementKind::Instance) {
    fail("mi_api_instgroup_additem: no instance named \"" + std::string(member ? member : "") + "\"");
    return false;
  }
  building_->element.members.push_back(e->element.name);
  return true;
}

bool GeometryEdit::instgroupClear() {
  if (!building(Kind::Instgroup, "mi_api_instgroup_clear outside mi_api_instgroup_begin .. _end")) return false;
  building_->element.members.clear();
  return true;
}

db::Tag GeometryEdit::instgroupEnd() {
  if (!building(Kind::Instgroup, "mi_api_instgroup_end without mi_api_instgroup_begin")) return db::kNullTag;
  std::unique_ptr<Building> b = std::move(building_);
  return define(std::move(b->element));
}

bool GeometryEdit::addResult(miTag* result, db::Tag item) {
  const db::StoredElement* e = db_.get(item);
  if (!e || (e->element.kind != mi::ElementKind::Object && e->element.kind != mi::ElementKind::Instance &&
             e->element.kind != mi::ElementKind::Instgroup)) {
    fail("mi_geoshader_add_result: tag " + std::to_string(item) + " is not an object, instance or instance group");
    return false;
  }
  results_.push_back(item);
  if (result && !*result) *result = item;
  return true;
}

db::Tag GeometryEdit::finish(const std::string& groupName) {
  if (building_) fail("the shader returned inside an unfinished element; it is dropped");
  building_.reset();
  if (results_.empty()) return db::kNullTag;
  mi::Element group;
  group.kind = mi::ElementKind::Instgroup;
  group.name = groupName;
  for (db::Tag t : results_) {
    const db::StoredElement* e = db_.get(t);
    if (!e) continue;
    if (e->element.kind == mi::ElementKind::Instance) {
      group.members.push_back(e->element.name);
      continue;
    }
    // Groups hold instances: an object or a group among the results gets one of its own.
    mi::Element wrap;
    wrap.kind = mi::ElementKind::Instance;
    wrap.name = nameFor(nullptr, "instance");
    wrap.item = e->element.name;
    group.members.push_back(wrap.name);
    define(std::move(wrap));
  }
  return define(std::move(group));
}

}  // namespace sandray::plugins

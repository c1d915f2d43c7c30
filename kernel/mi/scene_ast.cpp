#include "mi/scene_ast.h"

namespace sandray::mi {

const char* elementKindName(ElementKind k) {
  switch (k) {
    case ElementKind::Options: return "options";
    case ElementKind::Camera: return "camera";
    case ElementKind::Light: return "light";
    case ElementKind::Material: return "material";
    case ElementKind::Texture: return "texture";
    case ElementKind::Instance: return "instance";
    case ElementKind::Instgroup: return "instgroup";
    case ElementKind::Object: return "object";
    case ElementKind::Shader: return "shader";
    case ElementKind::UserData: return "data";
    case ElementKind::LightProfile: return "lightprofile";
  }
  return "?";
}

const char* paramTypeName(ParamType t) {
  switch (t) {
    case ParamType::Boolean: return "boolean";
    case ParamType::Integer: return "integer";
    case ParamType::Scalar: return "scalar";
    case ParamType::String: return "string";
    case ParamType::Color: return "color";
    case ParamType::Vector: return "vector";
    case ParamType::Transform: return "transform";
    case ParamType::Shader: return "shader";
    case ParamType::ScalarTexture: return "scalar texture";
    case ParamType::ColorTexture: return "color texture";
    case ParamType::VectorTexture: return "vector texture";
    case ParamType::Light: return "light";
    case ParamType::Material: return "material";
    case ParamType::Geometry: return "geometry";
    case ParamType::LightProfile: return "lightprofile";
    case ParamType::Data: return "data";
    case ParamType::Spectrum: return "spectrum";
    case ParamType::Struct: return "struct";
  }
  return "?";
}

bool VertexLayout::operator==(const VertexLayout& o) const {
  return normal == o.normal && derivs == o.derivs && motion == o.motion && textures == o.textures &&
         users == o.users && flag == o.flag && flagHasValue == o.flagHasValue;
}

uint32_t VertexLayout::intsPerVertex() const {
  uint32_t n = 1u + normal + derivs + motion + users + (flagHasValue ? 1u : 0u);
  for (uint8_t t : textures) n += t;
  return n;
}

void appendVertex(ObjectGroup& g, const VertexLayout& layout, const uint32_t* ints, size_t count) {
  if (g.vertexRuns.empty() || !(g.vertexRuns.back().layout == layout))
    g.vertexRuns.push_back(VertexRun{g.vertexCount, static_cast<uint32_t>(g.vertexData.size()), layout});
  for (size_t i = 0; i < count; ++i) g.vertexData.push_back(ints[i]);
  ++g.vertexCount;
}

void appendPolygon(ObjectGroup& g, PolygonRun::Kind kind, int32_t material, bool labelled, uint32_t firstIndex,
                   bool hasHole) {
  const uint32_t size = static_cast<uint32_t>(g.indices.size()) - firstIndex;
  PolygonRun* run = g.polygonRuns.empty() ? nullptr : &g.polygonRuns.back();
  bool fixedFits = run && run->kind == kind && run->material == material && run->labelled == labelled &&
                   run->verticesEach == size && !hasHole;
  bool variableFits = run && run->kind == kind && run->material == material && run->labelled == labelled &&
                      run->verticesEach == 0;
  if (fixedFits) {
    ++run->count;
  } else if (variableFits) {
    ++run->count;
    g.polygonSizes.push_back(size);
  } else if (run && run->kind == kind && run->material == material && run->labelled == labelled && run->count == 1 &&
             run->verticesEach != 0) {
    // A one-polygon run becomes variable-sized rather than starting a new run per size.
    g.polygonSizes.push_back(run->verticesEach);
    g.polygonSizes.push_back(size);
    run->verticesEach = 0;
    ++run->count;
  } else {
    PolygonRun r{kind, g.polygonCount, 1, firstIndex, hasHole ? 0u : size, material, labelled};
    g.polygonRuns.push_back(r);
    if (hasHole) g.polygonSizes.push_back(size);
  }
  ++g.polygonCount;
}

Element cloneElement(const Element& e) {
  Element c;
  c.kind = e.kind;
  c.name = e.name;
  c.location = e.location;
  c.statements = e.statements;
  c.shaders = e.shaders;
  c.item = e.item;
  c.members = e.members;
  c.params = e.params;
  c.hasParams = e.hasParams;
  if (e.geometry) c.geometry = std::make_unique<ObjectGeometry>(*e.geometry);
  return c;
}

uint32_t TriangleList::labelOf(uint32_t triangle) const {
  uint32_t label = 0;
  for (const LabelRun& r : labels) {
    if (r.firstTriangle > triangle) break;
    label = r.label;
  }
  return label;
}

bool switchesOn(const Value& v) {
  switch (v.kind) {
    case Value::Kind::Boolean: return v.boolean;
    case Value::Kind::Integer:
    case Value::Kind::Float: return v.number != 0;
    default: return v.text != "off";
  }
}

const Statement* lastStatement(const Element& e, const char* keyword) {
  const Statement* found = nullptr;
  for (const Statement& s : e.statements)
    if (s.keyword == keyword) found = &s;
  return found;
}

int Declaration::version() const {
  for (const Statement& s : options)
    if (s.keyword == "version" && !s.args.empty()) return static_cast<int>(s.args[0].integer);
  return 0;
}

}  // namespace sandray::mi

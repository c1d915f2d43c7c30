// What the parser hands to a Target: plain, owning C++ values. The database
// stores these as they are; the echo writer prints them back.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/pod_array.h"
#include "base/source_location.h"

namespace sandray::mi {

struct Param;
struct Value;
using ValueList = std::vector<Value>;

// One value in a parameter list, a statement's arguments or a default.
struct Value {
  enum class Kind : uint8_t {
    Null, Boolean, Integer, Float, String, Symbol, Bytes,
    Connection,  // = "shader" or = "shader.field": the parameter takes a shader's result
    Interface,   // = interface "param": bound to a phenomenon interface parameter
    Struct,      // { "member" value, ... }
    Array,       // [ value..., value..., ... ]
    ParamList,   // ( "name" value, ... ) inside a statement (state shaders, instance parameters)
  };
  Kind kind = Kind::Null;
  bool boolean = false;
  int64_t integer = 0;
  double number = 0;
  std::string text;                 // String, Symbol, Bytes (hex), Connection, Interface
  std::vector<Param> members;       // Struct, ParamList
  std::vector<ValueList> elements;  // Array: each element is one or more values

  static Value null() { return Value{}; }
  static Value makeBoolean(bool b);
  static Value makeInteger(int64_t i);
  static Value makeFloat(double f);
  static Value makeString(std::string s);
  static Value makeSymbol(std::string s);
  bool isNumber() const { return kind == Kind::Integer || kind == Kind::Float; }
};

struct Param {
  std::string name;
  ValueList values;
  SourceLocation location;
};

// One entry of a shader list.
struct ShaderCall {
  enum class Kind : uint8_t {
    Anonymous,  // "declared_shader" (params)
    Reference,  // = "named_shader"
    Inline,     // = [incremental] shader "named_shader" "declared_shader" (params)
  };
  Kind kind = Kind::Anonymous;
  std::string declaration;  // Anonymous, Inline
  std::string name;         // Reference, Inline (fully qualified)
  bool incremental = false; // Inline
  std::vector<Param> params;
  SourceLocation location;
};
using ShaderList = std::vector<ShaderCall>;

// A keyword statement inside a block: `trace depth 2 2 4`, `output "rgb" "x.tif"`,
// `lens "mylens" (...)`. The keyword is the canonical phrase ("trace depth").
struct Statement {
  std::string keyword;
  ValueList args;
  ShaderList shaders;  // statements that take a shader list
  SourceLocation location;
};

// A `gui` block, kept as its tokens so -echo can write it back.
struct GuiToken {
  enum class Kind : uint8_t { Word, String, Number, Punct };
  Kind kind;
  std::string text;
};
struct GuiBlock {
  std::vector<GuiToken> tokens;  // from `gui` to the closing brace, inclusive
  SourceLocation location;
};

// ----- object geometry, stored flat -----

// A run of vertices that share one layout (which of n, d, t, m, u they carry).
struct VertexLayout {
  uint8_t normal = 0;       // 0 or 1
  uint8_t derivs = 0;       // 0, 2, 3 or 5 indices after 'd'
  uint8_t motion = 0;       // 0 or 1
  std::vector<uint8_t> textures;  // per 't': 1 or 3 indices
  uint8_t users = 0;        // number of 'u'
  uint8_t flag = 0;         // 0 none, 1 cusp, 2 conic, 3 corner, 4 dart
  bool flagHasValue = false;
  bool operator==(const VertexLayout& o) const;
  uint32_t intsPerVertex() const;  // v + the rest
};
struct VertexRun {
  uint32_t firstVertex;
  uint32_t dataOffset;  // into ObjectGroup::vertexData
  VertexLayout layout;
};

// Consecutive polygons of one kind, size and material share a run.
struct PolygonRun {
  enum class Kind : uint8_t { Convex, General, Strip, Fan };
  Kind kind;
  uint32_t firstPolygon;
  uint32_t count;
  uint32_t firstIndex;     // into ObjectGroup::indices
  uint32_t verticesEach;   // 0 when the run's polygons have different sizes (see sizes)
  int32_t material;        // index into materialNames, -1 none; with 'tagged', the label
  bool labelled;           // material is an integer label
};

struct PolygonHole {
  uint32_t polygon;       // polygon index within the group
  uint32_t firstIndex;    // where the hole loop starts in ObjectGroup::indices
};

struct ObjectGroup {
  std::string name;
  bool hasMerge = false;
  double merge = 0;
  PodArray<float> vectors;        // x y z per vector
  uint32_t vertexCount = 0;
  std::vector<VertexRun> vertexRuns;
  PodArray<uint32_t> vertexData;  // per vertex: v, then the layout's other indices
  std::vector<PolygonRun> polygonRuns;
  PodArray<uint32_t> indices;     // polygon vertex indices, polygons back to back
  PodArray<uint32_t> polygonSizes;  // per polygon in runs with verticesEach == 0 (incl. holes)
  std::vector<PolygonHole> holes;
  std::vector<std::string> materialNames;
  std::vector<Statement> other;   // free-form, curve, surface, approximation statements, in order
  uint32_t polygonCount = 0;
};

// `trilist vertex N p [n] [t D]... [b K] ... triangle M [...] end trilist`
struct TriangleList {
  uint32_t vertexCount = 0;
  uint32_t triangleCount = 0;
  std::vector<std::string> layout;  // "p", "n", "t 2", "b 2", ... as written
  uint32_t floatsPerVertex = 0;
  PodArray<float> vertices;
  PodArray<uint32_t> indices;       // three vertex indices per triangle
  // Triangle labels, run-length coded (exporters mostly write one label for all).
  struct LabelRun {
    uint32_t firstTriangle;
    uint32_t label;
  };
  std::vector<LabelRun> labels;
  uint32_t labelOf(uint32_t triangle) const;
  std::vector<Statement> approximations;
};

// Appends one vertex: `ints` holds its v index, then the indices `layout` names, in order.
void appendVertex(ObjectGroup& g, const VertexLayout& layout, const uint32_t* ints, size_t count);
// Appends the polygon whose vertex indices (holes' loops included) were appended to g.indices
// from firstIndex on; consecutive polygons of one kind, size and material share a run.
void appendPolygon(ObjectGroup& g, PolygonRun::Kind kind, int32_t material, bool labelled, uint32_t firstIndex,
                   bool hasHole);

struct ObjectGeometry {
  std::vector<Statement> bases;     // `basis` statements
  std::vector<ObjectGroup> groups;
  std::vector<TriangleList> trilists;
  std::vector<Statement> other;     // hair, file, intersection, subdivision ...
};

// ----- toplevel elements -----

enum class ElementKind : uint8_t {
  Options, Camera, Light, Material, Texture, Instance, Instgroup, Object, Shader, UserData, LightProfile,
};
const char* elementKindName(ElementKind k);

struct Element {
  ElementKind kind;
  std::string name;  // fully qualified
  SourceLocation location;
  std::vector<Statement> statements;  // the block's keyword statements, in order
  ShaderList shaders;  // material/light/named shader/texture shader/instance geometry
  // Instance: the instanced item; Texture: the file name (empty for shader textures);
  // UserData: the declaration name.
  std::string item;
  std::vector<std::string> members;   // Instgroup members
  std::vector<Param> params;          // Instance and UserData parameters
  bool hasParams = false;
  std::unique_ptr<ObjectGeometry> geometry;  // Object
};

Element cloneElement(const Element& e);
// The last statement of `e` with this keyword (a later one overrides an earlier one), or null.
const Statement* lastStatement(const Element& e, const char* keyword);
// Whether a statement's value switches something on: `on`/`true`, a number other than 0, a
// word other than `off`.
bool switchesOn(const Value& v);

// ----- declarations -----

enum class ParamType : uint8_t {
  Boolean, Integer, Scalar, String, Color, Vector, Transform, Shader, ScalarTexture,
  ColorTexture, VectorTexture, Light, Material, Geometry, LightProfile, Data, Spectrum, Struct,
};
const char* paramTypeName(ParamType t);

struct ParamDecl {
  ParamType type = ParamType::Scalar;
  bool array = false;
  std::string name;
  std::vector<ParamDecl> members;  // Struct
  bool hasDefault = false;
  ValueList defaultValue;
  std::vector<std::string> metadata;  // '#:' lines that follow the parameter
  SourceLocation location;
};

struct ResultDecl {
  bool present = false;          // old style `declare "x" (...)` without a type: color
  bool isStruct = false;
  ParamType type = ParamType::Color;
  std::vector<ParamDecl> members;
};

struct Declaration {
  enum class Kind : uint8_t { Shader, Phenomenon, Data };
  Kind kind = Kind::Shader;
  bool oldStyle = false;              // no `shader` keyword and no `end declare`
  std::string name;
  ResultDecl result;
  std::vector<ParamDecl> params;
  std::vector<Statement> options;     // version, apply, scanline, trace, ...
  std::vector<GuiBlock> guis;
  std::vector<std::string> metadata;  // '#:' lines of the declaration itself
  // Phenomenon body: its own shaders, materials, lights, instances, and root/outputs.
  std::vector<Element> body;
  std::vector<Statement> phenomenonItems;  // root, output, lens, volume, environment, ...
  SourceLocation location;

  int version() const;  // `version N`, 0 when absent
};

// ----- commands -----

struct RegistryItem {
  std::string key;
  std::string value;
};
struct Registry {
  std::string name;
  std::vector<RegistryItem> items;
  SourceLocation location;
};

}  // namespace sandray::mi

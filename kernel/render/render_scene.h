// What a render needs, compiled from the database: the instances reachable from the
// root group with their world transforms and materials, one triangle mesh (and one
// Embree BVH) per object however often it is instanced, and Embree instances on top.
// An object whose version did not change keeps its mesh and BVH for the next render.
//
// Meshes, instances and lights live in a shared-memory arena (scene_arena.h) that a
// sandboxed worker can map and read as they are; the BVHs are this process's own, built
// over the arena's vertex and index arrays in place.
#pragma once

#include <embree3/rtcore.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "base/messages.h"
#include "db/database.h"
#include "plugins/element_views.h"
#include "render/camera_model.h"
#include "render/ray_visibility.h"
#include "render/scene_arena.h"

namespace sandray::render {

// Texture spaces kept per vertex; further `t` spaces of a vertex are not rendered.
constexpr int kMaxTextureSpaces = 8;

// One object's triangles, in the arena. Per-vertex arrays are empty when no vertex has the data.
struct Mesh {
  ArenaArray<float> positions;     // x y z pad per vertex, and one padding vertex (Embree reads 16 bytes)
  ArenaArray<float> normals;       // x y z per vertex (`n`)
  ArenaArray<float> uvs;           // textureSpaces x (x y z) per vertex (`t`)
  ArenaArray<float> bumps;         // textureSpaces x (u: x y z, v: x y z) per vertex (`t` with a bump basis)
  ArenaArray<float> derivs;        // derivCount x (x y z) per vertex: dP/du, dP/dv, d2P/du2, d2P/dv2, d2P/dudv
  ArenaArray<uint32_t> indices;    // three per triangle
  ArenaArray<db::Tag> materials;   // per triangle; 0: the instance's material
  ArenaArray<uint32_t> labels;     // per triangle (trilist labels), else empty
  uint32_t textureSpaces = 0;
  uint32_t derivCount = 0;
  uint32_t label = 0;              // the object's `tag`
  uint64_t version = 0;            // the object's version it was built from
  size_t vertices() const { return positions.empty() ? 0 : positions.size() / 4 - 1; }
  size_t triangles() const { return indices.size() / 3; }
};

enum class LightKind { Point, Spot, Directional };
enum class AreaShape { None, Rectangle, Disc, Sphere, Cylinder, Object };

struct SceneLight {
  db::Tag instance = db::kNullTag;
  db::Tag light = db::kNullTag;
  LightKind kind = LightKind::Point;
  Vec3 origin;     // world space
  Vec3 direction;  // world space, unit length (spot and directional lights)
  float spread = 0;
  // Area lights: the shape around `origin` (world space) and its samples (u x v).
  AreaShape area = AreaShape::None;
  Vec3 edgeU, edgeV;   // rectangle: the two edges; disc: the normal in edgeU; cylinder: the axis in edgeU
  float radius = 0;    // disc, sphere, cylinder
  int samplesU = 1, samplesV = 1;
  // Object lights: triangles [firstTriangle, firstTriangle + triangleCount) of SceneTables::lightTriangles.
  uint32_t firstTriangle = 0, triangleCount = 0;
  int samples() const { return area == AreaShape::None ? 1 : samplesU * samplesV; }
};

struct SceneInstance {
  db::Tag instance = db::kNullTag;
  db::Tag material = db::kNullTag;  // the instance's material (inherited by geometry without one)
  char face = 0;                     // the instance's `face`: 'f', 'b', 'a'; 0 follows the options
  RayVisibility visibility;          // its flags over its object's (ray_visibility.h)
  int lightList = -1;                // its `light` list (or an enclosing group instance's), or -1
  Matrix4 worldToLocal{}, localToWorld{};
  db::Tag object = db::kNullTag;
  boost::interprocess::offset_ptr<const Mesh> mesh;
};

constexpr size_t kLightTriangleFloats = 10;

// Where a process that maps the arena finds the scene (SceneArena::root()).
struct SceneTables {
  ArenaArray<SceneInstance> instances;  // index = the Embree instance id
  ArenaArray<SceneLight> lights;
  ArenaArray<uint32_t> lightInstances;  // the light instances, in scene order
  // The instances' `light` lists, resolved to light instances: list k is
  // lightListMembers[lightListStarts[k] .. lightListStarts[k + 1]).
  ArenaArray<uint32_t> lightListStarts;
  ArenaArray<uint32_t> lightListMembers;
  // Object lights' triangles in world space: x y z of three corners, then the area of every
  // triangle of the light up to and including this one (kLightTriangleFloats each).
  ArenaArray<float> lightTriangles;
  uint64_t compiles = 0;                // how often the scene was compiled
};

class RenderScene {
 public:
  // Lights are read through `views` (their miLight structs, as shaders see them).
  RenderScene(Messages& messages, plugins::ElementViews& views);
  ~RenderScene();
  RenderScene(const RenderScene&) = delete;
  RenderScene& operator=(const RenderScene&) = delete;

  // Compiles what `root` reaches into the arena. Returns false after reporting a problem.
  bool compile(const db::Database& db, const db::StoredElement& root);
  // Builds the BVHs this process traces with (those of meshes that changed since the last
  // time) and the top-level scene. A render shaded in sandbox workers never needs them here.
  void prepareTracing();
  // Inside a sandbox worker: maps the scene another process compiled (read-only) and builds
  // this process's BVHs over its buffers. Returns false after reporting a problem.
  bool attach(const std::string& arenaName, uint64_t rootHandle);

  RTCScene top() const { return top_; }  // null until prepareTracing
  // Empty until a compile succeeded (and after one that failed half way).
  const ArenaArray<SceneInstance>& instances() const { return tables().instances; }
  const SceneLight* light(db::Tag instance) const;
  const ArenaArray<SceneLight>& lights() const { return tables().lights; }
  const ArenaArray<float>& lightTriangles() const { return tables().lightTriangles; }
  const SceneArena& arena() const { return *arena_; }
  // The light instances of the scene, in the order they were met.
  const std::vector<unsigned>& lightInstances() const { return lightInstances_; }
  // The light instances an instance's `light` list lets through; null without a list. An
  // instance reached through group instances with different lists gets the first one met.
  const std::vector<unsigned>* instanceLights(db::Tag instance) const;
  size_t meshesBuilt() const { return meshesBuilt_; }  // during the last compile
  double bvhSeconds() const { return bvhSeconds_; }    // of the last compile, building BVHs
  size_t triangles() const;  // over the objects reachable in the last compile

 private:
  // An instance's `light ["exclusive"] [names]`, as written.
  struct LightList {
    std::vector<db::Tag> named;
    bool exclusive = false;
    std::vector<unsigned> resolved;  // the light instances it lets through
  };
  // `material`: the nearest instance material above (materials are inherited down the
  // hierarchy; an instance's own replaces it for what is below).
  // `visibility`: the nearest flags above; `forced`: those of the outermost instance above
  // with `override`, which win over everything below.
  struct InheritedVisibility {
    VisibilityFlags nearest, forced;
  };
  bool walk(const db::Database& db, const db::StoredElement& group, const Matrix4& worldToGroup, int lightList,
            db::Tag material, const InheritedVisibility& visibility, int depth);
  int lightListOf(const db::Database& db, const mi::Element& instance, int inherited);
  // Makes sure the arena holds what the meshes to build need, moving to a larger one (and
  // so rebuilding every mesh) when it does not, or when `grow` says so. False after reporting.
  bool reserveArena(const db::Database& db, const std::vector<db::Tag>& objects, bool grow, const SourceLocation& at);
  const Mesh* meshFor(const db::Database& db, const db::StoredElement& object);
  RTCScene buildBvh(const Mesh& mesh);
  void attachInstances();  // the top-level scene over tables_->instances and bvhs_
  void releaseMesh(db::Tag object);
  void addLight(const db::StoredElement& instance, const db::StoredElement& light, const Matrix4& worldToLocal);
  // Object lights: the instance whose triangles each one samples (by name until the walk is done).
  void resolveObjectLights(const db::Database& db);
  bool publishLightTriangles(const std::vector<SceneInstance>& instances);
  bool buildMesh(const db::Database& db, const mi::Element& object, Mesh& mesh);
  bool publishTables(const std::vector<SceneInstance>& instances, const std::vector<SceneLight>& lights);
  const SceneTables& tables() const {
    static const SceneTables none;
    return tables_ ? *tables_ : none;
  }

  Messages& messages_;
  plugins::ElementViews& views_;
  RTCDevice device_;
  RTCScene top_ = nullptr;
  std::unique_ptr<SceneArena> arena_;
  SceneTables* tables_ = nullptr;            // in the arena
  std::map<db::Tag, Mesh*> meshes_;          // in the arena, by object
  std::map<db::Tag, RTCScene> bvhs_;         // this process's BVH of each mesh
  std::vector<SceneInstance> instances_;     // while compiling
  std::vector<std::pair<size_t, std::string>> objectLightNames_;  // light, its object instance's name
  std::vector<std::pair<size_t, size_t>> objectLights_;             // light, its instance (index)
  std::vector<SceneLight> lights_;           // while compiling
  std::vector<unsigned> lightInstances_;
  std::vector<LightList> lightLists_;
  std::map<db::Tag, int> instanceLightLists_;  // instance tag -> index into lightLists_
  bool traceable_ = false;  // prepareTracing ran since the last compile
  size_t meshesBuilt_ = 0;
  double bvhSeconds_ = 0;
};

// A 4x4 product in mental ray's row-vector order: p * (a * b) = (p * a) * b.
Matrix4 multiply(const Matrix4& a, const Matrix4& b);

}  // namespace sandray::render

// Renderer, rays: tracing and shading hits, the environment, secondary, eye and probe rays.
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <vector>

#include "base/cache_line_allocator.h"
#include "base/stack_depth.h"
#include "render/ray_math.h"
#include "shader.h"

namespace sandray::render {

void Renderer::startState(miState& state, int kind, const Ray& ray) const {
  std::memset(&state, 0, sizeof state);
  state.version = MI_STATE_VERSION;
  state.camera_inst = cameraInstance_;
  state.camera = camera_;
  state.options = options_;
  state.type = static_cast<miRay_type>(kind);
  state.org = mv(ray.origin);
  state.dir = mv(ray.direction);
}

bool Renderer::culls(const SceneInstance& instance, const Vec3& normal, const Vec3& direction) const {
  char face = instance.face ? instance.face : (options_ ? options_->face : 'a');
  if (face == 'a' || face == 0) return false;
  bool back = dot(normal, direction) > 0;
  return (face == 'f' && back) || (face == 'b' && !back);
}

namespace {

// Whether this thread's stack holds another level of the ray tree (see kRayTreeStackBytes);
// a ray it does not hold is counted as cut.
bool stackHoldsAnotherRay() {
  const char* here = stackPosition();
  const bool tooDeep = tSampleStack && here < tSampleStack && size_t(tSampleStack - here) > kRayTreeStackBytes;
  if (!tooDeep && stackBytesLeft() > kStackReserveBytes) return true;
  ++tCounters.raysCut;
  return false;
}

thread_local PerThreadVector<ShadingFootprint> tFootprints;  // written per shading point

// What the last ray traced from a state met, kept after its trace returns: shaders read
// state->child->dist, point and normal then (mib_dielectric's absorption, for one), as in
// mental ray. One per thread: it describes the thread's latest finished trace, which is the
// one the shader that traced it reads. Pointers into the finished ray's stack are cleared.
thread_local miState tFinishedChild;

void publishFinishedChild(miState* parent, const miState& child) {
  tFinishedChild = child;
  tFinishedChild.tex_list = tFinishedChild.bump_x_list = tFinishedChild.bump_y_list = tFinishedChild.derivs = nullptr;
  tFinishedChild.pri = nullptr;
  tFinishedChild.shader = nullptr;
  tFinishedChild.child = nullptr;
  tFinishedChild.user = nullptr;
  parent->child = &tFinishedChild;
}

// Keeps a hit's footprint on the thread's stack while its shaders run.
struct FootprintScope {
  explicit FootprintScope(const ShadingFootprint& f) { tFootprints.push_back(f); }
  ~FootprintScope() { tFootprints.pop_back(); }
};

}  // namespace

const ShadingFootprint* Renderer::currentFootprint() {
  return tFootprints.empty() ? nullptr : &tFootprints.back();
}

bool Renderer::trace(const Ray& ray, const RaySource& from, miColor* result) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = rayHitFor(ray, from.mask);
  rtcIntersect1(scene_->top(), &context, &rh);
  return shadeHit(ray, rh, from, result);
}

bool Renderer::runVolume(miTag volume, miColor* result, miState* state) {
  if (volume < kVolumeTagBase || volume - kVolumeTagBase >= volumes_.size()) return true;
  const plugins::BoundList& list = volumes_[volume - kVolumeTagBase];
  if (list.empty()) return true;
  ++tCounters.shaderCalls;
  return shaders_.run(list, result, state);
}

bool Renderer::shadeHit(const Ray& ray, RTCRayHit& rh, const RaySource& from, miColor* result) {
  miState* parent = from.parent;
  const int kind = from.kind;
  // `face front` or `face back` (options, or the instance's own) skips hits on the other side.
  const SceneInstance* hitInstance = nullptr;
  Vec3 geometric;
  for (int culled = 0;; ++culled) {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return shadeEnvironment(ray, from, result);
    hitInstance = &scene_->instances()[rh.hit.instID[0]];
    // Embree's geometric normal, cross(v1 - v0, v2 - v0), is in the object's space.
    geometric = normalToWorld(hitInstance->worldToLocal, Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
    if (culled >= 64 || !culls(*hitInstance, geometric, ray.direction)) break;
    rh.ray.tnear = rh.ray.tfar * (1 + 1e-6f) + 1e-6f;  // on past the culled side
    rh.ray.tfar = ray.tfar;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene_->top(), &context, &rh);
  }
  ++tCounters.hits;
  const SceneInstance& si = *hitInstance;
  const Mesh& mesh = *si.mesh;
  uint32_t prim = rh.hit.primID;
  uint32_t i0 = 0, i1 = 0, i2 = 0;  // the vertices, read only when there is per-vertex data
  if (!mesh.normals.empty() || !mesh.uvs.empty() || !mesh.derivs.empty()) {
    i0 = mesh.indices[size_t(prim) * 3];
    i1 = mesh.indices[size_t(prim) * 3 + 1];
    i2 = mesh.indices[size_t(prim) * 3 + 2];
  }
  float u = rh.hit.u, v = rh.hit.v, w = 1 - u - v;
  Vec3 shading = geometric;
  if (!mesh.normals.empty()) {
    const float *n0 = &mesh.normals[size_t(i0) * 3], *n1 = &mesh.normals[size_t(i1) * 3], *n2 = &mesh.normals[size_t(i2) * 3];
    shading = normalToWorld(si.worldToLocal, Vec3{w * n0[0] + u * n1[0] + v * n2[0], w * n0[1] + u * n1[1] + v * n2[1],
                                                  w * n0[2] + u * n1[2] + v * n2[2]});
  }
  miState state;
  startState(state, kind, ray);
  state.raster_x = parent ? parent->raster_x : from.rasterX;
  state.raster_y = parent ? parent->raster_y : from.rasterY;
  state.parent = parent;
  if (parent) {
    parent->child = &state;
    state.reflection_level = from.reflectionLevel;
    state.refraction_level = from.refractionLevel;
    state.ior_in = parent->ior;
  }
  state.dist = rh.ray.tfar;
  Vec3 hit{ray.origin.x + ray.direction.x * rh.ray.tfar, ray.origin.y + ray.direction.y * rh.ray.tfar,
           ray.origin.z + ray.direction.z * rh.ray.tfar};
  state.point = mv(hit);
  // Normals face the ray; a back-side hit is flagged.
  if (dot(geometric, ray.direction) > 0) {
    geometric = Vec3{-geometric.x, -geometric.y, -geometric.z};
    shading = Vec3{-shading.x, -shading.y, -shading.z};
    state.inv_normal = miTRUE;
  }
  state.normal_geom = mv(geometric);
  state.normal = mv(shading);
  state.dot_nd = dot(shading, ray.direction);
  state.bary[0] = w;
  state.bary[1] = u;
  state.bary[2] = v;
  state.instance = si.instance;
  // Per-vertex data, interpolated: every texture space with its bump basis, the surface
  // derivatives (object-space vectors carried to world space like the normal).
  miVector spaces[kMaxTextureSpaces], bumpU[kMaxTextureSpaces], bumpV[kMaxTextureSpaces], derivs[5];
  auto interpolate = [&](const ArenaArray<float>& data, size_t stride, size_t at) {
    const float *a0 = &data[i0 * stride + at], *a1 = &data[i1 * stride + at], *a2 = &data[i2 * stride + at];
    return Vec3{w * a0[0] + u * a1[0] + v * a2[0], w * a0[1] + u * a1[1] + v * a2[1], w * a0[2] + u * a1[2] + v * a2[2]};
  };
  if (const size_t n = mesh.textureSpaces; n > 0) {
    // The spaces past the mesh's read as zero. Only here: without texture spaces the lists are
    // not handed out, and zeroing them was a tenth of the time of every hit.
    for (size_t k = n; k < size_t(kMaxTextureSpaces); ++k) spaces[k] = bumpU[k] = bumpV[k] = miVector{0, 0, 0};
    for (size_t k = 0; k < n; ++k) {
      spaces[k] = mv(interpolate(mesh.uvs, 3 * n, 3 * k));
      if (!mesh.bumps.empty()) {
        bumpU[k] = mv(transformVector(si.localToWorld, interpolate(mesh.bumps, 6 * n, 6 * k)));
        bumpV[k] = mv(transformVector(si.localToWorld, interpolate(mesh.bumps, 6 * n, 6 * k + 3)));
      }
    }
    state.tex_list = spaces;
    state.tex = spaces[0];
    if (!mesh.bumps.empty()) {
      state.bump_x_list = bumpU;
      state.bump_y_list = bumpV;
    }
  }
  if (const size_t n = mesh.derivCount; n > 0) {
    for (size_t k = 0; k < n; ++k) derivs[k] = mv(transformVector(si.localToWorld, interpolate(mesh.derivs, 3 * n, 3 * k)));
    for (size_t k = n; k < std::size(derivs); ++k) derivs[k] = miVector{0, 0, 0};  // the ones the mesh lacks read as zero
    state.derivs = derivs;
  }
  HitTriangle triangle{&mesh, prim};
  state.pri = reinterpret_cast<miRc_intersection*>(&triangle);  // opaque to shaders: mi_tri_vectors reads it
  state.label = mesh.labels.empty() ? mesh.label : mesh.labels[prim];
  state.thread = tCounters.thread;
  state.shadow_tol = surfaceOffset(hit, state.dist);
  // The pixel's cone at this hit, laid on the surface (its width across the ray, stretched by
  // 1 / cos along it) and carried into texture space 0 through the triangle's edges: what a
  // filtered texture averages over.
  ShadingFootprint footprint;
  footprint.pathLength = (parent && !tFootprints.empty() ? tFootprints.back().pathLength : 0) + state.dist;
  footprint.visibility = si.visibility;
  footprint.rayMask = rh.ray.mask;
  if (!mesh.uvs.empty()) {
    const float* p0 = &mesh.positions[size_t(i0) * 4];
    const float* p1 = &mesh.positions[size_t(i1) * 4];
    const float* p2 = &mesh.positions[size_t(i2) * 4];
    Vec3 e1 = transformVector(si.localToWorld, Vec3{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]});
    Vec3 e2 = transformVector(si.localToWorld, Vec3{p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]});
    const size_t uvStride = 3 * size_t(mesh.textureSpaces);
    const float *t0 = &mesh.uvs[i0 * uvStride], *t1 = &mesh.uvs[i1 * uvStride], *t2 = &mesh.uvs[i2 * uvStride];
    float g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2), det = g11 * g22 - g12 * g12;
    Vec3 across = cross(geometric, ray.direction);
    if (dot(across, across) < 1e-12f)  // head on: any direction in the surface will do
      across = cross(geometric, std::fabs(geometric.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0});
    across = unit(across);
    float facing = std::max(0.05f, std::fabs(dot(geometric, ray.direction)));
    float cone = pixelWidth_ + pixelSpread_ * static_cast<float>(footprint.pathLength);
    if (det > 0) {
      Vec3 along = cross(across, geometric);  // unit: across and geometric are orthonormal
      // A vector in the triangle's plane as a e1 + b e2, then the same in texture space.
      auto toTexture = [&](const Vec3& v, float& ds, float& dt) {
        float v1 = dot(v, e1), v2 = dot(v, e2);
        float a = (g22 * v1 - g12 * v2) / det, b = (g11 * v2 - g12 * v1) / det;
        ds = a * (t1[0] - t0[0]) + b * (t2[0] - t0[0]);
        dt = a * (t1[1] - t0[1]) + b * (t2[1] - t0[1]);
      };
      toTexture(Vec3{across.x * cone, across.y * cone, across.z * cone}, footprint.texture.dsdx, footprint.texture.dtdx);
      float stretched = cone / facing;
      toTexture(Vec3{along.x * stretched, along.y * stretched, along.z * stretched}, footprint.texture.dsdy,
                footprint.texture.dtdy);
    }
  }
  FootprintScope scope(footprint);
  db::Tag material = mesh.materials[prim] ? mesh.materials[prim] : si.material;
  state.material = material;
  // The ray came through `volume`; a refraction or transparency ray from here goes into the
  // material's own volume unless the material shader says otherwise.
  state.volume = from.volume;
  const BoundMaterial* bound = material ? boundMaterial(material) : nullptr;
  if (bound) state.refraction_volume = bound->volume;
  bool shaded = false;
  if (bound && !bound->shaders.empty()) {
    ++tCounters.shaderCalls;
    shaded = shaders_.run(bound->shaders, result, &state);
  }
  // The volume the material shader left in the state has the last word, as in mental ray.
  if (state.volume) shaded = runVolume(state.volume, result, &state);
  if (parent) publishFinishedChild(parent, state);
  return shaded;  // no material: nothing to shade, as a hull
}

bool Renderer::shadeEnvironment(const Ray& ray, const RaySource& from, miColor* result) {
  // A ray that leaves a material with an `environment` of its own meets that one.
  const plugins::BoundList* environment = &environment_;
  if (from.parent && from.parent->material)
    if (const BoundMaterial* m = boundMaterial(from.parent->material); m && !m->environment.empty())
      environment = &m->environment;
  if (environment->empty() && !from.volume) return false;
  miState state;
  startState(state, miRAY_ENVIRONMENT, ray);
  state.parent = from.parent;
  state.raster_x = from.parent ? from.parent->raster_x : from.rasterX;
  state.raster_y = from.parent ? from.parent->raster_y : from.rasterY;
  if (from.parent) {
    state.reflection_level = from.parent->reflection_level;
    state.refraction_level = from.parent->refraction_level;
  }
  bool shaded = false;
  if (!environment->empty()) {
    ++tCounters.shaderCalls;
    shaded = shaders_.run(*environment, result, &state);
  }
  // A ray to infinity has dist 0; a volume it passes through still colours it.
  state.volume = from.volume;
  if (state.volume) shaded = runVolume(state.volume, result, &state);
  if (from.parent) publishFinishedChild(from.parent, state);  // dist 0: nothing was hit
  return shaded;
}

bool Renderer::triangleVectors(const void* stateIn, int which, int space, const float* vertices[3]) {
  const auto* state = static_cast<const miState*>(stateIn);
  const auto* hit = state ? reinterpret_cast<const HitTriangle*>(state->pri) : nullptr;
  if (!hit || !hit->mesh) return false;
  const Mesh& m = *hit->mesh;
  for (int k = 0; k < 3; ++k) {
    size_t v = m.indices[size_t(hit->primitive) * 3 + size_t(k)];
    if (which == 'p') {
      vertices[k] = &m.positions[v * 4];
    } else if (which == 'n' && !m.normals.empty()) {
      vertices[k] = &m.normals[v * 3];
    } else if (which == 't' && space >= 0 && uint32_t(space) < m.textureSpaces) {
      vertices[k] = &m.uvs[(v * m.textureSpaces + size_t(space)) * 3];
    } else {
      return false;
    }
  }
  return true;
}

bool Renderer::textureSpaces(const void* stateIn, int* spaces, int* bumps) {
  const auto* state = static_cast<const miState*>(stateIn);
  const auto* hit = state ? reinterpret_cast<const HitTriangle*>(state->pri) : nullptr;
  if (!hit || !hit->mesh) return false;
  *spaces = static_cast<int>(hit->mesh->textureSpaces);
  *bumps = hit->mesh->bumps.empty() ? 0 : *spaces;
  return true;
}

bool Renderer::traceSecondary(void* resultOut, void* stateIn, int kind, const float* direction) {
  auto* result = static_cast<miColor*>(resultOut);
  auto* state = static_cast<miState*>(stateIn);
  if (!scene_ || !options_) return false;
  // Reflected and environment rays stay in the volume the ray came through; refracted and
  // transparency rays go into the refraction volume when the hit has one.
  RaySource from;
  from.parent = state;
  from.rasterX = state->raster_x;
  from.rasterY = state->raster_y;
  from.volume = (kind == miRAY_REFRACT || kind == miRAY_TRANSPARENT) && state->refraction_volume ? state->refraction_volume
                                                                                                  : state->volume;
  if (kind == miRAY_ENVIRONMENT) {
    Ray ray;
    ray.origin = Vec3{state->point.x, state->point.y, state->point.z};
    ray.direction = unit(Vec3{direction[0], direction[1], direction[2]});
    return shadeEnvironment(ray, from, result);
  }
  // The options' trace depths: reflections, refractions (transparency counts as refraction)
  // and their sum. mi_trace_continue goes on with the same ray and counts nothing.
  const bool continues = kind == plugins::kContinueRay;
  int reflections = state->reflection_level + (kind == miRAY_REFLECT ? 1 : 0);
  int refractions = state->refraction_level + (kind == miRAY_REFLECT || continues ? 0 : 1);
  if (!continues && (!options_->trace || reflections > options_->reflection_depth ||
                     refractions > options_->refraction_depth || reflections + refractions > options_->trace_depth))
    return false;
  if (!stackHoldsAnotherRay()) return false;
  ++tCounters.secondaryRays;
  Vec3 point{state->point.x, state->point.y, state->point.z};
  Vec3 dir = direction ? unit(Vec3{direction[0], direction[1], direction[2]}) : Vec3{state->dir.x, state->dir.y, state->dir.z};
  Vec3 ng{state->normal_geom.x, state->normal_geom.y, state->normal_geom.z};
  if (dot(ng, dir) < 0) ng = Vec3{-ng.x, -ng.y, -ng.z};  // leave on the side the ray goes to
  float eps = surfaceOffset(point, state->dist);
  Ray ray;
  ray.origin = Vec3{point.x + ng.x * eps, point.y + ng.y * eps, point.z + ng.z * eps};
  ray.direction = dir;
  ray.tnear = 0;
  ray.tfar = 1e30f;
  // A continued ray keeps the type and the levels of the ray it continues.
  from.kind = continues ? state->type : kind;
  from.reflectionLevel = continues ? state->reflection_level : reflections;
  from.refractionLevel = continues ? state->refraction_level : refractions;
  // What the ray sees: the casters of its kind, if the surface it leaves receives that kind.
  const ShadingFootprint* here = currentFootprint();
  const uint32_t rayKind = kind == miRAY_REFLECT ? kReflectionRays : kind == miRAY_REFRACT ? kRefractionRays
                                                                                            : kTransparencyRays;
  from.mask = continues ? (here ? here->rayMask : kEyeRays) : here ? here->visibility.maskFor(rayKind) : rayKind;
  return trace(ray, from, result);
}

bool Renderer::traceEye(void* resultOut, void* stateIn, const float* origin, const float* direction) {
  auto* state = static_cast<miState*>(stateIn);
  if (!scene_ || !stackHoldsAnotherRay()) return false;
  Ray ray;
  ray.origin = Vec3{origin[0], origin[1], origin[2]};
  ray.direction = unit(Vec3{direction[0], direction[1], direction[2]});
  ray.tnear = camera_ ? camera_->clip.min : 0;
  ray.tfar = camera_ ? camera_->clip.max : 1e30f;
  RaySource from;
  from.parent = state;
  from.rasterX = state->raster_x;
  from.rasterY = state->raster_y;
  from.volume = cameraVolume_;
  from.reflectionLevel = state->reflection_level;
  from.refractionLevel = state->refraction_level;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = rayHitFor(ray, from.mask);
  rtcIntersect1(scene_->top(), &context, &rh);
  // The first eye ray of a lens shader's sample gives the sample its depth: along the view
  // axis from where the sample's own eye ray began.
  if (tLensSampleDepth) {
    if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
      const Vec3 hit{ray.origin.x + ray.direction.x * rh.ray.tfar, ray.origin.y + ray.direction.y * rh.ray.tfar,
                     ray.origin.z + ray.direction.z * rh.ray.tfar};
      *tLensSampleDepth = dot(Vec3{hit.x - state->org.x, hit.y - state->org.y, hit.z - state->org.z}, viewAxis_);
    }
    tLensSampleDepth = nullptr;
  }
  return shadeHit(ray, rh, from, static_cast<miColor*>(resultOut));
}

bool Renderer::traceProbe(void* stateIn, const float* direction, const float* origin) {
  auto* state = static_cast<miState*>(stateIn);
  if (!scene_ || !state) return false;
  ++tCounters.secondaryRays;
  Ray ray;
  ray.origin = Vec3{origin[0], origin[1], origin[2]};
  ray.direction = unit(Vec3{direction[0], direction[1], direction[2]});
  ray.tnear = 0;
  ray.tfar = 1e30f;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = rayHitFor(ray, kAllRays);
  rtcIntersect1(scene_->top(), &context, &rh);
  for (int culled = 0; rh.hit.geomID != RTC_INVALID_GEOMETRY_ID && culled < 64; ++culled) {
    const SceneInstance& hit = scene_->instances()[rh.hit.instID[0]];
    if (!culls(hit, normalToWorld(hit.worldToLocal, Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}), ray.direction)) break;
    rh.ray.tnear = rh.ray.tfar * (1 + 1e-6f) + 1e-6f;
    rh.ray.tfar = ray.tfar;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_->top(), &context, &rh);
  }
  // The hit goes into a state of this thread's that stays valid until its next probe.
  thread_local miState probe;
  startState(probe, miRAY_PROBE, ray);
  probe.parent = state;
  probe.raster_x = state->raster_x;
  probe.raster_y = state->raster_y;
  state->child = &probe;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  const SceneInstance& si = scene_->instances()[rh.hit.instID[0]];
  Vec3 geometric = normalToWorld(si.worldToLocal, Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
  if (dot(geometric, ray.direction) > 0) {
    geometric = Vec3{-geometric.x, -geometric.y, -geometric.z};
    probe.inv_normal = miTRUE;
  }
  probe.dist = rh.ray.tfar;
  probe.point = mv(Vec3{ray.origin.x + ray.direction.x * rh.ray.tfar, ray.origin.y + ray.direction.y * rh.ray.tfar,
                        ray.origin.z + ray.direction.z * rh.ray.tfar});
  probe.normal_geom = probe.normal = mv(geometric);
  probe.dot_nd = dot(geometric, ray.direction);
  probe.bary[0] = 1 - rh.hit.u - rh.hit.v;
  probe.bary[1] = rh.hit.u;
  probe.bary[2] = rh.hit.v;
  probe.instance = si.instance;
  probe.material = si.mesh->materials[rh.hit.primID] ? si.mesh->materials[rh.hit.primID] : si.material;
  probe.label = si.mesh->labels.empty() ? si.mesh->label : si.mesh->labels[rh.hit.primID];
  return true;
}

}  // namespace sandray::render

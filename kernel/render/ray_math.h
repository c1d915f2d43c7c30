// Small vector helpers and ray set-up shared by the renderer's files.
#pragma once

#include <embree3/rtcore.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>

#include "render/camera_model.h"
#include "shader.h"

namespace sandray::render {

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 unit(const Vec3& v) {
  float l = std::sqrt(dot(v, v));
  return l > 0 ? Vec3{v.x / l, v.y / l, v.z / l} : v;
}
inline miVector mv(const Vec3& v) { return miVector{v.x, v.y, v.z}; }

// A normal from object space to world space: with row vectors, n_world = n_object * (world-to-local)^T.
inline Vec3 normalToWorld(const Matrix4& worldToLocal, const Vec3& n) {
  const Matrix4& m = worldToLocal;
  return unit(Vec3{n.x * m[0] + n.y * m[1] + n.z * m[2], n.x * m[4] + n.y * m[5] + n.z * m[6],
                   n.x * m[8] + n.y * m[9] + n.z * m[10]});
}

// How far a spawned ray starts off its surface. The hit point is off by a few float spacings
// of the largest magnitude on its way (its coordinates, the length of the ray that found it),
// so the offset is a fixed number of those spacings: a relative 1e-4 would be ten units at 1e5.
inline float surfaceOffset(const Vec3& p, double incomingLength) {
  float scale = std::max({1.0f, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), static_cast<float>(incomingLength)});
  return scale * 64 * FLT_EPSILON;
}

// An Embree ray for `ray`, with no hit yet, that sees the instances `mask` names (ray_visibility.h).
inline RTCRayHit rayHitFor(const Ray& ray, uint32_t mask) {
  RTCRayHit rh;
  rh.ray.org_x = ray.origin.x;
  rh.ray.org_y = ray.origin.y;
  rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.direction.x;
  rh.ray.dir_y = ray.direction.y;
  rh.ray.dir_z = ray.direction.z;
  rh.ray.tnear = ray.tnear;
  rh.ray.tfar = ray.tfar;
  rh.ray.time = 0;
  rh.ray.mask = mask;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// Counted per thread and added to the statistics after each row of samples: shared counters
// per ray would make the threads fight over one cache line.
struct RayCounters {
  uint64_t eyeRays = 0, hits = 0, shaderCalls = 0, badSamples = 0, lightSamples = 0, shadowRays = 0, secondaryRays = 0,
           raysCut = 0;
  short thread = 0;  // this thread's number in the render (state->thread), set per batch
};
extern thread_local RayCounters tCounters;

// Where the render thread's stack stood when its current eye sample began (null outside one).
extern thread_local const char* tSampleStack;
// Where a lens shader's sample keeps its depth until its first mi_trace_eye hit sets it; null otherwise.
extern thread_local float* tLensSampleDepth;
// A ray tree that has used this much stack since its eye sample is cut: the rays it would
// trace next are not traced, as past the trace depths. About 900 levels of the base
// shaders' reflections (2.3 KB a level); the same on every thread, so images do not depend
// on which thread shades a sample. TBB's render threads have 4 MiB.
constexpr size_t kRayTreeStackBytes = size_t(2) << 20;
// Whatever the tree, this much of a thread's stack is kept for the shader code that runs at
// the deepest level (and for threads with smaller stacks).
constexpr size_t kStackReserveBytes = size_t(256) << 10;

}  // namespace sandray::render

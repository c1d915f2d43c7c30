// Renderer, lights: area-light samples, mi_sample_light, shadow rays and the light lists.
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "render/ray_math.h"
#include "render/sample_pattern.h"
#include "shader.h"

namespace sandray::render {

namespace {
// The sample counter of a light loop whose light shader said it wants no more samples (2).
thread_local const int* tFinishedLoop = nullptr;
}  // namespace
namespace {

// Two orthonormal vectors perpendicular to `n`.
void basisAround(const Vec3& n, Vec3& a, Vec3& b) {
  Vec3 axis = std::fabs(n.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  a = unit(cross(n, axis));
  b = cross(n, a);
}

// The light whose sample's shader runs on this thread (its shadow ray needs to know), or null.
thread_local const SceneLight* tSampledLight = nullptr;

}  // namespace

// Sample `index` of an area light: stratified over the u x v grid of the shape, jittered by
// numbers keyed by the pixel and the sample (deterministic like everything else).
Vec3 Renderer::areaSample(const SceneLight& l, int index, const miState* surface) const {
  int iu = index % l.samplesU, iv = index / l.samplesU;
  int px = static_cast<int>(std::floor(surface->raster_x)), py = static_cast<int>(std::floor(surface->raster_y));
  uint32_t key = static_cast<uint32_t>(index) * 7919u + l.instance * 104729u;
  float su = (iu + sampleRandom(px, py, key, 11)) / l.samplesU;
  float sv = (iv + sampleRandom(px, py, key, 12)) / l.samplesV;
  const Vec3& o = l.origin;
  const float pi = 3.14159265358979f;
  switch (l.area) {
    case AreaShape::Rectangle:
      return Vec3{o.x + (su - 0.5f) * l.edgeU.x + (sv - 0.5f) * l.edgeV.x, o.y + (su - 0.5f) * l.edgeU.y + (sv - 0.5f) * l.edgeV.y,
                  o.z + (su - 0.5f) * l.edgeU.z + (sv - 0.5f) * l.edgeV.z};
    case AreaShape::Disc: {
      Vec3 a, b;
      basisAround(unit(l.edgeU), a, b);
      float r = l.radius * std::sqrt(su), phi = 2 * pi * sv;
      float x = r * std::cos(phi), y = r * std::sin(phi);
      return Vec3{o.x + x * a.x + y * b.x, o.y + x * a.y + y * b.y, o.z + x * a.z + y * b.z};
    }
    case AreaShape::Sphere: {
      float z = 1 - 2 * su, r = std::sqrt(std::max(0.0f, 1 - z * z)), phi = 2 * pi * sv;
      return Vec3{o.x + l.radius * r * std::cos(phi), o.y + l.radius * r * std::sin(phi), o.z + l.radius * z};
    }
    case AreaShape::Cylinder: {
      Vec3 axis = l.edgeU, a, b;
      basisAround(unit(axis), a, b);
      float phi = 2 * pi * sv, t = su - 0.5f;
      float x = l.radius * std::cos(phi), y = l.radius * std::sin(phi);
      return Vec3{o.x + t * axis.x + x * a.x + y * b.x, o.y + t * axis.y + x * a.y + y * b.y, o.z + t * axis.z + x * a.z + y * b.z};
    }
    case AreaShape::Object: return objectLightPoint(l, su, sv);
    case AreaShape::None: break;
  }
  return o;
}

// A point on an object light's triangles, uniform by area: `su` picks the triangle by the
// running area (what is left of it places the point across the triangle), `sv` along it.
Vec3 Renderer::objectLightPoint(const SceneLight& l, float su, float sv) const {
  const ArenaArray<float>& triangles = scene_->lightTriangles();
  const size_t first = size_t(l.firstTriangle), count = size_t(l.triangleCount);
  if (count == 0 || (first + count) * kLightTriangleFloats > triangles.size()) return l.origin;
  const float* base = &triangles[first * kLightTriangleFloats];
  const float total = base[(count - 1) * kLightTriangleFloats + 9], target = su * total;
  size_t lo = 0, hi = count - 1;  // the first triangle whose running area passes the target
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (base[mid * kLightTriangleFloats + 9] > target) hi = mid;
    else lo = mid + 1;
  }
  const float* t = base + lo * kLightTriangleFloats;
  const float before = lo ? t[9 - kLightTriangleFloats] : 0.0f, area = t[9] - before;
  const float across = area > 0 ? std::clamp((target - before) / area, 0.0f, 1.0f) : 0.5f;
  const float r = std::sqrt(across), b1 = r * (1 - sv), b2 = r * sv, b0 = 1 - r;
  return Vec3{b0 * t[0] + b1 * t[3] + b2 * t[6], b0 * t[1] + b1 * t[4] + b2 * t[7], b0 * t[2] + b1 * t[5] + b2 * t[8]};
}

bool Renderer::sampleLight(void* resultOut, void* directionOut, float* dotNl, void* stateIn, unsigned lightInstance,
                           int* samples) {
  auto* result = static_cast<miColor*>(resultOut);
  auto* direction = static_cast<miVector*>(directionOut);
  auto* surface = static_cast<miState*>(stateIn);
  const SceneLight* light = scene_ ? scene_->light(lightInstance) : nullptr;
  if (!light || !db_) return false;
  if (*samples == 0) tFinishedLoop = nullptr;  // a new loop
  if (*samples >= light->samples() || tFinishedLoop == samples) {  // point, spot and directional lights have one sample
    tFinishedLoop = nullptr;
    return false;
  }
  int index = (*samples)++;
  ++tCounters.lightSamples;
  *result = miColor{0, 0, 0, 0};
  miState ls = *surface;
  ls.parent = surface;
  ls.child = nullptr;
  ls.type = miRAY_LIGHT;
  ls.light_instance = lightInstance;
  ls.instance = lightInstance;
  Vec3 point{surface->point.x, surface->point.y, surface->point.z};
  Vec3 fromLight;
  if (light->kind == LightKind::Directional) {
    fromLight = light->direction;
    ls.org = surface->point;
    ls.dist = 0;
  } else {
    Vec3 from = light->area == AreaShape::None ? light->origin : areaSample(*light, index, surface);
    Vec3 d = sub(point, from);
    float dist = std::sqrt(dot(d, d));
    if (dist <= 0) return false;
    fromLight = Vec3{d.x / dist, d.y / dist, d.z / dist};
    ls.org = mv(from);
    ls.dist = dist;
  }
  ls.dir = mv(fromLight);
  Vec3 toLight{-fromLight.x, -fromLight.y, -fromLight.z};
  *direction = mv(toLight);
  *dotNl = dot(Vec3{surface->normal.x, surface->normal.y, surface->normal.z}, toLight);
  ls.dot_nd = -*dotNl;
  auto bound = lightShaders_.find(light->light);
  if (bound == lightShaders_.end() || bound->second.empty()) return false;
  // A sample the light shader turns down (shadowed, outside its cone) is black but still a
  // sample: the loop goes on while samples remain, and the shader divides by all of them.
  // A light shader that returns 2 takes no more samples after this one.
  ++tCounters.shaderCalls;
  const SceneLight* outer = tSampledLight;
  tSampledLight = light;  // for the shadow ray its shader may trace
  const int answer = shaders_.runValue(bound->second, result, &ls);
  tSampledLight = outer;
  if (answer == 2) tFinishedLoop = samples;  // the shader divides by the samples it took
  if (answer == 0) {
    *result = miColor{0, 0, 0, 0};
    return true;
  }
  // The light crossed the surface's volume on its way: once for the whole distance, unless
  // `shadow segments` has the shadow ray call it for each segment instead.
  ls.volume = surface->volume;
  if (ls.volume && options_ && options_->shadow != 's' && !runVolume(ls.volume, result, &ls))
    *result = miColor{0, 0, 0, 0};
  return true;
}

bool Renderer::traceShadow(void* resultOut, void* stateIn) {
  auto* result = static_cast<miColor*>(resultOut);
  auto* ls = static_cast<miState*>(stateIn);
  const miState* surface = ls->parent;
  if (!surface || !scene_ || (options_ && options_->shadow == 0)) return true;  // `shadow off`
  // A surface that does not receive shadows (its `shadow` mode) is lit as if nothing were in the way.
  const ShadingFootprint* here = currentFootprint();
  const uint32_t mask = here ? here->visibility.maskFor(kShadowRays) : kShadowRays;
  if (!mask) return true;
  ++tCounters.shadowRays;
  Vec3 point{surface->point.x, surface->point.y, surface->point.z};
  Vec3 toLight{-ls->dir.x, -ls->dir.y, -ls->dir.z};
  // Leave the surface on the light's side.
  Vec3 ng{surface->normal_geom.x, surface->normal_geom.y, surface->normal_geom.z};
  if (dot(ng, toLight) < 0) ng = Vec3{-ng.x, -ng.y, -ng.z};
  float eps = surfaceOffset(point, surface->dist);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  std::memset(&ray, 0, sizeof ray);
  ray.org_x = point.x + ng.x * eps;
  ray.org_y = point.y + ng.y * eps;
  ray.org_z = point.z + ng.z * eps;
  ray.dir_x = toLight.x;
  ray.dir_y = toLight.y;
  ray.dir_z = toLight.z;
  ray.tnear = 0;
  // A sample of an object light lies on the light's own triangles: the ray ends a little
  // further before it than before a light that has no geometry.
  const float shortBy = tSampledLight && tSampledLight->area == AreaShape::Object ? 1e-3f : 1e-5f;
  ray.tfar = ls->dist > 0 ? static_cast<float>(ls->dist) * (1 - shortBy) - eps : 1e30f;
  if (ray.tfar <= 0) return true;  // the light is closer than the offset: nothing fits between
  ray.mask = mask;
  // `shadow segments`: the surface's volume filters each stretch of the shadow ray.
  const miTag segmentVolume = options_ && options_->shadow == 's' ? surface->volume : 0;
  auto throughVolume = [&](const Vec3& from, float length) {
    if (!segmentVolume) return true;
    miState vs = *ls;
    vs.parent = ls;
    vs.type = miRAY_SHADOW;
    vs.org = mv(from);
    vs.point = mv(Vec3{from.x + toLight.x * length, from.y + toLight.y * length, from.z + toLight.z * length});
    vs.dist = length;
    vs.volume = segmentVolume;
    return runVolume(segmentVolume, result, &vs);
  };
  if (!hasShadowShaders_ && !culling_ && !segmentVolume) {
    rtcOccluded1(scene_->top(), &context, &ray);
    if (ray.tfar < 0) {  // Embree sets tfar to -inf when something is in the way
      *result = miColor{0, 0, 0, 0};
      return false;
    }
    return true;
  }
  // Occluders are met in order from the surface to the light (`shadow sort`; any order is
  // right for `shadow on`): culled faces are passed, those whose material has a shadow
  // shader filter the light, any other blocks it.
  float remaining = ray.tfar;
  Vec3 origin{ray.org_x, ray.org_y, ray.org_z};
  for (int steps = 0; steps < 256; ++steps) {
    RTCRayHit rh;
    std::memset(&rh, 0, sizeof rh);
    rh.ray.org_x = origin.x, rh.ray.org_y = origin.y, rh.ray.org_z = origin.z;
    rh.ray.dir_x = toLight.x, rh.ray.dir_y = toLight.y, rh.ray.dir_z = toLight.z;
    rh.ray.tnear = 0, rh.ray.tfar = remaining, rh.ray.mask = mask;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_->top(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
      if (throughVolume(origin, remaining)) return true;
      *result = miColor{0, 0, 0, 0};
      return false;
    }
    const SceneInstance& si = scene_->instances()[rh.hit.instID[0]];
    if (!throughVolume(origin, rh.ray.tfar)) {
      *result = miColor{0, 0, 0, 0};
      return false;
    }
    float advance = rh.ray.tfar + eps;
    auto moveOn = [&] {
      origin = Vec3{origin.x + toLight.x * advance, origin.y + toLight.y * advance, origin.z + toLight.z * advance};
      remaining -= advance;
    };
    if (culls(si, normalToWorld(si.worldToLocal, Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}), toLight)) {
      moveOn();
      if (remaining <= 0) return true;
      continue;
    }
    db::Tag material = si.mesh->materials[rh.hit.primID] ? si.mesh->materials[rh.hit.primID] : si.material;
    auto shadow = shadowShaders_.find(material);
    if (shadow == shadowShaders_.end() || shadow->second.empty()) {
      *result = miColor{0, 0, 0, 0};
      return false;
    }
    miState ss = *ls;
    ss.parent = ls;
    ss.type = miRAY_SHADOW;
    ss.material = material;
    ss.instance = si.instance;
    ss.pri = nullptr;  // the occluder's triangle is not recorded: mi_tri_vectors fails here
    Vec3 hit{origin.x + toLight.x * rh.ray.tfar, origin.y + toLight.y * rh.ray.tfar, origin.z + toLight.z * rh.ray.tfar};
    ss.point = mv(hit);
    ss.dist = rh.ray.tfar;
    ++tCounters.shaderCalls;
    if (!shaders_.run(shadow->second, result, &ss) || (result->r <= 0 && result->g <= 0 && result->b <= 0)) {
      *result = miColor{0, 0, 0, 0};
      return false;
    }
    moveOn();
    if (remaining <= 0) return true;
  }
  return true;
}

const std::vector<unsigned>& Renderer::globalLights() {
  static const std::vector<unsigned> none;
  return scene_ ? scene_->lightInstances() : none;
}

const std::vector<unsigned>* Renderer::instanceLights(unsigned instance) {
  return scene_ ? scene_->instanceLights(instance) : nullptr;
}

void* Renderer::lightParameters(unsigned tag) {
  if (!scene_) return nullptr;
  for (const SceneLight& l : scene_->lights())
    if (l.instance == tag || l.light == tag) {
      auto bound = lightShaders_.find(l.light);
      if (bound == lightShaders_.end() || bound->second.empty()) return nullptr;
      return bound->second.front()->params;
    }
  return nullptr;
}

}  // namespace sandray::render

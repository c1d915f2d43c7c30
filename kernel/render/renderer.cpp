#include "render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <sys/resource.h>
#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "render/pixel_filter.h"
#include "render/progress_bar.h"
#include "render/sample_pattern.h"
#include "shader.h"

namespace sandray::render {
namespace {

const mi::Statement* find(const mi::Element& e, const char* keyword) { return mi::lastStatement(e, keyword); }

Vec3 sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 unit(const Vec3& v) {
  float l = std::sqrt(dot(v, v));
  return l > 0 ? Vec3{v.x / l, v.y / l, v.z / l} : v;
}
miVector mv(const Vec3& v) { return miVector{v.x, v.y, v.z}; }

// A normal from object space to world space: with row vectors, n_world = n_object * (world-to-local)^T.
Vec3 normalToWorld(const Matrix4& worldToLocal, const Vec3& n) {
  const Matrix4& m = worldToLocal;
  return unit(Vec3{n.x * m[0] + n.y * m[1] + n.z * m[2], n.x * m[4] + n.y * m[5] + n.z * m[6],
                   n.x * m[8] + n.y * m[9] + n.z * m[10]});
}

// How far a spawned ray starts off its surface. The hit point is off by a few float spacings
// of the largest magnitude on its way (its coordinates, the length of the ray that found it),
// so the offset is a fixed number of those spacings: a relative 1e-4 would be ten units at 1e5.
float surfaceOffset(const Vec3& p, double incomingLength) {
  float scale = std::max({1.0f, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), static_cast<float>(incomingLength)});
  return scale * 64 * FLT_EPSILON;
}

RTCRayHit rayHitFor(const Ray& ray) {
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
  rh.ray.mask = 0xffffffffu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

// The camera's `output` statements: [data type] [file type] file name.
struct Output {
  OutputSettings settings;
};

std::vector<Output> outputsOf(const mi::Element& camera, const miOptions* options) {
  std::vector<Output> out;
  for (const mi::Statement& s : camera.statements) {
    if (s.keyword != "output" || !s.shaders.empty()) continue;
    std::vector<std::string> strings;
    for (const mi::Value& v : s.args)
      if (v.kind == mi::Value::Kind::String) strings.push_back(v.text);
    if (strings.size() < 2) continue;
    Output o;
    std::string type = strings[0];
    if (!type.empty() && (type[0] == '+' || type[0] == '-')) type.erase(0, 1);  // interpolation prefixes
    o.settings.dataType = type;
    o.settings.path = strings.back();
    if (strings.size() >= 3) o.settings.fileType = strings[1];
    if (options) {
      o.settings.premultiply = !options->nopremult;
      o.settings.gamma = options->gamma > 0 ? options->gamma : 1;
      o.settings.dither = options->dither != 0;
      o.settings.colorClip = options->colorclip == 1 ? OutputSettings::ColorClip::Alpha
                             : options->colorclip == 2 ? OutputSettings::ColorClip::Raw
                                                       : OutputSettings::ColorClip::Rgb;
    }
    out.push_back(o);
  }
  return out;
}

}  // namespace

Renderer::Renderer(plugins::ShaderHost& shaders) : shaders_(shaders) {}

namespace {
// Two orthonormal vectors perpendicular to `n`.
void basisAround(const Vec3& n, Vec3& a, Vec3& b) {
  Vec3 axis = std::fabs(n.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  a = unit(cross(n, axis));
  b = cross(n, a);
}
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
    case AreaShape::None: break;
  }
  return o;
}

namespace {
// Counted per thread and added up after each row: shared counters per ray would make the
// threads fight over one cache line.
struct LocalCounters {
  uint64_t eyeRays = 0, hits = 0, shaderCalls = 0, badSamples = 0, lightSamples = 0, shadowRays = 0, secondaryRays = 0;
};
thread_local LocalCounters tLocal;
}  // namespace

namespace {
// Registers the renderer's services with the shader host for the duration of a render.
struct ServicesDuringRender {
  ServicesDuringRender(plugins::ShaderHost& host, plugins::RenderServices* services) : host_(host) {
    host_.setRenderServices(services);
  }
  ~ServicesDuringRender() { host_.setRenderServices(nullptr); }
  plugins::ShaderHost& host_;
};
}  // namespace

bool Renderer::sampleLight(void* resultOut, void* directionOut, float* dotNl, void* stateIn, unsigned lightInstance,
                           int* samples) {
  auto* result = static_cast<miColor*>(resultOut);
  auto* direction = static_cast<miVector*>(directionOut);
  auto* surface = static_cast<miState*>(stateIn);
  const SceneLight* light = scene_ ? scene_->light(lightInstance) : nullptr;
  if (!light || !db_) return false;
  if (*samples >= light->samples()) return false;  // point, spot and directional lights have one sample
  int index = (*samples)++;
  ++tLocal.lightSamples;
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
  ++tLocal.shaderCalls;
  if (!shaders_.run(bound->second, result, &ls)) {
    *result = miColor{0, 0, 0, 0};
    return false;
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

bool Renderer::lookupTexture(unsigned tag, void* stateIn, const float* coord, int channels, float* out) {
  auto* state = static_cast<miState*>(stateIn);
  const db::StoredElement* e = db_ ? db_->get(tag) : nullptr;
  if (!e || e->element.kind != mi::ElementKind::Texture) return false;
  if (!e->element.shaders.empty()) {
    // A shader texture: its shader list, with state->tex at the lookup coordinate.
    const plugins::BoundList* list;
    {
      std::lock_guard<std::mutex> guard(textureLock_);
      auto it = textureShaders_.find(tag);
      if (it == textureShaders_.end()) {
        plugins::BoundList bound;
        if (!shaders_.bindShared(e->element.shaders, bound)) bound.clear();
        it = textureShaders_.emplace(tag, std::move(bound)).first;
      }
      list = &it->second;
    }
    if (list->empty() || !state) return false;
    miState ts = *state;
    ts.tex = miVector{coord[0], coord[1], coord[2]};
    uint64_t result[8] = {};
    bool ok = shaders_.run(*list, result, &ts);
    const float* f = reinterpret_cast<const float*>(result);
    for (int k = 0; k < channels; ++k) out[k] = f[k];
    return ok;
  }
  std::string file = e->element.item;
  if (!file.empty() && file[0] != '/' && e->element.location.known()) {
    // Relative names: the working folder first, then the folder of the file that named it.
    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (f) {
      std::fclose(f);
    } else {
      const std::string& scene = FileNames::name(e->element.location.file);
      size_t slash = scene.rfind('/');
      if (slash != std::string::npos) file = scene.substr(0, slash + 1) + file;
    }
  }
  bool filtered = false;
  for (const mi::Statement& s : e->element.statements) filtered = filtered || s.keyword == "filter";
  std::string error;
  if (textures_.lookup(file, coord[0], coord[1], filtered, channels, out, error)) return true;
  {
    std::lock_guard<std::mutex> guard(textureLock_);
    if (!textureFailed_[tag] && messages_) {
      textureFailed_[tag] = true;
      messages_->error(Module::Image, e->element.location,
                       "texture \"" + e->element.name + "\": cannot read \"" + file + "\": " + error);
    }
  }
  const float magenta[4] = {1, 0, 1, 1};  // visible, so that a missing texture is noticed
  for (int k = 0; k < channels; ++k) out[k] = magenta[k < 4 ? k : 3];
  return false;
}

bool Renderer::traceEye(void* resultOut, void* stateIn, const float* origin, const float* direction) {
  auto* state = static_cast<miState*>(stateIn);
  if (!scene_) return false;
  Ray ray;
  ray.origin = Vec3{origin[0], origin[1], origin[2]};
  ray.direction = unit(Vec3{direction[0], direction[1], direction[2]});
  ray.tnear = camera_ ? camera_->clip.min : 0;
  ray.tfar = camera_ ? camera_->clip.max : 1e30f;
  return trace(ray, state, miRAY_EYE, static_cast<miColor*>(resultOut), state->raster_x, state->raster_y);
}

bool Renderer::culls(const SceneInstance& instance, const Vec3& objectNormal, const Vec3& direction) const {
  char face = instance.face ? instance.face : (options_ ? options_->face : 'a');
  if (face == 'a' || face == 0) return false;
  bool back = dot(normalToWorld(instance.worldToLocal, objectNormal), direction) > 0;
  return (face == 'f' && back) || (face == 'b' && !back);
}

bool Renderer::traceShadow(void* resultOut, void* stateIn) {
  auto* result = static_cast<miColor*>(resultOut);
  auto* ls = static_cast<miState*>(stateIn);
  const miState* surface = ls->parent;
  if (!surface || !scene_ || (options_ && options_->shadow == 0)) return true;  // `shadow off`
  ++tLocal.shadowRays;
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
  ray.tfar = ls->dist > 0 ? static_cast<float>(ls->dist) * (1 - 1e-5f) - eps : 1e30f;
  if (ray.tfar <= 0) return true;  // the light is closer than the offset: nothing fits between
  ray.mask = 0xffffffffu;
  if (!hasShadowShaders_ && !culling_) {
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
    rh.ray.tnear = 0, rh.ray.tfar = remaining, rh.ray.mask = 0xffffffffu;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_->top(), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return true;
    const SceneInstance& si = scene_->instances()[rh.hit.instID[0]];
    float advance = rh.ray.tfar + eps;
    auto moveOn = [&] {
      origin = Vec3{origin.x + toLight.x * advance, origin.y + toLight.y * advance, origin.z + toLight.z * advance};
      remaining -= advance;
    };
    if (culls(si, Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}, toLight)) {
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
    Vec3 hit{origin.x + toLight.x * rh.ray.tfar, origin.y + toLight.y * rh.ray.tfar, origin.z + toLight.z * rh.ray.tfar};
    ss.point = mv(hit);
    ss.dist = rh.ray.tfar;
    ++tLocal.shaderCalls;
    if (!shaders_.run(shadow->second, result, &ss) || (result->r <= 0 && result->g <= 0 && result->b <= 0)) {
      *result = miColor{0, 0, 0, 0};
      return false;
    }
    moveOn();
    if (remaining <= 0) return true;
  }
  return true;
}

bool Renderer::traceProbe(void* stateIn, const float* direction, const float* origin) {
  auto* state = static_cast<miState*>(stateIn);
  if (!scene_ || !state) return false;
  ++tLocal.secondaryRays;
  Ray ray;
  ray.origin = Vec3{origin[0], origin[1], origin[2]};
  ray.direction = unit(Vec3{direction[0], direction[1], direction[2]});
  ray.tnear = 0;
  ray.tfar = 1e30f;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = rayHitFor(ray);
  rtcIntersect1(scene_->top(), &context, &rh);
  for (int culled = 0; rh.hit.geomID != RTC_INVALID_GEOMETRY_ID && culled < 64; ++culled) {
    if (!culls(scene_->instances()[rh.hit.instID[0]], Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}, ray.direction)) break;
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
  return true;
}

bool Renderer::sample(float x, float y, float rgba[4]) {
  Ray ray = eyeCamera_->primaryRay(x, y);
  ++tLocal.eyeRays;
  miColor color{0, 0, 0, 0};
  bool answered;
  if (lens_.empty()) {
    answered = trace(ray, nullptr, miRAY_EYE, &color, x, y);
  } else {
    // Lens shaders see the eye ray and trace what they choose with mi_trace_eye.
    miState ls;
    startState(ls, miRAY_EYE, ray);
    ls.raster_x = x;
    ls.raster_y = y;
    answered = shaders_.run(lens_, &color, &ls);
  }
  return answered && finiteSample(color, rgba);  // nothing: black, alpha 0
}

void Renderer::batchDone() {
  {
    std::lock_guard<std::mutex> hold(statsLock_);
    stats_.eyeRays += tLocal.eyeRays;
    stats_.hits += tLocal.hits;
    stats_.shaderCalls += tLocal.shaderCalls;
    stats_.badSamples += tLocal.badSamples;
    stats_.lightSamples += tLocal.lightSamples;
    stats_.shadowRays += tLocal.shadowRays;
    stats_.secondaryRays += tLocal.secondaryRays;
  }
  tLocal = LocalCounters{};
}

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

bool Renderer::shadeEnvironment(const Ray& ray, miState* parent, miColor* result) {
  if (environment_.empty()) return false;
  miState state;
  startState(state, miRAY_ENVIRONMENT, ray);
  state.parent = parent;
  if (parent) {
    state.reflection_level = parent->reflection_level;
    state.refraction_level = parent->refraction_level;
  }
  ++tLocal.shaderCalls;
  return shaders_.run(environment_, result, &state);
}


bool Renderer::trace(const Ray& ray, miState* parent, int kind, miColor* result, float rasterX, float rasterY) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh = rayHitFor(ray);
  rtcIntersect1(scene_->top(), &context, &rh);
  return shadeHit(ray, rh, parent, kind, result, rasterX, rasterY);
}

void Renderer::sampleMany(int count, const float* xy, float* rgba, uint8_t* answered) {
  if (!lens_.empty()) return SampleSource::sampleMany(count, xy, rgba, answered);
  // Eye rays of neighbouring samples are coherent: Embree traces them together as packets.
  thread_local std::vector<RTCRayHit> hits;
  thread_local std::vector<Ray> rays;
  hits.resize(size_t(count));
  rays.resize(size_t(count));
  for (int k = 0; k < count; ++k) {
    rays[k] = eyeCamera_->primaryRay(xy[2 * k], xy[2 * k + 1]);
    hits[k] = rayHitFor(rays[k]);
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(scene_->top(), &context, hits.data(), static_cast<unsigned>(count), sizeof(RTCRayHit));
  tLocal.eyeRays += uint64_t(count);
  for (int k = 0; k < count; ++k) {
    miColor color{0, 0, 0, 0};
    answered[k] = shadeHit(rays[k], hits[k], nullptr, miRAY_EYE, &color, xy[2 * k], xy[2 * k + 1]) &&
                  finiteSample(color, rgba + 4 * k);
  }
}

bool Renderer::finiteSample(const miColor& color, float rgba[4]) {
  const float col[4] = {color.r, color.g, color.b, color.a};
  for (float f : col)
    if (!std::isfinite(f)) {
      ++tLocal.badSamples;
      return false;
    }
  std::copy(col, col + 4, rgba);
  return true;
}

bool Renderer::shadeHit(const Ray& ray, RTCRayHit& rh, miState* parent, int kind, miColor* result, float rasterX,
                        float rasterY) {
  // `face front` or `face back` (options, or the instance's own) skips hits on the other side.
  const SceneInstance* hitInstance = nullptr;
  Vec3 geometric;
  for (int culled = 0;; ++culled) {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return shadeEnvironment(ray, parent, result);
    hitInstance = &scene_->instances()[rh.hit.instID[0]];
    // Embree's geometric normal, cross(v1 - v0, v2 - v0), is in the object's space.
    geometric = normalToWorld(hitInstance->worldToLocal, Vec3{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
    char face = hitInstance->face ? hitInstance->face : (options_ ? options_->face : 'a');
    bool back = dot(geometric, ray.direction) > 0;
    if (culled >= 64 || face == 'a' || face == 0 || (face == 'f' && !back) || (face == 'b' && back)) break;
    rh.ray.tnear = rh.ray.tfar * (1 + 1e-6f) + 1e-6f;  // on past the culled side
    rh.ray.tfar = ray.tfar;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    rtcIntersect1(scene_->top(), &context, &rh);
  }
  ++tLocal.hits;
  const SceneInstance& si = *hitInstance;
  const Mesh& mesh = *si.mesh;
  uint32_t prim = rh.hit.primID;
  uint32_t i0 = 0, i1 = 0, i2 = 0;  // the vertices, read only when there is per-vertex data
  if (!mesh.normals.empty() || !mesh.uvs.empty()) {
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
  state.raster_x = parent ? parent->raster_x : rasterX;
  state.raster_y = parent ? parent->raster_y : rasterY;
  state.parent = parent;
  if (parent) {
    parent->child = &state;
    state.reflection_level = parent->reflection_level + (kind == miRAY_REFLECT ? 1 : 0);
    state.refraction_level = parent->refraction_level + (kind == miRAY_REFRACT ? 1 : 0);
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
  miVector uv{0, 0, 0};
  if (!mesh.uvs.empty()) {
    const float *t0 = &mesh.uvs[size_t(i0) * 3], *t1 = &mesh.uvs[size_t(i1) * 3], *t2 = &mesh.uvs[size_t(i2) * 3];
    uv = miVector{w * t0[0] + u * t1[0] + v * t2[0], w * t0[1] + u * t1[1] + v * t2[1], w * t0[2] + u * t1[2] + v * t2[2]};
    state.tex_list = &uv;
    state.tex = uv;
  }
  db::Tag material = mesh.materials[prim] ? mesh.materials[prim] : si.material;
  state.material = material;
  bool shaded = false;
  if (const plugins::BoundList* shaders = material ? materialShaders(material) : nullptr) {
    ++tLocal.shaderCalls;
    shaded = shaders_.run(*shaders, result, &state);
  }
  if (parent) parent->child = nullptr;
  return shaded;  // no material: nothing to shade, as a hull
}

bool Renderer::traceSecondary(void* resultOut, void* stateIn, int kind, const float* direction) {
  auto* result = static_cast<miColor*>(resultOut);
  auto* state = static_cast<miState*>(stateIn);
  if (!scene_ || !options_) return false;
  if (kind == miRAY_ENVIRONMENT) {
    Ray ray;
    ray.origin = Vec3{state->point.x, state->point.y, state->point.z};
    ray.direction = unit(Vec3{direction[0], direction[1], direction[2]});
    return shadeEnvironment(ray, state, result);
  }
  // The options' trace depths: reflections, refractions (transparency counts as refraction)
  // and their sum. mi_trace_continue goes on with the same ray and counts nothing.
  const bool continues = kind == plugins::kContinueRay;
  int reflections = state->reflection_level + (kind == miRAY_REFLECT ? 1 : 0);
  int refractions = state->refraction_level + (kind == miRAY_REFLECT || continues ? 0 : 1);
  if (!continues && (!options_->trace || reflections > options_->reflection_depth ||
                     refractions > options_->refraction_depth || reflections + refractions > options_->trace_depth))
    return false;
  ++tLocal.secondaryRays;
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
  // A continued ray keeps the type of the ray it continues.
  int type = continues ? state->type : kind;
  return trace(ray, state, type, result, state->raster_x, state->raster_y);
}

void Renderer::bindShaders(const db::Database& db) {
  auto bindMaterial = [&](db::Tag tag) {
    if (!tag || materials_.count(tag)) return;
    plugins::BoundList list;
    const db::StoredElement* m = db.get(tag);
    if (m && !shaders_.bind(m->element.shaders, list)) list.clear();
    materials_.emplace(tag, std::move(list));
  };
  for (const SceneInstance& si : scene_->instances()) {
    bindMaterial(si.material);
    for (db::Tag t : si.mesh->materials) bindMaterial(t);
  }
  // Shadow shaders: the material's `shadow` list (an `opaque` material has none that counts).
  hasShadowShaders_ = false;
  for (const auto& [tag, list] : materials_) {
    const db::StoredElement* m = db.get(tag);
    if (!m) continue;
    const mi::Statement* shadow = find(m->element, "shadow");
    if (!shadow || shadow->shaders.empty() || find(m->element, "opaque")) continue;
    plugins::BoundList bound;
    if (!shaders_.bind(shadow->shaders, bound)) continue;
    shadowShaders_[tag] = std::move(bound);
    hasShadowShaders_ = true;
  }
  for (const SceneLight& l : scene_->lights()) {
    if (lightShaders_.count(l.light)) continue;
    plugins::BoundList list;
    const db::StoredElement* e = db.get(l.light);
    if (e && !shaders_.bind(e->element.shaders, list)) list.clear();
    lightShaders_.emplace(l.light, std::move(list));
  }
}

const plugins::BoundList* Renderer::materialShaders(db::Tag material) const {
  auto it = materials_.find(material);
  return it == materials_.end() || it->second.empty() ? nullptr : &it->second;
}

bool Renderer::render(const db::Database& db, const db::StoredElement& root, const db::StoredElement& cameraInstance,
                      const db::StoredElement& options, const SourceLocation& at, Messages& messages) {
  stats_ = RenderStatistics{};
  // Materials and lights may have changed since the last render; the host rebinds only what did.
  materials_.clear();
  lightShaders_.clear();
  shadowShaders_.clear();
  auto* cam = static_cast<miCamera*>(shaders_.views().camera(cameraInstance.tag));
  auto* opt = static_cast<miOptions*>(shaders_.views().options(options.tag));
  if (!cam || !opt) {
    messages.error(Module::Render, at, "render: the camera or the options cannot be read");
    return false;
  }
  optionsCopy_ = *opt;
  opt = &optionsCopy_;
  if (overrides_.samples) {
    opt->min_samples = overrides_.minSamples;
    opt->max_samples = overrides_.maxSamples;
  }
  if (overrides_.traceDepth) {
    opt->reflection_depth = overrides_.reflectionDepth;
    opt->refraction_depth = overrides_.refractionDepth;
    opt->trace_depth = overrides_.traceDepthSum;
  }
  CameraSettings cs;
  cs.orthographic = cam->orthographic != 0;
  cs.focal = cam->focal;
  cs.aperture = cam->aperture;
  cs.aspect = cam->aspect;
  cs.xResolution = cam->x_resolution;
  cs.yResolution = cam->y_resolution;
  cs.xOffset = cam->x_offset;
  cs.yOffset = cam->y_offset;
  cs.windowXl = std::max(0, cam->window.xl);
  cs.windowYl = std::max(0, cam->window.yl);
  cs.windowXh = std::min(cam->x_resolution, cam->window.xh);
  cs.windowYh = std::min(cam->y_resolution, cam->window.yh);
  if (overrides_.xResolution > 0) {
    cs.xResolution = overrides_.xResolution;
    cs.yResolution = overrides_.yResolution;
    cs.windowXl = cs.windowYl = 0;
    cs.windowXh = cs.xResolution;
    cs.windowYh = cs.yResolution;
  }
  cs.clipNear = cam->clip.min;
  cs.clipFar = cam->clip.max;
  if (const mi::Statement* t = find(cameraInstance.element, "transform"))
    if (t->args.size() == 16)
      for (size_t i = 0; i < 16; ++i) cs.worldToCamera[i] = static_cast<float>(t->args[i].number);
  CameraModel camera;
  const char* problem = nullptr;
  if (!camera.configure(cs, &problem)) {
    messages.error(Module::Render, at, std::string("render: ") + problem);
    return false;
  }
  if (!scene_) scene_ = std::make_unique<RenderScene>(messages, shaders_.views());
  auto compileStart = std::chrono::steady_clock::now();
  stats_.readSeconds = std::chrono::duration<double>(compileStart - lastRenderEnd_).count();
  if (!scene_->compile(db, root)) return false;
  stats_.compileSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - compileStart).count();
  stats_.meshesBuilt = scene_->meshesBuilt();
  db_ = &db;
  messages_ = &messages;
  textureShaders_.clear();
  textureFailed_.clear();
  cameraInstance_ = cameraInstance.tag;
  camera_ = cam;
  options_ = opt;
  environment_.clear();
  lens_.clear();
  if (const db::StoredElement* cameraElement = db.find(cameraInstance.element.item)) {
    if (const mi::Statement* env = find(cameraElement->element, "environment"))
      if (!shaders_.bind(env->shaders, environment_)) environment_.clear();
    if (const mi::Statement* lens = find(cameraElement->element, "lens"))
      if (!shaders_.bind(lens->shaders, lens_)) lens_.clear();
  }
  ServicesDuringRender services(shaders_, this);
  stats_.triangles = scene_->triangles();
  culling_ = opt->face == 'f' || opt->face == 'b';
  for (const SceneInstance& si : scene_->instances()) culling_ = culling_ || si.face == 'f' || si.face == 'b';

  image_.width = cs.xResolution;
  image_.height = cs.yResolution;
  image_.channels = 4;
  image_.pixels.assign(size_t(image_.width) * image_.height * 4, 0.0f);
  bindShaders(db);
  SamplingSettings sampling;
  sampling.minLevel = opt->min_samples;
  sampling.maxLevel = std::max(opt->min_samples, opt->max_samples);
  const float contrast[4] = {opt->contrast.r, opt->contrast.g, opt->contrast.b, opt->contrast.a};
  std::copy(contrast, contrast + 4, sampling.contrast);
  sampling.jitter = opt->jitter;
  sampling.x0 = cs.windowXl;
  sampling.y0 = cs.windowYl;
  sampling.x1 = cs.windowXh;
  sampling.y1 = cs.windowYh;
  if (sampling.maxLevel > kMaxSampleLevel || sampling.minLevel < kMinSampleLevel)
    messages.warning(Module::Render, at,
                     "samples " + std::to_string(sampling.minLevel) + " " + std::to_string(sampling.maxLevel) +
                         " is outside sandray's range " + std::to_string(kMinSampleLevel) + " .. " +
                         std::to_string(kMaxSampleLevel) + " (256 samples per pixel): clamped");
  // The pixel filter: `filter type [width [height]]`, mental ray's default widths.
  if (const mi::Statement* f = find(options.element, "filter"); f && !f->args.empty()) {
    bool known = false;
    sampling.filter = PixelFilter::named(f->args[0].text, &known);
    if (f->args.size() > 1) sampling.filter.width = sampling.filter.height = static_cast<float>(f->args[1].number);
    if (f->args.size() > 2) sampling.filter.height = static_cast<float>(f->args[2].number);
  }
  // The progress bar is for people watching a terminal; logs and pipes get none.
  ProgressBar progress(std::max(0, cs.windowYh - cs.windowYl), messages.level() >= 3 && isatty(fileno(stderr)));
  eyeCamera_ = &camera;
  auto renderStart = std::chrono::steady_clock::now();
  // Every sample is keyed by its position: the image does not depend on the number of threads.
  tbb::task_arena arena(threads_ > 0 ? threads_ : tbb::task_arena::automatic);
  arena.execute([&] { sampleImage(sampling, *this, image_.pixels.data(), image_.width, &progress); });
  eyeCamera_ = nullptr;
  progress.finish();
  stats_.renderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - renderStart).count();
  if (stats_.badSamples)
    messages.warning(Module::Render, at,
                     std::to_string(stats_.badSamples) + " samples were NaN or infinite and were replaced by black");
  messages.info(Module::Render, at,
                "rendered " + std::to_string(image_.width) + "x" + std::to_string(image_.height) + ": " +
                    std::to_string(stats_.eyeRays) + " eye rays, " + std::to_string(stats_.hits) + " hits, " +
                    std::to_string(stats_.triangles) + " triangles (" + std::to_string(stats_.meshesBuilt) +
                    " meshes built)");
  const db::StoredElement* cameraElement = db.find(cameraInstance.element.item);
  std::vector<Output> outputs = outputsOf(cameraElement ? cameraElement->element : cameraInstance.element, opt);
  if (!overrides_.outputPath.empty()) {
    Output o = outputs.empty() ? Output{} : outputs.front();
    o.settings.path = overrides_.outputPath;
    o.settings.fileType = overrides_.outputType;
    if (outputs.empty()) o.settings.dataType = "rgba";
    outputs = {o};
  }
  if (outputs.empty())
    messages.warning(Module::Render, at, "the camera has no output statement: the image is not written");
  bool ok = true;
  auto outputStart = std::chrono::steady_clock::now();
  for (const Output& o : outputs) {
    std::string error;
    if (!writeImage(image_, o.settings, error)) {
      messages.error(Module::Image, at, error);
      ok = false;
    } else {
      messages.info(Module::Image, at, "wrote " + o.settings.path);
    }
  }
  lastRenderEnd_ = std::chrono::steady_clock::now();
  stats_.outputSeconds = std::chrono::duration<double>(lastRenderEnd_ - outputStart).count();
  reportStatistics(messages, at);
  return ok;
}

// At verbosity 4 and up: rays by type, shader calls, time per phase, peak memory.
void Renderer::reportStatistics(Messages& messages, const SourceLocation& at) const {
  if (!messages.prints(Severity::Progress)) return;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);  // ru_maxrss is in KiB on Linux
  char text[512];
  std::snprintf(text, sizeof text,
                "statistics: %llu eye rays, %llu shadow rays, %llu secondary rays, %llu light samples, "
                "%llu shader calls; %.3f s reading the scene, %.3f s compiling (BVH included), %.3f s rendering, "
                "%.3f s writing output; peak memory %.1f MiB",
                static_cast<unsigned long long>(stats_.eyeRays), static_cast<unsigned long long>(stats_.shadowRays),
                static_cast<unsigned long long>(stats_.secondaryRays),
                static_cast<unsigned long long>(stats_.lightSamples),
                static_cast<unsigned long long>(stats_.shaderCalls), stats_.readSeconds, stats_.compileSeconds,
                stats_.renderSeconds, stats_.outputSeconds, usage.ru_maxrss / 1024.0);
  messages.report(Severity::Progress, Module::Render, at, text);
}

}  // namespace sandray::render

// The render-time calls the renderer provides (mi_sample_light, mi_trace_light,
// mi_trace_shadow, secondary rays, light lists): forwarded while it renders; outside a
// render they fail and say so once. mi_light_info reads the light element at any time.

#include <algorithm>
#include <vector>

#include "base/cache_line_allocator.h"
#include "first_time.h"
#include "plugins/shader_host.h"
#include "shader.h"

namespace {

sandray::plugins::RenderServices* services(const char* function) {
  sandray::plugins::ShaderHost* host = sandray::plugins::ShaderHost::active();
  sandray::plugins::RenderServices* s = host ? host->renderServices() : nullptr;
  if (!s && sandray::api::firstTime(function))
    mi_warning("%s is available only while rendering (not during parsing or `call`); the call returns failure", function);
  return s;
}

}  // namespace

extern "C" {

miBoolean mi_sample_light(miColor* result, miVector* dir, float* dot_nl, miState* state, miTag light_inst, int* samples) {
  sandray::plugins::RenderServices* s = services("mi_sample_light");
  if (!s || !result || !dir || !dot_nl || !state || !samples) return miFALSE;
  return s->sampleLight(result, dir, dot_nl, state, light_inst, samples) ? miTRUE : miFALSE;
}

miBoolean mi_trace_light(miColor* result, miVector* dir, float* dot_nl, miState* state, miTag light_inst) {
  int samples = 0;
  return mi_sample_light(result, dir, dot_nl, state, light_inst, &samples);
}

static miBoolean secondary(const char* function, miColor* result, miState* state, miRay_type kind, const miVector* dir) {
  sandray::plugins::RenderServices* s = services(function);
  if (!s || !result || !state) return miFALSE;
  float d[3] = {dir ? dir->x : 0, dir ? dir->y : 0, dir ? dir->z : 0};
  return s->traceSecondary(result, state, kind, dir ? d : nullptr) ? miTRUE : miFALSE;
}

miBoolean mi_trace_eye(miColor* result, miState* state, const miVector* org, const miVector* dir) {
  sandray::plugins::RenderServices* s = services("mi_trace_eye");
  if (!s || !result || !state || !org || !dir) return miFALSE;
  float o[3] = {org->x, org->y, org->z}, d[3] = {dir->x, dir->y, dir->z};
  return s->traceEye(result, state, o, d) ? miTRUE : miFALSE;
}

miBoolean mi_trace_reflection(miColor* result, miState* state, const miVector* dir) {
  return secondary("mi_trace_reflection", result, state, miRAY_REFLECT, dir);
}

miBoolean mi_trace_refraction(miColor* result, miState* state, const miVector* dir) {
  return secondary("mi_trace_refraction", result, state, miRAY_REFRACT, dir);
}

miBoolean mi_trace_transparent(miColor* result, miState* state) {
  return secondary("mi_trace_transparent", result, state, miRAY_TRANSPARENT, nullptr);
}

miBoolean mi_trace_environment(miColor* result, miState* state, const miVector* dir) {
  return secondary("mi_trace_environment", result, state, miRAY_ENVIRONMENT, dir);
}

static miBoolean lookup(const char* function, miState* state, miTag tex, const miVector* coord, int channels, float* out) {
  sandray::plugins::RenderServices* s = services(function);
  if (!s || !coord) return miFALSE;
  float c[3] = {coord->x, coord->y, coord->z};
  return s->lookupTexture(tex, state, c, channels, out) ? miTRUE : miFALSE;
}

miBoolean mi_lookup_color_texture(miColor* color, miState* state, miTag tex, const miVector* coord) {
  float v[4] = {0, 0, 0, 1};
  miBoolean ok = lookup("mi_lookup_color_texture", state, tex, coord, 4, v);
  if (color) *color = miColor{v[0], v[1], v[2], v[3]};
  return ok;
}

miBoolean mi_lookup_scalar_texture(miScalar* scalar, miState* state, miTag tex, const miVector* coord) {
  float v[1] = {0};
  miBoolean ok = lookup("mi_lookup_scalar_texture", state, tex, coord, 1, v);
  if (scalar) *scalar = v[0];
  return ok;
}

miBoolean mi_lookup_vector_texture(miVector* vector, miState* state, miTag tex, const miVector* coord) {
  float v[3] = {0, 0, 0};
  miBoolean ok = lookup("mi_lookup_vector_texture", state, tex, coord, 3, v);
  if (vector) *vector = miVector{v[0], v[1], v[2]};
  return ok;
}

// The filter width is not used yet: lookups are filtered as the texture element says.
miBoolean mi_lookup_color_texture_x(miColor* color, miState* state, miTag tex, const miVector* coord, miScalar) {
  return mi_lookup_color_texture(color, state, tex, coord);
}
miBoolean mi_lookup_scalar_texture_x(miScalar* scalar, miState* state, miTag tex, const miVector* coord, miScalar) {
  return mi_lookup_scalar_texture(scalar, state, tex, coord);
}
miBoolean mi_lookup_vector_texture_x(miVector* vector, miState* state, miTag tex, const miVector* coord, miScalar) {
  return mi_lookup_vector_texture(vector, state, tex, coord);
}

miBoolean mi_trace_probe_x(miState* state, const miVector* dir, const miVector* org, miUint) {
  sandray::plugins::RenderServices* s = services("mi_trace_probe");
  if (!s || !state || !dir || !org) return miFALSE;
  float d[3] = {dir->x, dir->y, dir->z}, o[3] = {org->x, org->y, org->z};
  return s->traceProbe(state, d, o) ? miTRUE : miFALSE;
}

miBoolean mi_trace_probe(miState* state, const miVector* dir, const miVector* org) {
  return mi_trace_probe_x(state, dir, org, 0);
}

miBoolean mi_trace_continue(miColor* result, miState* state) {
  return secondary("mi_trace_continue", result, state, static_cast<miRay_type>(sandray::plugins::kContinueRay), nullptr);
}

// Shadow segments: sandray's shadow walk goes from occluder to occluder itself, so a shadow
// shader that hands on to the next segment has nothing left to do.
miBoolean mi_trace_shadow_seg(miColor* result, miState* state) { return result && state ? miTRUE : miFALSE; }

miBoolean(mi_tri_vectors)(miState* state, int which, int ntex, const miVector** a, const miVector** b,
                          const miVector** c) {
  sandray::plugins::RenderServices* s = services("mi_tri_vectors");
  const float* v[3] = {nullptr, nullptr, nullptr};
  if (!s || !state || !a || !b || !c || !s->triangleVectors(state, which, ntex, v)) return miFALSE;
  *a = reinterpret_cast<const miVector*>(v[0]);
  *b = reinterpret_cast<const miVector*>(v[1]);
  *c = reinterpret_cast<const miVector*>(v[2]);
  return miTRUE;
}

// The options' luminance weights (0.299 0.587 0.114 unless set), or those without options.
miScalar mi_luminance(miState* state, const miColor* c) {
  if (!c) return 0;
  miColor w = state && state->options ? state->options->luminance_weight : miColor{0.299f, 0.587f, 0.114f, 0};
  return w.r * c->r + w.g * c->g + w.b * c->b;
}

miBoolean mi_trace_shadow(miColor* result, miState* state) {
  sandray::plugins::RenderServices* s = services("mi_trace_shadow");
  if (!s || !result || !state) return miFALSE;
  return s->traceShadow(result, state) ? miTRUE : miFALSE;
}

}  // extern "C"

// Light lists name light instances. sandray has no light groups, so expanding a list
// changes nothing.
namespace {

sandray::plugins::RenderServices* quietServices() {
  sandray::plugins::ShaderHost* host = sandray::plugins::ShaderHost::active();
  return host ? host->renderServices() : nullptr;
}

// Tags handed to shaders stay valid until the next call on the same thread.
sandray::PerThreadVector<miTag>& threadList() {
  thread_local sandray::PerThreadVector<miTag> list;
  return list;
}

void handOut(const std::vector<unsigned>& tags, int* n, miTag** lights) {
  sandray::PerThreadVector<miTag>& list = threadList();
  list.assign(tags.begin(), tags.end());
  *n = static_cast<int>(list.size());
  *lights = list.empty() ? nullptr : list.data();
}

}  // namespace

extern "C" {

miBoolean mi_inclusive_lightlist(int* n_lights, miTag** lights, miState*) { return n_lights && lights ? miTRUE : miFALSE; }

miBoolean mi_expand_lightlist(int* n_lights, miTag** lights, miState*) { return n_lights && lights ? miTRUE : miFALSE; }

miBoolean mi_exclusive_lightlist(int* n_lights, miTag** lights, miState*) {
  sandray::plugins::RenderServices* s = services("mi_exclusive_lightlist");
  if (!s || !n_lights || !lights) return miFALSE;
  std::vector<unsigned> rest;
  for (unsigned l : s->globalLights())
    if (!*lights || std::find(*lights, *lights + std::max(0, *n_lights), l) == *lights + std::max(0, *n_lights))
      rest.push_back(l);
  handOut(rest, n_lights, lights);
  return miTRUE;
}

miBoolean mi_instance_lightlist(int* n_lights, miTag** lights, miState* state) {
  sandray::plugins::RenderServices* s = services("mi_instance_lightlist");
  if (!s || !n_lights || !lights) return miFALSE;
  const std::vector<unsigned>* own = state ? s->instanceLights(state->instance) : nullptr;
  handOut(own ? *own : s->globalLights(), n_lights, lights);
  return miTRUE;
}

int mi_global_lights_info(miTag** lights) {
  sandray::plugins::RenderServices* s = quietServices();
  if (!s) {
    if (lights) *lights = nullptr;
    return 0;
  }
  int n = 0;
  miTag* dummy = nullptr;
  handOut(s->globalLights(), &n, lights ? lights : &dummy);
  return n;
}

void mi_light_info(miTag light, miVector* org, miVector* dir, void** paras) {
  sandray::plugins::ShaderHost* host = sandray::plugins::ShaderHost::active();
  const auto* l = host ? static_cast<const miLight*>(host->views().light(light)) : nullptr;
  if (org) *org = l ? l->origin : miVector{0, 0, 0};
  if (dir) *dir = l ? l->direction : miVector{0, 0, 0};
  if (paras) {
    sandray::plugins::RenderServices* s = quietServices();
    *paras = s ? s->lightParameters(light) : nullptr;
  }
}

}  // extern "C"

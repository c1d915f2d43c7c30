// What the renderer provides to shaders through the mi_* API while it renders:
// light sampling and shadow rays. Registered with the ShaderHost for the duration of
// a render; without it (parsing, `call`) those calls fail and say so once.
#pragma once

#include <vector>

struct miImg_image;

namespace sandray::plugins {

constexpr int kContinueRay = -1;  // a traceSecondary kind: mi_trace_continue

class RenderServices {
 public:
  virtual ~RenderServices() = default;
  // mi_sample_light: the next sample of `lightInstance` for the surface `state`; false
  // when the light has no more samples. See shader.h for the arguments.
  virtual bool sampleLight(void* result, void* direction, float* dotNl, void* state, unsigned lightInstance,
                           int* samples) = 0;
  // mi_trace_shadow, called by a light shader with its light state: false when the
  // light is blocked (the result is then black).
  virtual bool traceShadow(void* result, void* state) = 0;
  // mi_trace_reflection / _refraction / _transparent / _environment: a secondary ray from
  // the hit of `state` (direction null: straight on, for transparency); false when the
  // trace depth is exhausted or nothing answers the ray. `kind` is a miRay_type.
  // kContinueRay as `kind` is mi_trace_continue: the same ray on past the hit, its type
  // kept and no trace depth counted.
  virtual bool traceSecondary(void* result, void* state, int kind, const float* direction) = 0;
  // mi_trace_probe: the first hit from `origin` along `direction`, no shaders run; the hit
  // goes into a state that state->child points at. False when nothing is hit.
  virtual bool traceProbe(void* state, const float* direction, const float* origin) = 0;
  // mi_trace_eye, from a lens shader: an eye ray from `origin` along `direction`.
  virtual bool traceEye(void* result, void* state, const float* origin, const float* direction) = 0;
  // mi_lookup_*_texture: `channels` values of texture element `texture` at `coord`
  // (x, y in [0, 1) from the lower left; repeated outside). False for a missing file
  // (after one error naming it; the values are then a visible magenta) or a bad tag.
  virtual bool lookupTexture(unsigned texture, void* state, const float* coord, int channels, float* out) = 0;
  // mi_tri_vectors: the three vertices' vectors of the triangle `state` hit, in object space;
  // `which` 'p' (points), 'n' (normals), 't' (texture space `space`); false when absent.
  virtual bool triangleVectors(const void* state, int which, int space, const float* vertices[3]) = 0;
  // miQ_NUM_TEXTURES / miQ_NUM_BUMPS: the texture spaces and bump bases of the hit's vertices.
  virtual bool textureSpaces(const void* state, int* spaces, int* bumps) = 0;
  // The light instances of the render, in scene order (mi_global_lights_info).
  virtual const std::vector<unsigned>& globalLights() = 0;
  // The light instances that illuminate `instance` by its (or an enclosing group
  // instance's) `light` list, exclusive lists resolved; null when it has no list.
  virtual const std::vector<unsigned>* instanceLights(unsigned instance) = 0;
  // The parameters of the first shader of a light (element or instance), for
  // mi_light_info; null when it has none.
  virtual void* lightParameters(unsigned lightOrInstance) = 0;
  // mi_output_image_open, from an output shader: the frame buffer `index` (miRC_IMAGE_*),
  // or null when the render has none of that kind.
  virtual miImg_image* outputImage(unsigned index) = 0;
};

}  // namespace sandray::plugins

/* Shaders for the plugin host tests, written against sandray's shader.h as any
 * mental ray shader library would be. Each records what happened to it in a log
 * that the tests read through test_log(). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "shader.h"

static char g_log[8192];

void test_note(const char* what);
void test_note(const char* what) {
  size_t n = strlen(g_log);
  snprintf(g_log + n, sizeof g_log - n, "%s;", what);
}

DLLEXPORT const char* test_log(void) { return g_log; }
DLLEXPORT void test_log_clear(void) { g_log[0] = 0; }

/* t_const: color "value" -> value */
struct t_const_params { miColor value; };
DLLEXPORT int t_const_version(void) { return 1; }
DLLEXPORT miBoolean t_const(miColor* result, miState* state, struct t_const_params* p) {
  *result = *mi_eval_color(&p->value);
  return miTRUE;
}

/* t_add: color "a", color "b" -> a + b, both possibly connected */
struct t_add_params { miColor a, b; };
DLLEXPORT int t_add_version(void) { return 1; }
DLLEXPORT miBoolean t_add(miColor* result, miState* state, struct t_add_params* p) {
  const miColor* a = mi_eval_color(&p->a);
  const miColor* b = mi_eval_color(&p->b);
  result->r = a->r + b->r;
  result->g = a->g + b->g;
  result->b = a->b + b->b;
  result->a = a->a + b->a;
  return miTRUE;
}

/* t_scale: scalar "factor": multiplies what the previous shader of the list left */
struct t_scale_params { miScalar factor; };
DLLEXPORT int t_scale_version(void) { return 1; }
DLLEXPORT miBoolean t_scale(miColor* result, miState* state, struct t_scale_params* p) {
  miScalar f = *mi_eval_scalar(&p->factor);
  result->r *= f;
  result->g *= f;
  result->b *= f;
  return miTRUE;
}

/* t_count: counts its evaluations (to show the per-point cache) -> color count,0,0 */
static int g_count;
DLLEXPORT int t_count_version(void) { return 1; }
DLLEXPORT int test_count(void) { return g_count; }
DLLEXPORT miBoolean t_count(miColor* result, miState* state, void* p) {
  (void)state;
  (void)p;
  ++g_count;
  result->r = (miScalar)g_count;
  result->g = result->b = result->a = 0;
  return miTRUE;
}

/* t_pair: struct { color "c", scalar "s" } from color "in" */
struct t_pair_result { miColor c; miScalar s; };
struct t_pair_params { miColor in; };
DLLEXPORT int t_pair_version(void) { return 1; }
DLLEXPORT miBoolean t_pair(struct t_pair_result* result, miState* state, struct t_pair_params* p) {
  const miColor* in = mi_eval_color(&p->in);
  result->c = *in;
  result->s = in->r + in->g + in->b;
  return miTRUE;
}

/* t_sum: array scalar "values" -> their sum in r */
struct t_sum_params { int i_values; int n_values; miScalar values[1]; };
DLLEXPORT int t_sum_version(void) { return 1; }
DLLEXPORT miBoolean t_sum(miColor* result, miState* state, struct t_sum_params* p) {
  int i = *mi_eval_integer(&p->i_values), n = *mi_eval_integer(&p->n_values), k;
  miScalar sum = 0;
  for (k = 0; k < n; ++k) sum += *mi_eval_scalar(&p->values[i + k]);
  result->r = sum;
  result->g = result->b = result->a = 0;
  return miTRUE;
}

/* t_life: init/exit recorder with per-instance init and a user pointer */
struct t_life_params { miInteger id; };
DLLEXPORT int t_life_version(void) { return 1; }
DLLEXPORT void t_life_init(miState* state, struct t_life_params* p, miBoolean* inst_req) {
  char buf[64];
  if (!p) {
    test_note("init");
    *inst_req = miTRUE;
    return;
  }
  {
    void** user = NULL;
    mi_query(miQ_FUNC_USERPTR, state, 0, &user);
    *user = mi_mem_allocate(sizeof(int));
    *(int*)*user = p->id * 10;
  }
  snprintf(buf, sizeof buf, "init %d", p->id);
  test_note(buf);
}
DLLEXPORT void t_life_exit(miState* state, struct t_life_params* p) {
  char buf[64];
  if (!p) {
    test_note("exit");
    return;
  }
  {
    void** user = NULL;
    mi_query(miQ_FUNC_USERPTR, state, 0, &user);
    snprintf(buf, sizeof buf, "exit %d user %d", p->id, *user ? *(int*)*user : -1);
    mi_mem_release(*user);
  }
  test_note(buf);
}
DLLEXPORT miBoolean t_life(miColor* result, miState* state, struct t_life_params* p) {
  char buf[64];
  void** user = NULL;
  mi_query(miQ_FUNC_USERPTR, state, 0, &user);
  snprintf(buf, sizeof buf, "call %d user %d", p->id, *user ? *(int*)*user : -1);
  test_note(buf);
  result->r = (miScalar)p->id;
  return miTRUE;
}

/* t_setup: a `call` statement shader: reports what the null-filled state holds */
struct t_setup_params { miTag message; miInteger code; };
DLLEXPORT int t_setup_version(void) { return 1; }
DLLEXPORT miBoolean t_setup(miColor* result, miState* state, struct t_setup_params* p) {
  char buf[256];
  const char* message = p->message ? (const char*)mi_db_access(p->message) : "(none)";
  const char* version = NULL;
  mi_query(miQ_VERSION, state, 0, &version);
  snprintf(buf, sizeof buf, "setup %s %d camera %d options %d type %d", message, p->code,
           state->camera ? state->camera->x_resolution : -1,
           state->options ? state->options->reflection_depth : -1, (int)state->type);
  test_note(buf);
  mi_info("setup says %s", message);
  (void)result;
  (void)version;
  return miTRUE;
}

/* t_newer: its library is newer than its declaration */
DLLEXPORT int t_newer_version(void) { return 2; }
DLLEXPORT miBoolean t_newer(miColor* result, miState* state, void* p) {
  (void)result; (void)state; (void)p;
  return miTRUE;
}

/* t_unversioned: no _version function */
DLLEXPORT miBoolean t_unversioned(miColor* result, miState* state, void* p) {
  (void)state; (void)p;
  result->r = 7;
  return miTRUE;
}

/* t_crash_init: its init dereferences a null pointer */
DLLEXPORT int t_crash_init_version(void) { return 1; }
DLLEXPORT void t_crash_init_init(miState* state, void* p, miBoolean* req) {
  volatile int* nowhere = NULL;
  (void)state; (void)p; (void)req;
  *nowhere = 1;
}
DLLEXPORT miBoolean t_crash_init(miColor* result, miState* state, void* p) {
  (void)result; (void)state; (void)p;
  return miTRUE;
}

/* t_tracer: asks for a render-time service that is not built yet */
DLLEXPORT int t_tracer_version(void) { return 1; }
DLLEXPORT miBoolean t_tracer(miColor* result, miState* state, void* p) {
  miVector dir = {0, 0, -1};
  (void)p;
  return mi_trace_reflection(result, state, &dir);
}

/* t_uv: the texture coordinate and the normal's z (for sandray-shade tests) */
DLLEXPORT int t_uv_version(void) { return 1; }
DLLEXPORT miBoolean t_uv(miColor* result, miState* state, void* p) {
  (void)p;
  result->r = state->tex_list ? state->tex_list[0].x : -1;
  result->g = state->tex_list ? state->tex_list[0].y : -1;
  result->b = state->normal.z;
  result->a = state->type == miRAY_EYE ? 1.0f : 0.0f;
  return miTRUE;
}

/* t_coord: state->tex as a colour, for shader textures: the coordinate a lookup asked for */
DLLEXPORT int t_coord_version(void) { return 1; }
DLLEXPORT miBoolean t_coord(miColor* result, miState* state, void* p) {
  (void)p;
  result->r = state->tex.x;
  result->g = state->tex.y;
  result->b = state->tex.z;
  result->a = 1;
  return miTRUE;
}

/* t_point: state->point as a colour, alpha 0 (what a ray marcher sees along its ray) */
DLLEXPORT int t_point_version(void) { return 1; }
DLLEXPORT miBoolean t_point(miColor* result, miState* state, void* p) {
  (void)p;
  result->r = state->point.x;
  result->g = state->point.y;
  result->b = state->point.z;
  result->a = 0;
  return miTRUE;
}

/* t_isset: which of its parameters the scene gave (mi_is_set) */
struct t_isset_params { miColor a, b; miScalar c; };
DLLEXPORT int t_isset_version(void) { return 1; }
DLLEXPORT miBoolean t_isset(miColor* result, miState* state, struct t_isset_params* p) {
  result->r = mi_is_set(state, &p->a) ? 1.0f : 0.0f;
  result->g = mi_is_set(state, &p->b) ? 1.0f : 0.0f;
  result->b = mi_is_set(state, &p->c) ? 1.0f : 0.0f;
  result->a = *mi_eval_scalar(&p->c);
  return miTRUE;
}

/* t_point_light: a light of one color, shadows optional (mental ray's point light without falloff) */
struct t_point_light_params { miColor color; miBoolean shadow; };
DLLEXPORT int t_point_light_version(void) { return 1; }
DLLEXPORT miBoolean t_point_light(miColor* result, miState* state, struct t_point_light_params* p) {
  *result = *mi_eval_color(&p->color);
  if (*mi_eval_boolean(&p->shadow)) return mi_trace_shadow(result, state);
  return miTRUE;
}

/* t_lambert: diffuse times the sum over its lights of color * cos, averaged over samples */
struct t_lambert_params { miColor diffuse; int i_lights; int n_lights; miTag lights[1]; };
DLLEXPORT int t_lambert_version(void) { return 1; }
DLLEXPORT miBoolean t_lambert(miColor* result, miState* state, struct t_lambert_params* p) {
  const miColor* diffuse = mi_eval_color(&p->diffuse);
  int i = *mi_eval_integer(&p->i_lights), n = *mi_eval_integer(&p->n_lights), k;
  miTag* lights = mi_eval_tag(p->lights) + i;
  result->r = result->g = result->b = 0;
  result->a = 1;
  for (k = 0; k < n; ++k) {
    miColor sum = {0, 0, 0, 0}, c;
    miVector dir;
    miScalar dot_nl;
    int samples = 0;
    while (mi_sample_light(&c, &dir, &dot_nl, state, lights[k], &samples)) {
      if (dot_nl <= 0) continue;
      sum.r += c.r * dot_nl;
      sum.g += c.g * dot_nl;
      sum.b += c.b * dot_nl;
    }
    if (samples > 0) {
      result->r += diffuse->r * sum.r / samples;
      result->g += diffuse->g * sum.g / samples;
      result->b += diffuse->b * sum.b / samples;
    }
  }
  return miTRUE;
}

/* t_glass: clear glass of index ior, mental ray's way: entering from the front, leaving
   from the back (state->inv_normal), mi_refraction_dir then mi_trace_refraction */
struct t_glass_params { miScalar ior; };
DLLEXPORT int t_glass_version(void) { return 1; }
DLLEXPORT miBoolean t_glass(miColor* result, miState* state, struct t_glass_params* p) {
  miScalar ior = *mi_eval_scalar(&p->ior);
  miVector dir;
  result->r = result->g = result->b = result->a = 0;
  if (state->inv_normal ? !mi_refraction_dir(&dir, state, ior, 1) : !mi_refraction_dir(&dir, state, 1, ior))
    return mi_trace_reflection(result, state, &dir);
  return mi_trace_refraction(result, state, &dir);
}

/* t_mirror: base + k * (the reflection), mental ray's way: mi_reflection_dir, mi_trace_reflection */
struct t_mirror_params { miColor base; miScalar k; };
DLLEXPORT int t_mirror_version(void) { return 1; }
DLLEXPORT miBoolean t_mirror(miColor* result, miState* state, struct t_mirror_params* p) {
  const miColor* base = mi_eval_color(&p->base);
  miScalar k = *mi_eval_scalar(&p->k);
  miVector dir;
  miColor reflected = {0, 0, 0, 0};
  *result = *base;
  mi_reflection_dir(&dir, state);
  if (mi_trace_reflection(&reflected, state, &dir)) {
    result->r += k * reflected.r;
    result->g += k * reflected.g;
    result->b += k * reflected.b;
  }
  result->a = 1;
  return miTRUE;
}

/* t_tex: the color texture at texture space 0 */
struct t_tex_params { miTag tex; };
DLLEXPORT int t_tex_version(void) { return 1; }
DLLEXPORT miBoolean t_tex(miColor* result, miState* state, struct t_tex_params* p) {
  miTag tex = *mi_eval_tag(&p->tex);
  if (!state->tex_list) return miFALSE;
  mi_lookup_color_texture(result, state, tex, &state->tex_list[0]);
  result->a = 1;
  return miTRUE;
}

/* t_area_light: a uniformly emitting area light of radiance L: L cos(at the light) area / r^2 per
 * sample, so that averaging over the samples estimates the irradiance integral; shadows optional */
struct t_area_light_params { miColor radiance; miVector normal; miScalar area; miBoolean shadow; };
DLLEXPORT int t_area_light_version(void) { return 1; }
DLLEXPORT miBoolean t_area_light(miColor* result, miState* state, struct t_area_light_params* p) {
  const miColor* L = mi_eval_color(&p->radiance);
  const miVector* n = mi_eval_vector(&p->normal);
  miScalar area = *mi_eval_scalar(&p->area);
  miScalar cosl = n->x * state->dir.x + n->y * state->dir.y + n->z * state->dir.z;
  miScalar w = cosl > 0 ? cosl * area / (miScalar)(state->dist * state->dist) : 0;
  result->r = L->r * w;
  result->g = L->g * w;
  result->b = L->b * w;
  if (w > 0 && *mi_eval_boolean(&p->shadow)) return mi_trace_shadow(result, state);
  return w > 0;
}

/* t_shift_lens: moves every eye ray by "offset" (in internal space) and traces it */
struct t_shift_lens_params { miVector offset; };
DLLEXPORT int t_shift_lens_version(void) { return 1; }
DLLEXPORT miBoolean t_shift_lens(miColor* result, miState* state, struct t_shift_lens_params* p) {
  const miVector* off = mi_eval_vector(&p->offset);
  miVector org = {state->org.x + off->x, state->org.y + off->y, state->org.z + off->z};
  return mi_trace_eye(result, state, &org, &state->dir);
}

/* t_tint_shadow: a shadow shader that lets the light through, filtered by "tint" */
struct t_tint_shadow_params { miColor tint; };
DLLEXPORT int t_tint_shadow_version(void) { return 1; }
DLLEXPORT miBoolean t_tint_shadow(miColor* result, miState* state, struct t_tint_shadow_params* p) {
  const miColor* t = mi_eval_color(&p->tint);
  result->r *= t->r;
  result->g *= t->g;
  result->b *= t->b;
  return miTRUE;
}

/* t_lights: which lights a light list names. mode 0/1: the given list, 2: all but it,
   4: the shaded instance's light list. r = how many, g = the sum of their origins' x by
   mi_query, b = the same by mi_light_info, a = the number of lights in the scene */
struct t_lights_params { int mode; int i_lights; int n_lights; miTag lights[1]; };
DLLEXPORT int t_lights_version(void) { return 1; }
DLLEXPORT miBoolean t_lights(miColor* result, miState* state, struct t_lights_params* p) {
  int mode = *mi_eval_integer(&p->mode), n = *mi_eval_integer(&p->n_lights), k, global = 0;
  miTag* lights = mi_eval_tag(p->lights) + *mi_eval_integer(&p->i_lights);
  if (mode == 1) mi_inclusive_lightlist(&n, &lights, state);
  if (mode == 2) mi_exclusive_lightlist(&n, &lights, state);
  if (mode == 4) mi_instance_lightlist(&n, &lights, state);
  result->r = (miScalar)n;
  result->g = result->b = 0;
  for (k = 0; k < n; ++k) {
    miVector org, info;
    const miInstance* inst = (const miInstance*)mi_db_access(lights[k]);
    miTag light = inst->item;
    mi_db_unpin(lights[k]);
    if (mi_query(miQ_LIGHT_ORIGIN, state, light, &org)) result->g += org.x;
    mi_light_info(light, &info, NULL, NULL);
    result->b += info.x;
  }
  mi_query(miQ_NUM_GLOBAL_LIGHTS, state, miNULLTAG, &global);
  result->a = (miScalar)global;
  return miTRUE;
}

/* t_probe: probes on along the ray from just past the hit; r = the distance to what it
   finds, g = 1 if it found something */
DLLEXPORT int t_probe_version(void) { return 1; }
DLLEXPORT miBoolean t_probe(miColor* result, miState* state, void* p) {
  miVector org;
  (void)p;
  org.x = state->point.x + state->dir.x * 0.001f;
  org.y = state->point.y + state->dir.y * 0.001f;
  org.z = state->point.z + state->dir.z * 0.001f;
  result->g = mi_trace_probe(state, &state->dir, &org) ? 1.0f : 0.0f;
  result->r = state->child ? (miScalar)state->child->dist : -1;
  result->b = 0;
  result->a = 1;
  return miTRUE;
}

/* t_continue: what is behind, by mi_trace_continue or (transparent on) mi_trace_transparent */
struct t_continue_params { miBoolean transparent; };
DLLEXPORT int t_continue_version(void) { return 1; }
DLLEXPORT miBoolean t_continue(miColor* result, miState* state, struct t_continue_params* p) {
  return *mi_eval_boolean(&p->transparent) ? mi_trace_transparent(result, state) : mi_trace_continue(result, state);
}

/* t_fog: a volume that fades what it sees to `fog` over `max` units (opaque for rays to
   infinity, whose dist is 0); on light and shadow rays it dims the light the same way */
struct t_fog_params { miColor fog; miScalar max; };
DLLEXPORT int t_fog_version(void) { return 1; }
DLLEXPORT miBoolean t_fog(miColor* result, miState* state, struct t_fog_params* p) {
  const miColor* fog = mi_eval_color(&p->fog);
  miScalar max = *mi_eval_scalar(&p->max);
  miScalar f = state->dist <= 0 || max <= 0 ? 1.0f : (miScalar)(state->dist / max);
  if (f > 1) f = 1;
  result->r = result->r * (1 - f) + fog->r * f;
  result->g = result->g * (1 - f) + fog->g * f;
  result->b = result->b * (1 - f) + fog->b * f;
  result->a = result->a * (1 - f) + f;
  return miTRUE;
}

/* t_sky: an environment from `horizon` (dir.y <= 0) to `zenith` (dir.y = 1) */
struct t_sky_params { miColor horizon, zenith; };
DLLEXPORT int t_sky_version(void) { return 1; }
DLLEXPORT miBoolean t_sky(miColor* result, miState* state, struct t_sky_params* p) {
  const miColor* h = mi_eval_color(&p->horizon);
  const miColor* z = mi_eval_color(&p->zenith);
  miScalar t = state->dir.y > 0 ? state->dir.y : 0;
  result->r = h->r + t * (z->r - h->r);
  result->g = h->g + t * (z->g - h->g);
  result->b = h->b + t * (z->b - h->b);
  result->a = 1;
  return miTRUE;
}

/* t_spaces: what the state holds for a hit: r = texture space 1's x, g = the bump basis u
   of space 1 (x), b = dP/du (x), a = the label; -1 for what is missing */
DLLEXPORT int t_spaces_version(void) { return 1; }
DLLEXPORT miBoolean t_spaces(miColor* result, miState* state, void* p) {
  (void)p;
  result->r = state->tex_list ? state->tex_list[1].x : -1;
  result->g = state->bump_x_list ? state->bump_x_list[1].x : -1;
  result->b = state->derivs ? state->derivs[0].x : -1;
  result->a = (miScalar)state->label;
  return miTRUE;
}

/* t_derivs: the surface derivatives past the first two (dP/du, dP/dv): r = the sum of the
   absolute x, y, z of derivs[2] to derivs[4], which a mesh with two reads as zero; g = derivs[1].y;
   -1 without derivatives */
DLLEXPORT int t_derivs_version(void) { return 1; }
DLLEXPORT miBoolean t_derivs(miColor* result, miState* state, void* p) {
  int k;
  (void)p;
  result->r = result->g = -1;
  if (state->derivs) {
    result->r = 0;
    for (k = 2; k < 5; ++k)
      result->r += fabsf(state->derivs[k].x) + fabsf(state->derivs[k].y) + fabsf(state->derivs[k].z);
    result->g = state->derivs[1].y;
  }
  result->b = 0;
  result->a = 1;
  return miTRUE;
}

/* t_trivec: mi_tri_vectors of the hit triangle: r = the sum of its points' x (object
   space), g = the sum of texture space 1's x, b = mi_luminance of pure red, a = 1 */
DLLEXPORT int t_trivec_version(void) { return 1; }
DLLEXPORT miBoolean t_trivec(miColor* result, miState* state, void* p) {
  const miVector *a, *b, *c;
  miColor red = {1, 0, 0, 1};
  (void)p;
  result->r = mi_tri_vectors(state, 'p', 0, &a, &b, &c) ? a->x + b->x + c->x : -100;
  result->g = mi_tri_vectors(state, 't', 1, &a, &b, &c) ? a->x + b->x + c->x : -100;
  result->b = mi_luminance(state, &red);
  result->a = 1;
  return miTRUE;
}

/* t_once_light: an area light that answers its first sample with (miBoolean)2: no more
   samples of this light for this point */
struct t_once_light_params { miColor color; };
DLLEXPORT int t_once_light_version(void) { return 1; }
DLLEXPORT miBoolean t_once_light(miColor* result, miState* state, struct t_once_light_params* p) {
  (void)state;
  *result = *mi_eval_color(&p->color);
  return (miBoolean)2;
}

/* t_output_invert: an output shader that inverts the colour buffer's r g b and scales the
   depth buffer, when there is one, by "gain" */
struct t_output_invert_params { miScalar gain; };
DLLEXPORT int t_output_invert_version(void) { return 1; }
DLLEXPORT miBoolean t_output_invert(void* result, miState* state, struct t_output_invert_params* p) {
  miImg_image* color = mi_output_image_open(state, miRC_IMAGE_RGBA);
  miImg_image* depth = mi_output_image_open(state, miRC_IMAGE_Z);
  miScalar gain = *mi_eval_scalar(&p->gain);
  int x, y;
  (void)result;
  if (!color || state->type != miRAY_OUTPUT) return miFALSE;
  for (y = 0; y < mi_img_get_height(color); ++y)
    for (x = 0; x < mi_img_get_width(color); ++x) {
      miColor c;
      mi_img_get_color(color, &c, x, y);
      c.r = 1 - c.r;
      c.g = 1 - c.g;
      c.b = 1 - c.b;
      mi_img_put_color(color, &c, x, y);
      if (depth) {
        float d;
        mi_img_get_depth(depth, &d, x, y);
        mi_img_put_depth(depth, d * gain, x, y);
      }
    }
  mi_output_image_close(state, miRC_IMAGE_RGBA);
  if (depth) mi_output_image_close(state, miRC_IMAGE_Z);
  return miTRUE;
}

/* t_output_crash: an output shader that scribbles over the colour buffer, then dereferences
   a null pointer (run it sandboxed only) */
DLLEXPORT int t_output_crash_version(void) { return 1; }
DLLEXPORT miBoolean t_output_crash(void* result, miState* state, void* p) {
  miImg_image* color = mi_output_image_open(state, miRC_IMAGE_RGBA);
  miColor nan = {0, 0, 0, 0};
  volatile int* nowhere = NULL;
  (void)result;
  (void)p;
  nan.r = nan.r / nan.r;
  if (color) mi_img_put_color(color, &nan, 8, 8);
  *nowhere = 1;
  return miTRUE;
}

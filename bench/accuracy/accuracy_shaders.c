/* Shaders made for scripts/bench accuracy and the stability tests: a physically uniform area
 * emitter, Lambert's closed form for the irradiance it gives, flat and checkered colours,
 * and a shadow test with a naive fixed offset to hold against the renderer's own. */
#include <math.h>

#include "shader.h"

#define ACC_PI 3.14159265358979323846

static double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* acc_area_light: a surface of uniform radiance L. Each sample returns L cos(at the light) A / r^2,
 * so the mean over uniformly placed samples estimates the irradiance integral. */
struct acc_area_light_params { miColor radiance; miVector normal; miScalar area; };
DLLEXPORT int acc_area_light_version(void) { return 1; }
DLLEXPORT miBoolean acc_area_light(miColor* result, miState* state, struct acc_area_light_params* p) {
  const miColor* L = mi_eval_color(&p->radiance);
  const miVector* n = mi_eval_vector(&p->normal);
  miScalar area = *mi_eval_scalar(&p->area);
  miScalar cosl = n->x * state->dir.x + n->y * state->dir.y + n->z * state->dir.z;
  miScalar w = cosl > 0 && state->dist > 0 ? cosl * area / (miScalar)(state->dist * state->dist) : 0;
  result->r = L->r * w;
  result->g = L->g * w;
  result->b = L->b * w;
  return w > 0;
}

/* Clips the polygon (n corners, 3 doubles each, relative to the shaded point) to the half space
 * above the plane of normal `nrm`; returns the corners left (at most n + 1). */
static int clip_above(const double* in, int n, const double* nrm, double* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const double* a = in + 3 * i;
    const double* b = in + 3 * ((i + 1) % n);
    double da = dot3(a, nrm), db = dot3(b, nrm);
    if (da > 0) {
      out[3 * m] = a[0], out[3 * m + 1] = a[1], out[3 * m + 2] = a[2];
      ++m;
    }
    if ((da > 0) != (db > 0)) {
      double t = da / (da - db);
      for (int k = 0; k < 3; ++k) out[3 * m + k] = a[k] + t * (b[k] - a[k]);
      ++m;
    }
  }
  return m;
}

/* acc_polygon_irradiance: the irradiance a uniform polygon emitter of radiance L gives the shaded
 * point, by Lambert's formula E = L/2 sum_i angle(v_i, v_i+1) n . unit(v_i x v_i+1), with the
 * polygon clipped to the point's upper hemisphere first. Nothing is traced: no occlusion. */
struct acc_polygon_irradiance_params { miColor radiance; miVector c0, c1, c2, c3; };
DLLEXPORT int acc_polygon_irradiance_version(void) { return 1; }
DLLEXPORT miBoolean acc_polygon_irradiance(miColor* result, miState* state, struct acc_polygon_irradiance_params* p) {
  const miColor* L = mi_eval_color(&p->radiance);
  const miVector* c[4] = {mi_eval_vector(&p->c0), mi_eval_vector(&p->c1), mi_eval_vector(&p->c2), mi_eval_vector(&p->c3)};
  double corners[12], clipped[15];
  double nrm[3] = {state->normal.x, state->normal.y, state->normal.z};
  for (int i = 0; i < 4; ++i) {
    corners[3 * i] = c[i]->x - state->point.x;
    corners[3 * i + 1] = c[i]->y - state->point.y;
    corners[3 * i + 2] = c[i]->z - state->point.z;
  }
  int n = clip_above(corners, 4, nrm, clipped);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double* a = clipped + 3 * i;
    const double* b = clipped + 3 * ((i + 1) % n);
    double la = sqrt(dot3(a, a)), lb = sqrt(dot3(b, b));
    if (la <= 0 || lb <= 0) continue;
    double x[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    double lx = sqrt(dot3(x, x));
    if (lx <= 0) continue;
    double angle = atan2(lx, dot3(a, b));
    sum += angle * dot3(nrm, x) / lx;
  }
  /* The winding decides the sign; irradiance is not negative. */
  double E = fabs(sum) / 2;
  result->r = (miScalar)(L->r * E);
  result->g = (miScalar)(L->g * E);
  result->b = (miScalar)(L->b * E);
  result->a = 1;
  return miTRUE;
}

/* acc_flat: one colour, opaque. */
struct acc_flat_params { miColor color; };
DLLEXPORT int acc_flat_version(void) { return 1; }
DLLEXPORT miBoolean acc_flat(miColor* result, miState* state, struct acc_flat_params* p) {
  (void)state;
  *result = *mi_eval_color(&p->color);
  result->a = 1;
  return miTRUE;
}

/* acc_checker: squares of side `size` in the x y plane of object space, alternating two colours. */
struct acc_checker_params { miColor a, b; miScalar size; };
DLLEXPORT int acc_checker_version(void) { return 1; }
DLLEXPORT miBoolean acc_checker(miColor* result, miState* state, struct acc_checker_params* p) {
  miVector o;
  miScalar size = *mi_eval_scalar(&p->size);
  mi_point_to_object(state, &o, &state->point);
  long i = (long)floor(o.x / size) + (long)floor(o.y / size);
  *result = *mi_eval_color((i & 1) ? &p->b : &p->a);
  result->a = 1;
  return miTRUE;
}

/* acc_naive_shadow: white where nothing lies between the point and a directional light along
 * `to_light`, black where something does; the probe starts `epsilon` along the geometric normal,
 * the fixed offset of a hand-written tracer. */
struct acc_naive_shadow_params { miVector to_light; miScalar epsilon; };
DLLEXPORT int acc_naive_shadow_version(void) { return 1; }
DLLEXPORT miBoolean acc_naive_shadow(miColor* result, miState* state, struct acc_naive_shadow_params* p) {
  miVector dir = *mi_eval_vector(&p->to_light);
  miScalar eps = *mi_eval_scalar(&p->epsilon);
  miVector n = state->normal_geom;
  if (n.x * dir.x + n.y * dir.y + n.z * dir.z < 0) n.x = -n.x, n.y = -n.y, n.z = -n.z;
  miVector org = {state->point.x + eps * n.x, state->point.y + eps * n.y, state->point.z + eps * n.z};
  miScalar lit = mi_trace_probe(state, &dir, &org) ? 0.0f : 1.0f;
  result->r = result->g = result->b = lit;
  result->a = 1;
  return miTRUE;
}

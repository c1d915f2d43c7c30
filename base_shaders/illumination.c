/* mib_illum_lambert and mib_illum_phong: ambient plus, for each light of the list, the
 * light's samples weighted by the cosine at the surface (and a Phong highlight), each
 * light's sum divided by its sample count; then the irradiance from indirect light. */
#include <math.h>
#include <shader.h>

#include "light_list.h"

struct mib_illum_lambert_params {
    miColor ambience, ambient, diffuse;
    miInteger mode;
    int i_lights, n_lights;
    miTag lights[1];
};

struct mib_illum_phong_params {
    miColor ambience, ambient, diffuse, specular;
    miScalar exponent;
    miInteger mode;
    int i_lights, n_lights;
    miTag lights[1];
};

/* Everything both share: ambience x ambient into result, diffuse (and, with a specular color,
 * the Phong highlight of `exponent`) from every light of the list. */
static void illuminate(miColor* result, miState* state, const miColor* ambience, const miColor* ambient,
                       const miColor* diffuse_in, const miColor* specular_in, miScalar exponent, miInteger mode,
                       int n_lights, miTag* lights) {
    /* Copied: light and shadow shaders may evaluate the same connected shaders again. */
    const miColor diffuse_copy = *diffuse_in, specular_copy = specular_in ? *specular_in : diffuse_copy;
    const miColor* diffuse = &diffuse_copy;
    const miColor* specular = specular_in ? &specular_copy : 0;
    int n;
    result->r = ambience->r * ambient->r;
    result->g = ambience->g * ambient->g;
    result->b = ambience->b * ambient->b;
    base_light_list(mode, &n_lights, &lights, state);
    for (n = 0; n < n_lights; ++n) {
        miColor sum = {0, 0, 0, 0}, color;
        miVector dir;
        miScalar dot_nl;
        int samples = 0;
        while (mi_sample_light(&color, &dir, &dot_nl, state, lights[n], &samples)) {
            if (dot_nl <= 0) continue; /* the light is behind the surface */
            sum.r += dot_nl * diffuse->r * color.r;
            sum.g += dot_nl * diffuse->g * color.g;
            sum.b += dot_nl * diffuse->b * color.b;
            if (specular) {
                miScalar s = mi_phong_specular(exponent, state, &dir);
                if (s > 0) {
                    sum.r += s * specular->r * color.r;
                    sum.g += s * specular->g * color.g;
                    sum.b += s * specular->b * color.b;
                }
            }
        }
        if (samples > 0) {
            result->r += sum.r / samples;
            result->g += sum.g / samples;
            result->b += sum.b / samples;
        }
    }
    {
        miColor irradiance;
        if (mi_compute_irradiance(&irradiance, state)) {
            result->r += irradiance.r * diffuse->r;
            result->g += irradiance.g * diffuse->g;
            result->b += irradiance.b * diffuse->b;
        }
    }
    result->a = 1;
}

static int shades(const miState* state) {
    return state->type != miRAY_SHADOW && state->type != miRAY_DISPLACE;
}

DLLEXPORT int mib_illum_lambert_version(void) { return 1; }

DLLEXPORT miBoolean mib_illum_lambert(miColor* result, miState* state, struct mib_illum_lambert_params* p) {
    if (!shades(state)) return miFALSE;
    illuminate(result, state, mi_eval_color(&p->ambience), mi_eval_color(&p->ambient), mi_eval_color(&p->diffuse), 0, 0,
               *mi_eval_integer(&p->mode), *mi_eval_integer(&p->n_lights),
               mi_eval_tag(p->lights) + *mi_eval_integer(&p->i_lights));
    return miTRUE;
}

DLLEXPORT int mib_illum_phong_version(void) { return 1; }

DLLEXPORT miBoolean mib_illum_phong(miColor* result, miState* state, struct mib_illum_phong_params* p) {
    if (!shades(state)) return miFALSE;
    illuminate(result, state, mi_eval_color(&p->ambience), mi_eval_color(&p->ambient), mi_eval_color(&p->diffuse),
               mi_eval_color(&p->specular), *mi_eval_scalar(&p->exponent), *mi_eval_integer(&p->mode),
               *mi_eval_integer(&p->n_lights), mi_eval_tag(p->lights) + *mi_eval_integer(&p->i_lights));
    return miTRUE;
}

/* The shared light loop, and mib_illum_lambert and mib_illum_phong: ambient plus, for each
 * light of the list, the light's samples weighted by the cosine at the surface (and a Phong
 * highlight), each light's sum divided by its sample count; then the irradiance from
 * indirect light. */
#include "illumination.h"

#include <math.h>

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

int base_illumination_shades(const miState* state) {
    return state->type != miRAY_SHADOW && state->type != miRAY_DISPLACE;
}

void base_illuminate(miColor* result, miState* state, const miColor* ambience, const miColor* ambient,
                     const miColor* diffuse_in, const struct base_highlight* highlight, miInteger mode, int n_lights,
                     miTag* lights, miBoolean indirect) {
    /* Copied: light and shadow shaders may evaluate the same connected shaders again. */
    const miColor diffuse = *diffuse_in;
    int n;
    result->r = ambience->r * ambient->r;
    result->g = ambience->g * ambient->g;
    result->b = ambience->b * ambient->b;
    base_light_list(mode, &n_lights, &lights, state);
    for (n = 0; n < n_lights; ++n) {
        miColor sum = {0, 0, 0, 0}, color, factor;
        miVector dir;
        miScalar dot_nl;
        int samples = 0;
        while (mi_sample_light(&color, &dir, &dot_nl, state, lights[n], &samples)) {
            if (dot_nl <= 0) continue; /* the light is behind the surface */
            sum.r += dot_nl * diffuse.r * color.r;
            sum.g += dot_nl * diffuse.g * color.g;
            sum.b += dot_nl * diffuse.b * color.b;
            if (highlight && highlight->at(&factor, state, &dir, dot_nl, highlight->model)) {
                sum.r += factor.r * highlight->color.r * color.r;
                sum.g += factor.g * highlight->color.g * color.g;
                sum.b += factor.b * highlight->color.b * color.b;
            }
        }
        if (samples > 0) {
            /* One division and three products: the three divisions GCC made of this took two
             * thirds of mib_illum_lambert's time (docs/benchmarks.md). */
            const miScalar share = 1.0f / (miScalar)samples;
            result->r += sum.r * share;
            result->g += sum.g * share;
            result->b += sum.b * share;
        }
    }
    if (indirect) {
        miColor irradiance;
        if (mi_compute_irradiance(&irradiance, state)) {
            result->r += irradiance.r * diffuse.r;
            result->g += irradiance.g * diffuse.g;
            result->b += irradiance.b * diffuse.b;
        }
    }
    result->a = 1;
}

DLLEXPORT int mib_illum_lambert_version(void) { return 1; }

DLLEXPORT miBoolean mib_illum_lambert(miColor* result, miState* state, struct mib_illum_lambert_params* p) {
    if (!base_illumination_shades(state)) return miFALSE;
    base_illuminate(result, state, mi_eval_color(&p->ambience), mi_eval_color(&p->ambient), mi_eval_color(&p->diffuse),
                    0, *mi_eval_integer(&p->mode), *mi_eval_integer(&p->n_lights),
                    mi_eval_tag(p->lights) + *mi_eval_integer(&p->i_lights), miTRUE);
    return miTRUE;
}

static miBoolean phong_at(miColor* factor, miState* state, const miVector* dir, miScalar dot_nl, const void* model) {
    miScalar s = mi_phong_specular(*(const miScalar*)model, state, dir);
    (void)dot_nl;
    factor->r = factor->g = factor->b = s;
    return s > 0;
}

DLLEXPORT int mib_illum_phong_version(void) { return 1; }

DLLEXPORT miBoolean mib_illum_phong(miColor* result, miState* state, struct mib_illum_phong_params* p) {
    struct base_highlight phong;
    miScalar exponent;
    if (!base_illumination_shades(state)) return miFALSE;
    exponent = *mi_eval_scalar(&p->exponent);
    phong.at = phong_at;
    phong.model = &exponent;
    phong.color = *mi_eval_color(&p->specular);
    base_illuminate(result, state, mi_eval_color(&p->ambience), mi_eval_color(&p->ambient), mi_eval_color(&p->diffuse),
                    &phong, *mi_eval_integer(&p->mode), *mi_eval_integer(&p->n_lights),
                    mi_eval_tag(p->lights) + *mi_eval_integer(&p->i_lights), miTRUE);
    return miTRUE;
}

/* Every struct above against base.mi (declared_layout.h). */
#include "declared_layout.h"
BASE_PARAMS_MATCH(mib_illum_lambert, struct mib_illum_lambert_params);
BASE_PARAMS_MATCH(mib_illum_phong, struct mib_illum_phong_params);

/* mib_illum_hair: Kajiya and Kay's hair model. A hair is lit as a thin cylinder along its
 * tangent t: diffuse light by the cosine at a normal bent from the surface normal towards the
 * hair's own (the part of the geometric normal across t), and a highlight
 * (1 - (t . h)^2)^(exponent / 2), h halfway between the viewer and the light: the sine of the
 * angle between the hair and h, which is largest when h lies across the hair. */
#include <math.h>

#include "illumination.h"
#include "light_list.h"

struct mib_illum_hair_params {
    miColor ambience, ambient, diffuse, specular;
    miScalar exponent;
    miInteger mode;
    int i_lights, n_lights;
    miTag lights[1];
};

/* The hair's direction: the first surface derivative, else texture space 0's bump vector,
 * else the camera's x axis. */
static void hair_tangent(miVector* t, miState* state) {
    if (state->derivs) {
        *t = state->derivs[0];
    } else if (state->bump_x_list) {
        *t = state->bump_x_list[0];
    } else {
        miVector x = {1, 0, 0};
        mi_vector_from_camera(state, t, &x);
    }
    mi_vector_normalize(t);
}

/* The diffuse normal: the geometric normal's part across t, blended back towards the
 * geometric normal as much as that normal runs along t. */
static void hair_normal(miVector* n, const miVector* t, const miState* state) {
    const miVector* ng = &state->normal_geom;
    miScalar along = mi_vector_dot(ng, t), blend = fabsf(along);
    miVector across;
    across.x = ng->x - along * t->x;
    across.y = ng->y - along * t->y;
    across.z = ng->z - along * t->z;
    mi_vector_normalize(&across);
    n->x = (1 - blend) * across.x + blend * ng->x;
    n->y = (1 - blend) * across.y + blend * ng->y;
    n->z = (1 - blend) * across.z + blend * ng->z;
    mi_vector_normalize(n);
}

DLLEXPORT int mib_illum_hair_version(void) { return 1; }

DLLEXPORT miBoolean mib_illum_hair(miColor* result, miState* state, struct mib_illum_hair_params* p) {
    miColor diffuse, specular;
    miScalar half_exponent;
    miVector t, n, view;
    miInteger mode;
    int n_lights, i;
    miTag* lights;
    if (state->type == miRAY_DISPLACE) return miFALSE;
    diffuse = *mi_eval_color(&p->diffuse);
    if (state->type == miRAY_SHADOW) { /* a hair lets its own colour through */
        result->r *= diffuse.r;
        result->g *= diffuse.g;
        result->b *= diffuse.b;
        return miTRUE;
    }
    {
        const miColor* ambience = mi_eval_color(&p->ambience);
        const miColor* ambient = mi_eval_color(&p->ambient);
        result->r = ambience->r * ambient->r;
        result->g = ambience->g * ambient->g;
        result->b = ambience->b * ambient->b;
        result->a = 1;
    }
    specular = *mi_eval_color(&p->specular);
    half_exponent = *mi_eval_scalar(&p->exponent) / 2;
    mode = *mi_eval_integer(&p->mode);
    n_lights = *mi_eval_integer(&p->n_lights);
    lights = mi_eval_tag(p->lights) + *mi_eval_integer(&p->i_lights);
    hair_tangent(&t, state);
    hair_normal(&n, &t, state);
    view.x = -state->dir.x;
    view.y = -state->dir.y;
    view.z = -state->dir.z;
    base_light_list(mode, &n_lights, &lights, state);
    for (i = 0; i < n_lights; ++i) {
        miColor sum = {0, 0, 0, 0}, color;
        miVector dir, h;
        miScalar dot_nl, d, th, s;
        int samples = 0;
        /* No light is behind a hair: every sample counts, lit by the hair's own normal. */
        while (mi_sample_light(&color, &dir, &dot_nl, state, lights[i], &samples)) {
            d = mi_vector_dot(&n, &dir);
            d = d < 0 ? 0 : d > 1 ? 1 : d;
            h.x = view.x + dir.x;
            h.y = view.y + dir.y;
            h.z = view.z + dir.z;
            mi_vector_normalize(&h);
            th = mi_vector_dot(&t, &h);
            s = 1 - th * th;
            s = s > 0 ? powf(s, half_exponent) : 0;
            sum.r += (d * diffuse.r + s * specular.r) * color.r;
            sum.g += (d * diffuse.g + s * specular.g) * color.g;
            sum.b += (d * diffuse.b + s * specular.b) * color.b;
        }
        if (samples > 0) { /* one division: see base_illuminate */
            const miScalar share = 1.0f / (miScalar)samples;
            result->r += sum.r * share;
            result->g += sum.g * share;
            result->b += sum.b * share;
        }
    }
    return miTRUE;
}

/* Every struct above against base.mi (declared_layout.h). */
#include "declared_layout.h"
BASE_PARAMS_MATCH(mib_illum_hair, struct mib_illum_hair_params);

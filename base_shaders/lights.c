/* mib_light_point: a point light of one color with no distance falloff unless `atten` asks
 * for a linear one between `start` and `stop`; with `shadow`, occluders dim it down to
 * `factor` of its color (0: black shadows), through their shadow shaders when they have one. */
#include <shader.h>

struct mib_light_point_params {
    miColor color;
    miBoolean shadow;
    miScalar factor;
    miBoolean atten;
    miScalar start, stop;
};

DLLEXPORT int mib_light_point_version(void) { return 1; }

DLLEXPORT miBoolean mib_light_point(miColor* result, miState* state, struct mib_light_point_params* p) {
    *result = *mi_eval_color(&p->color);
    if (*mi_eval_boolean(&p->atten)) {
        miScalar start = *mi_eval_scalar(&p->start), stop = *mi_eval_scalar(&p->stop);
        if (state->dist >= stop) return miFALSE;
        if (state->dist > start && stop - start > 1e-6f) {
            miScalar t = 1 - (miScalar)(state->dist - start) / (stop - start);
            result->r *= t;
            result->g *= t;
            result->b *= t;
        }
    }
    if (*mi_eval_boolean(&p->shadow)) {
        miScalar factor = *mi_eval_scalar(&p->factor);
        if (factor < 1) {
            miColor filter = {1, 1, 1, 1};
            if (!mi_trace_shadow(&filter, state) || (filter.r <= 0 && filter.g <= 0 && filter.b <= 0)) {
                if (factor <= 0) return miFALSE;
                result->r *= factor;
                result->g *= factor;
                result->b *= factor;
            } else {
                miScalar keep = 1 - factor;
                result->r *= factor + keep * filter.r;
                result->g *= factor + keep * filter.g;
                result->b *= factor + keep * filter.b;
            }
        }
    }
    return miTRUE;
}

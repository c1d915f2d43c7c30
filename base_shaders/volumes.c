/* mib_volume: fog of one colour that grows with the distance a ray travels and is opaque at
 * `max` (and for rays to infinity, whose dist is 0); light rays pass through it untouched
 * unless `lightrays` says otherwise. */
#include <shader.h>

struct mib_volume_params { miColor color; miScalar max; miBoolean lightrays; };

DLLEXPORT int mib_volume_version(void) { return 1; }

DLLEXPORT miBoolean mib_volume(miColor* result, miState* state, struct mib_volume_params* p) {
    const miColor* fog;
    miScalar max, t;
    if (state->type == miRAY_LIGHT && !*mi_eval_boolean(&p->lightrays)) return miTRUE;
    fog = mi_eval_color(&p->color);
    max = *mi_eval_scalar(&p->max);
    if (state->dist <= 0 || state->dist >= max) {
        result->r = fog->r;
        result->g = fog->g;
        result->b = fog->b;
        result->a = 1;
        return miTRUE;
    }
    t = (miScalar)(state->dist / max);
    result->r = t * fog->r + (1 - t) * result->r;
    result->g = t * fog->g + (1 - t) * result->g;
    result->b = t * fog->b + (1 - t) * result->b;
    result->a = t + (1 - t) * result->a;
    return miTRUE;
}

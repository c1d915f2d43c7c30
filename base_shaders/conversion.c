/* Colour conversion: one number of a colour spread into all four channels, times a factor:
 * its alpha (mib_color_alpha), the mean of r g b (mib_color_average), or its intensity with
 * the options' luminance weights (mib_color_intensity). */
#include <shader.h>

struct mib_color_convert_params { miColor input; miScalar factor; };

static void spread(miColor* result, miScalar v) { result->r = result->g = result->b = result->a = v; }

DLLEXPORT int mib_color_alpha_version(void) { return 2; }

DLLEXPORT miBoolean mib_color_alpha(miColor* result, miState* state, struct mib_color_convert_params* p) {
    (void)state;
    spread(result, mi_eval_color(&p->input)->a * *mi_eval_scalar(&p->factor));
    return miTRUE;
}

DLLEXPORT int mib_color_average_version(void) { return 2; }

DLLEXPORT miBoolean mib_color_average(miColor* result, miState* state, struct mib_color_convert_params* p) {
    const miColor* c = mi_eval_color(&p->input);
    (void)state;
    spread(result, (c->r + c->g + c->b) / 3 * *mi_eval_scalar(&p->factor));
    return miTRUE;
}

DLLEXPORT int mib_color_intensity_version(void) { return 1; }

DLLEXPORT miBoolean mib_color_intensity(miColor* result, miState* state, struct mib_color_convert_params* p) {
    spread(result, mi_luminance(state, mi_eval_color(&p->input)) * *mi_eval_scalar(&p->factor));
    return miTRUE;
}

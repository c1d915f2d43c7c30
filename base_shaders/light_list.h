/* The light-list modes of the illumination shaders: 0 the shader's list as given, 1 the same
 * (inclusive), 2 every scene light but those (exclusive), 4 the instance's light list (light
 * linking; every light when it has none). */
#ifndef BASE_LIGHT_LIST_H
#define BASE_LIGHT_LIST_H

#include <shader.h>

static void base_light_list(miInteger mode, int* n_lights, miTag** lights, miState* state) {
    if (mode == 1) mi_inclusive_lightlist(n_lights, lights, state);
    else if (mode == 2) mi_exclusive_lightlist(n_lights, lights, state);
    else if (mode == 4) mi_instance_lightlist(n_lights, lights, state);
}

#endif

/* Geometry shaders for the translator API tests: one that misuses the API in every way
 * geometry_edit.cpp checks, one that builds a triangle of its own in a named group with a
 * hole-free polygon and a material, and one that makes nothing. */
#include <geoshader.h>

/* The triangle (-1,-1) (1,-1) (0,1) as object `name`, with the flags `visible` and the
 * shadow mode `shadow` */
static miTag triangle(const char* name, miUint1 visible, miUint1 shadow) {
    miVector corners[3] = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
    int k;
    miObject* object = mi_api_object_begin(mi_mem_strdup(name));
    if (object) {
        object->visible = visible;
        object->shadow = shadow;
    }
    mi_api_object_group_begin(0);
    for (k = 0; k < 3; ++k) mi_api_vector_xyz_add(&corners[k]);
    for (k = 0; k < 3; ++k) mi_api_vertex_add(k);
    mi_api_poly_begin_tag(1, 0);
    for (k = 0; k < 3; ++k) mi_api_poly_index_add(k);
    mi_api_poly_end();
    mi_api_object_group_end();
    return mi_api_object_end();
}

DLLEXPORT int t_geo_misuse_version(void) { return 1; }

/* Each misuse must fail (miFALSE or null) with a message, and none may crash the renderer;
 * then a valid triangle is made, which must still work. */
DLLEXPORT miBoolean t_geo_misuse(miTag* result, miState* state, void* p) {
    miVector v = {0, 0, 0};
    int failures = 0;
    (void)state;
    (void)p;
    failures += !mi_api_object_group_begin(0);      /* outside an object */
    failures += !mi_api_poly_index_add(0);          /* outside a polygon */
    failures += mi_api_object_end() == miNULLTAG;   /* no object begun */
    failures += mi_api_instance_end(0, 12345, 0) == miNULLTAG;
    mi_api_object_begin(mi_mem_strdup("broken"));
    mi_api_object_group_begin(0);
    mi_api_vector_xyz_add(&v);
    failures += !mi_api_vertex_add(7);              /* no such vector */
    mi_api_vertex_add(0);
    failures += !mi_api_vertex_normal_add(3);       /* no such vector */
    mi_api_poly_begin_tag(1, 0);
    mi_api_poly_index_add(0);
    failures += !mi_api_poly_index_add(5);          /* no such vertex */
    failures += !mi_api_poly_end();                 /* fewer than 3 vertices */
    mi_api_object_group_end();
    failures += mi_api_object_end() == miNULLTAG;   /* broken: not defined */
    failures += !mi_geoshader_add_result(result, 99999);
    mi_info("t_geo_misuse: %d failures", failures);
    return mi_geoshader_add_result(result, triangle("triangle", 1, 3));
}

DLLEXPORT int t_geo_nothing_version(void) { return 1; }

DLLEXPORT miBoolean t_geo_nothing(miTag* result, miState* state, void* p) {
    (void)result;
    (void)state;
    (void)p;
    return miTRUE;
}

DLLEXPORT int t_geo_flood_version(void) { return 1; }

/* Adds vectors to an object until the API refuses one (memory runs out: run it under an
 * address-space limit; it stops at 400 million, 4.8 GB, regardless), then checks that the
 * calls after the refusal fail too. */
DLLEXPORT miBoolean t_geo_flood(miTag* result, miState* state, void* p) {
    miVector v = {1, 2, 3};
    long added = 0;
    (void)result;
    (void)state;
    (void)p;
    mi_api_object_begin(mi_mem_strdup("flood"));
    mi_api_object_group_begin(0.0);
    while (added < 400000000L && mi_api_vector_xyz_add(&v)) ++added;
    if (mi_api_vector_xyz_add(&v) || mi_api_object_group_end() || mi_api_object_end())
        mi_error("a call after the refusal succeeded");
    mi_info("refused after %ld vectors", added);
    return miTRUE;
}

DLLEXPORT int t_geo_crash_version(void) { return 1; }

/* Makes half an object, then dies of a segmentation fault: in a sandbox worker the render
 * must report it, and nothing half-made may reach the scene. */
DLLEXPORT miBoolean t_geo_crash(miTag* result, miState* state, void* p) {
    volatile int* volatile nowhere = (volatile int*)(size_t)16;
    (void)result;
    (void)state;
    (void)p;
    mi_api_object_begin(mi_mem_strdup("half"));
    *nowhere = 1;
    return miTRUE;
}

DLLEXPORT int t_geo_outside_version(void) { return 1; }

/* Called as a `call` statement (not a geometry shader): the API refuses. */
DLLEXPORT miBoolean t_geo_outside(miColor* result, miState* state, void* p) {
    (void)state;
    (void)p;
    result->r = mi_api_object_begin(0) == 0 ? 1.0f : 0.0f;
    return miTRUE;
}

DLLEXPORT int t_deriv_u_version(void) { return 1; }

/* state->derivs[0] (dP/du) as a colour; -9 where the surface has none. */
DLLEXPORT miBoolean t_deriv_u(miColor* result, miState* state, void* p) {
    (void)p;
    result->r = state->derivs ? state->derivs[0].x : -9;
    result->g = state->derivs ? state->derivs[0].y : -9;
    result->b = state->derivs ? state->derivs[0].z : -9;
    result->a = 1;
    return miTRUE;
}

DLLEXPORT int t_geo_invisible_version(void) { return 1; }

/* A triangle (-1,-1) (1,-1) (0,1) that eye rays do not see and that receives no shadows:
 * the flags a geometry shader sets in its miObject reach the renderer. */
DLLEXPORT miBoolean t_geo_invisible(miTag* result, miState* state, void* p) {
    (void)state;
    (void)p;
    return mi_geoshader_add_result(result, triangle("invisible", miFALSE, 1));
}

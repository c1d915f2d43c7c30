/* Geometry shaders: polygon primitives built through the translator API (mib_geo_sphere,
 * _cone, _cylinder, _cube, _square, _torus), each with smooth normals and texture space 0,
 * and instances of an existing object (mib_geo_instance, mib_geo_instance_mlist). The
 * primitives carry the surface derivatives of texture space 0 (dP/du, dP/dv). Every
 * element they make is anonymous: the renderer names it in the calling instance's namespace. */
#include <math.h>
#include <geoshader.h>

#include "base_math.h"

struct mib_geo_sphere_params { miInteger u_subdiv, v_subdiv; };
struct mib_geo_cone_params { miInteger u_subdiv, v_subdiv; miBoolean capped; };
struct mib_geo_cylinder_params { miInteger u_subdiv, v_subdiv; miBoolean bottom_capped, top_capped; };
struct mib_geo_torus_params { miScalar radius, thickness; miInteger uSpans, vSpans; };
struct mib_geo_instance_params { miTag object; miMatrix matrix; miTag material; };
struct mib_geo_add_uv_texsurf_params { miTag object; };
struct mib_geo_instance_mlist_params {
    miTag object;
    miMatrix matrix;
    int i_material, n_material;
    miTag material[1];
};

/* One vertex of a group: its position, normal, texture coordinate and the two surface
 * derivatives are five vectors added in that order, so vertex k's vectors are 5k .. 5k + 4. */
struct vertex_data { double p[3], n[3], uv[2], du[3], dv[3]; };

/* Subdivisions above this are clamped with a warning: (u + 1)(v + 1) vertices of five vectors
 * each must index as int, and 8192 x 8192 is 67 million vertices (about 4 GB of vectors). */
#define MAX_SUBDIV 8192

static int clamp_subdiv(const char* parameter, int n) {
    if (n <= MAX_SUBDIV) return n;
    mi_warning("%s %d is more than %d; %d is used", parameter, n, MAX_SUBDIV, MAX_SUBDIV);
    return MAX_SUBDIV;
}

static int vertex(int* count, const struct vertex_data* d) {
    miVector p, n, t, du, dv;
    int k = (*count)++;
    p.x = (miScalar)d->p[0], p.y = (miScalar)d->p[1], p.z = (miScalar)d->p[2];
    n.x = (miScalar)d->n[0], n.y = (miScalar)d->n[1], n.z = (miScalar)d->n[2];
    t.x = (miScalar)d->uv[0], t.y = (miScalar)d->uv[1], t.z = 0;
    du.x = (miScalar)d->du[0], du.y = (miScalar)d->du[1], du.z = (miScalar)d->du[2];
    dv.x = (miScalar)d->dv[0], dv.y = (miScalar)d->dv[1], dv.z = (miScalar)d->dv[2];
    mi_api_vector_xyz_add(&p);
    mi_api_vector_xyz_add(&n);
    mi_api_vector_xyz_add(&t);
    mi_api_vector_xyz_add(&du);
    mi_api_vector_xyz_add(&dv);
    return k;
}

/* A vertex with derivatives along two fixed axes. */
static int flat_vertex(int* count, double x, double y, double z, const double n[3], double u, double v,
                       const double du[3], const double dv[3]) {
    struct vertex_data d = {{x, y, z}, {n[0], n[1], n[2]}, {u, v}, {du[0], du[1], du[2]}, {dv[0], dv[1], dv[2]}};
    return vertex(count, &d);
}

/* The vertices of the group, once all their vectors are in. */
static void vertices(int count) {
    int k;
    for (k = 0; k < count; ++k) {
        mi_api_vertex_add(5 * k);
        mi_api_vertex_normal_add(5 * k + 1);
        mi_api_vertex_deriv_add(5 * k + 3, 5 * k + 4);
        mi_api_vertex_tex_add(5 * k + 2, -1, -1);
    }
}

static void triangle(int a, int b, int c) {
    mi_api_poly_begin_tag(1, miNULLTAG);
    mi_api_poly_index_add(a);
    mi_api_poly_index_add(b);
    mi_api_poly_index_add(c);
    mi_api_poly_end();
}

static void quad(int a, int b, int c, int d) {
    mi_api_poly_begin_tag(1, miNULLTAG);
    mi_api_poly_index_add(a);
    mi_api_poly_index_add(b);
    mi_api_poly_index_add(c);
    mi_api_poly_index_add(d);
    mi_api_poly_end();
}

static void begin(void) {
    mi_api_object_begin(0);
    mi_api_basis_list_clear();
    mi_api_object_group_begin(0.0);
}

static miBoolean end(miTag* result) {
    miTag object;
    mi_api_object_group_end();
    object = mi_api_object_end();
    return object ? mi_geoshader_add_result(result, object) : miFALSE;
}

/* A grid of (u + 1) x (v + 1) vertices, column i row j at where(i / u, j / v); quads between,
 * counterclockwise seen from where the normals point. Returns the first vertex. */
typedef void (*surface_point)(double s, double t, const void* shape, double p[3], double n[3]);

static int grid(int* count, int u, int v, surface_point where, const void* shape) {
    const double h = 1e-4;
    int first = *count, i, j, k;
    for (j = 0; j <= v; ++j)
        for (i = 0; i <= u; ++i) {
            struct vertex_data d;
            double s = (double)i / u, t = (double)j / v, a[3], b[3], n[3];
            where(s, t, shape, d.p, d.n);
            /* dP/du and dP/dv of the texture coordinates, by central differences. */
            where(s + h, t, shape, a, n);
            where(s - h, t, shape, b, n);
            for (k = 0; k < 3; ++k) d.du[k] = (a[k] - b[k]) / (2 * h);
            where(s, t + h, shape, a, n);
            where(s, t - h, shape, b, n);
            for (k = 0; k < 3; ++k) d.dv[k] = (a[k] - b[k]) / (2 * h);
            d.uv[0] = s;
            d.uv[1] = t;
            vertex(count, &d);
        }
    return first;
}

/* The faces between a grid's vertices: quads, and triangles in a band whose row at the start
 * (t = 0) or the end (t = 1) is one point (a pole or an apex). */
static void grid_faces(int first, int u, int v, int pole_at_start, int pole_at_end) {
    int i, j;
    for (j = 0; j < v; ++j)
        for (i = 0; i < u; ++i) {
            int a = first + j * (u + 1) + i;
            if (j == 0 && pole_at_start)
                triangle(a, a + u + 2, a + u + 1);
            else if (j == v - 1 && pole_at_end)
                triangle(a, a + 1, a + u + 1);
            else
                quad(a, a + 1, a + u + 2, a + u + 1);
        }
}

/* A disc of radius 1 at height z facing +z (up) or -z, as one convex polygon. */
static void cap(int* count, int u, double z, int up) {
    static const double du[3] = {2, 0, 0}, dv[3] = {0, 2, 0}; /* u = (x + 1) / 2 */
    const double n[3] = {0, 0, up ? 1 : -1};
    int i;
    for (i = 0; i < u; ++i) {
        double a = 2 * BASE_PI * i / u, x = cos(a), y = sin(a);
        flat_vertex(count, x, y, z, n, 0.5 + 0.5 * x, 0.5 + 0.5 * y, du, dv);
    }
}

static void cap_polygon(int first, int u, int up) {
    int i;
    mi_api_poly_begin_tag(1, miNULLTAG);
    for (i = 0; i < u; ++i) mi_api_poly_index_add(first + (up ? i : u - 1 - i));
    mi_api_poly_end();
}

static void sphere_point(double s, double t, const void* shape, double p[3], double n[3]) {
    double phi = 2 * BASE_PI * s, theta = BASE_PI * (1 - t); /* t = 0 at the south pole (-z) */
    (void)shape;
    n[0] = p[0] = sin(theta) * cos(phi);
    n[1] = p[1] = sin(theta) * sin(phi);
    n[2] = p[2] = cos(theta);
}

DLLEXPORT int mib_geo_sphere_version(void) { return 1; }

/* The unit sphere about the origin, poles on the z axis: u_subdiv segments around (fewer than
 * 3: 8), v_subdiv from pole to pole (fewer than 2: 8). */
DLLEXPORT miBoolean mib_geo_sphere(miTag* result, miState* state, struct mib_geo_sphere_params* p) {
    int u = *mi_eval_integer(&p->u_subdiv), v = *mi_eval_integer(&p->v_subdiv), count = 0, first;
    (void)state;
    if (u < 3) u = 8;
    if (v < 2) v = 8;
    u = clamp_subdiv("u_subdiv", u);
    v = clamp_subdiv("v_subdiv", v);
    begin();
    first = grid(&count, u, v, sphere_point, 0);
    vertices(count);
    grid_faces(first, u, v, 1, 1);
    return end(result);
}

/* The cone's side, r = -z for z from -1 to 0: its normal leans out at 45 degrees. */
static void cone_point(double s, double t, const void* shape, double p[3], double n[3]) {
    double phi = 2 * BASE_PI * s, r = 1 - t;
    (void)shape;
    p[0] = r * cos(phi);
    p[1] = r * sin(phi);
    p[2] = -r;
    n[0] = cos(phi) / sqrt(2.0);
    n[1] = sin(phi) / sqrt(2.0);
    n[2] = 1 / sqrt(2.0);
}

DLLEXPORT int mib_geo_cone_version(void) { return 1; }

/* Apex at the origin, base of radius 1 at z = -1 (closed with `capped`); u_subdiv around
 * (fewer than 3: 8), v_subdiv from base to apex (fewer than 1: 8). The row at the apex has
 * zero radius: its quads are triangles. */
DLLEXPORT miBoolean mib_geo_cone(miTag* result, miState* state, struct mib_geo_cone_params* p) {
    int u = *mi_eval_integer(&p->u_subdiv), v = *mi_eval_integer(&p->v_subdiv), count = 0, first, base = 0;
    miBoolean capped = *mi_eval_boolean(&p->capped);
    (void)state;
    if (u < 3) u = 8;
    if (v < 1) v = 8;
    u = clamp_subdiv("u_subdiv", u);
    v = clamp_subdiv("v_subdiv", v);
    begin();
    first = grid(&count, u, v, cone_point, 0);
    if (capped) {
        base = count;
        cap(&count, u, -1, 0);
    }
    vertices(count);
    grid_faces(first, u, v, 0, 1);
    if (capped) cap_polygon(base, u, 0);
    return end(result);
}

static void cylinder_point(double s, double t, const void* shape, double p[3], double n[3]) {
    double phi = 2 * BASE_PI * s;
    (void)shape;
    n[0] = p[0] = cos(phi);
    n[1] = p[1] = sin(phi);
    n[2] = 0;
    p[2] = t - 1;
}

DLLEXPORT int mib_geo_cylinder_version(void) { return 1; }

/* Radius 1 about the z axis from z = -1 to 0, closed at either end with bottom_capped and
 * top_capped; u_subdiv around (fewer than 3: 8), v_subdiv along (fewer than 1: 1). */
DLLEXPORT miBoolean mib_geo_cylinder(miTag* result, miState* state, struct mib_geo_cylinder_params* p) {
    int u = *mi_eval_integer(&p->u_subdiv), v = *mi_eval_integer(&p->v_subdiv), count = 0, first, bottom = 0, top = 0;
    miBoolean bottom_capped = *mi_eval_boolean(&p->bottom_capped), top_capped = *mi_eval_boolean(&p->top_capped);
    (void)state;
    if (u < 3) u = 8;
    if (v < 1) v = 1;
    u = clamp_subdiv("u_subdiv", u);
    v = clamp_subdiv("v_subdiv", v);
    begin();
    first = grid(&count, u, v, cylinder_point, 0);
    if (bottom_capped) {
        bottom = count;
        cap(&count, u, -1, 0);
    }
    if (top_capped) {
        top = count;
        cap(&count, u, 0, 1);
    }
    vertices(count);
    grid_faces(first, u, v, 0, 0);
    if (bottom_capped) cap_polygon(bottom, u, 0);
    if (top_capped) cap_polygon(top, u, 1);
    return end(result);
}

DLLEXPORT int mib_geo_cube_version(void) { return 1; }

/* The cube from -0.5 to 0.5 on every axis: six faces of four vertices each, flat normals. */
DLLEXPORT miBoolean mib_geo_cube(miTag* result, miState* state, void* p) {
    /* Per face: its normal axis and sign; corners go counterclockwise seen from outside. */
    static const int axis[6] = {0, 0, 1, 1, 2, 2};
    static const double sign[6] = {1, -1, 1, -1, 1, -1};
    static const double corner[4][2] = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
    int count = 0, f, k;
    (void)state;
    (void)p;
    begin();
    for (f = 0; f < 6; ++f) {
        int a = axis[f], b = (a + 1) % 3, c = (a + 2) % 3;
        for (k = 0; k < 4; ++k) {
            double pos[3], n[3] = {0, 0, 0}, du[3] = {0, 0, 0}, dv[3] = {0, 0, 0};
            int kk = sign[f] > 0 ? k : 3 - k; /* the other winding on the negative side */
            pos[a] = 0.5 * sign[f];
            pos[b] = corner[kk][0];
            pos[c] = corner[kk][1];
            n[a] = sign[f];
            du[b] = 1;
            dv[c] = 1;
            flat_vertex(&count, pos[0], pos[1], pos[2], n, corner[kk][0] + 0.5, corner[kk][1] + 0.5, du, dv);
        }
    }
    vertices(count);
    for (f = 0; f < 6; ++f) quad(4 * f, 4 * f + 1, 4 * f + 2, 4 * f + 3);
    return end(result);
}

DLLEXPORT int mib_geo_square_version(void) { return 1; }

/* The square from -0.5 to 0.5 in x and y at z = 0, facing +z, texture space 0 across it. */
DLLEXPORT miBoolean mib_geo_square(miTag* result, miState* state, void* p) {
    int count = 0;
    (void)state;
    (void)p;
    begin();
    static const double n[3] = {0, 0, 1}, du[3] = {1, 0, 0}, dv[3] = {0, 1, 0};
    flat_vertex(&count, -0.5, -0.5, 0, n, 0, 0, du, dv);
    flat_vertex(&count, 0.5, -0.5, 0, n, 1, 0, du, dv);
    flat_vertex(&count, 0.5, 0.5, 0, n, 1, 1, du, dv);
    flat_vertex(&count, -0.5, 0.5, 0, n, 0, 1, du, dv);
    vertices(count);
    quad(0, 1, 2, 3);
    return end(result);
}

struct torus_shape { double radius, thickness; };

static void torus_point(double s, double t, const void* shape, double p[3], double n[3]) {
    const struct torus_shape* torus = (const struct torus_shape*)shape;
    double u = 2 * BASE_PI * s, v = 2 * BASE_PI * t, ring = torus->radius + torus->thickness * cos(v);
    p[0] = ring * cos(u);
    p[1] = ring * sin(u);
    p[2] = torus->thickness * sin(v);
    n[0] = cos(v) * cos(u);
    n[1] = cos(v) * sin(u);
    n[2] = sin(v);
}

DLLEXPORT int mib_geo_torus_version(void) { return 1; }

/* A torus about the z axis in the xy plane: its tube of radius `thickness` around a circle of
 * `radius`, u_spans around the axis and v_spans around the tube; zeros are 2, 1, 32, 32. */
DLLEXPORT miBoolean mib_geo_torus(miTag* result, miState* state, struct mib_geo_torus_params* p) {
    struct torus_shape shape;
    int u = *mi_eval_integer(&p->uSpans), v = *mi_eval_integer(&p->vSpans), count = 0, first;
    (void)state;
    shape.radius = *mi_eval_scalar(&p->radius);
    shape.thickness = *mi_eval_scalar(&p->thickness);
    if (shape.radius == 0) shape.radius = 2;
    if (shape.thickness == 0) shape.thickness = 1;
    if (u < 3) u = 32;
    if (v < 3) v = 32;
    u = clamp_subdiv("uSpans", u);
    v = clamp_subdiv("vSpans", v);
    begin();
    first = grid(&count, u, v, torus_point, &shape);
    vertices(count);
    grid_faces(first, u, v, 0, 0);
    return end(result);
}

/* An instance of `object` placed by `matrix` (world to object, as an instance's transform;
 * unset: none), with `material`. */
static miBoolean instance_of(miTag* result, miState* state, miTag object, const miScalar* matrix, miTag material) {
    miInstance* inst;
    miTag made;
    int k;
    if (!object) {
        mi_error("mib_geo_instance: no object to instance");
        return miFALSE;
    }
    inst = mi_api_instance_begin(0);
    if (!inst) return miFALSE;
    if (matrix[15] != 0) {
        for (k = 0; k < 16; ++k) inst->tf.global_to_local[k] = matrix[k];
        mi_matrix_invert(inst->tf.local_to_global, inst->tf.global_to_local);
    }
    if (material) inst->material = mi_phen_clone(state, material);
    made = mi_api_instance_end(0, object, miNULLTAG);
    return made ? mi_geoshader_add_result(result, made) : miFALSE;
}

DLLEXPORT int mib_geo_instance_version(void) { return 1; }

DLLEXPORT miBoolean mib_geo_instance(miTag* result, miState* state, struct mib_geo_instance_params* p) {
    return instance_of(result, state, *mi_eval_tag(&p->object), mi_eval_transform(p->matrix),
                       *mi_eval_tag(&p->material));
}

DLLEXPORT int mib_geo_instance_mlist_version(void) { return 1; }

/* sandray's instances carry one material: the first of the list; more say so. */
DLLEXPORT miBoolean mib_geo_instance_mlist(miTag* result, miState* state, struct mib_geo_instance_mlist_params* p) {
    int n = *mi_eval_integer(&p->n_material);
    const miTag* materials = mi_eval_tag(p->material) + *mi_eval_integer(&p->i_material);
    if (n > 1)
        mi_warning("mib_geo_instance_mlist: instance material lists are not built yet; the first of %d materials is used",
                   n);
    return instance_of(result, state, *mi_eval_tag(&p->object), mi_eval_transform(p->matrix), n > 0 ? materials[0] : 0);
}

/* Every struct above against base.mi (declared_layout.h). */
#include "declared_layout.h"
BASE_PARAMS_MATCH(mib_geo_sphere, struct mib_geo_sphere_params);
BASE_PARAMS_MATCH(mib_geo_cone, struct mib_geo_cone_params);
BASE_PARAMS_MATCH(mib_geo_cylinder, struct mib_geo_cylinder_params);
BASE_PARAMS_MATCH(mib_geo_torus, struct mib_geo_torus_params);
BASE_PARAMS_MATCH(mib_geo_instance, struct mib_geo_instance_params);
BASE_PARAMS_MATCH(mib_geo_instance_mlist, struct mib_geo_instance_mlist_params);

DLLEXPORT int mib_geo_add_uv_texsurf_version(void) { return 1; }

/* Adds texture surfaces to an object's free-form surfaces that have none. sandray tessellates
 * no free-form surfaces, and polygon objects need none: the object comes back as it is. */
DLLEXPORT miBoolean mib_geo_add_uv_texsurf(miTag* result, miState* state, struct mib_geo_add_uv_texsurf_params* p) {
    miTag object = *mi_eval_tag(&p->object);
    (void)state;
    if (!object) {
        mi_error("mib_geo_add_uv_texsurf: no object");
        return miFALSE;
    }
    return mi_geoshader_add_result(result, object);
}

BASE_PARAMS_MATCH(mib_geo_add_uv_texsurf, struct mib_geo_add_uv_texsurf_params);

/* Glossy reflection and refraction layered over a base material: mib_glossy_reflection and
 * mib_glossy_refraction. Rays leave about a normal jittered by u_spread and v_spread (along
 * u_axis and v_axis), weighted from the base weight at normal incidence to the edge weight at
 * grazing angles by (1 - cos)^edge_factor, and fade with their length towards max_distance
 * ((1 - d / max_distance)^falloff) into the environment (reflection) or the deep material
 * (refraction). Dispersion (`dispersion`, `spectrum`) is not built yet and says so. */
#include <math.h>
#include <shader.h>

#include "base_math.h"

struct mib_glossy_reflection_params {
    miTag base_material;
    miColor reflection_color;
    miScalar max_distance, falloff;
    miColor environment_color;
    miScalar reflection_base_weight, reflection_edge_weight, edge_factor;
    miTag environment;
    miBoolean single_env_sample;
    miInteger samples;
    miScalar u_spread, v_spread;
    miVector u_axis, v_axis;
    miScalar dispersion;
    int i_spectrum, n_spectrum;
    miColor spectrum[1];
};

struct mib_glossy_refraction_params {
    miTag top_material, deep_material, back_material;
    miBoolean render_reverse_of_back_material;
    miColor refraction_color;
    miScalar max_distance, falloff;
    miScalar refraction_base_weight, refraction_edge_weight, edge_factor;
    miScalar ior;
    miInteger samples;
    miScalar u_spread, v_spread;
    miVector u_axis, v_axis;
    miScalar dispersion;
    int i_spectrum, n_spectrum;
    miColor spectrum[1];
};

/* What both shaders share: the jitter frame and the sampling settings. */
struct glossy_lobe {
    miVector normal, u, v;
    miScalar u_spread, v_spread;
    miUint samples;
    miScalar max_distance, falloff;
};

static void add_scaled(miColor* sum, const miColor* c, miScalar w) {
    sum->r += c->r * w;
    sum->g += c->g * w;
    sum->b += c->b * w;
    sum->a += c->a * w;
}

static miScalar edge_weight(const miState* state, miScalar base, miScalar edge, miScalar factor) {
    miScalar grazing = 1 + (state->dot_nd < 0 ? state->dot_nd : -state->dot_nd); /* 1 - cos */
    miScalar e = (miScalar)pow(grazing > 0 ? grazing : 0, factor > 0 ? factor : 5);
    return edge * e + base * (1 - e);
}

/* The sampling settings (samples 0 or less: one ray, not jittered; falloff 0 or less: 2) and
 * the jitter frame: u along u_axis (world space; zero: the surface's first derivative, else
 * any direction) laid into the tangent plane, v = normal x u. */
static void lobe_begin(struct glossy_lobe* lobe, miState* state, miInteger samples, miScalar u_spread,
                       miScalar v_spread, miScalar max_distance, miScalar falloff, const miVector* u_axis) {
    miVector u = {0, 0, 0};
    miScalar d;
    lobe->samples = samples > 0 ? (miUint)samples : 1;
    lobe->u_spread = samples > 0 ? u_spread : 0;
    lobe->v_spread = samples > 0 ? v_spread : 0;
    lobe->max_distance = max_distance;
    lobe->falloff = falloff > 0 ? falloff : 2;
    lobe->normal = state->normal;
    if (u_axis->x != 0 || u_axis->y != 0 || u_axis->z != 0) mi_vector_from_world(state, &u, u_axis);
    else if (state->derivs) u = state->derivs[0];
    d = mi_vector_dot(&u, &lobe->normal);
    u.x -= d * lobe->normal.x;
    u.y -= d * lobe->normal.y;
    u.z -= d * lobe->normal.z;
    if (mi_vector_norm(&u) < 1e-6f) {
        miVector axis = fabsf(lobe->normal.x) < 0.9f ? (miVector){1, 0, 0} : (miVector){0, 1, 0};
        mi_vector_prod(&u, &lobe->normal, &axis);
    }
    mi_vector_normalize(&u);
    lobe->u = u;
    mi_vector_prod(&lobe->v, &lobe->normal, &lobe->u);
}

/* The normal jittered by a sample: N + sqrt(s0) (sin, cos)(2 pi s1) scaled by the spreads. */
static void jittered_normal(miVector* n, const struct glossy_lobe* lobe, const double s[2]) {
    double r = sqrt(s[0]), a = 2 * BASE_PI * s[1];
    miScalar du = (miScalar)(r * sin(a)) * lobe->u_spread, dv = (miScalar)(r * cos(a)) * lobe->v_spread;
    n->x = lobe->normal.x + du * lobe->u.x + dv * lobe->v.x;
    n->y = lobe->normal.y + du * lobe->u.y + dv * lobe->v.y;
    n->z = lobe->normal.z + du * lobe->u.z + dv * lobe->v.z;
    mi_vector_normalize(n);
}

/* How much of a ray that met something at distance d keeps what it met. */
static miScalar fade(const struct glossy_lobe* lobe, double d) {
    if (lobe->max_distance <= 0) return 1;
    if (d >= lobe->max_distance) return 0;
    return (miScalar)pow(1 - d / lobe->max_distance, lobe->falloff);
}

static void call_material(miColor* c, miState* state, miTag material) {
    if (!material || !mi_call_shader(c, miSHADER_MATERIAL, state, material)) base_black(c);
}

/* The environment seen along dir: the given shader, else the scene's. */
static void environment_along(miColor* c, miState* state, miTag environment, const miVector* dir) {
    base_black(c);
    if (environment) {
        const miVector saved = state->dir;
        state->dir = *dir;
        if (!mi_call_shader(c, miSHADER_ENVIRONMENT, state, environment)) base_black(c);
        state->dir = saved;
    } else if (!mi_trace_environment(c, state, dir)) {
        base_black(c);
    }
}

static void warn_dispersion(miScalar dispersion, const char* shader) {
    if (dispersion != 0) mi_warning("%s: dispersion is not built yet; the spectrum is ignored", shader);
}

DLLEXPORT int mib_glossy_reflection_version(void) { return 3; }

DLLEXPORT void mib_glossy_reflection_init(miState* state, struct mib_glossy_reflection_params* p, miBoolean* instances) {
    (void)state;
    if (!p) *instances = miTRUE;
    else warn_dispersion(p->dispersion, "mib_glossy_reflection");
}

/* result = base material + weight (reflections x reflection_color + environment x
 * environment_color), averaged over `samples` rays (0: one mirror ray); a ray that meets
 * nothing, fades with distance or leaves max_distance sees the environment for the rest
 * (single_env_sample: one lookup along the mirror direction for all of them). */
DLLEXPORT miBoolean mib_glossy_reflection(miColor* result, miState* state, struct mib_glossy_reflection_params* p) {
    const miColor reflection_color = *mi_eval_color(&p->reflection_color);
    const miColor environment_color = *mi_eval_color(&p->environment_color);
    miTag environment = *mi_eval_tag(&p->environment);
    miBoolean single = *mi_eval_boolean(&p->single_env_sample);
    miScalar weight;
    struct glossy_lobe lobe;
    miColor reflected = {0, 0, 0, 0}, seen = {0, 0, 0, 0}, c;
    miScalar env_share = 0;
    int instance = 0;
    double s[2];
    if (state->type == miRAY_SHADOW || state->type == miRAY_DISPLACE) return miFALSE;
    call_material(result, state, *mi_eval_tag(&p->base_material));
    weight = edge_weight(state, *mi_eval_scalar(&p->reflection_base_weight), *mi_eval_scalar(&p->reflection_edge_weight),
                         *mi_eval_scalar(&p->edge_factor));
    if (weight <= 0) return miTRUE;
    lobe_begin(&lobe, state, *mi_eval_integer(&p->samples), *mi_eval_scalar(&p->u_spread), *mi_eval_scalar(&p->v_spread),
               *mi_eval_scalar(&p->max_distance), *mi_eval_scalar(&p->falloff), mi_eval_vector(&p->u_axis));
    {
        const miUint count = lobe.samples;
        miUint n = count;
        const miVector normal = state->normal;
        const miScalar dot_nd = state->dot_nd;
        while (mi_sample(s, &instance, state, 2, &n)) {
            miVector dir;
            miScalar keep;
            jittered_normal(&state->normal, &lobe, s);
            state->dot_nd = mi_vector_dot(&state->normal, &state->dir);
            mi_reflection_dir(&dir, state);
            state->normal = normal;
            state->dot_nd = dot_nd;
            if (mi_vector_dot(&dir, &normal) <= 0) continue; /* below the surface: nothing */
            base_black(&c); /* a trace that fails (past the trace depth) leaves c as it was */
            keep = mi_trace_reflection(&c, state, &dir) && state->child && state->child->dist > 0
                       ? fade(&lobe, state->child->dist)
                       : 0;
            add_scaled(&reflected, &c, keep / count);
            env_share += (1 - keep) / count;
            if (!single) {
                environment_along(&c, state, environment, &dir);
                add_scaled(&seen, &c, (1 - keep) / count);
            }
        }
    }
    if (single && env_share > 0) {
        miVector mirror;
        mi_reflection_dir(&mirror, state);
        environment_along(&c, state, environment, &mirror);
        add_scaled(&seen, &c, env_share);
    }
    result->r += weight * (reflected.r * reflection_color.r + seen.r * environment_color.r);
    result->g += weight * (reflected.g * reflection_color.g + seen.g * environment_color.g);
    result->b += weight * (reflected.b * reflection_color.b + seen.b * environment_color.b);
    result->a += weight * (reflected.a * reflection_color.a + seen.a * environment_color.a);
    return miTRUE;
}

DLLEXPORT int mib_glossy_refraction_version(void) { return 3; }

DLLEXPORT void mib_glossy_refraction_init(miState* state, struct mib_glossy_refraction_params* p, miBoolean* instances) {
    (void)state;
    if (!p) {
        *instances = miTRUE;
        return;
    }
    warn_dispersion(p->dispersion, "mib_glossy_refraction");
    if (p->render_reverse_of_back_material)
        mi_warning("mib_glossy_refraction: render_reverse_of_back_material is not built yet");
}

/* result = top material + weight x refracted x refraction_color on the front; the back side
 * shows back_material when there is one, else it refracts on with the index inverted. ior is
 * the index entered (0 or less: straight through); total internal reflection reflects. A ray
 * that fades with distance, or goes beyond max_distance, shows deep_material for the rest. */
DLLEXPORT miBoolean mib_glossy_refraction(miColor* result, miState* state, struct mib_glossy_refraction_params* p) {
    const miColor refraction_color = *mi_eval_color(&p->refraction_color);
    miTag back = *mi_eval_tag(&p->back_material), deep = *mi_eval_tag(&p->deep_material);
    miScalar ior = *mi_eval_scalar(&p->ior), weight;
    struct glossy_lobe lobe;
    miColor refracted = {0, 0, 0, 0}, c, deep_color;
    miScalar deep_share = 0;
    int instance = 0;
    double s[2];
    if (state->type == miRAY_SHADOW || state->type == miRAY_DISPLACE) return miFALSE;
    if (state->inv_normal && back) {
        call_material(result, state, back);
        return miTRUE;
    }
    call_material(result, state, *mi_eval_tag(&p->top_material));
    weight = edge_weight(state, *mi_eval_scalar(&p->refraction_base_weight), *mi_eval_scalar(&p->refraction_edge_weight),
                         *mi_eval_scalar(&p->edge_factor));
    if (weight <= 0) return miTRUE;
    lobe_begin(&lobe, state, *mi_eval_integer(&p->samples), *mi_eval_scalar(&p->u_spread), *mi_eval_scalar(&p->v_spread),
               *mi_eval_scalar(&p->max_distance), *mi_eval_scalar(&p->falloff), mi_eval_vector(&p->u_axis));
    {
        const miUint count = lobe.samples;
        miUint n = count;
        const miVector normal = state->normal;
        const miScalar dot_nd = state->dot_nd;
        const miScalar ior_in = state->inv_normal ? ior : 1, ior_out = state->inv_normal ? 1 : ior;
        while (mi_sample(s, &instance, state, 2, &n)) {
            miVector dir;
            miBoolean hit, through;
            miScalar keep;
            jittered_normal(&state->normal, &lobe, s);
            state->dot_nd = mi_vector_dot(&state->normal, &state->dir);
            if (ior <= 0) {
                /* Straight on, leaning as the jittered normal leans from the true one. */
                dir.x = state->dir.x + (normal.x - state->normal.x);
                dir.y = state->dir.y + (normal.y - state->normal.y);
                dir.z = state->dir.z + (normal.z - state->normal.z);
                mi_vector_normalize(&dir);
                through = miTRUE;
            } else {
                through = mi_refraction_dir(&dir, state, ior_in, ior_out);
            }
            state->normal = normal;
            state->dot_nd = dot_nd;
            hit = through ? mi_trace_refraction(&c, state, &dir) : mi_trace_reflection(&c, state, &dir);
            if (!hit && !mi_trace_environment(&c, state, &dir)) base_black(&c);
            keep = lobe.max_distance <= 0 ? 1 : hit && state->child && state->child->dist > 0 ? fade(&lobe, state->child->dist) : 0;
            add_scaled(&refracted, &c, keep / count);
            deep_share += (1 - keep) / count;
        }
    }
    if (deep_share > 0 && deep) {
        call_material(&deep_color, state, deep);
        add_scaled(&refracted, &deep_color, deep_share);
    }
    result->r += weight * refracted.r * refraction_color.r;
    result->g += weight * refracted.g * refraction_color.g;
    result->b += weight * refracted.b * refraction_color.b;
    result->a += weight * refracted.a * refraction_color.a;
    return miTRUE;
}

/* Every struct above against base.mi (declared_layout.h). */
#include "declared_layout.h"
BASE_PARAMS_MATCH(mib_glossy_reflection, struct mib_glossy_reflection_params);
BASE_PARAMS_MATCH(mib_glossy_refraction, struct mib_glossy_refraction_params);

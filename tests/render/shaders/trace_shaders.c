/*
 * trace_shaders.c - test shaders for the tracer's picture tests (tests/render/render_tracing_test.cpp),
 * built with the plain shader author's command: cc -shared -fPIC -I shaderapi/include.
 * Each has an answer that can be derived by hand.
 *
 *   trace_record (color color)                                         material
 *       Returns `color` and logs "trace_record type=T ior_in=N refl=R refr=F" (mi_info).
 *   trace_type_probe (color color)                                     material
 *       Logs its own call, and on an eye ray shoots one ray of each kind, logging each child
 *       state's type: reflection (+x), refraction and transparency (along the ray), the
 *       environment (+z), a probe (along the ray; then mi_call_material,
 *       mi_call_shadow_material, mi_call_environment_material and mi_call_volume_material on
 *       the probe's child, logging the last one's return value), and every light
 *       (mi_sample_light). Returns `color`.
 *   trace_type_light (color color)                                     light
 *       Logs "trace_type light type=T", calls mi_trace_shadow on `color`.
 *   trace_type_shadow ()                                               shadow
 *       Logs "trace_type shadow type=T parent=P"; passes the light unchanged.
 *   trace_type_env (color color)                                       environment
 *       Logs "trace_type environment type=T"; returns `color`.
 *   trace_fog (color fog, scalar density)                              volume
 *       An exponential fog: with a = exp(-density * dist) (a = 0 when dist <= 0, a ray of
 *       infinite length), eye-like rays get result = a * result + (1 - a) * fog; light and
 *       shadow rays are only absorbed: result = a * result.
 *   trace_shadow_tint (color tint)                                     shadow
 *       Calls mi_trace_shadow_seg first (a no-op outside shadow segments mode), then replaces
 *       the light by its grey value times the tint: result = (r + g + b) / 3 * tint. Two such
 *       filters do not commute, so the order of the calls shows in the colour.
 *   trace_lens_affine (vector offset, scalar mul, scalar add)          lens
 *       mi_trace_eye from org + offset along dir; then result.rgb = result.rgb * mul + add.
 */
#include <math.h>
#include "shader.h"

struct trace_color_params { miColor color; };

static int parent_type(const miState *s) { return s->parent ? (int)s->parent->type : -1; }

DLLEXPORT int trace_record_version(void) { return 1; }
DLLEXPORT miBoolean trace_record(miColor *result, miState *state, struct trace_color_params *p)
{
    mi_info("trace_record type=%d ior_in=%g refl=%d refr=%d", (int)state->type, (double)state->ior_in,
            state->reflection_level, state->refraction_level);
    *result = *mi_eval_color(&p->color);
    return miTRUE;
}

DLLEXPORT int trace_type_probe_version(void) { return 1; }
DLLEXPORT miBoolean trace_type_probe(miColor *result, miState *state, struct trace_color_params *p)
{
    miColor c;
    miVector dir;
    int i, n = 0, samples;
    miTag *lights = 0;
    mi_info("trace_type material type=%d parent=%d", (int)state->type, parent_type(state));
    *result = *mi_eval_color(&p->color);
    if (state->type != miRAY_EYE)
        return miTRUE;
    dir.x = 1; dir.y = 0; dir.z = 0;
    if (mi_trace_reflection(&c, state, &dir)) mi_info("trace_type child reflection=%d", (int)state->child->type);
    dir = state->dir;
    if (mi_trace_refraction(&c, state, &dir)) mi_info("trace_type child refraction=%d", (int)state->child->type);
    if (mi_trace_transparent(&c, state)) mi_info("trace_type child transparent=%d", (int)state->child->type);
    dir.x = 0; dir.y = 0; dir.z = 1;
    if (mi_trace_environment(&c, state, &dir)) mi_info("trace_type child environment=%d", (int)state->child->type);
    dir = state->dir;
    if (mi_trace_probe(state, &dir, &state->point)) {
        mi_info("trace_type child probe=%d", (int)state->child->type);
        mi_call_material(&c, state->child);
        mi_call_shadow_material(&c, state->child);
        mi_call_environment_material(&c, state->child);
        c.r = c.g = c.b = c.a = 1;
        mi_info("trace_type call volume=%d", (int)mi_call_volume_material(&c, state->child));
    }
    mi_instance_lightlist(&n, &lights, state);
    for (i = 0; i < n; ++i) {
        samples = 0;
        while (mi_sample_light(&c, 0, 0, state, lights[i], &samples)) {}
    }
    return miTRUE;
}

DLLEXPORT int trace_type_light_version(void) { return 1; }
DLLEXPORT miBoolean trace_type_light(miColor *result, miState *state, struct trace_color_params *p)
{
    mi_info("trace_type light type=%d parent=%d", (int)state->type, parent_type(state));
    *result = *mi_eval_color(&p->color);
    return mi_trace_shadow(result, state);
}

DLLEXPORT int trace_type_shadow_version(void) { return 1; }
DLLEXPORT miBoolean trace_type_shadow(miColor *result, miState *state, void *p)
{
    (void)p;
    (void)result;
    mi_info("trace_type shadow type=%d parent=%d", (int)state->type, parent_type(state));
    return miTRUE;
}

DLLEXPORT int trace_type_env_version(void) { return 1; }
DLLEXPORT miBoolean trace_type_env(miColor *result, miState *state, struct trace_color_params *p)
{
    mi_info("trace_type environment type=%d", (int)state->type);
    *result = *mi_eval_color(&p->color);
    return miTRUE;
}

struct trace_fog_params { miColor fog; miScalar density; };

DLLEXPORT int trace_fog_version(void) { return 1; }
DLLEXPORT miBoolean trace_fog(miColor *result, miState *state, struct trace_fog_params *p)
{
    miColor fog = *mi_eval_color(&p->fog);
    miScalar k = *mi_eval_scalar(&p->density);
    miScalar a = state->dist > 0 ? (miScalar)exp(-k * state->dist) : 0.0f;
    if (state->type == miRAY_LIGHT || state->type == miRAY_SHADOW) {
        result->r *= a;
        result->g *= a;
        result->b *= a;
        return miTRUE;
    }
    result->r = a * result->r + (1 - a) * fog.r;
    result->g = a * result->g + (1 - a) * fog.g;
    result->b = a * result->b + (1 - a) * fog.b;
    result->a = a * result->a + (1 - a) * fog.a;
    return miTRUE;
}

struct trace_tint_params { miColor tint; };

DLLEXPORT int trace_shadow_tint_version(void) { return 1; }
DLLEXPORT miBoolean trace_shadow_tint(miColor *result, miState *state, struct trace_tint_params *p)
{
    miColor t = *mi_eval_color(&p->tint);
    miScalar grey;
    if (!mi_trace_shadow_seg(result, state))
        return miFALSE;
    grey = (result->r + result->g + result->b) / 3;
    result->r = grey * t.r;
    result->g = grey * t.g;
    result->b = grey * t.b;
    return result->r > 0 || result->g > 0 || result->b > 0;
}

struct trace_lens_params { miVector offset; miScalar mul; miScalar add; };

DLLEXPORT int trace_lens_affine_version(void) { return 1; }
DLLEXPORT miBoolean trace_lens_affine(miColor *result, miState *state, struct trace_lens_params *p)
{
    miVector off = *mi_eval_vector(&p->offset), org = state->org, dir = state->dir;
    miScalar mul = *mi_eval_scalar(&p->mul), add = *mi_eval_scalar(&p->add);
    miBoolean ok;
    org.x += off.x;
    org.y += off.y;
    org.z += off.z;
    ok = mi_trace_eye(result, state, &org, &dir);
    result->r = result->r * mul + add;
    result->g = result->g * mul + add;
    result->b = result->b * mul + add;
    return ok;
}

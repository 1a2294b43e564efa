/* point_light.c - a light shader: a point light whose intensity falls off with the square of
 * the distance, as a physical point source does.
 *
 * A light shader runs when a material samples the light (mi_sample_light). The host sets up a
 * light state (state->type miRAY_LIGHT) for it:
 *     state->org       the light's position,
 *     state->dir       the unit direction from the light toward the point being lit,
 *     state->dist      the distance between them,
 *     state->parent    the state of the material that asked (its point, normal, ...).
 * The shader writes the colour that arrives at the point into *result and returns miTRUE, or
 * returns miFALSE when no light arrives (the material then skips the sample). Shadows are the
 * light's job: mi_trace_shadow sends the colour through the occluders between the light and
 * the point, whose shadow shaders filter it (see the tinted_shadow example); it returns
 * miFALSE when an opaque object blocks the light.
 *
 *     result = color * intensity / dist^2      (shadowed when "shadow" is on)
 */
#include <shader.h>

struct point_light_params {
    miColor color;       /* color "color" */
    miScalar intensity;  /* scalar "intensity": the colour arriving at distance 1 */
    miBoolean shadow;    /* boolean "shadow" */
};

DLLEXPORT int point_light_version(void) { return 1; }

DLLEXPORT miBoolean point_light(miColor *result, miState *state, struct point_light_params *params)
{
    const miColor *color = mi_eval_color(&params->color);
    miScalar intensity = *mi_eval_scalar(&params->intensity);
    double d2 = state->dist * state->dist;
    miScalar k;

    if (state->type != miRAY_LIGHT || d2 <= 0.0)
        return miFALSE;
    k = (miScalar)(intensity / d2);
    result->r = color->r * k;
    result->g = color->g * k;
    result->b = color->b * k;
    result->a = 1.0f;
    if (*mi_eval_boolean(&params->shadow) && !mi_trace_shadow(result, state))
        return miFALSE;
    return result->r > 0.0f || result->g > 0.0f || result->b > 0.0f;
}

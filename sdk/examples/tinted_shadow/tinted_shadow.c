/* tinted_shadow.c - a shadow shader: light passing through a transparent, coloured object
 * (stained glass, a gel) is filtered instead of blocked.
 *
 * When a light shader calls mi_trace_shadow, the host looks for the objects between the
 * light and the lit point. For each one that casts shadows it calls the shadow shader of the
 * object's material (state->type miRAY_SHADOW, state->point on the occluder) with *result
 * holding the light that reached the occluder; the shader leaves in *result what passes
 * through. An occluder whose material has no shadow shader is opaque.
 *
 *     result = result * transmit          (miFALSE when nothing passes: fully blocked)
 *
 * In shadow segments mode (options `shadow segments`) the shader must first trace the segment
 * from the light to itself with mi_trace_shadow_seg, so that occluders are visited in order
 * (volumes between them apply); in the other modes that call is not made. */
#include <shader.h>

struct tinted_shadow_params {
    miColor transmit;  /* color "transmit": the fraction of each channel that passes */
};

DLLEXPORT int tinted_shadow_version(void) { return 1; }

DLLEXPORT miBoolean tinted_shadow(miColor *result, miState *state,
                                  struct tinted_shadow_params *params)
{
    const miColor *t = mi_eval_color(&params->transmit);

    if (state->options->shadow == 's' && !mi_trace_shadow_seg(result, state))
        return miFALSE;
    result->r *= t->r;
    result->g *= t->g;
    result->b *= t->b;
    return result->r > 0.0f || result->g > 0.0f || result->b > 0.0f;
}

/*
 * shadow.c - the shadow shader of mirage's base library (base.so).
 *
 * mirage's own implementation, written from the documented behaviour of the mental ray base
 * shadow shader (declaration: plugins/base/base.mi).
 *
 * A shadow shader runs when a shadow ray meets an occluding surface. *result comes in as the
 * light colour arriving at the occluder and goes out filtered by it; miFALSE means the light
 * is fully blocked. state->light_instance is the light whose shadow is being computed.
 *
 *   mib_shadow_transparency (color, transp, mode, array light "light")             version 1
 *       color  RGBA colour of the occluder; multiplies the transmitted light.
 *       transp RGB transparency, 0 opaque, 1 fully transparent; its components are multiplied
 *              by the alpha of "color" before being used.
 *       Per channel, with a = color.a [assumed reading of "the colour multiplies the light
 *       transmitted", "transp is multiplied by the alpha" and "either an alpha < 1 or a
 *       non-zero transparency transmits light": the uncovered fraction (1 - a) and the
 *       transparent part a * transp of the covered fraction pass, tinted by the colour]:
 *           filter_c = color_c * ((1 - a) + a * transp_c)
 *           result_c = result_c * filter_c          (result alpha unchanged)
 *       (A colour written with three components gets alpha 1 from the host, so then
 *       filter_c = color_c * transp_c.)
 *       Returns miFALSE (and black) when the filtered light is black.
 *       Light selection: the filter applies only to the lights selected by mode:
 *           0  the lights of the "light" array; an empty array means every light [assumed]
 *           1  inclusive: the array through mi_inclusive_lightlist
 *           2  exclusive: every light except those of the array (mi_exclusive_lightlist)
 *           3  (and any other value) every light: no light dependency
 *       For a light that is not selected the occluder does not cast a shadow: the light passes
 *       unchanged (miTRUE).
 */
#include "shader.h"

struct mib_shadow_transparency_params {
    miColor color;
    miColor transp;
    miInteger mode;
    int i_light;
    int n_light;
    miTag light[1];
};

/* In shadow segments mode (options->shadow == 's') a shadow shader sees one segment of the
   shadow ray and continues it itself, toward the light, with mi_trace_shadow_seg; otherwise the
   renderer walks the occluders and this is a no-op. */
static miBoolean continue_segments(miColor *result, miState *state)
{
    if (state->options && state->options->shadow == 's')
        return mi_trace_shadow_seg(result, state);
    return miTRUE;
}

DLLEXPORT int mib_shadow_transparency_version(void) { return 1; }

/* Is the current light (state->light_instance) selected by mode and the array? */
static miBoolean shadow_light_selected(miState *state, int mode, miTag *lights, int n)
{
    int i;
    switch (mode) {
    case 0:
        if (n <= 0)
            return miTRUE;
        break;
    case 1:
        mi_inclusive_lightlist(&n, &lights, state);
        break;
    case 2:
        mi_exclusive_lightlist(&n, &lights, state);
        break;
    default:
        return miTRUE;
    }
    if (lights == NULL)
        return miFALSE;
    for (i = 0; i < n; i++)
        if (lights[i] == state->light_instance)
            return miTRUE;
    return miFALSE;
}

DLLEXPORT miBoolean mib_shadow_transparency(miColor *result, miState *state,
                                            struct mib_shadow_transparency_params *p)
{
    miColor color, transp;
    miScalar a;
    miInteger mode = *mi_eval_integer(&p->mode);
    int i_light = *mi_eval_integer(&p->i_light);
    int n_light = *mi_eval_integer(&p->n_light);
    miTag *lights = mi_eval_tag(p->light) + i_light;

    if (!shadow_light_selected(state, mode, lights, n_light))
        return continue_segments(result, state);

    color = *mi_eval_color(&p->color);
    transp = *mi_eval_color(&p->transp);
    a = color.a;
    result->r *= color.r * ((1.0f - a) + a * transp.r);
    result->g *= color.g * ((1.0f - a) + a * transp.g);
    result->b *= color.b * ((1.0f - a) + a * transp.b);
    if (result->r <= 0.0f && result->g <= 0.0f && result->b <= 0.0f) {
        result->r = result->g = result->b = 0.0f;
        return miFALSE;
    }
    return continue_segments(result, state);
}

/* fog_volume.c - a volume shader: a uniform fog that fills the space rays travel through.
 *
 * After a ray has been shaded (or has left the scene), the host calls the volume shader in
 * effect for the medium the ray crossed: the camera's `volume` for eye rays, a material's
 * volume slot for rays inside its object. *result holds the colour arriving at the ray's
 * origin end as shaded at the far end; state->dist is the length of the segment (0 for a ray
 * that hit nothing: infinitely long). The shader changes *result for what the medium does on
 * the way:
 *
 *     a = exp(-density * dist)             (a = 0 for an infinite ray)
 *     eye and secondary rays:   result = a * result + (1 - a) * fog     (absorbs and glows)
 *     light and shadow rays:    result = a * result                     (absorbs only)
 *
 * so that light reaching a surface through the fog is dimmed as well. */
#include <math.h>
#include <shader.h>

struct fog_volume_params {
    miColor fog;       /* color "fog": the colour of thick fog */
    miScalar density;  /* scalar "density": extinction per unit length */
};

DLLEXPORT int fog_volume_version(void) { return 1; }

DLLEXPORT miBoolean fog_volume(miColor *result, miState *state, struct fog_volume_params *params)
{
    miScalar density = *mi_eval_scalar(&params->density);
    miScalar a = state->dist > 0.0 ? (miScalar)exp(-density * state->dist) : 0.0f;

    if (density <= 0.0f)
        return miTRUE;
    if (state->type == miRAY_LIGHT || state->type == miRAY_SHADOW) {
        result->r *= a;
        result->g *= a;
        result->b *= a;
    } else {
        const miColor *fog = mi_eval_color(&params->fog);
        result->r = a * result->r + (1.0f - a) * fog->r;
        result->g = a * result->g + (1.0f - a) * fog->g;
        result->b = a * result->b + (1.0f - a) * fog->b;
        result->a = a * result->a + (1.0f - a) * fog->a;
    }
    return miTRUE;
}

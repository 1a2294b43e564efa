/* wave_displace.c - a displacement shader: it moves a surface's points along their normals,
 * here in parallel waves across the first texture space.
 *
 * mental ray calls a material's displacement shader while it tessellates the object, once per
 * vertex (or per point of the fine approximation), before anything is rendered: state->type is
 * miRAY_DISPLACE, state->point and state->normal are the point and its normal in object space,
 * state->tex_list[0] its first texture coordinate. The shader returns a scalar, the distance to
 * move the point along the normal; the renderer moves it and computes new normals.
 *
 *     result = amplitude * sin(2 pi * frequency * u)        u = state->tex_list[0].x
 *
 * How finely the surface is split first is the object's `approximate displace` statement. */
#include <math.h>
#include <shader.h>

#define WAVE_TWO_PI 6.28318530717958647692 /* M_PI is not C99 */

struct wave_displace_params {
    miScalar amplitude;  /* scalar "amplitude": the largest displacement, in object units */
    miScalar frequency;  /* scalar "frequency": waves per unit of u */
};

DLLEXPORT int wave_displace_version(void) { return 1; }

DLLEXPORT miBoolean wave_displace(miScalar *result, miState *state,
                                  struct wave_displace_params *params)
{
    miScalar amplitude = *mi_eval_scalar(&params->amplitude);
    miScalar frequency = *mi_eval_scalar(&params->frequency);
    double u = state->tex_list ? state->tex_list[0].x : 0.0;

    *result = (miScalar)(amplitude * sin(WAVE_TWO_PI * frequency * u));
    return miTRUE;
}

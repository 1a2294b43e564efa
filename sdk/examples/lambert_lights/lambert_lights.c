/* lambert_lights.c - a Lambert material that loops over its lights: the first shader that
 * asks the scene for light.
 *
 *     result = ambient + diffuse * SUM over lights L of ( mean over L's samples of  c * N.L )
 *
 * For each light instance in the "lights" array, mi_sample_light is called until it returns
 * miFALSE; each call gives the colour c that arrives at state->point (already shadowed), the
 * unit direction toward the light and dot_nl = N.L. An area light answers several samples,
 * a point or infinite light one; the loop is the same. Samples from behind the surface
 * (dot_nl <= 0) add nothing.
 *
 * Array parameters arrive as three fields: i_<name> (the first element's index), n_<name>
 * (the count) and <name>[1] (the storage). The elements are read from &lights[i_lights]
 * through mi_eval_tag, like every parameter, so a connected array works as well. */
#include <shader.h>

struct lambert_lights_params {
    miColor ambient;  /* color "ambient" */
    miColor diffuse;  /* color "diffuse" */
    int i_lights;     /* array light "lights" */
    int n_lights;
    miTag lights[1];
};

DLLEXPORT int lambert_lights_version(void) { return 1; }

DLLEXPORT miBoolean lambert_lights(miColor *result, miState *state,
                                   struct lambert_lights_params *params)
{
    const miColor *ambient = mi_eval_color(&params->ambient);
    const miColor *diffuse = mi_eval_color(&params->diffuse);
    int first = *mi_eval_integer(&params->i_lights);
    int count = *mi_eval_integer(&params->n_lights);
    const miTag *lights = mi_eval_tag(params->lights) + first;
    int l;

    result->r = ambient->r;
    result->g = ambient->g;
    result->b = ambient->b;
    result->a = 1.0f;

    for (l = 0; l < count; ++l) {
        miColor sum = {0, 0, 0, 0}, c;
        miVector dir;
        miScalar dot_nl;
        int samples = 0;
        while (mi_sample_light(&c, &dir, &dot_nl, state, lights[l], &samples)) {
            if (dot_nl <= 0.0f)
                continue;
            sum.r += c.r * dot_nl;
            sum.g += c.g * dot_nl;
            sum.b += c.b * dot_nl;
        }
        if (samples > 0) {
            result->r += diffuse->r * sum.r / (miScalar)samples;
            result->g += diffuse->g * sum.g / (miScalar)samples;
            result->b += diffuse->b * sum.b / (miScalar)samples;
        }
    }
    return miTRUE;
}

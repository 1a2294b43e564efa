/* A Lambert material in the style of mental ray 1.x shader libraries: one mi_trace_light call
 * per light, no sample loop. Built with cc -shared -fPIC -I shaderapi/include, no link library.
 *
 *   mr1_lambert (color ambient, color diffuse, array light lights)       material
 *       result = ambient + diffuse * sum over the lights of (light colour * N.L), alpha 1;
 *       lights that mi_trace_light reports as not illuminating the point add nothing.
 */
#include "shader.h"

struct mr1_lambert_params {
    miColor ambient;
    miColor diffuse;
    int i_lights;
    int n_lights;
    miTag lights[1];
};

DLLEXPORT int mr1_lambert_version(void) { return 1; }

DLLEXPORT miBoolean mr1_lambert(miColor *result, miState *state, struct mr1_lambert_params *p)
{
    const miColor *ambient = mi_eval_color(&p->ambient);
    const miColor *diffuse = mi_eval_color(&p->diffuse);
    int n = *mi_eval_integer(&p->n_lights);
    miTag *lights = mi_eval_tag(p->lights) + *mi_eval_integer(&p->i_lights);
    int i;

    *result = *ambient;
    result->a = 1;
    for (i = 0; i < n; i++) {
        miColor color;
        miVector dir;
        miScalar dot_nl;
        if (!mi_trace_light(&color, &dir, &dot_nl, state, lights[i]))
            continue;
        result->r += diffuse->r * color.r * dot_nl;
        result->g += diffuse->g * color.g * dot_nl;
        result->b += diffuse->b * color.b * dot_nl;
    }
    return miTRUE;
}

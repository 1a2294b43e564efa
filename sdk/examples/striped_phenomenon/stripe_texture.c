/* stripe_texture.c - the one C shader inside the phenomenon "striped_matte"
 * (striped_phenomenon.mi): vertical stripes in object space.
 *
 *     result = color_a where floor(x / width) is even, else color_b
 *
 * A phenomenon is written in the .mi language only: it packages shaders (this one and base.so's
 * mib_illum_lambert) into a graph that the scene uses like one shader, with its own parameters
 * (the "interface"). The C code of the shaders inside does not know it runs in a phenomenon:
 * mi_eval_* on a parameter wired to the interface returns the value the scene gave the
 * phenomenon. */
#include <math.h>
#include <shader.h>

struct stripe_texture_params {
    miColor color_a;  /* color "color_a" */
    miColor color_b;  /* color "color_b" */
    miScalar width;   /* scalar "width": of one stripe, in object space */
};

DLLEXPORT int stripe_texture_version(void) { return 1; }

DLLEXPORT miBoolean stripe_texture(miColor *result, miState *state,
                                   struct stripe_texture_params *params)
{
    miScalar width = *mi_eval_scalar(&params->width);
    miVector p;

    mi_point_to_object(state, &p, &state->point);
    if (width > 0.0f && (long)floorf(p.x / width) % 2 != 0)
        *result = *mi_eval_color(&params->color_b);
    else
        *result = *mi_eval_color(&params->color_a);
    return miTRUE;
}

/* checker_texture.c - a procedural texture shader, meant to be connected to another shader's
 * parameter through a shader graph (scene.mi: the "diffuse" of base.so's mib_illum_lambert).
 *
 * A texture shader is called whenever the shader it feeds evaluates the connected parameter
 * (mi_eval_color(&params->diffuse) inside mib_illum_lambert), on the same state: state->point
 * is the hit being shaded. Here the point is taken to object space, so that the pattern
 * sticks to the object when its instance moves, and the cells are squares of side "size" in
 * the object's x-y plane:
 *
 *     result = color1 where floor(x / size) + floor(y / size) is even, else color2
 *
 * The shader only reads the state and its parameters; it is called concurrently from every
 * render thread. */
#include <math.h>
#include <shader.h>

struct checker_texture_params {
    miColor color1;  /* color "color1" */
    miColor color2;  /* color "color2" */
    miScalar size;   /* scalar "size": the side of a cell, in object space */
};

DLLEXPORT int checker_texture_version(void) { return 1; }

DLLEXPORT miBoolean checker_texture(miColor *result, miState *state,
                                    struct checker_texture_params *params)
{
    miScalar size = *mi_eval_scalar(&params->size);
    miVector p;
    long cell;

    if (size <= 0.0f) {
        *result = *mi_eval_color(&params->color1);
        return miTRUE;
    }
    mi_point_to_object(state, &p, &state->point);
    cell = (long)floorf(p.x / size) + (long)floorf(p.y / size);
    /* Only the parameter that is used is evaluated: a connected colour costs nothing when its
     * cell is not the one being shaded. */
    *result = (cell % 2 == 0) ? *mi_eval_color(&params->color1) : *mi_eval_color(&params->color2);
    return miTRUE;
}

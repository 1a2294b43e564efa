/* constant_material.c - the smallest useful material shader: every surface it is assigned to
 * shows one colour, whatever the lights, the angle or the distance.
 *
 * A mirage shader library is a plain shared object that includes shader.h and exports C
 * functions named after the shaders its .mi file declares (constant_material.mi):
 *
 *     constant_material_version   must return the declared `version`
 *     constant_material           the shader itself, called once per shading sample
 *
 * The parameter struct lists the declared parameters in declaration order. Parameters are read
 * through mi_eval_*, so that a scene may connect another shader's output to them
 * ("color" = "some_texture") as well as give a constant.
 *
 * Build (see this folder's CMakeLists.txt and Makefile):
 *     cc $(pkg-config --cflags mirage-shader) -shared -fPIC constant_material.c -o constant_material.so
 */
#include <shader.h>

struct constant_material_params {
    miColor color; /* declared: color "color" default 1 0 1 1 */
};

DLLEXPORT int constant_material_version(void) { return 1; }

DLLEXPORT miBoolean constant_material(miColor *result, miState *state,
                                      struct constant_material_params *params)
{
    *result = *mi_eval_color(&params->color);
    return miTRUE;
}

/* A material shader that crashes (a store through NULL) the first time it is called, for the
 * exit-code tests: a crashing shader is a render error (exit 1), reported, never a crash of
 * mirage. Built like any mental ray shader: cc -shared -fPIC -I shaderapi/include. */
#include "shader.h"

static int *volatile null_pointer = 0;

DLLEXPORT int crash_material_version(void) { return 1; }

DLLEXPORT miBoolean crash_material(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    *null_pointer = 1;
    result->r = result->g = result->b = result->a = 1.0f;
    return miTRUE;
}

/* mirage-shaderinfo test library: bv_shader reports version 3 but broken_version.mi declares 2;
 * bv_leaky has an init function and no exit; bv_nover has no _version function. */
#include <shader.h>

DLLEXPORT int bv_shader_version(void) { return 3; }
DLLEXPORT miBoolean bv_shader(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = result->g = result->b = result->a = 0.5f;
    return miTRUE;
}

DLLEXPORT int bv_leaky_version(void) { return 1; }
DLLEXPORT void bv_leaky_init(miState *state, void *paras, miBoolean *inst_init_req) {
    (void)state;
    (void)paras;
    (void)inst_init_req;
}
DLLEXPORT miBoolean bv_leaky(miScalar *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    *result = 0.5f;
    return miTRUE;
}

DLLEXPORT miBoolean bv_nover(miVector *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->x = result->y = result->z = 0.0f;
    return miTRUE;
}

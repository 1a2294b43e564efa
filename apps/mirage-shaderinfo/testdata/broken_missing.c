/* mirage-shaderinfo test library: broken_missing.mi declares bm_present and bm_absent; this file
 * exports bm_present only, plus bm_extra, which no declaration names. */
#include <shader.h>

DLLEXPORT int bm_present_version(void) { return 1; }
DLLEXPORT miBoolean bm_present(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = result->g = result->b = result->a = 1.0f;
    return miTRUE;
}

DLLEXPORT int bm_extra_version(void) { return 4; }
DLLEXPORT miBoolean bm_extra(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = result->g = result->b = result->a = 0.0f;
    return miTRUE;
}

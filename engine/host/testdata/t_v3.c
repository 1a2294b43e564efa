/* Test plugin: t_v3 reports version 3 (declared 2 in the test: a mismatch). It also exports
 * t_ok, version 3, to show that the first library in link order wins. */
#include <shader.h>

#include "unload_hook.h"

DLLEXPORT int t_v3_version(void) { return 3; }

DLLEXPORT miBoolean t_v3(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = 3.0f;
    return miTRUE;
}

DLLEXPORT int t_ok_version(void) { return 3; }

DLLEXPORT miBoolean t_ok(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = 33.0f;
    return miTRUE;
}

MIRAGE_TEST_UNLOAD_HOOK(t_v3, "t_v3")

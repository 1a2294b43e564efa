/* Test plugin: a well-formed shader library. t_ok has version 2 and init/exit functions;
 * t_nover has no _version function. */
#include <shader.h>

#include "unload_hook.h"

static int init_calls = 0;
static int exit_calls = 0;

DLLEXPORT int t_ok_version(void) { return 2; }

DLLEXPORT void t_ok_init(miState *state, void *paras, miBoolean *inst_init_req) {
    (void)state;
    (void)paras;
    ++init_calls;
    if (inst_init_req) *inst_init_req = miTRUE;
}

DLLEXPORT void t_ok_exit(miState *state, void *paras) {
    (void)state;
    (void)paras;
    ++exit_calls;
}

DLLEXPORT miBoolean t_ok(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = 0.25f;
    result->g = 0.5f;
    result->b = 0.75f;
    result->a = 1.0f;
    return miTRUE;
}

DLLEXPORT miBoolean t_nover(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = 1.0f;
    return miTRUE;
}

/* Counters for the test. */
DLLEXPORT int t_ok_init_calls(void) { return init_calls; }
DLLEXPORT int t_ok_exit_calls(void) { return exit_calls; }

MIRAGE_TEST_UNLOAD_HOOK(t_ok, "t_ok")

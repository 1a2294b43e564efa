/* Test plugin: references a symbol nobody defines, so dlopen(RTLD_NOW) must fail. */
#include <shader.h>

extern int mirage_no_such_symbol;

DLLEXPORT miBoolean t_undef(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = (float)mirage_no_such_symbol;
    return miTRUE;
}

/* Test plugin: built twice, into two folders, under the same file name t_order.so, with
 * T_ORDER_VALUE 1 and 2; the test checks which folder the search finds first. */
#include <shader.h>

#ifndef T_ORDER_VALUE
#error T_ORDER_VALUE must be defined
#endif

DLLEXPORT int t_order_version(void) { return T_ORDER_VALUE; }

DLLEXPORT miBoolean t_order(miColor *result, miState *state, void *paras) {
    (void)state;
    (void)paras;
    result->r = (float)T_ORDER_VALUE;
    return miTRUE;
}

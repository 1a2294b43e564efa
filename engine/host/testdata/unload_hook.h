/* Shared by the test plugins: an exported hook the test sets, called from the library's
 * destructor when dlclose() unloads it, so the test can observe unload order. */
#ifndef MIRAGE_TEST_UNLOAD_HOOK_H
#define MIRAGE_TEST_UNLOAD_HOOK_H
#include <shader.h>

#define MIRAGE_TEST_UNLOAD_HOOK(prefix, label)                                        \
    static void (*prefix##_hook)(const char *) = 0;                                    \
    DLLEXPORT void prefix##_set_unload_hook(void (*hook)(const char *)) {              \
        prefix##_hook = hook;                                                          \
    }                                                                                  \
    __attribute__((destructor)) static void prefix##_on_unload(void) {                 \
        if (prefix##_hook) prefix##_hook(label);                                       \
    }

#endif

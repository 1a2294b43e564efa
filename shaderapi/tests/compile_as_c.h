/* compile_as_c.h - what compile_as_c.c (built as C99) exposes to abi_layout_test.cpp. */
#ifndef MIRAGE_SHADERAPI_COMPILE_AS_C_H
#define MIRAGE_SHADERAPI_COMPILE_AS_C_H

#include "shader.h"

MI_BEGIN_C_DECLS

/* sizeof/offsetof values as the C compiler computed them, in the order listed in the .c file. */
extern const size_t mirage_shaderapi_c_layout[];
extern const size_t mirage_shaderapi_c_layout_count;

miBoolean mirage_shaderapi_c_shade(miColor *result, miState *state, void *paras,
                                   miVector *axis_out, miTag *first_item, miScalar *m12);
double mirage_shaderapi_c_macros(void);

MI_END_C_DECLS

#endif

/*
 * compile_as_c.c - proves that shader.h is valid C99: this file is built with
 * -std=c99 -Wall -Wextra -pedantic -Werror (see shaderapi/CMakeLists.txt) and uses the header's
 * macros the way shader sources do. It also records the struct layout as the C compiler sees it,
 * so abi_layout_test.cpp can check that C and C++ agree.
 *
 * Among host functions it calls only mi_eval, which the layout test stubs, so it links into the
 * test without a host.
 */
#include "shader.h"

#include "compile_as_c.h"

const size_t mirage_shaderapi_c_layout[] = {
    sizeof(miColor),
    sizeof(miVector),
    sizeof(miVector2d),
    sizeof(miMatrix),
    sizeof(miLock),
    sizeof(miPointer),
    sizeof(miCamera),
    sizeof(miOptions),
    sizeof(miState),
    sizeof(miTexfilter),
    sizeof(miShader_state_arg),
    sizeof(miRay_type),
    offsetof(miState, pad),
    offsetof(miState, ts),
    offsetof(miState, type),
    offsetof(miState, face),
    offsetof(miState, dist),
    offsetof(miState, pri),
    offsetof(miState, dot_nd),
    offsetof(miState, shadow_tol),
    offsetof(miState, motion),
    offsetof(miState, derivs),
    offsetof(miState, tex),
    offsetof(miState, shader),
    offsetof(miState, count),
    offsetof(miState, user),
    offsetof(miState, user_size),
    offsetof(miCamera, window),
    offsetof(miCamera, radius),
    offsetof(miOptions, luminance_weight),
    offsetof(miOptions, gamma),
};
const size_t mirage_shaderapi_c_layout_count =
    sizeof(mirage_shaderapi_c_layout) / sizeof(mirage_shaderapi_c_layout[0]);

/* A parameter block in the usual style, with an array parameter. */
struct c_check_params {
    miColor color;
    miScalar scale;
    miVector axis;
    miBoolean flag;
    miInteger count;
    miMatrix xform;
    miTag texture;
    int i_item;
    int n_item;
    miTag item[1];
};

/* result = color * scale, unless flag; *axis_out = normalize(axis x (1,0,0)) scaled by count;
 * *first_item = item[i_item] and *m12 = xform[12]. Every read goes through mi_eval_*. */
miBoolean mirage_shaderapi_c_shade(miColor *result, miState *state, void *paras_v,
                                   miVector *axis_out, miTag *first_item, miScalar *m12)
{
    struct c_check_params *paras = (struct c_check_params *)paras_v;
    miColor c = *mi_eval_color(&paras->color);
    miScalar s = *mi_eval_scalar(&paras->scale);
    miVector a = *mi_eval_vector(&paras->axis);
    miVector x_axis = {1.0f, 0.0f, 0.0f};
    miVector cross;
    miBoolean flag = *mi_eval_boolean(&paras->flag);
    miInteger n = *mi_eval_integer(&paras->count);
    miScalar *m = mi_eval_transform(&paras->xform);
    miTag *items = mi_eval_tag(paras->item) + *mi_eval_integer(&paras->i_item);
    int n_items = *mi_eval_integer(&paras->n_item);

    if (flag)
        return miFALSE;
    result->r = c.r * s;
    result->g = c.g * s;
    result->b = c.b * s;
    result->a = c.a;

    mi_vector_prod(&cross, &a, &x_axis);
    mi_vector_normalize(&cross);
    mi_vector_mul(&cross, n);
    *axis_out = cross;
    *first_item = n_items > 0 ? items[0] : miNULLTAG;
    *m12 = m[12];
    return miRAY_PRIMARY(state->type) ? miTRUE : miFALSE;
}

/* Exercises the remaining macros; returns a value so nothing is optimised into a warning. */
double mirage_shaderapi_c_macros(void)
{
    miVector a = {1.0f, 2.0f, 3.0f}, b = {4.0f, -5.0f, 6.0f}, r;
    miMatrix m, n;
    double sum = 0.0;
    miRay_type t = miRAY_REFLECT;

    mi_vector_add(&r, &a, &b);
    mi_vector_sub(&r, &r, &a);
    mi_vector_neg(&r);
    mi_vector_div(&r, 2.0f);
    mi_vector_div_d(&r, 0.5);
    mi_vector_min(&r, &a, &b);
    mi_vector_max(&r, &r, &a);
    mi_vector_normalize_d(&r);
    sum += mi_vector_dot(&a, &b) + mi_vector_dot_d(&a, &b) + mi_vector_norm(&a) +
           mi_vector_norm_d(&b) + mi_vector_det(&a, &b, &r) + mi_vector_dist(&a, &b);
    mi_matrix_null(m);
    mi_matrix_copy(n, m);
    sum += n[15];
    if (miRAY_SECONDARY(t) && !miRAY_PHOTON(t) && MI_ABI_VERSION >= 1000)
        sum += 1.0;
    return sum + M_PI * 0.0 + (double)miSCALAR_EPSILON * 0.0;
}

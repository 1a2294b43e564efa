// abi_layout_test.cpp - pins the binary layout of the shader ABI (shaderapi/include/shader.h).
//
// Every number below was derived by hand for x86-64 Linux (LP64: int/float 4 bytes, pointers and
// double 8 bytes and 8-aligned, enums 4 bytes). A failure means a struct, enum or macro of the
// ABI changed: that needs a version decision under the policy in mirage_abi.h, not an edit of
// the expected numbers.
#include <cmath>
#include <cstddef>
#include <cstring>

#include <gtest/gtest.h>

#include "shader.h"
#include "compile_as_c.h"

namespace {

// The test's stand-in for the host: mi_eval of an unconnected parameter returns the parameter
// itself. Records its last arguments so the macros' use of `state` can be checked.
miState *g_last_state = nullptr;
void *g_last_param = nullptr;
int g_eval_calls = 0;

}  // namespace

extern "C" void *mi_eval(miState *state, void *param)
{
    g_last_state = state;
    g_last_param = param;
    ++g_eval_calls;
    return param;
}

namespace {

#if defined(__x86_64__) && defined(__linux__)
constexpr bool kPinnedPlatform = true;
#else
constexpr bool kPinnedPlatform = false;
#endif

#define EXPECT_OFFSET(type, field, value) EXPECT_EQ(offsetof(type, field), std::size_t{value}) << #field

TEST(AbiLayout, PlatformIsThePinnedOne)
{
    if (!kPinnedPlatform)
        GTEST_SKIP() << "layout numbers are pinned for x86-64 Linux only";
    EXPECT_EQ(sizeof(void *), 8u);
}

TEST(AbiLayout, ScalarTypes)
{
    if (!kPinnedPlatform)
        GTEST_SKIP();
    EXPECT_EQ(sizeof(miBoolean), 4u);
    EXPECT_EQ(sizeof(miCBoolean), 1u);
    EXPECT_EQ(sizeof(miInteger), 4u);
    EXPECT_EQ(sizeof(miScalar), 4u);
    EXPECT_EQ(sizeof(miGeoScalar), 8u);
    EXPECT_EQ(sizeof(miUint), 4u);
    EXPECT_EQ(sizeof(miUint1), 1u);
    EXPECT_EQ(sizeof(miUint2), 2u);
    EXPECT_EQ(sizeof(miUint4), 4u);
    EXPECT_EQ(sizeof(miSint1), 1u);
    EXPECT_EQ(sizeof(miSint2), 2u);
    EXPECT_EQ(sizeof(miSint4), 4u);
    EXPECT_EQ(sizeof(miUlong), 8u);
    EXPECT_EQ(sizeof(miIndex), 2u);
    EXPECT_EQ(sizeof(miGeoIndex), 4u);
    EXPECT_EQ(sizeof(miTag), 4u);
    EXPECT_EQ(sizeof(miRay_type), 4u);
    EXPECT_EQ(sizeof(miShader_type), 4u);
    EXPECT_EQ(sizeof(miQ_type), 4u);
}

TEST(AbiLayout, Aggregates)
{
    if (!kPinnedPlatform)
        GTEST_SKIP();
    EXPECT_EQ(sizeof(miColor), 16u);
    EXPECT_OFFSET(miColor, r, 0);
    EXPECT_OFFSET(miColor, g, 4);
    EXPECT_OFFSET(miColor, b, 8);
    EXPECT_OFFSET(miColor, a, 12);

    EXPECT_EQ(sizeof(miVector), 12u);
    EXPECT_OFFSET(miVector, x, 0);
    EXPECT_OFFSET(miVector, y, 4);
    EXPECT_OFFSET(miVector, z, 8);

    EXPECT_EQ(sizeof(miVector2d), 8u);
    EXPECT_OFFSET(miVector2d, u, 0);
    EXPECT_OFFSET(miVector2d, v, 4);

    EXPECT_EQ(sizeof(miGeoVector), 24u);
    EXPECT_OFFSET(miGeoVector, x, 0);
    EXPECT_OFFSET(miGeoVector, y, 8);
    EXPECT_OFFSET(miGeoVector, z, 16);
    EXPECT_EQ(sizeof(miGeoVector2d), 16u);
    EXPECT_OFFSET(miGeoVector2d, v, 8);

    EXPECT_EQ(sizeof(miQuaternion), 16u);
    EXPECT_OFFSET(miQuaternion, w, 12);
    EXPECT_EQ(sizeof(miRange), 8u);
    EXPECT_OFFSET(miRange, max, 4);
    EXPECT_EQ(sizeof(miGeoRange), 16u);
    EXPECT_OFFSET(miGeoRange, max, 8);

    EXPECT_EQ(sizeof(miMatrix), 64u);
    EXPECT_EQ(sizeof(miPointer), 8u);
    EXPECT_EQ(sizeof(miLock), 8u);
    EXPECT_EQ(alignof(miLock), 8u);

    EXPECT_EQ(sizeof(miTexfilter), 56u);
    EXPECT_OFFSET(miTexfilter, eccmax, 0);
    EXPECT_OFFSET(miTexfilter, max_minor, 4);
    EXPECT_OFFSET(miTexfilter, circle_radius, 8);
    EXPECT_OFFSET(miTexfilter, bilinear, 12);
    EXPECT_OFFSET(miTexfilter, spare, 16);

    EXPECT_EQ(sizeof(miShader_state_arg), 8u);
    EXPECT_OFFSET(miShader_state_arg, op, 0);
    EXPECT_OFFSET(miShader_state_arg, shader_return, 4);
}

TEST(AbiLayout, Camera)
{
    if (!kPinnedPlatform)
        GTEST_SKIP();
    EXPECT_EQ(sizeof(miCamera_window), 16u);
    EXPECT_OFFSET(miCamera_window, xl, 0);
    EXPECT_OFFSET(miCamera_window, yl, 4);
    EXPECT_OFFSET(miCamera_window, xh, 8);
    EXPECT_OFFSET(miCamera_window, yh, 12);

    EXPECT_EQ(sizeof(miCamera), 100u);
    EXPECT_OFFSET(miCamera, orthographic, 0);
    EXPECT_OFFSET(miCamera, focal, 4);
    EXPECT_OFFSET(miCamera, aperture, 8);
    EXPECT_OFFSET(miCamera, aspect, 12);
    EXPECT_OFFSET(miCamera, clip, 16);
    EXPECT_OFFSET(miCamera, x_resolution, 24);
    EXPECT_OFFSET(miCamera, y_resolution, 28);
    EXPECT_OFFSET(miCamera, window, 32);
    EXPECT_OFFSET(miCamera, volume, 48);
    EXPECT_OFFSET(miCamera, environment, 52);
    EXPECT_OFFSET(miCamera, lens, 56);
    EXPECT_OFFSET(miCamera, output, 60);
    EXPECT_OFFSET(miCamera, frame, 64);
    EXPECT_OFFSET(miCamera, frame_time, 68);
    EXPECT_OFFSET(miCamera, frame_field, 72);
    EXPECT_OFFSET(miCamera, x_offset, 76);
    EXPECT_OFFSET(miCamera, y_offset, 80);
    EXPECT_OFFSET(miCamera, userdata, 84);
    EXPECT_OFFSET(miCamera, pass, 88);
    EXPECT_OFFSET(miCamera, focus, 92);
    EXPECT_OFFSET(miCamera, radius, 96);
}

TEST(AbiLayout, Options)
{
    if (!kPinnedPlatform)
        GTEST_SKIP();
    EXPECT_EQ(sizeof(miOptions), 72u);
    EXPECT_OFFSET(miOptions, reflection_depth, 0);
    EXPECT_OFFSET(miOptions, refraction_depth, 4);
    EXPECT_OFFSET(miOptions, trace_depth, 8);
    EXPECT_OFFSET(miOptions, shadow, 12);
    EXPECT_OFFSET(miOptions, finalgather, 16);
    EXPECT_OFFSET(miOptions, finalgather_rays, 20);
    EXPECT_OFFSET(miOptions, finalgather_maxradius, 24);
    EXPECT_OFFSET(miOptions, finalgather_minradius, 28);
    EXPECT_OFFSET(miOptions, globillum_accuracy, 32);
    EXPECT_OFFSET(miOptions, globillum_radius, 36);
    EXPECT_OFFSET(miOptions, caustic_accuracy, 40);
    EXPECT_OFFSET(miOptions, caustic_radius, 44);
    EXPECT_OFFSET(miOptions, render_space, 48);
    EXPECT_OFFSET(miOptions, luminance_weight, 52);
    EXPECT_OFFSET(miOptions, gamma, 68);
}

TEST(AbiLayout, State)
{
    if (!kPinnedPlatform)
        GTEST_SKIP();
    EXPECT_EQ(sizeof(miState), 352u);
    EXPECT_EQ(alignof(miState), 8u);
    EXPECT_OFFSET(miState, version, 0);
    EXPECT_OFFSET(miState, camera_inst, 4);
    EXPECT_OFFSET(miState, camera, 8);
    EXPECT_OFFSET(miState, options, 16);
    EXPECT_OFFSET(miState, global_lock, 24);
    EXPECT_OFFSET(miState, qmc_instance, 32);
    EXPECT_OFFSET(miState, pad, 36);
    EXPECT_OFFSET(miState, ts, 40);
    EXPECT_OFFSET(miState, raster_x, 48);
    EXPECT_OFFSET(miState, raster_y, 52);
    EXPECT_OFFSET(miState, parent, 56);
    EXPECT_OFFSET(miState, type, 64);
    EXPECT_OFFSET(miState, qmc_component, 68);
    EXPECT_OFFSET(miState, scanline, 69);
    EXPECT_OFFSET(miState, inv_normal, 70);
    EXPECT_OFFSET(miState, face, 71);
    EXPECT_OFFSET(miState, spare0, 72);
    EXPECT_OFFSET(miState, cache, 80);
    EXPECT_OFFSET(miState, reflection_level, 88);
    EXPECT_OFFSET(miState, refraction_level, 92);
    EXPECT_OFFSET(miState, org, 96);
    EXPECT_OFFSET(miState, dir, 108);
    EXPECT_OFFSET(miState, dist, 120);
    EXPECT_OFFSET(miState, time, 128);
    EXPECT_OFFSET(miState, ior, 132);
    EXPECT_OFFSET(miState, ior_in, 136);
    EXPECT_OFFSET(miState, material, 140);
    EXPECT_OFFSET(miState, volume, 144);
    EXPECT_OFFSET(miState, environment, 148);
    EXPECT_OFFSET(miState, refraction_volume, 152);
    EXPECT_OFFSET(miState, label, 156);
    EXPECT_OFFSET(miState, instance, 160);
    EXPECT_OFFSET(miState, light_instance, 164);
    EXPECT_OFFSET(miState, pri, 168);
    EXPECT_OFFSET(miState, pri_idx, 176);
    EXPECT_OFFSET(miState, bary, 180);
    EXPECT_OFFSET(miState, point, 196);
    EXPECT_OFFSET(miState, normal, 208);
    EXPECT_OFFSET(miState, normal_geom, 220);
    EXPECT_OFFSET(miState, dot_nd, 232);
    EXPECT_OFFSET(miState, shadow_tol, 240);  // hole 236..239
    EXPECT_OFFSET(miState, tex_list, 248);
    EXPECT_OFFSET(miState, bump_x_list, 256);
    EXPECT_OFFSET(miState, bump_y_list, 264);
    EXPECT_OFFSET(miState, motion, 272);
    EXPECT_OFFSET(miState, derivs, 288);  // hole 284..287
    EXPECT_OFFSET(miState, tex, 296);
    EXPECT_OFFSET(miState, shader, 312);  // hole 308..311
    EXPECT_OFFSET(miState, child, 320);
    EXPECT_OFFSET(miState, thread, 328);
    EXPECT_OFFSET(miState, count, 330);
    EXPECT_OFFSET(miState, user, 336);  // hole 332..335
    EXPECT_OFFSET(miState, user_size, 344);  // tail padding 348..351
}

// The C compiler (compile_as_c.c, built as C99) must see the same layout as C++.
TEST(AbiLayout, CAndCppAgree)
{
    const std::size_t cpp[] = {
        sizeof(miColor), sizeof(miVector), sizeof(miVector2d), sizeof(miMatrix), sizeof(miLock),
        sizeof(miPointer), sizeof(miCamera), sizeof(miOptions), sizeof(miState),
        sizeof(miTexfilter), sizeof(miShader_state_arg), sizeof(miRay_type),
        offsetof(miState, pad), offsetof(miState, ts), offsetof(miState, type),
        offsetof(miState, face), offsetof(miState, dist), offsetof(miState, pri),
        offsetof(miState, dot_nd), offsetof(miState, shadow_tol), offsetof(miState, motion),
        offsetof(miState, derivs), offsetof(miState, tex), offsetof(miState, shader),
        offsetof(miState, count), offsetof(miState, user), offsetof(miState, user_size),
        offsetof(miCamera, window), offsetof(miCamera, radius),
        offsetof(miOptions, luminance_weight), offsetof(miOptions, gamma),
    };
    ASSERT_EQ(mirage_shaderapi_c_layout_count, sizeof(cpp) / sizeof(cpp[0]));
    for (std::size_t i = 0; i < mirage_shaderapi_c_layout_count; ++i)
        EXPECT_EQ(mirage_shaderapi_c_layout[i], cpp[i]) << "entry " << i;
}

TEST(AbiConstants, Versions)
{
    EXPECT_EQ(MI_ABI_VERSION_MAJOR, 1);
    EXPECT_EQ(MI_ABI_VERSION_MINOR, 2);
    EXPECT_EQ(MI_ABI_VERSION, 1002);
    EXPECT_EQ(MI_ABI_VERSION_MAJOR_OF(MI_ABI_VERSION_ENCODE(3, 17)), 3);
    EXPECT_EQ(MI_ABI_VERSION_MINOR_OF(MI_ABI_VERSION_ENCODE(3, 17)), 17);
    EXPECT_EQ(MI_STATE_VERSION, 2);
    EXPECT_EQ(miTRUE, 1);
    EXPECT_EQ(miFALSE, 0);
    EXPECT_EQ(miNULLTAG, 0u);
    EXPECT_EQ(miNOLIGHTS, 0xffffffffu);
    EXPECT_EQ(miGHOSTTAG, 0xffffffffu);
    EXPECT_EQ(miPARAMTAG, 0xfffffffeu);
    EXPECT_EQ(MAX_TEX, 64);
    EXPECT_EQ(NO_DERIVS, 5);
    EXPECT_EQ(miNULL_INDEX, 0xffff);
    EXPECT_EQ(miNULL_GEOINDEX, 0xffffffffu);
    EXPECT_EQ(miHUGE_INT, 2147483647);
    EXPECT_EQ(miSS_LIFETIME_EYERAY, 1);
    EXPECT_EQ(miSS_LIFETIME_RECT, 2);
}

TEST(AbiConstants, RayTypes)
{
    const int expected[] = {
        miRAY_EYE, miRAY_TRANSPARENT, miRAY_REFLECT, miRAY_REFRACT, miRAY_LIGHT, miRAY_SHADOW,
        miRAY_ENVIRONMENT, miRAY_NONE, miPHOTON_ABSORB, miPHOTON_LIGHT,
        miPHOTON_REFLECT_SPECULAR, miPHOTON_REFLECT_GLOSSY, miPHOTON_REFLECT_DIFFUSE,
        miPHOTON_TRANSMIT_SPECULAR, miPHOTON_TRANSMIT_GLOSSY, miPHOTON_TRANSMIT_DIFFUSE,
        miRAY_DISPLACE, miRAY_OUTPUT, miPHOTON_SCATTER_VOLUME, miPHOTON_TRANSPARENT,
        miRAY_FINALGATHER, miRAY_LM_VERTEX, miRAY_LM_MESH, miPHOTON_EMIT_GLOBILLUM,
        miPHOTON_EMIT_CAUSTIC, miRAY_PROBE, miRAY_HULL, miPHOTON_HULL, miRAY_NO_TYPES,
    };
    ASSERT_EQ(sizeof(expected) / sizeof(expected[0]), 29u);
    for (int i = 0; i < 29; ++i)
        EXPECT_EQ(expected[i], i);

    EXPECT_TRUE(miRAY_PRIMARY(miRAY_EYE));
    EXPECT_FALSE(miRAY_PRIMARY(miRAY_REFLECT));
    for (int i = 0; i < miRAY_NO_TYPES; ++i) {
        const bool secondary = (i >= miRAY_TRANSPARENT && i <= miRAY_NONE) ||
                               i == miRAY_FINALGATHER || i == miRAY_HULL;
        const bool photon = (i >= miPHOTON_ABSORB && i <= miPHOTON_TRANSMIT_DIFFUSE) ||
                            i == miPHOTON_SCATTER_VOLUME || i == miPHOTON_TRANSPARENT ||
                            i == miPHOTON_EMIT_GLOBILLUM || i == miPHOTON_EMIT_CAUSTIC ||
                            i == miPHOTON_HULL;
        EXPECT_EQ(static_cast<bool>(miRAY_SECONDARY(i)), secondary) << i;
        EXPECT_EQ(static_cast<bool>(miRAY_PHOTON(i)), photon) << i;
    }
}

TEST(AbiConstants, ShaderTypes)
{
    const int expected[] = {
        miSHADER_LENS, miSHADER_MATERIAL, miSHADER_LIGHT, miSHADER_SHADOW,
        miSHADER_ENVIRONMENT, miSHADER_VOLUME, miSHADER_TEXTURE, miSHADER_PHOTON,
        miSHADER_GEOMETRY, miSHADER_DISPLACE, miSHADER_PHOTON_EMITTER, miSHADER_OUTPUT,
        miSHADER_OTHER, miSHADER_LIGHTMAP, miSHADER_PHOTONVOL, miSHADER_STATE,
        miSHADER_CONTOUR, miSHADER_NO_TYPES,
    };
    ASSERT_EQ(sizeof(expected) / sizeof(expected[0]), 18u);
    for (int i = 0; i < 18; ++i)
        EXPECT_EQ(expected[i], i);
}

TEST(AbiConstants, QueryCodes)
{
    struct Code {
        int value;
        int expected;
    };
    const Code codes[] = {
        {miQ_VERSION, 1}, {miQ_DATE, 2}, {miQ_INST_GLOBAL_TO_LOCAL, 4},
        {miQ_INST_LOCAL_TO_GLOBAL, 5}, {miQ_INST_ITEM, 7}, {miQ_INST_PARENT, 8},
        {miQ_OBJ_TYPE, 16}, {miQ_OBJ_LABEL, 22}, {miQ_LIGHT_TYPE, 23}, {miQ_LIGHT_AREA, 24},
        {miQ_LIGHT_EXPONENT, 25}, {miQ_LIGHT_ENERGY, 28}, {miQ_LIGHT_SHADER, 29},
        {miQ_LIGHT_ORIGIN, 31}, {miQ_LIGHT_DIRECTION, 32}, {miQ_LIGHT_SPREAD, 40},
        {miQ_MTL_OPAQUE, 42}, {miQ_MTL_SHADER, 43}, {miQ_MTL_DISPLACE, 44},
        {miQ_MTL_SHADOW, 45}, {miQ_MTL_VOLUME, 46}, {miQ_MTL_ENVIRONMENT, 47},
        {miQ_MTL_PHOTON, 49}, {miQ_FUNC_USERPTR, 51}, {miQ_FUNC_TYPE, 53},
        {miQ_FUNC_DECL, 54}, {miQ_FUNC_PARAM, 59}, {miQ_DECL_NAME, 63}, {miQ_DECL_PARAM, 64},
        {miQ_IMAGE_WIDTH, 65}, {miQ_IMAGE_HEIGHT, 66}, {miQ_IMAGE_BITS, 67},
        {miQ_IMAGE_COMP, 68}, {miQ_NUM_GLOBAL_LIGHTS, 70}, {miQ_GLOBAL_LIGHTS, 71},
        {miQ_TRANS_INTERNAL_TO_WORLD, 72}, {miQ_TRANS_INTERNAL_TO_CAMERA, 73},
        {miQ_TRANS_INTERNAL_TO_OBJECT, 74}, {miQ_TRANS_WORLD_TO_INTERNAL, 75},
        {miQ_TRANS_CAMERA_TO_INTERNAL, 76}, {miQ_TRANS_OBJECT_TO_INTERNAL, 77},
        {miQ_TRANS_WORLD_TO_CAMERA, 78}, {miQ_TRANS_WORLD_TO_OBJECT, 79},
        {miQ_TRANS_CAMERA_TO_WORLD, 80}, {miQ_TRANS_OBJECT_TO_WORLD, 81},
        {miQ_NUM_TEXTURES, 82}, {miQ_INST_MATERIAL, 83}, {miQ_GEO_LABEL, 84},
        {miQ_IMAGE_GAMMA, 88}, {miQ_DECL_VERSION, 89}, {miQ_PRI_BBOX_MIN, 94},
        {miQ_PRI_BBOX_MAX, 95}, {miQ_OBJ_DATA, 100}, {miQ_INST_LABEL, 101},
        {miQ_INST_DATA, 102}, {miQ_GEO_DATA, 114}, {miQ_TILE_PIXELS, 116},
        {miQ_TILE_SAMPLES, 117}, {miQ_SCENE_BBOX_ALL, 118}, {miQ_FUNC_TLS_GET, 124},
        {miQ_FUNC_TLS_SET, 126}, {miQ_FUNC_TLS_GETALL, 127}, {miQ_NUM_BUMPS, 137},
        {miQ_GEO_HAS_DERIVS, 138}, {miQ_GEO_HAS_DERIVS2, 139}, {miQ_FUNC_CALLTYPE, 140},
        {miQ_FUNC_TAG, 141}, {miQ_FINALGATHER_STATE, 142}, {miQ_PIXEL_SAMPLE, 143},
        {miQ_SCENE_ROOT_GROUP, 148}, {miQ_TEXTURE_DIM, 152}, {miQ_INST_PLACEHOLDER_ITEM, 153},
        {miNQ, 154},
    };
    for (const Code &c : codes)
        EXPECT_EQ(c.value, c.expected);
}

// ---- macro semantics -------------------------------------------------------------------------

struct TestParams {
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

TEST(AbiMacros, EvalUsesCallerStateAndReturnsPointers)
{
    miState st;
    std::memset(&st, 0, sizeof st);
    miState *state = &st;  // the mi_eval_* macros use this name
    TestParams p{};
    p.color = {0.5f, 0.25f, 1.0f, 1.0f};
    p.scale = 2.0f;
    p.item[0] = 42u;

    g_eval_calls = 0;
    miColor *c = mi_eval_color(&p.color);
    EXPECT_EQ(c, &p.color);
    EXPECT_EQ(g_last_state, state);
    EXPECT_EQ(g_last_param, static_cast<void *>(&p.color));
    EXPECT_EQ(mi_eval_scalar(&p.scale), &p.scale);
    EXPECT_EQ(mi_eval_vector(&p.axis), &p.axis);
    EXPECT_EQ(mi_eval_boolean(&p.flag), &p.flag);
    EXPECT_EQ(mi_eval_integer(&p.count), &p.count);
    EXPECT_EQ(mi_eval_transform(&p.xform), &p.xform[0]);
    EXPECT_EQ(mi_eval_tag(&p.texture), &p.texture);
    EXPECT_EQ(*mi_eval_tag(p.item), 42u);
    EXPECT_EQ(g_eval_calls, 8);

    // const parameter blocks work too (the macros cast the address to void *).
    const TestParams &cp = p;
    EXPECT_EQ(mi_eval_scalar(&cp.scale), &p.scale);
}

TEST(AbiMacros, CompiledAsCGivesTheSameResults)
{
    miState st;
    std::memset(&st, 0, sizeof st);
    st.type = miRAY_EYE;
    TestParams p{};
    p.color = {0.5f, 0.25f, 1.0f, 0.75f};
    p.scale = 2.0f;
    p.axis = {0.0f, 0.0f, 3.0f};  // axis x (1,0,0) = (0,3,0) -> normalised (0,1,0)
    p.count = 4;
    p.xform[12] = 7.0f;
    p.i_item = 0;
    p.n_item = 1;
    p.item[0] = 9u;

    miColor result{};
    miVector axis{};
    miTag first = 0;
    miScalar m12 = 0.0f;
    EXPECT_EQ(mirage_shaderapi_c_shade(&result, &st, &p, &axis, &first, &m12), miTRUE);
    EXPECT_FLOAT_EQ(result.r, 1.0f);
    EXPECT_FLOAT_EQ(result.g, 0.5f);
    EXPECT_FLOAT_EQ(result.b, 2.0f);
    EXPECT_FLOAT_EQ(result.a, 0.75f);
    EXPECT_FLOAT_EQ(axis.x, 0.0f);
    EXPECT_FLOAT_EQ(axis.y, 4.0f);
    EXPECT_FLOAT_EQ(axis.z, 0.0f);
    EXPECT_EQ(first, 9u);
    EXPECT_FLOAT_EQ(m12, 7.0f);

    p.flag = miTRUE;
    EXPECT_EQ(mirage_shaderapi_c_shade(&result, &st, &p, &axis, &first, &m12), miFALSE);
    EXPECT_GT(mirage_shaderapi_c_macros(), 0.0);
}

TEST(AbiMacros, VectorArithmetic)
{
    miVector a = {1.0f, 2.0f, 3.0f};
    miVector b = {4.0f, -5.0f, 6.0f};
    miVector r;

    mi_vector_add(&r, &a, &b);
    EXPECT_FLOAT_EQ(r.x, 5.0f);
    EXPECT_FLOAT_EQ(r.y, -3.0f);
    EXPECT_FLOAT_EQ(r.z, 9.0f);
    mi_vector_sub(&r, &a, &b);
    EXPECT_FLOAT_EQ(r.x, -3.0f);
    EXPECT_FLOAT_EQ(r.y, 7.0f);
    EXPECT_FLOAT_EQ(r.z, -3.0f);
    mi_vector_neg(&r);
    EXPECT_FLOAT_EQ(r.x, 3.0f);
    EXPECT_FLOAT_EQ(r.y, -7.0f);
    EXPECT_FLOAT_EQ(r.z, 3.0f);
    mi_vector_mul(&r, 2.0f);
    EXPECT_FLOAT_EQ(r.y, -14.0f);
    mi_vector_div(&r, 7.0f);
    EXPECT_FLOAT_EQ(r.y, -2.0f);
    mi_vector_div(&r, 0.0f);  // no-op
    EXPECT_FLOAT_EQ(r.y, -2.0f);
    mi_vector_div_d(&r, 0.5);
    EXPECT_FLOAT_EQ(r.y, -4.0f);
    mi_vector_div_d(&r, 0);  // no-op
    EXPECT_FLOAT_EQ(r.y, -4.0f);

    EXPECT_FLOAT_EQ(mi_vector_dot(&a, &b), 12.0f);  // 4 - 10 + 18
    EXPECT_DOUBLE_EQ(mi_vector_dot_d(&a, &b), 12.0);
    mi_vector_prod(&r, &a, &b);  // (2*6 - 3*-5, 3*4 - 1*6, 1*-5 - 2*4)
    EXPECT_FLOAT_EQ(r.x, 27.0f);
    EXPECT_FLOAT_EQ(r.y, 6.0f);
    EXPECT_FLOAT_EQ(r.z, -13.0f);
    EXPECT_FLOAT_EQ(mi_vector_dot(&r, &a), 0.0f);

    miVector v = {3.0f, 0.0f, 4.0f};
    EXPECT_FLOAT_EQ(mi_vector_norm(&v), 5.0f);
    EXPECT_DOUBLE_EQ(mi_vector_norm_d(&v), 5.0);
    mi_vector_normalize(&v);
    EXPECT_FLOAT_EQ(v.x, 0.6f);
    EXPECT_FLOAT_EQ(v.z, 0.8f);
    miVector zero = {0.0f, 0.0f, 0.0f};
    mi_vector_normalize(&zero);  // left unchanged, no NaN
    EXPECT_EQ(zero.x, 0.0f);
    EXPECT_EQ(zero.y, 0.0f);
    EXPECT_EQ(zero.z, 0.0f);
    miVector w = {0.0f, -2.0f, 0.0f};
    mi_vector_normalize_d(&w);
    EXPECT_FLOAT_EQ(w.y, -1.0f);

    mi_vector_min(&r, &a, &b);
    EXPECT_FLOAT_EQ(r.x, 1.0f);
    EXPECT_FLOAT_EQ(r.y, -5.0f);
    EXPECT_FLOAT_EQ(r.z, 3.0f);
    mi_vector_max(&r, &a, &b);
    EXPECT_FLOAT_EQ(r.x, 4.0f);
    EXPECT_FLOAT_EQ(r.y, 2.0f);
    EXPECT_FLOAT_EQ(r.z, 6.0f);

    const miVector ex = {1, 0, 0}, ey = {0, 1, 0}, ez = {0, 0, 1};
    EXPECT_FLOAT_EQ(mi_vector_det(&ex, &ey, &ez), 1.0f);
    EXPECT_FLOAT_EQ(mi_vector_det(&ey, &ex, &ez), -1.0f);
    EXPECT_FLOAT_EQ(mi_vector_dist(&a, &b), std::sqrt(9.0f + 49.0f + 9.0f));
}

TEST(AbiMacros, MatrixCopyAndNull)
{
    miMatrix m, n;
    for (int i = 0; i < 16; ++i)
        m[i] = static_cast<miScalar>(i);
    mi_matrix_copy(n, m);  // destination first
    for (int i = 0; i < 16; ++i)
        EXPECT_EQ(n[i], static_cast<miScalar>(i));
    mi_matrix_null(n);
    for (int i = 0; i < 16; ++i)
        EXPECT_EQ(n[i], 0.0f);
    EXPECT_EQ(m[12], 12.0f);  // translation lives in elements 12..14
}

}  // namespace

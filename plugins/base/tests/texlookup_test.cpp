// Texture and environment lookups (plugins/base/src/texlookup.c): mib_texture_lookup,
// lookup2, filter_lookup, filter_lookup_2, mib_lookup_background, spherical, cube1, cube6,
// cylindrical.
//
// Every lookup here goes to a SHADER texture (`color texture "t" "shader" (...)`; image files
// are in teximage_test.cpp), whose coordinate is the lookup coordinate: mib_texture_vector select -11 reads state->tex, which mi_lookup_color_texture
// sets for a shader texture. The textures:
//   "chkt"   checkerboard, xsize 0.5, ysize 0.4, zsize 0.5, color<x><y><z> = (x, y, z, 1):
//            a result names the quadrant (bit x = u >= 0.5, bit y = v >= 0.4)
//   "ramp_u" grey cos(pi u)   (mib_texture_wave of the coordinate halved by mib_texture_remap)
//   "ramp_v" grey cos(pi v)   so an exact coordinate in [0, 1] can be checked
//   "f0".."f5" constant grey 10 .. 15 (mib_texture_wave offset only)
// Expected coordinates follow texlookup.c's head comment.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/host/shader_bench.h"

namespace {

using mirage::ShaderBench;

const double kPi = 3.141592653589793;

const std::string kPrelude = R"(
    link "base.so"
    $include <base.mi>
    shader "lookup_coord" "mib_texture_vector" ("select" -11)
    color texture "chkt" "mib_texture_checkerboard" ("coord" = "lookup_coord",
        "xsize" 0.5, "ysize" 0.4, "zsize" 0.5,
        "color000" 0 0 0 1, "color001" 0 0 1 1, "color010" 0 1 0 1, "color011" 0 1 1 1,
        "color100" 1 0 0 1, "color101" 1 0 1 1, "color110" 1 1 0 1, "color111" 1 1 1 1)
    shader "half" "mib_texture_remap" ("input" = "lookup_coord",
        "transform" 0.5 0 0 0  0 0.5 0 0  0 0 1 0  0 0 0 1)
    color texture "ramp_u" "mib_texture_wave" ("coord" = "half", "amplitude_x" 1)
    color texture "ramp_v" "mib_texture_wave" ("coord" = "half", "amplitude_y" 1)
    color texture "f0" "mib_texture_wave" ("offset" 10)
    color texture "f1" "mib_texture_wave" ("offset" 11)
    color texture "f2" "mib_texture_wave" ("offset" 12)
    color texture "f3" "mib_texture_wave" ("offset" 13)
    color texture "f4" "mib_texture_wave" ("offset" 14)
    color texture "f5" "mib_texture_wave" ("offset" 15)
)";

#define LOAD(bench, text) \
    ASSERT_TRUE((bench).load(kPrelude + (text))) << (bench).diagnostics()

void expect_color(const miColor& c, double r, double g, double b, double a, const char* what,
                  double tol = 1e-5) {
    EXPECT_NEAR(c.r, r, tol) << what << " r";
    EXPECT_NEAR(c.g, g, tol) << what << " g";
    EXPECT_NEAR(c.b, b, tol) << what << " b";
    EXPECT_NEAR(c.a, a, tol) << what << " a";
}

// The value "ramp_u" / "ramp_v" returns for a coordinate x.
double ramp(double x) { return std::cos(kPi * x); }

miState& standard_hit(ShaderBench& bench) {
    return bench.hit({0, 0, -5}, {0, 0, 1}, {0, 0, 0});
}

struct Call {
    miBoolean ok;
    miColor c;
};

Call call(ShaderBench& bench, const char* name, miShader_type type = miSHADER_TEXTURE) {
    Call r = {miFALSE, {-1, -1, -1, -1}};
    r.ok = bench.call_shader(bench.tag(name), &r.c, type);
    return r;
}

miColor ok_color(ShaderBench& bench, const char* name, miShader_type type = miSHADER_TEXTURE) {
    Call r = call(bench, name, type);
    EXPECT_TRUE(r.ok) << name;
    return r.c;
}

TEST(BaseTexlookup, ShaderTexturePrecondition) {
    ShaderBench bench;
    LOAD(bench, "");
    miState& s = standard_hit(bench);
    miColor c;
    miVector coord = {0.75f, 0.25f, 0};
    ASSERT_TRUE(mi_lookup_color_texture(&c, &s, bench.tag("chkt"), &coord));
    expect_color(c, 1, 0, 0, 1, "chkt at (0.75, 0.25)");
    standard_hit(bench);
    coord = {0.3f, 0.8f, 0};
    ASSERT_TRUE(mi_lookup_color_texture(&c, &s, bench.tag("ramp_v"), &coord));
    EXPECT_NEAR(c.r, ramp(0.8), 1e-5) << "ramp_v at v = 0.8";
}

TEST(BaseTexlookup, TextureLookup) {
    ShaderBench bench;
    LOAD(bench, R"(
        shader "lk"     "mib_texture_lookup" ("tex" "chkt", "coord" 0.75 0.25 0)
        shader "lk_y"   "mib_texture_lookup" ("tex" "chkt", "coord" 0.25 0.5 0)
        shader "lk_out" "mib_texture_lookup" ("tex" "chkt", "coord" 1.5 0.25 0)
        shader "lk_neg" "mib_texture_lookup" ("tex" "chkt", "coord" 0.5 -0.01 0)
        shader "lk_one" "mib_texture_lookup" ("tex" "chkt", "coord" 0.5 1 0)
        shader "lk_nul" "mib_texture_lookup" ("coord" 0.5 0.5 0)
        shader "vec"    "mib_texture_vector" ("select" 0)
        shader "lk_con" "mib_texture_lookup" ("tex" "ramp_u", "coord" = "vec")
    )");
    standard_hit(bench);
    expect_color(ok_color(bench, "lk"), 1, 0, 0, 1, "(0.75, 0.25): color100");
    standard_hit(bench);
    expect_color(ok_color(bench, "lk_y"), 0, 1, 0, 1, "(0.25, 0.5): color010");
    // Outside [0, 1): black and miFALSE, without a lookup.
    for (const char* name : {"lk_out", "lk_neg", "lk_one", "lk_nul"}) {
        standard_hit(bench);
        Call r = call(bench, name);
        EXPECT_FALSE(r.ok) << name;
        expect_color(r.c, 0, 0, 0, 0, name);
    }
    // A connected coordinate.
    miState& s = standard_hit(bench);
    s.tex_list[0] = {0.3f, 0.9f, 0};
    EXPECT_NEAR(ok_color(bench, "lk_con").r, ramp(0.3), 1e-5);
}

TEST(BaseTexlookup, TextureLookup2) {
    ShaderBench bench;
    LOAD(bench, R"(
        shader "lk2"   "mib_texture_lookup2" ("tex" "chkt", "factor" 2)
        shader "lk2_1" "mib_texture_lookup2" ("tex" "chkt")
        shader "lk2_u" "mib_texture_lookup2" ("tex" "ramp_u", "factor" 0.5)
    )");
    // tex_list[0] = (0.3, 0.1) * 2 = (0.6, 0.2): color100; factor 0 = 1: (0.3, 0.1): color000.
    miState& s = standard_hit(bench);
    s.tex_list[0] = {0.3f, 0.1f, 0};
    expect_color(ok_color(bench, "lk2"), 1, 0, 0, 1, "factor 2");
    standard_hit(bench);
    s.tex_list[0] = {0.3f, 0.1f, 0};
    expect_color(ok_color(bench, "lk2_1"), 0, 0, 0, 1, "factor 0");
    // (0.9, 0) * 0.5 = 0.45: ramp(0.45).
    standard_hit(bench);
    s.tex_list[0] = {0.9f, 0, 0};
    EXPECT_NEAR(ok_color(bench, "lk2_u").r, ramp(0.45), 1e-5);
}

TEST(BaseTexlookup, FilterLookupsFallBackToPlainLookups) {
    ShaderBench bench;
    LOAD(bench, R"(
        shader "fl" "mib_texture_filter_lookup" ("tex" "chkt", "coord" 0.25 0.75 0,
            "eccmax" 20, "maxminor" 16, "bilinear" on)
        shader "fl2" "mib_texture_filter_lookup_2" ("tex" "chkt", "coord" 0.3 0.1 0,
            "repeat" 2 2 1)
        shader "fl2b" "mib_texture_filter_lookup_2" ("tex" "chkt", "coord" 0.8 0.1 0,
            "repeat" 2 2 1)
        shader "fl2alt" "mib_texture_filter_lookup_2" ("tex" "chkt", "coord" 0.8 0.1 0,
            "repeat" 2 2 1, "alt_x" on)
        shader "fl2xf" "mib_texture_filter_lookup_2" ("tex" "ramp_u", "coord" 0.2 0.5 0,
            "transform" 2 0 0 0  0 2 0 0  0 0 1 0  0.1 0 0 1)
        shader "fl2crop" "mib_texture_filter_lookup_2" ("tex" "ramp_u", "coord" 0.5 0.5 0,
            "min" 0.2 0 0, "max" 0.6 0 0)
    )");
    standard_hit(bench);
    expect_color(ok_color(bench, "fl"), 0, 1, 0, 1, "filter_lookup (0.25, 0.75): color010");
    // repeat 2: (0.3, 0.1) -> (0.6, 0.2): color100.
    standard_hit(bench);
    expect_color(ok_color(bench, "fl2"), 1, 0, 0, 1, "repeat");
    // (0.8, 0.1) -> x = frac 1.6 = 0.6 (color100), with alt_x the odd copy runs back: 0.4.
    standard_hit(bench);
    expect_color(ok_color(bench, "fl2b"), 1, 0, 0, 1, "repeat, second copy");
    standard_hit(bench);
    expect_color(ok_color(bench, "fl2alt"), 0, 0, 0, 1, "alternate");
    // transform: 0.2 * 2 + 0.1 = 0.5.
    standard_hit(bench);
    EXPECT_NEAR(ok_color(bench, "fl2xf").r, ramp(0.5), 1e-5);
    // crop to [0.2, 0.6): 0.2 + 0.5 * 0.4 = 0.4.
    standard_hit(bench);
    EXPECT_NEAR(ok_color(bench, "fl2crop").r, ramp(0.4), 1e-5);
}

TEST(BaseTexlookup, Background) {
    ShaderBench bench;
    LOAD(bench, R"(
        shader "bg"   "mib_lookup_background" ("tex" "chkt")
        shader "bgz"  "mib_lookup_background" ("tex" "chkt", "zoom" 4 4 0)
        shader "bgp"  "mib_lookup_background" ("tex" "chkt", "pan" 0.25 0 0)
        shader "bgpb" "mib_lookup_background" ("tex" "chkt", "pan" 0.8 0 0)
        shader "bgpt" "mib_lookup_background" ("tex" "chkt", "pan" 0.8 0 0, "torus_u" on)
        shader "bgy"  "mib_lookup_background" ("tex" "chkt", "pan" 0 0.5 0)
        shader "bgyt" "mib_lookup_background" ("tex" "chkt", "pan" 0 0.5 0, "torus_v" on)
        shader "bgu"  "mib_lookup_background" ("tex" "ramp_u", "zoom" 2 0 0, "pan" 0.1 0 0)
    )");
    // Places the sample at the screen position (sx, sy) (fractions of the resolution).
    auto screen = [&](double sx, double sy) {
        miState& s = standard_hit(bench);
        EXPECT_NE(s.camera, nullptr);
        s.raster_x = static_cast<float>(sx * s.camera->x_resolution);
        s.raster_y = static_cast<float>(sy * s.camera->y_resolution);
    };
    // zoom 1, pan 0: (u, v) = the screen position. (0.7, 0.2): color100.
    screen(0.7, 0.2);
    expect_color(ok_color(bench, "bg", miSHADER_ENVIRONMENT), 1, 0, 0, 1, "plain");
    // zoom 4 about the centre: (0.3, 0.3) -> (0.45, 0.45): color010 (unzoomed: color000).
    screen(0.3, 0.3);
    expect_color(ok_color(bench, "bg", miSHADER_ENVIRONMENT), 0, 0, 0, 1, "(0.3, 0.3)");
    screen(0.3, 0.3);
    expect_color(ok_color(bench, "bgz", miSHADER_ENVIRONMENT), 0, 1, 0, 1, "zoom 4");
    // pan 0.25: u = 0.7 - 0.25 = 0.45: color000.
    screen(0.7, 0.2);
    expect_color(ok_color(bench, "bgp", miSHADER_ENVIRONMENT), 0, 0, 0, 1, "pan 0.25");
    // pan 0.8: u = -0.1, outside: transparent black (miTRUE); torus_u: 0.9: color100.
    screen(0.7, 0.2);
    Call r = call(bench, "bgpb", miSHADER_ENVIRONMENT);
    EXPECT_TRUE(r.ok);
    expect_color(r.c, 0, 0, 0, 0, "pan 0.8, outside");
    screen(0.7, 0.2);
    expect_color(ok_color(bench, "bgpt", miSHADER_ENVIRONMENT), 1, 0, 0, 1, "pan 0.8, torus");
    // pan.y 0.5: v = 0.2 - 0.5 = -0.3: black; torus_v: 0.7: color110.
    screen(0.7, 0.2);
    r = call(bench, "bgy", miSHADER_ENVIRONMENT);
    EXPECT_TRUE(r.ok);
    expect_color(r.c, 0, 0, 0, 0, "pan y, outside");
    screen(0.7, 0.2);
    expect_color(ok_color(bench, "bgyt", miSHADER_ENVIRONMENT), 1, 1, 0, 1, "pan y, torus");
    // zoom 2, pan 0.1: u = (0.8 - 0.1 - 0.5) / 2 + 0.5 = 0.6.
    screen(0.8, 0.5);
    EXPECT_NEAR(ok_color(bench, "bgu", miSHADER_ENVIRONMENT).r, ramp(0.6), 1e-5);
}

TEST(BaseTexlookup, Spherical) {
    ShaderBench bench;
    LOAD(bench, R"(
        shader "px"  "mib_lookup_spherical" ("dir" 1 0 0, "tex" "chkt")
        shader "mx"  "mib_lookup_spherical" ("dir" -1 0 0.2, "tex" "chkt")
        shader "my"  "mib_lookup_spherical" ("dir" 0 -1 0, "tex" "chkt")
        shader "py"  "mib_lookup_spherical" ("dir" 0 1 0.1, "tex" "chkt")
        shader "r2"  "mib_lookup_spherical" ("dir" 1 0 0, "rotate" 2, "tex" "chkt")
        shader "r4"  "mib_lookup_spherical" ("dir" 1 0 0, "rotate" 4, "tex" "chkt")
        shader "ray" "mib_lookup_spherical" ("tex" "chkt")
        shader "su"  "mib_lookup_spherical" ("dir" 0.3 0.4 -0.5, "tex" "ramp_u")
        shader "sv"  "mib_lookup_spherical" ("dir" 0.3 0.4 -0.5, "tex" "ramp_v")
    )");
    auto env = [&](const char* name) {
        standard_hit(bench);
        return ok_color(bench, name, miSHADER_ENVIRONMENT);
    };
    // u = frac(atan2(-z, x) / 2pi + rotate / 2pi), v = acos(-y) / pi.
    // (1, 0, 0): (0, 0.5): color010.
    expect_color(env("px"), 0, 1, 0, 1, "+x");
    // (-1, 0, 0.2): u = atan2(-0.2, -1) / 2pi + 1 = 0.5314, v = 0.5: color110.
    expect_color(env("mx"), 1, 1, 0, 1, "-x");
    // (0, -1, 0): v = 0: color000.  (0, 1, 0.1): u = 0.75, v = 0.968: color110.
    expect_color(env("my"), 0, 0, 0, 1, "-y");
    expect_color(env("py"), 1, 1, 0, 1, "+y");
    // rotate 2 rad: u = 2 / 2pi = 0.318 (color010); 4 rad: 0.637 (color110).
    expect_color(env("r2"), 0, 1, 0, 1, "rotate 2");
    expect_color(env("r4"), 1, 1, 0, 1, "rotate 4");
    // Null dir: the ray direction in world space.
    miState& s = standard_hit(bench);
    s.dir = {-0.98058068f, 0, 0.19611614f};  // (-1, 0, 0.2) normalised
    miVector w;
    mi_vector_to_world(&s, &w, &s.dir);
    Call r = call(bench, "ray", miSHADER_ENVIRONMENT);
    ASSERT_TRUE(r.ok);
    if (std::fabs(w.x - s.dir.x) < 1e-6 && std::fabs(w.z - s.dir.z) < 1e-6)
        expect_color(r.c, 1, 1, 0, 1, "ray direction");
    // Exact coordinates for (0.3, 0.4, -0.5), |d| = sqrt(0.5):
    //   u = atan2(0.5, 0.3) / 2pi = 1.0303768 / 2pi = 0.1639896
    //   v = acos(-0.4 / 0.7071068) / pi = acos(-0.5656854) / pi = 0.6913883
    EXPECT_NEAR(env("su").r, ramp(0.1639896), 1e-5);
    EXPECT_NEAR(env("sv").r, ramp(0.6913883), 1e-5);
}

TEST(BaseTexlookup, Cube6) {
    ShaderBench bench;
    LOAD(bench, R"(
        shader "c_px" "mib_lookup_cube6" ("dir" 1 0.2 0.1,
            "tex_mx" "f0", "tex_px" "f1", "tex_my" "f2", "tex_py" "f3", "tex_mz" "f4", "tex_pz" "f5")
        shader "c_mx" "mib_lookup_cube6" ("dir" -1 0.3 0,
            "tex_mx" "f0", "tex_px" "f1", "tex_my" "f2", "tex_py" "f3", "tex_mz" "f4", "tex_pz" "f5")
        shader "c_my" "mib_lookup_cube6" ("dir" 0 -1 0.5,
            "tex_mx" "f0", "tex_px" "f1", "tex_my" "f2", "tex_py" "f3", "tex_mz" "f4", "tex_pz" "f5")
        shader "c_py" "mib_lookup_cube6" ("dir" 0.2 1 0,
            "tex_mx" "f0", "tex_px" "f1", "tex_my" "f2", "tex_py" "f3", "tex_mz" "f4", "tex_pz" "f5")
        shader "c_mz" "mib_lookup_cube6" ("dir" 0 0 -1,
            "tex_mx" "f0", "tex_px" "f1", "tex_my" "f2", "tex_py" "f3", "tex_mz" "f4", "tex_pz" "f5")
        shader "c_pz" "mib_lookup_cube6" ("dir" 0.1 0.2 1,
            "tex_mx" "f0", "tex_px" "f1", "tex_my" "f2", "tex_py" "f3", "tex_mz" "f4", "tex_pz" "f5")
        shader "u_px" "mib_lookup_cube6" ("dir" 1 0.2 0.1, "tex_px" "ramp_u")
        shader "v_px" "mib_lookup_cube6" ("dir" 1 0.2 0.1, "tex_px" "ramp_v")
        shader "u_my" "mib_lookup_cube6" ("dir" 0.1 -1 0.2, "tex_my" "ramp_u")
        shader "v_my" "mib_lookup_cube6" ("dir" 0.1 -1 0.2, "tex_my" "ramp_v")
        shader "u_pz" "mib_lookup_cube6" ("dir" 0.1 0.2 1, "tex_pz" "ramp_u")
        shader "v_pz" "mib_lookup_cube6" ("dir" 0.1 0.2 1, "tex_pz" "ramp_v")
    )");
    auto env = [&](const char* name) {
        standard_hit(bench);
        return ok_color(bench, name, miSHADER_ENVIRONMENT);
    };
    // The exit face picks the texture: f0 .. f5 = -x, +x, -y, +y, -z, +z = 10 .. 15.
    EXPECT_NEAR(env("c_mx").r, 10, 1e-5);
    EXPECT_NEAR(env("c_px").r, 11, 1e-5);
    EXPECT_NEAR(env("c_my").r, 12, 1e-5);
    EXPECT_NEAR(env("c_py").r, 13, 1e-5);
    EXPECT_NEAR(env("c_mz").r, 14, 1e-5);
    EXPECT_NEAR(env("c_pz").r, 15, 1e-5);
    // Face coordinates, unit cube seen from its centre (size 0):
    //   (1, 0.2, 0.1) exits +x at (0.5, 0.1, 0.05): s = z + 0.5 = 0.55, t = y + 0.5 = 0.6
    //   (0.1, -1, 0.2) exits -y at (0.05, -0.5, 0.1): s = x + 0.5 = 0.55, t = -z + 0.5 = 0.4
    //   (0.1, 0.2, 1) exits +z at (0.05, 0.1, 0.5): s = -x + 0.5 = 0.45, t = y + 0.5 = 0.6
    EXPECT_NEAR(env("u_px").r, ramp(0.55), 1e-5);
    EXPECT_NEAR(env("v_px").r, ramp(0.6), 1e-5);
    EXPECT_NEAR(env("u_my").r, ramp(0.55), 1e-5);
    EXPECT_NEAR(env("v_my").r, ramp(0.4), 1e-5);
    EXPECT_NEAR(env("u_pz").r, ramp(0.45), 1e-5);
    EXPECT_NEAR(env("v_pz").r, ramp(0.6), 1e-5);
}

TEST(BaseTexlookup, Cube1) {
    ShaderBench bench;
    LOAD(bench, R"(
        shader "u_px" "mib_lookup_cube1" ("dir" 1 0.2 0.1, "tex" "ramp_u")
        shader "v_px" "mib_lookup_cube1" ("dir" 1 0.2 0.1, "tex" "ramp_v")
        shader "v_mz" "mib_lookup_cube1" ("dir" 0 0 -1, "tex" "ramp_v")
        shader "v_mx" "mib_lookup_cube1" ("dir" -1 0 0, "tex" "ramp_v")
        shader "v_pz" "mib_lookup_cube1" ("dir" 0 0 1, "tex" "ramp_v")
        shader "v_box" "mib_lookup_cube1" ("point" 0.25 0 0, "dir" 1 0.5 0, "size" 1 1 1,
            "tex" "ramp_v")
        shader "v_inf" "mib_lookup_cube1" ("point" 0.25 0 0, "dir" 1 0.5 0, "tex" "ramp_v")
    )");
    auto env = [&](const char* name) {
        standard_hit(bench);
        return ok_color(bench, name, miSHADER_ENVIRONMENT).r;
    };
    // Faces stacked top to bottom -x, +x, -y, +y, -z, +z: face k at v = (5 - k + t) / 6.
    // +x (k = 1), s = 0.55, t = 0.6: u = 0.55, v = 4.6 / 6 = 0.7666667.
    EXPECT_NEAR(env("u_px"), ramp(0.55), 1e-5);
    EXPECT_NEAR(env("v_px"), ramp(4.6 / 6), 1e-5);
    // -z (k = 4), t = 0.5: v = 1.5 / 6 = 0.25.  -x (k = 0): 5.5 / 6.  +z (k = 5): 0.5 / 6.
    EXPECT_NEAR(env("v_mz"), ramp(0.25), 1e-5);
    EXPECT_NEAR(env("v_mx"), ramp(5.5 / 6), 1e-5);
    EXPECT_NEAR(env("v_pz"), ramp(0.5 / 6), 1e-5);
    // A box of size 1 seen from (0.25, 0, 0) along (1, 0.5, 0): the +x plane at distance
    // 0.25 / 1 is nearer than the +y plane (0.5 / 0.5 = 1); exit (0.5, 0.125, 0):
    // t = 0.625, v = 4.625 / 6. Size 0 ignores the point: exit (0.5, 0.25, 0), v = 4.75 / 6.
    EXPECT_NEAR(env("v_box"), ramp(4.625 / 6), 1e-5);
    EXPECT_NEAR(env("v_inf"), ramp(4.75 / 6), 1e-5);
}

TEST(BaseTexlookup, Cylindrical) {
    ShaderBench bench;
    LOAD(bench, R"(
        shader "cu" "mib_lookup_cylindrical" ("tex" "ramp_u")
        shader "cv" "mib_lookup_cylindrical" ("tex" "ramp_v")
        shader "part" "mib_lookup_cylindrical" ("begin" 0, "end" 1, "tex" "ramp_u")
        shader "moved" "mib_lookup_cylindrical" ("tex" "ramp_v",
            "xform" 1 0 0 0  0 1 0 0  0 0 1 0  0 0 0.8 1)
    )");
    // Rays from the origin (the bench camera; internal space assumed = world space here).
    auto ray = [&](const char* name, double x, double y, double z) {
        miState& s = standard_hit(bench);
        const double len = std::sqrt(x * x + y * y + z * z);
        s.org = {0, 0, 0};
        s.dir = {static_cast<float>(x / len), static_cast<float>(y / len),
                 static_cast<float>(z / len)};
        return call(bench, name, miSHADER_ENVIRONMENT);
    };
    // (0, 1, 0.5) hits x^2 + y^2 = 1 at (0, 1, 0.5): angle pi/2 -> u = 0.25, v = 0.75.
    Call r = ray("cu", 0, 1, 0.5);
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(r.c.r, ramp(0.25), 1e-5);
    r = ray("cv", 0, 1, 0.5);
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(r.c.r, ramp(0.75), 1e-5);
    // (-1, 0, 0): angle pi -> u = 0.5; (1, 0, 0): v = 0.5.
    r = ray("cu", -1, 0, 0);
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(r.c.r, ramp(0.5), 1e-5);
    // Along the axis or out through a cap: no hit.
    r = ray("cu", 0, 0, -1);
    EXPECT_FALSE(r.ok);
    expect_color(r.c, 0, 0, 0, 0, "along the axis");
    r = ray("cu", 0.1, 0, 1);
    EXPECT_FALSE(r.ok) << "through the cap";
    // begin 0, end 1 rad: angle pi/2 = 1.57 is cut away; atan(0.5) = 0.4636 is kept
    // (u = 0.4636476 / 2pi = 0.0737918).
    r = ray("part", 0, 1, 0.5);
    EXPECT_FALSE(r.ok) << "outside the angular range";
    r = ray("part", 1, 0.5, 0);
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(r.c.r, ramp(0.0737918), 1e-5);
    // xform translates by (0, 0, 0.8): (0, 1, 0.5) now meets z = 1.3, beyond the end;
    // (1, 0, 0) meets z = 0.8 -> v = 0.9.
    r = ray("moved", 0, 1, 0.5);
    EXPECT_FALSE(r.ok) << "moved cylinder";
    r = ray("moved", 1, 0, 0);
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(r.c.r, ramp(0.9), 1e-5);
}

}  // namespace

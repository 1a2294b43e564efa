// Procedural textures (plugins/base/src/texproc.c): mib_texture_checkerboard, polkadot,
// polkasphere, turbulence, wave. Expected values come from the formulas in texproc.c's head
// comment; the coordinate is fed through mib_texture_vector (select 0) so one shader can be
// probed at many points (each probe starts a new shading point with mtk_hit()).
// The shaders are called through the C shader test kit (mirage_testkit.h), as an author would.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mirage_testkit.h"

namespace {

// One test's kit (mirage_testkit.h, the C API shader authors use), freed at the end of the test.
struct Kit {
    mtk_kit* k = mtk_new();
    Kit() = default;
    Kit(const Kit&) = delete;
    Kit& operator=(const Kit&) = delete;
    ~Kit() { mtk_free(k); }
    operator mtk_kit*() const { return k; }
};

const std::string kPrelude = "link \"base.so\"\n$include <base.mi>\n"
                             "shader \"uvw\" \"mib_texture_vector\" (\"select\" 0)\n";

#define LOAD(kit, text) \
    ASSERT_TRUE(mtk_load((kit), (kPrelude + (text)).c_str())) << mtk_diagnostics(kit)

void expect_color(const miColor& c, double r, double g, double b, double a, const char* what,
                  double tol = 1e-5) {
    EXPECT_NEAR(c.r, r, tol) << what << " r";
    EXPECT_NEAR(c.g, g, tol) << what << " g";
    EXPECT_NEAR(c.b, b, tol) << what << " b";
    EXPECT_NEAR(c.a, a, tol) << what << " a";
}

// Starts a shading point whose texture space 0 is (x, y, z).
miState& at(mtk_kit* kit, float x, float y, float z) {
    miState& s = *mtk_hit(kit, {0, 0, -5}, {0, 0, 1}, {0, 0, 0});
    mtk_set_texture(kit, 0, {x, y, z});
    return s;
}

miColor color_at(mtk_kit* kit, const char* name, float x, float y, float z) {
    at(kit, x, y, z);
    miColor c = {-1, -1, -1, -1};
    EXPECT_TRUE(mtk_call(kit, name, &c, miSHADER_TEXTURE)) << name;
    return c;
}

miScalar scalar_at(mtk_kit* kit, const char* name, float x, float y, float z) {
    at(kit, x, y, z);
    miScalar v = -1;
    EXPECT_TRUE(mtk_call(kit, name, &v, miSHADER_TEXTURE)) << name;
    return v;
}

// color<x><y><z> = (x, y, z, 0.5) for every corner, so a result names its box.
const char* kCheckerColors = R"mi(
    "color000" 0 0 0 0.5, "color001" 0 0 1 0.5, "color010" 0 1 0 0.5, "color011" 0 1 1 0.5,
    "color100" 1 0 0 0.5, "color101" 1 0 1 0.5, "color110" 1 1 0 0.5, "color111" 1 1 1 0.5)
)mi";

TEST(BaseTexproc, Checkerboard) {
    Kit kit;
    LOAD(kit, std::string(R"(
        shader "chk" "mib_texture_checkerboard" ("coord" = "uvw",
            "xsize" 0.5, "ysize" 0.5, "zsize" 0.5,)") + kCheckerColors + R"(
        shader "stripes" "mib_texture_checkerboard" ("coord" = "uvw",
            "xsize" 0.25, "ysize" 1, "zsize" 0,)" + kCheckerColors);
    // bit = frac(c) < size ? 0 : 1 per axis; the colour is color<bx><by><bz>.
    expect_color(color_at(kit, "chk", 0.25f, 0.75f, 0.25f), 0, 1, 0, 0.5, "(.25 .75 .25)");
    expect_color(color_at(kit, "chk", 0.75f, 0.25f, 0.75f), 1, 0, 1, 0.5, "(.75 .25 .75)");
    expect_color(color_at(kit, "chk", 0.1f, 0.1f, 0.1f), 0, 0, 0, 0.5, "(.1 .1 .1)");
    // Periodic: frac(1.75) = 0.75, frac(-0.25) = 0.75, 0.6 -> all bits 1.
    expect_color(color_at(kit, "chk", 1.75f, -0.25f, 0.6f), 1, 1, 1, 0.5, "periodic");
    // Exactly at the boundary the second part starts: frac = 0.5 is not < 0.5.
    expect_color(color_at(kit, "chk", 0.5f, 0.0f, 0.0f), 1, 0, 0, 0.5, "boundary");
    // Sizes 0.25 / 1 / 0: x bit from 0.25, y always 0 (< 1), z always 1 (never < 0).
    expect_color(color_at(kit, "stripes", 0.2f, 0.9f, 0.0f), 0, 0, 1, 0.5, "stripes 0.2");
    expect_color(color_at(kit, "stripes", 0.3f, 0.1f, 0.9f), 1, 0, 1, 0.5, "stripes 0.3");
}

TEST(BaseTexproc, PolkadotAndPolkasphere) {
    Kit kit;
    LOAD(kit, R"(
        shader "dot" "mib_texture_polkadot" ("coord" = "uvw", "radius" 0.3,
            "fgcolor" 1 0 0 1, "bgcolor" 0 0 1 1)
        shader "sph" "mib_texture_polkasphere" ("coord" = "uvw", "radius" 0.3,
            "fgcolor" 1 0 0 1, "bgcolor" 0 0 1 1)
        shader "none" "mib_texture_polkadot" ("coord" = "uvw",
            "fgcolor" 1 0 0 1, "bgcolor" 0 0 1 1)
    )");
    // Distance from (frac x, frac y) to (0.5, 0.5) < 0.3 -> fgcolor.
    expect_color(color_at(kit, "dot", 0.5f, 0.5f, 0.9f), 1, 0, 0, 1, "dot centre");
    expect_color(color_at(kit, "dot", 0.75f, 0.5f, 0.0f), 1, 0, 0, 1, "dot d = 0.25");
    expect_color(color_at(kit, "dot", 1.75f, -0.5f, 0.0f), 1, 0, 0, 1, "dot periodic");
    // d = 0.4 * sqrt 2 = 0.566 and d = 0.35 are outside.
    expect_color(color_at(kit, "dot", 0.1f, 0.1f, 0.0f), 0, 0, 1, 1, "dot corner");
    expect_color(color_at(kit, "dot", 0.5f, 0.85f, 0.0f), 0, 0, 1, 1, "dot d = 0.35");
    // The sphere also counts z: (0.5, 0.5, 0.1) is 0.4 from the centre (0.5, 0.5, 0.5), the
    // dot ignores z (d = 0) above.
    expect_color(color_at(kit, "sph", 0.5f, 0.5f, 0.1f), 0, 0, 1, 1, "sphere d = 0.4");
    expect_color(color_at(kit, "sph", 0.6f, 0.4f, 0.6f), 1, 0, 0, 1, "sphere d = 0.17");
    expect_color(color_at(kit, "dot", 0.5f, 0.5f, 0.1f), 1, 0, 0, 1, "dot ignores z");
    // radius 0: no dots.
    expect_color(color_at(kit, "none", 0.5f, 0.5f, 0.5f), 0, 0, 1, 1, "radius 0");
}

// Reference turbulence: strength * sum_i |noise(2^i * spacing * p)| / 2^(i * power), computed
// with the host's mi_noise_3d (the test checks the octave sum, defaults and polar mode, not
// the host's noise).
double turbulence(miVector p, double spacing, double strength, double power, int iterations) {
    double sum = 0, freq = 1;
    for (int i = 0; i < iterations; i++) {
        miVector q = {static_cast<float>(p.x * spacing * freq),
                      static_cast<float>(p.y * spacing * freq),
                      static_cast<float>(p.z * spacing * freq)};
        sum += std::fabs(mi_noise_3d(&q)) / std::pow(freq, power);
        freq *= 2;
    }
    return strength * sum;
}

TEST(BaseTexproc, Turbulence) {
    Kit kit;
    LOAD(kit, R"(
        shader "t1" "mib_texture_turbulence" ("coord" = "uvw", "spacing" 3, "strength" 2,
            "power" 1, "iteration" 1)
        shader "t3" "mib_texture_turbulence" ("coord" = "uvw", "spacing" 0.5, "strength" 0.75,
            "power" 2, "iteration" 3)
        shader "tdef" "mib_texture_turbulence" ("coord" = "uvw")
        shader "tmax" "mib_texture_turbulence" ("coord" = "uvw", "iteration" 20)
        shader "tcyl" "mib_texture_turbulence" ("coord" = "uvw", "polar_dim" 2)
        shader "tsph" "mib_texture_turbulence" ("coord" = "uvw", "polar_dim" 3)
    )");
    const miVector p = {0.37f, 1.21f, -0.63f};
    mtk_hit(kit, {0, 0, -5}, {0, 0, 1}, {0, 0, 0});  // a host thread for mi_noise_3d
    EXPECT_NEAR(scalar_at(kit, "t1", p.x, p.y, p.z), turbulence(p, 3, 2, 1, 1), 1e-5);
    EXPECT_NEAR(scalar_at(kit, "t3", p.x, p.y, p.z), turbulence(p, 0.5, 0.75, 2, 3), 1e-5);
    // All zero: spacing 1, strength 1, power 1, iteration 2.
    EXPECT_NEAR(scalar_at(kit, "tdef", p.x, p.y, p.z), turbulence(p, 1, 1, 1, 2), 1e-5);
    // iteration is clamped to 8.
    EXPECT_NEAR(scalar_at(kit, "tmax", p.x, p.y, p.z), turbulence(p, 1, 1, 1, 8), 1e-5);
    // polar_dim 2: (x, y, z) -> (sqrt(x^2 + y^2), 0, z): (3, 4, 0.5) equals (5, 0, 0.5) and
    // (0, -5, 0.5).
    const miVector cyl = {5, 0, 0.5f};
    EXPECT_NEAR(scalar_at(kit, "tcyl", 3, 4, 0.5f), turbulence(cyl, 1, 1, 1, 2), 1e-5);
    EXPECT_NEAR(scalar_at(kit, "tcyl", 0, -5, 0.5f), turbulence(cyl, 1, 1, 1, 2), 1e-5);
    // polar_dim 3: (|p|, 0, 0): (1, 2, 2) equals (3, 0, 0).
    const miVector sph = {3, 0, 0};
    EXPECT_NEAR(scalar_at(kit, "tsph", 1, 2, 2), turbulence(sph, 1, 1, 1, 2), 1e-5);
    // Turbulence is a sum of absolute values: never negative.
    for (int i = 0; i < 16; i++) {
        const float fi = static_cast<float>(i);
        const float x = 0.173f * fi, y = 0.291f * fi - 1, z = 0.05f * fi * fi;
        EXPECT_GE(scalar_at(kit, "tdef", x, y, z), 0.0f) << i;
    }
}

TEST(BaseTexproc, Wave) {
    Kit kit;
    LOAD(kit, R"(
        shader "w" "mib_texture_wave" ("coord" = "uvw", "amplitude_x" 1, "amplitude_y" 0.5,
            "amplitude_z" 0.25, "offset" 2)
        shader "flat" "mib_texture_wave" ("coord" = "uvw", "offset" 0.3)
    )");
    // w = 2 + cos(2 pi x) + 0.5 cos(2 pi y) + 0.25 cos(2 pi z), grey in all four channels.
    // (0, 0.5, 0.25): 2 + 1 - 0.5 + 0 = 2.5
    expect_color(color_at(kit, "w", 0, 0.5f, 0.25f), 2.5, 2.5, 2.5, 2.5, "(0 .5 .25)");
    // (0, 0, 0): the maximum 2 + 1.75 = 3.75; (0.5, 0.5, 0.5): the minimum 2 - 1.75 = 0.25.
    expect_color(color_at(kit, "w", 0, 0, 0), 3.75, 3.75, 3.75, 3.75, "max");
    expect_color(color_at(kit, "w", 0.5f, 1.5f, -0.5f), 0.25, 0.25, 0.25, 0.25, "min");
    // (1/6, 0, 0): 2 + cos(60 deg) + 0.5 + 0.25 = 3.25
    expect_color(color_at(kit, "w", 1.0f / 6, 0, 0), 3.25, 3.25, 3.25, 3.25, "(1/6 0 0)");
    // No amplitudes: the offset.
    expect_color(color_at(kit, "flat", 0.3f, 0.7f, 0.1f), 0.3, 0.3, 0.3, 0.3, "offset only");
}

}  // namespace

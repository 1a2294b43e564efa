// Colour conversion and mixing (plugins/base/src/color.c): mib_color_alpha, average,
// intensity, interpolate, mix, spread. Expected values are derived by hand from the formulas
// in color.c's head comment.
// The shaders are called through the C shader test kit (mirage_testkit.h), as an author would.
#include <gtest/gtest.h>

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

const std::string kPrelude = "link \"base.so\"\n$include <base.mi>\n";

#define LOAD(kit, text) \
    ASSERT_TRUE(mtk_load((kit), (kPrelude + (text)).c_str())) << mtk_diagnostics(kit)

void expect_color(const miColor& c, double r, double g, double b, double a, const char* what,
                  double tol = 1e-5) {
    EXPECT_NEAR(c.r, r, tol) << what << " r";
    EXPECT_NEAR(c.g, g, tol) << what << " g";
    EXPECT_NEAR(c.b, b, tol) << what << " b";
    EXPECT_NEAR(c.a, a, tol) << what << " a";
}

miColor call_color(mtk_kit* kit, const char* name) {
    mtk_hit(kit, {0, 0, -5}, {0, 0, 1}, {0, 0, 0});
    miColor c = {-1, -1, -1, -1};
    EXPECT_TRUE(mtk_call(kit, name, &c, miSHADER_TEXTURE)) << name;
    return c;
}

TEST(BaseColor, ToGrey) {
    Kit kit;
    LOAD(kit, R"(
        shader "alpha" "mib_color_alpha"     ("input" 0.2 0.4 0.6 0.8, "factor" 0.5)
        shader "avg"   "mib_color_average"   ("input" 0.2 0.4 0.6 0.8, "factor" 0.5)
        shader "int"   "mib_color_intensity" ("input" 0.2 0.4 0.6 0.8, "factor" 0.5)
        shader "zero"  "mib_color_average"   ("input" 0.2 0.4 0.6 0.8)
        shader "src"   "mib_color_alpha"     ("input" 0 0 0 0.25, "factor" 2)
        shader "chain" "mib_color_intensity" ("input" = "src", "factor" 1)
    )");
    // alpha: 0.8 * 0.5 = 0.4 in all channels.
    expect_color(call_color(kit, "alpha"), 0.4, 0.4, 0.4, 0.4, "alpha");
    // average: (0.2 + 0.4 + 0.6) / 3 * 0.5 = 0.2.
    expect_color(call_color(kit, "avg"), 0.2, 0.2, 0.2, 0.2, "average");
    // intensity: (0.299 * 0.2 + 0.587 * 0.4 + 0.114 * 0.6) * 0.5
    //          = (0.0598 + 0.2348 + 0.0684) * 0.5 = 0.1815.
    expect_color(call_color(kit, "int"), 0.1815, 0.1815, 0.1815, 0.1815, "intensity");
    // factor 0 (the default): black.
    expect_color(call_color(kit, "zero"), 0, 0, 0, 0, "factor 0");
    // Connected: src = grey 0.5; intensity of grey 0.5 = (0.299 + 0.587 + 0.114) * 0.5 = 0.5.
    expect_color(call_color(kit, "chain"), 0.5, 0.5, 0.5, 0.5, "connected input");
}

TEST(BaseColor, Interpolate) {
    // Three colours at 0, 0.25 (weight_1) and 1: c0 = (0 0 0 0), c1 = (1 1 1 1), c2 = (1 0 0 1).
    const std::string colors =
        "\"num\" 3, \"weight_1\" 0.25, \"color_0\" 0 0 0 0, \"color_1\" 1 1 1 1, "
        "\"color_2\" 1 0 0 1, \"color_3\" 5 5 5 5";
    Kit kit;
    LOAD(kit, "shader \"below\" \"mib_color_interpolate\" (\"input\" -1, " + colors + ")\n" +
                "shader \"i0125\" \"mib_color_interpolate\" (\"input\" 0.125, " + colors + ")\n" +
                "shader \"i025\" \"mib_color_interpolate\" (\"input\" 0.25, " + colors + ")\n" +
                "shader \"i0625\" \"mib_color_interpolate\" (\"input\" 0.625, " + colors + ")\n" +
                "shader \"above\" \"mib_color_interpolate\" (\"input\" 2, " + colors + ")\n" +
                R"(shader "one" "mib_color_interpolate" ("input" 0.5, "num" 1,
                       "color_0" 0.3 0.3 0.3 0.3, "color_1" 9 9 9 9)
                   shader "two" "mib_color_interpolate" ("input" 0.75, "num" 2,
                       "weight_1" 0.9, "color_0" 0 0 0 0, "color_1" 1 2 3 4)
                   shader "eight" "mib_color_interpolate" ("input" 0.95, "num" 8,
                       "weight_1" 0.1, "weight_2" 0.2, "weight_3" 0.3, "weight_4" 0.4,
                       "weight_5" 0.5, "weight_6" 0.9,
                       "color_6" 1 1 1 1, "color_7" 0 0 0 0)
                )");
    expect_color(call_color(kit, "below"), 0, 0, 0, 0, "input <= 0: color_0");
    // 0.125 is halfway between 0 and 0.25: (c0 + c1) / 2.
    expect_color(call_color(kit, "i0125"), 0.5, 0.5, 0.5, 0.5, "0.125");
    expect_color(call_color(kit, "i025"), 1, 1, 1, 1, "exactly weight_1: color_1");
    // 0.625 between 0.25 and 1: t = 0.375 / 0.75 = 0.5 -> (1, 0.5, 0.5, 1).
    expect_color(call_color(kit, "i0625"), 1, 0.5, 0.5, 1, "0.625");
    // input >= 1: color_{num-1} = color_2 (color_3 is beyond num).
    expect_color(call_color(kit, "above"), 1, 0, 0, 1, "input >= 1");
    // One colour: always color_0.
    expect_color(call_color(kit, "one"), 0.3, 0.3, 0.3, 0.3, "num 1");
    // Two colours at 0 and 1 (weight_1 unused): 0.75 * (1 2 3 4).
    expect_color(call_color(kit, "two"), 0.75, 1.5, 2.25, 3, "num 2");
    // Eight colours: 0.95 is between weight_6 = 0.9 (color_6) and 1 (color_7): t = 0.5.
    expect_color(call_color(kit, "eight"), 0.5, 0.5, 0.5, 0.5, "num 8");
}

TEST(BaseColor, Mix) {
    Kit kit;
    LOAD(kit, R"(
        shader "base" "mib_color_mix" ("num" 0, "color_base" 0.1 0.2 0.3 0.4,
            "mode_0" 2, "weight_0" 1, "color_0" 1 1 1 1)
        shader "addmul" "mib_color_mix" ("num" 2, "color_base" 0.5 0.5 0.5 1,
            "mode_0" 2, "weight_0" 0.5, "color_0" 0.2 0.4 0.6 0,
            "mode_1" 4, "weight_1" 0.5, "color_1" 1 0.5 2 1,
            "mode_2" 2, "weight_2" 1, "color_2" 9 9 9 9)
        shader "blend" "mib_color_mix" ("num" 1, "color_base" 0.5 0.5 0.5 1,
            "mode_0" 0, "weight_0" 1, "color_0" 0.2 0 0 0.5)
        shader "blendw" "mib_color_mix" ("num" 1, "color_base" 0.5 0.5 0.5 1,
            "mode_0" 0, "weight_0" 0.5, "color_0" 0.2 0 0 0.5)
        shader "mix" "mib_color_mix" ("num" 1, "color_base" 1 0 0 1,
            "mode_0" 1, "weight_0" 0.25, "color_0" 0 1 0 0)
        shader "bounded" "mib_color_mix" ("num" 2, "color_base" 0.8 0.2 -0.5 1,
            "mode_0" 3, "weight_0" 1, "color_0" 0.5 0.5 0.1 0.5,
            "mode_1" 5, "weight_1" 2, "color_1" 1 3 1 1)
        shader "alpha" "mib_color_mix" ("num" 1, "color_base" 0.1 0.2 0.3 0.4,
            "mode_0" 6, "weight_0" 0, "color_0" 0.9 0.9 0.9 0.05)
        shader "unknown" "mib_color_mix" ("num" 1, "color_base" 0.1 0.2 0.3 0.4,
            "mode_0" 9, "weight_0" 1, "color_0" 0.9 0.9 0.9 0.9)
    )");
    // num 0: the base colour.
    expect_color(call_color(kit, "base"), 0.1, 0.2, 0.3, 0.4, "num 0");
    // add: (0.5 0.5 0.5 1) + 0.5 (0.2 0.4 0.6 0) = (0.6 0.7 0.8 1);
    // multiply: (0.6 0.7 0.8 1) * (1 0.5 2 1) * 0.5 = (0.3 0.175 0.8 0.5); layer 2 is beyond num.
    expect_color(call_color(kit, "addmul"), 0.3, 0.175, 0.8, 0.5, "add then multiply");
    // blend: A (1 - B.a) w + B w = 0.5 * 0.5 + (0.2 0 0 0.5) = (0.45 0.25 0.25 1.0)
    //        (alpha: 1 * 0.5 + 0.5).
    expect_color(call_color(kit, "blend"), 0.45, 0.25, 0.25, 1.0, "blend w = 1");
    // w = 0.5 scales the whole composite: (0.225 0.125 0.125 0.5).
    expect_color(call_color(kit, "blendw"), 0.225, 0.125, 0.125, 0.5, "blend w = 0.5");
    // mix: A 0.75 + B 0.25 = (0.75 0.25 0 0.75).
    expect_color(call_color(kit, "mix"), 0.75, 0.25, 0, 0.75, "mix");
    // bounded add: clamp((0.8 0.2 -0.5 1) + (0.5 0.5 0.1 0.5)) = clamp(1.3 0.7 -0.4 1.5)
    //              = (1 0.7 0 1);
    // bounded multiply: clamp((1 0.7 0 1) * (1 3 1 1) * 2) = clamp(2 4.2 0 2) = (1 1 0 1).
    expect_color(call_color(kit, "bounded"), 1, 1, 0, 1, "bounded");
    // replace alpha: rgb kept, alpha from color_0.
    expect_color(call_color(kit, "alpha"), 0.1, 0.2, 0.3, 0.05, "replace alpha");
    // an unknown mode leaves the colour alone.
    expect_color(call_color(kit, "unknown"), 0.1, 0.2, 0.3, 0.4, "unknown mode");
}

TEST(BaseColor, Spread) {
    Kit kit;
    LOAD(kit, R"(
        shader "sp" "mib_color_spread" ("input" 0.2 0.4 0.6 0.8, "num" 6,
            "mode_0" 0, "weight_0" 1 0.5 2 1,
            "mode_1" 1, "weight_1" 1 0.5 2 1,
            "mode_2" 2, "weight_2" 1 0.5 2 1,
            "mode_3" 3, "weight_3" 1 1 1 2,
            "mode_4" 4, "weight_4" 1 0.5 2 1,
            "mode_5" 7, "weight_5" 1 1 1 1,
            "mode_6" 0, "weight_6" 1 1 1 1)
        shader "pick" "mib_color_mix" ("num" 1, "mode_0" 2, "weight_0" 1,
            "color_0" = "sp.out_4")
    )");
    mtk_hit(kit, {0, 0, -5}, {0, 0, 1}, {0, 0, 0});
    miColor out[8];
    for (miColor& c : out) c = {-1, -1, -1, -1};
    ASSERT_TRUE(mtk_call(kit, "sp", out, miSHADER_TEXTURE));
    // A = (0.2 0.4 0.6 0.8)
    // mode 0: w A = (0.2 0.2 1.2 0.8)
    expect_color(out[0], 0.2, 0.2, 1.2, 0.8, "out_0 weighted");
    // mode 1: w A.a = w 0.8 = (0.8 0.4 1.6 0.8)
    expect_color(out[1], 0.8, 0.4, 1.6, 0.8, "out_1 alpha");
    // mode 2: w (0.2 + 0.4 + 0.6) / 3 = w 0.4 = (0.4 0.2 0.8 0.4)
    expect_color(out[2], 0.4, 0.2, 0.8, 0.4, "out_2 average");
    // mode 3: w (0.299 0.2 + 0.587 0.4 + 0.114 0.6) = w 0.363 = (0.363 0.363 0.363 0.726)
    expect_color(out[3], 0.363, 0.363, 0.363, 0.726, "out_3 intensity");
    // mode 4: w A.r = w 0.2 = (0.2 0.1 0.4 0.2)
    expect_color(out[4], 0.2, 0.1, 0.4, 0.2, "out_4 red");
    // unknown mode 7: zero; out_6 and out_7 are beyond num: zero.
    expect_color(out[5], 0, 0, 0, 0, "out_5 unknown mode");
    expect_color(out[6], 0, 0, 0, 0, "out_6 beyond num");
    expect_color(out[7], 0, 0, 0, 0, "out_7 beyond num");
    // A struct member connected into another shader: base (default 0) + out_4.
    expect_color(call_color(kit, "pick"), 0.2, 0.1, 0.4, 0.2, "sp.out_4 connected");
}

}  // namespace

// The texture shaders of plugins/base/src/texlookup.c and bump.c on real image files, written
// here with OpenImageIO (the other tests use shader textures): mib_texture_lookup,
// mib_texture_lookup2, mib_texture_filter_lookup(_2) without a footprint, a latitude-longitude
// map through mib_lookup_spherical, mib_lookup_background, mib_bump_map and
// mib_passthrough_bump_map on a height ramp. The bench has no geometry, so lookups read the
// finest level; the filtered paths are checked in tests/render (render_texture_test.cpp).
#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "engine/host/shader_bench.h"

namespace {

using mirage::ShaderBench;
namespace fs = std::filesystem;
const double kPi = 3.141592653589793;

fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("mirage_base_teximage_" + std::to_string(::getpid())) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// A w x h float RGB image whose texel (i, j), j counted from the BOTTOM, holds
// ((i + 0.5) / w, (j + 0.5) / h, 0.25) (files are written top row first).
void write_index_image(const fs::path& p, int w, int h) {
    OIIO::ImageBuf buf(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int j = h - 1 - y;
            const float px[3] = {(float(x) + 0.5f) / float(w), (float(j) + 0.5f) / float(h), 0.25f};
            buf.setpixel(x, y, px);
        }
    ASSERT_TRUE(buf.write(p.string())) << buf.geterror();
}

struct Result {
    miBoolean ok;
    miColor c;
};

Result call(ShaderBench& bench, const char* name, miShader_type type = miSHADER_TEXTURE) {
    Result r = {miFALSE, {-1, -1, -1, -1}};
    r.ok = bench.call_shader(bench.tag(name), &r.c, type);
    return r;
}

void expect_texel(const Result& r, int i, int j, int w, int h, const char* what) {
    EXPECT_TRUE(r.ok) << what;
    EXPECT_NEAR(r.c.r, (i + 0.5) / w, 1e-5) << what;
    EXPECT_NEAR(r.c.g, (j + 0.5) / h, 1e-5) << what;
    EXPECT_NEAR(r.c.b, 0.25, 1e-6) << what;
    EXPECT_NEAR(r.c.a, 1.0, 1e-6) << what;
}

miState& standard_hit(ShaderBench& bench) { return bench.hit({0, 0, -5}, {0, 0, 1}, {0, 0, 0}); }

}  // namespace

TEST(BaseTexImage, LookupsReadTexelsLowerLeftOrigin) {
    const fs::path dir = temp_dir("lookup");
    write_index_image(dir / "index.exr", 8, 4);
    ShaderBench bench;
    ASSERT_TRUE(bench.load(R"(
        link "base.so"
        $include <base.mi>
        color texture "img" "index.exr"
        shader "at"     "mib_texture_lookup" ("tex" "img", "coord" 0.3125 0.125 0)
        shader "corner" "mib_texture_lookup" ("tex" "img", "coord" 0.9375 0.875 0)
        shader "out"    "mib_texture_lookup" ("tex" "img", "coord" 1.3125 0.125 0)
        shader "rep"    "mib_texture_lookup2" ("tex" "img", "factor" 3)
        shader "fl"     "mib_texture_filter_lookup" ("tex" "img", "coord" 0.6875 0.625 0, "bilinear" on)
        shader "fl2"    "mib_texture_filter_lookup_2" ("tex" "img", "coord" 0.34375 0.4375 0, "repeat" 2 2 1)
    )", (dir / "bench.mi").string()))
        << bench.diagnostics();
    standard_hit(bench);
    expect_texel(call(bench, "at"), 2, 0, 8, 4, "texel (2, 0)");
    standard_hit(bench);
    expect_texel(call(bench, "corner"), 7, 3, 8, 4, "upper right texel");
    // mib_texture_lookup textures only the unit square.
    standard_hit(bench);
    Result r = call(bench, "out");
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.c.a, 0.0f);
    // lookup2: texture space 0 times 3, the image repeating: (0.7291667, 0.375) * 3 = (2.1875, 1.125)
    // reads (0.1875, 0.125): texel (1, 0).
    miState& s = standard_hit(bench);
    s.tex_list[0] = {0.7291667f, 0.375f, 0};
    expect_texel(call(bench, "rep"), 1, 0, 8, 4, "repeated");
    // filter_lookup without a footprint: the plain lookup, texel (5, 2).
    standard_hit(bench);
    expect_texel(call(bench, "fl"), 5, 2, 8, 4, "filter_lookup");
    // filter_lookup_2: repeat 2 -> (0.6875, 0.875): texel (5, 3).
    standard_hit(bench);
    expect_texel(call(bench, "fl2"), 5, 3, 8, 4, "filter_lookup_2");
    int xres = 0, yres = 0;
    mi_texture_info(bench.tag("img"), &xres, &yres, nullptr);
    EXPECT_EQ(xres, 8);
    EXPECT_EQ(yres, 4);
}

// A latitude-longitude map: u = frac(atan2(-z, x) / 2pi), v = acos(-y) / pi (texlookup.c).
TEST(BaseTexImage, SphericalLatLongMap) {
    const fs::path dir = temp_dir("latlong");
    write_index_image(dir / "sky.exr", 8, 4);
    ShaderBench bench;
    // Texel (i, j)'s centre: u = (i + 0.5) / 8, v = (j + 0.5) / 4. For (i, j) = (1, 0): azimuth
    // 3pi/8 (atan2(-z, x)), polar acos(-y) = pi/8; for (6, 3): azimuth 13pi/8, polar 7pi/8.
    auto dir_of = [](double az, double polar) {
        const double y = -std::cos(polar), r = std::sin(polar);
        return std::to_string(r * std::cos(az)) + " " + std::to_string(y) + " " + std::to_string(-r * std::sin(az));
    };
    ASSERT_TRUE(bench.load(R"(
        link "base.so"
        $include <base.mi>
        color texture "sky" "sky.exr"
        shader "a" "mib_lookup_spherical" ("dir" )" + dir_of(3 * kPi / 8, kPi / 8) + R"(, "tex" "sky")
        shader "b" "mib_lookup_spherical" ("dir" )" + dir_of(13 * kPi / 8, 7 * kPi / 8) + R"(, "tex" "sky")
        shader "r" "mib_lookup_spherical" ("dir" )" + dir_of(3 * kPi / 8, kPi / 8) + R"(, "rotate" 1.5707963, "tex" "sky")
    )", (dir / "bench.mi").string()))
        << bench.diagnostics();
    standard_hit(bench);
    expect_texel(call(bench, "a", miSHADER_ENVIRONMENT), 1, 0, 8, 4, "low, azimuth 3pi/8");
    standard_hit(bench);
    expect_texel(call(bench, "b", miSHADER_ENVIRONMENT), 6, 3, 8, 4, "high, azimuth 13pi/8");
    // rotate pi/2 adds a quarter turn: texel (3, 0).
    standard_hit(bench);
    expect_texel(call(bench, "r", miSHADER_ENVIRONMENT), 3, 0, 8, 4, "rotated");
}

TEST(BaseTexImage, BackgroundPlate) {
    const fs::path dir = temp_dir("background");
    write_index_image(dir / "plate.exr", 4, 4);
    ShaderBench bench;
    ASSERT_TRUE(bench.load(R"(
        link "base.so"
        $include <base.mi>
        color texture "plate" "plate.exr"
        shader "bg" "mib_lookup_background" ("tex" "plate")
    )", (dir / "bench.mi").string()))
        << bench.diagnostics();
    // Screen position (0.625, 0.125), the centre of the plate's texel (2, 0) (origin lower left).
    miState& s = standard_hit(bench);
    ASSERT_NE(s.camera, nullptr);
    s.raster_x = 0.625f * float(s.camera->x_resolution);
    s.raster_y = 0.125f * float(s.camera->y_resolution);
    expect_texel(call(bench, "bg", miSHADER_ENVIRONMENT), 2, 0, 4, 4, "background");
}

// Heights h(i) = i / 16 in a 16 x 1 image (linear float, grey). At the centre of texel 4 with a
// step of one texel: du = h(5) - h(4) = 1/16, dv = 0 (the single row repeats), so with u = x,
// v = y and factor 1 the normal (0, 0, 1) becomes normalize(1/16, 0, 1).
TEST(BaseTexImage, BumpMapOnAHeightRamp) {
    const fs::path dir = temp_dir("bump");
    {
        OIIO::ImageBuf buf(OIIO::ImageSpec(16, 1, 1, OIIO::TypeDesc::FLOAT));
        for (int x = 0; x < 16; ++x) {
            const float v = float(x) / 16;
            buf.setpixel(x, 0, &v);
        }
        ASSERT_TRUE(buf.write((dir / "ramp.exr").string()));
    }
    ShaderBench bench;
    ASSERT_TRUE(bench.load(R"(
        link "base.so"
        $include <base.mi>
        color texture "ramp" "ramp.exr"
        shader "bump" "mib_bump_map" ("u" 1 0 0, "v" 0 1 0, "coord" 0.28125 0.5 0, "step" 0.0625 0.0625 0,
            "factor" 1, "tex" "ramp")
        shader "pass" "mib_passthrough_bump_map" ("u" 1 0 0, "v" 0 1 0, "coord" 0.28125 0.5 0,
            "step" 0.0625 0.0625 0, "factor" 1, "tex" "ramp")
    )", (dir / "bench.mi").string()))
        << bench.diagnostics();
    const double len = std::sqrt(1.0 + 1.0 / 256);
    miState& s = standard_hit(bench);
    miVector n{};
    ASSERT_TRUE(bench.call_shader(bench.tag("bump"), &n, miSHADER_TEXTURE));
    EXPECT_NEAR(n.x, (1.0 / 16) / len, 1e-5);
    EXPECT_NEAR(n.y, 0, 1e-6);
    EXPECT_NEAR(n.z, 1 / len, 1e-5);
    EXPECT_NEAR(s.normal.x, n.x, 1e-6);
    miState& s2 = standard_hit(bench);
    miColor c{0.1f, 0.2f, 0.3f, 0.4f};
    ASSERT_TRUE(bench.call_shader(bench.tag("pass"), &c, miSHADER_TEXTURE));
    EXPECT_FLOAT_EQ(c.g, 0.2f);  // the colour is passed through
    EXPECT_NEAR(s2.normal.x, (1.0 / 16) / len, 1e-5);
}

TEST(BaseTexImage, MissingFileIsALocatedError) {
    const fs::path dir = temp_dir("missing");
    ShaderBench bench;
    EXPECT_FALSE(bench.load(R"(link "base.so"
$include <base.mi>
color texture "gone" "gone.exr"
)", (dir / "bench.mi").string()));
    const std::string d = bench.diagnostics();
    EXPECT_NE(d.find("bench.mi:3:15: error: texture \"gone\": file \"gone.exr\" not found (searched " + dir.string()),
              std::string::npos)
        << d;
    EXPECT_NE(d.find("[missing-texture]"), std::string::npos) << d;
}

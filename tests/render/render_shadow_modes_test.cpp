// Shadow modes with base.so's shadow shaders (scenes/shadow_stack.mi.in): each mode that calls
// shadow shaders filters the light through both stacked filters, including segments mode, where
// mib_shadow_transparency continues the shadow ray itself with mi_trace_shadow_seg.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <regex>
#include <string>

#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace {

float red_at(const std::string& shadow, int x, int raster_row) {
    const fs::path dir = fs::temp_directory_path() / "mirage_shadow_mode_tests";
    fs::create_directories(dir);
    std::string text = mirage::test::read_text(std::string(MIRAGE_TESTS_DIR) + "/render/scenes/shadow_stack.mi.in");
    text = std::regex_replace(text, std::regex("@SHADOW@"), shadow);
    const std::string name = std::regex_replace(shadow, std::regex(" "), "_");
    const fs::path scene = dir / (name + ".mi"), out = dir / (name + ".exr");
    mirage::test::write_text(scene.string(), text);
    const auto r = mirage::test::run_mirage({scene.string(), "-o", out.string()});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    OIIO::ImageBuf img(out.string());
    img.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return img.getchannel(x, 63 - raster_row, 0, 0);
}

}  // namespace

// Column 44 is x = 0.9375 (raster 32 + 12.8 x), inside both filters' x range; column 20 (x =
// -0.94) is outside. Raster row 12 (y = -1.5625) is under both shadows: 0.05 + 0.25 * 0.5 * 0.5
// = 0.1125; row 23 (y = -0.7031) under the first only: 0.05 + 0.25 * 0.5 = 0.175.
TEST(RenderShadowModes, EveryModeFiltersThroughBothStackedShadowShaders) {
    for (const char* mode : {"shadow on", "shadow sort", "shadow segments"}) {
        SCOPED_TRACE(mode);
        EXPECT_NEAR(red_at(mode, 44, 12), 0.1125f, 1e-3);
        EXPECT_NEAR(red_at(mode, 44, 23), 0.175f, 1e-3);
        EXPECT_NEAR(red_at(mode, 20, 12), 0.30f, 1e-3);
    }
    EXPECT_NEAR(red_at("shadow off", 44, 12), 0.30f, 1e-3);
}

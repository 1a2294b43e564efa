// Area lights through the mirage program: an object light emits like the area light of the
// same shape, and a bad object light is a located error.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <filesystem>
#include <regex>
#include <string>

#include "tests/test_support.h"

namespace fs = std::filesystem;
using mirage::test::read_text;
using mirage::test::run_mirage;
using mirage::test::write_text;

namespace {

fs::path temp_dir() {
    fs::path dir = fs::temp_directory_path() / "mirage_area_light_tests";
    fs::create_directories(dir);
    return dir;
}

std::string area_scene(const std::string& name, const std::string& light) {
    std::string text = read_text(std::string(MIRAGE_TESTS_DIR) + "/render/scenes/area_light.mi.in");
    text = std::regex_replace(text, std::regex("@LIGHT@"), light);
    const std::string path = (temp_dir() / (name + ".mi")).string();
    write_text(path, text);
    return path;
}

}  // namespace

// Both lights take 64 points spread evenly over the same square (the rectangle by its grid, the
// object light by area over the square's two triangles), and mib_light_point gives each the
// light's colour, so the plane's Lambert shading (diffuse 1, no falloff) is the mean of N.L over
// the light's points and must agree up to the sampling noise of 64 points. Directly below the
// square's centre N.L = 1.5 / |q - p| for a light point q; its mean over the unit square at
// height 1.5 is 0.9656 (midpoint rule, 400 x 400), the analytic anchor of the comparison.
TEST(RenderAreaLight, ObjectLightMatchesTheRectangleOfTheSameShape) {
    const std::string dir = temp_dir().string();
    const auto rect = run_mirage({area_scene("rect", "origin 0 0 1.5 rectangle 1 0 0 0 1 0 8 8"), "-o", dir + "/rect.exr"});
    const auto obj = run_mirage({area_scene("object", "object \"square_i\" 8 8"), "-o", dir + "/object.exr"});
    ASSERT_EQ(rect.exit_code, 0) << rect.output;
    ASSERT_EQ(obj.exit_code, 0) << obj.output;
    OIIO::ImageBuf a(dir + "/rect.exr"), b(dir + "/object.exr");
    ASSERT_TRUE(a.read(0, 0, true, OIIO::TypeDesc::FLOAT));
    ASSERT_TRUE(b.read(0, 0, true, OIIO::TypeDesc::FLOAT));
    // The pixel over the plane's centre: raster (24, 24) is the ray through (0.02, 0.02, 0).
    EXPECT_NEAR(a.getchannel(24, 23, 0, 0), 0.9656f, 0.01f);
    EXPECT_NEAR(b.getchannel(24, 23, 0, 0), 0.9656f, 0.01f);
    const auto cmp = OIIO::ImageBufAlgo::compare(a, b, 0.03f, 0.03f);
    EXPECT_LT(cmp.rms_error, 0.01) << "object vs rectangle light";
    EXPECT_LT(cmp.maxerror, 0.05) << "object vs rectangle light";
    const auto mean_a = OIIO::ImageBufAlgo::computePixelStats(a).avg[0];
    const auto mean_b = OIIO::ImageBufAlgo::computePixelStats(b).avg[0];
    EXPECT_NEAR(mean_a, mean_b, 0.002 * mean_a);
}

TEST(RenderAreaLight, ObjectLightNamingNoObjectIsALocatedError) {
    const auto r = run_mirage({area_scene("missing", "object \"nothing_i\""), "-o", (temp_dir() / "missing.exr").string()});
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("missing.mi:23:"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("\"nothing_i\" is not an object instance of this render job [object-light]"), std::string::npos)
        << r.output;
}

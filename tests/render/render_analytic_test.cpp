// Rendered pictures checked against numbers derived by hand, and the determinism of the render:
// the mirage program renders a scene of tests/render/scenes to a float image, read back with
// OpenImageIO.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <filesystem>
#include <string>

#include "../test_support.h"

namespace mirage::test {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(MIRAGE_TESTS_DIR) + "/render/scenes/";

std::string temp_image(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / "mirage_render_tests";
    fs::create_directories(dir);
    return (dir / name).string();
}

// Renders `scene` to an EXR; returns the image (empty on failure, with the output in *log).
OIIO::ImageBuf render(const std::string& scene, const std::string& out, std::vector<std::string> extra,
                      std::string* log) {
    std::vector<std::string> args = {kScenes + scene, "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    RunResult r = run_mirage(args);
    *log = r.output;
    if (r.exit_code != 0) return {};
    OIIO::ImageBuf img(out);
    img.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return img;
}

// A pixel by file coordinates (row 0 at the top).
float red(const OIIO::ImageBuf& img, int x, int y) { return img.getchannel(x, y, 0, 0); }

TEST(RenderAnalytic, LambertPlaneUnderInfiniteLight) {
    std::string log;
    OIIO::ImageBuf img = render("lambert_infinite.mi", temp_image("lambert.exr"), {}, &log);
    ASSERT_TRUE(img.initialized()) << log;
    ASSERT_EQ(img.spec().width, 64);
    // Lit: ambient 0.05 + diffuse 0.5 * colour 1 * cos 60 = 0.30 (half-float output: 1e-3).
    for (auto [x, y] : {std::pair{10, 10}, {19, 31}, {32, 31}, {52, 20}})
        EXPECT_NEAR(red(img, x, y), 0.30, 1e-3) << x << "," << y;
    // Shadowed by the occluder: its shadow on z = 0 spans x 0.5..1.5, y -2.23..-1.23 (the
    // occluder moved by 2 along the light direction), pixels 38..51 x 47..60 in file rows.
    for (auto [x, y] : {std::pair{44, 54}, {44, 50}, {40, 56}, {49, 49}})
        EXPECT_NEAR(red(img, x, y), 0.05, 1e-3) << x << "," << y;
    // Off the plane (the 4 x 4 plane covers pixels 6..57): nothing hit, no environment: black.
    EXPECT_EQ(red(img, 2, 2), 0);
    EXPECT_EQ(img.getchannel(2, 2, 0, 3), 0);      // alpha 0 where nothing was hit
    EXPECT_EQ(img.getchannel(32, 31, 0, 3), 1);    // alpha 1 on the plane
}

TEST(RenderAnalytic, FaceFlagsCullTheExcludedSide) {
    std::string log;
    OIIO::ImageBuf img = render("face_culling.mi", temp_image("face.exr"), {}, &log);
    ASSERT_TRUE(img.initialized()) << log;
    // Left plane (face front, seen from the front): 0.8 * cos 0 = 0.8. Right (face back): culled.
    EXPECT_NEAR(red(img, 16, 16), 0.8, 1e-3);
    EXPECT_EQ(img.getchannel(16, 16, 0, 3), 1);
    EXPECT_EQ(red(img, 48, 16), 0);
    EXPECT_EQ(img.getchannel(48, 16, 0, 3), 0);
}

TEST(RenderCommand, VerbosityFiveReportsProgressAndRaysPerSecond) {
    std::string log;
    ASSERT_TRUE(render("lambert_infinite.mi", temp_image("v5.exr"), {"-v", "5"}, &log).initialized()) << log;
    EXPECT_NE(log.find("mirage: progress: 100% rendered, "), std::string::npos) << log;
    EXPECT_NE(log.find("million rays per second"), std::string::npos) << log;
    EXPECT_NE(log.find("mirage: rendered 64x64"), std::string::npos) << log;
    // The default level (4) prints the summary but no progress lines when not on a terminal.
    ASSERT_TRUE(render("lambert_infinite.mi", temp_image("v4.exr"), {}, &log).initialized()) << log;
    EXPECT_EQ(log.find("progress:"), std::string::npos) << log;
    EXPECT_NE(log.find("mirage: rendered 64x64"), std::string::npos) << log;
    // -v 1: fatal errors only, no summary.
    ASSERT_TRUE(render("lambert_infinite.mi", temp_image("v1.exr"), {"-v", "1"}, &log).initialized()) << log;
    EXPECT_EQ(log.find("mirage: rendered"), std::string::npos) << log;
}

TEST(RenderDeterminism, SameImageForOneAndTwoThreads) {
    std::string log;
    OIIO::ImageBuf one = render("lambert_infinite.mi", temp_image("t1.exr"), {"--threads", "1", "--samples", "1"}, &log);
    ASSERT_TRUE(one.initialized()) << log;
    OIIO::ImageBuf two = render("lambert_infinite.mi", temp_image("t2.exr"), {"--threads", "2", "--samples", "1"}, &log);
    ASSERT_TRUE(two.initialized()) << log;
    OIIO::ImageBufAlgo::CompareResults cr = OIIO::ImageBufAlgo::compare(one, two, 0.0f, 0.0f);
    EXPECT_EQ(cr.nfail, 0u);
    EXPECT_EQ(cr.maxerror, 0.0);
}

TEST(RenderAdaptive, RefinesOnlyWhereSamplesDiffer) {
    std::string log;
    OIIO::ImageBuf img = render("lambert_adaptive.mi", temp_image("adaptive.exr"), {}, &log);
    ASSERT_TRUE(img.initialized()) << log;
    // "rendered 64x64, N samples/pixel (at most 16)": flat pixels stay at 4, edges go to 16.
    const size_t at = log.find("64x64, ");
    ASSERT_NE(at, std::string::npos) << log;
    const double spp = std::stod(log.substr(at + 7));
    EXPECT_GT(spp, 4.0) << log;
    EXPECT_LT(spp, 8.0) << log;
    EXPECT_NE(log.find("(at most 16)"), std::string::npos) << log;
    // The flat lit and shadowed areas keep their exact values.
    EXPECT_NEAR(red(img, 19, 31), 0.30, 1e-3);
    EXPECT_NEAR(red(img, 44, 54), 0.05, 1e-3);
    // The same image with one and two threads.
    OIIO::ImageBuf one = render("lambert_adaptive.mi", temp_image("adaptive1.exr"), {"--threads", "1"}, &log);
    ASSERT_TRUE(one.initialized()) << log;
    EXPECT_EQ(OIIO::ImageBufAlgo::compare(img, one, 0.0f, 0.0f).nfail, 0u);
}

TEST(RenderDeterminism, RegionsAssembleToTheFullImage) {
    std::string log;
    OIIO::ImageBuf full = render("lambert_infinite.mi", temp_image("full.exr"), {"--samples", "1"}, &log);
    ASSERT_TRUE(full.initialized()) << log;
    // The bottom and top halves (raster y is up), rendered separately as a farm would.
    OIIO::ImageBuf low = render("lambert_infinite.mi", temp_image("low.exr"),
                                {"--samples", "1", "--region", "0", "0", "64", "32"}, &log);
    ASSERT_TRUE(low.initialized()) << log;
    OIIO::ImageBuf high = render("lambert_infinite.mi", temp_image("high.exr"),
                                 {"--samples", "1", "--region", "0", "32", "64", "64"}, &log);
    ASSERT_TRUE(high.initialized()) << log;
    // Outside its region each part is empty, so the sum is the full image, exactly.
    OIIO::ImageBuf sum = OIIO::ImageBufAlgo::add(low, high);
    OIIO::ImageBufAlgo::CompareResults cr = OIIO::ImageBufAlgo::compare(sum, full, 0.0f, 0.0f);
    EXPECT_EQ(cr.nfail, 0u);
    EXPECT_EQ(cr.maxerror, 0.0);
    // The bottom raster half is the bottom of the file: the top file rows of `low` are empty.
    EXPECT_EQ(red(low, 19, 10), 0);
    EXPECT_NEAR(red(low, 19, 40), 0.30, 1e-3);
}

TEST(RenderAnalytic, ResolutionOverrideKeepsTheView) {
    std::string log;
    OIIO::ImageBuf img = render("lambert_infinite.mi", temp_image("small.exr"), {"--resolution", "32", "32"}, &log);
    ASSERT_TRUE(img.initialized()) << log;
    EXPECT_EQ(img.spec().width, 32);
    EXPECT_EQ(img.spec().height, 32);
    EXPECT_NEAR(red(img, 10, 15), 0.30, 1e-3);  // pixel (19, 31) of the 64 x 64 image, halved
    EXPECT_NEAR(red(img, 22, 27), 0.05, 1e-3);  // (44, 54) halved: in the shadow
}

}  // namespace
}  // namespace mirage::test

// Output shaders on the rendered frame: a C output shader (output_invert.c, built with plain
// `cc -shared -fPIC`) runs between two file outputs of the camera; the file before it has the
// rendered colour, the file after it the inverted colour, layered with the user frame buffer
// the shader filled.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../test_support.h"

namespace mirage::test {
namespace {

namespace fs = std::filesystem;

struct Rendered {
    OIIO::ImageBuf before, after;
    std::string log;
};

Rendered render_output_scene(const fs::path& dir) {
    fs::create_directories(dir);
    std::ifstream in(std::string(MIRAGE_TESTS_DIR) + "/render/scenes/output_shader.mi");
    std::stringstream text;
    text << in.rdbuf();
    std::string scene = text.str();
    for (size_t at; (at = scene.find("@DIR@")) != std::string::npos;) scene.replace(at, 5, dir.string());
    const fs::path mi = dir / "output_shader.mi";
    std::ofstream(mi) << scene;
    Rendered r;
    RunResult run = run_mirage({mi.string(), "-L", MIRAGE_OUTPUT_SHADER_DIR});
    r.log = run.output;
    if (run.exit_code != 0) return r;
    r.before.reset((dir / "output_before.exr").string());
    r.after.reset((dir / "output_after.exr").string());
    r.before.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    r.after.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return r;
}

int channel(const OIIO::ImageBuf& img, const std::string& name) {
    const auto& names = img.spec().channelnames;
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return int(i);
    return -1;
}

TEST(RenderOutput, ShaderInvertsTheFrameBetweenTwoFileOutputs) {
    const fs::path dir = fs::temp_directory_path() / "mirage_render_tests" / "output_shader";
    Rendered r = render_output_scene(dir);
    ASSERT_TRUE(r.before.initialized()) << r.log;
    ASSERT_TRUE(r.after.initialized()) << r.log;
    ASSERT_EQ(r.after.spec().width, 64);
    // Before: lambert_infinite's analytic values (lit 0.30, shadowed 0.05, empty 0, alpha 0).
    // After: 1 - those (0.70, 0.95, 1), alpha unchanged (1 on the plane, 0 off it).
    const int R = channel(r.after, "R"), A = channel(r.after, "A");
    ASSERT_GE(R, 0);
    ASSERT_GE(A, 0);
    for (auto [x, y] : {std::pair{10, 10}, {52, 20}}) {
        EXPECT_NEAR(r.before.getchannel(x, y, 0, 0), 0.30, 1e-5) << x << "," << y;
        EXPECT_NEAR(r.after.getchannel(x, y, 0, R), 0.70, 1e-5) << x << "," << y;
        EXPECT_EQ(r.after.getchannel(x, y, 0, A), 1.0f);
    }
    EXPECT_NEAR(r.before.getchannel(44, 54, 0, 0), 0.05, 1e-5);
    EXPECT_NEAR(r.after.getchannel(44, 54, 0, R), 0.95, 1e-5);
    EXPECT_EQ(r.before.getchannel(2, 2, 0, 0), 0.0f);
    EXPECT_EQ(r.after.getchannel(2, 2, 0, R), 1.0f);
    EXPECT_EQ(r.after.getchannel(2, 2, 0, A), 0.0f);
    // The same file holds user buffer 0 as layer fb0: the shader's gradient, by raster row
    // (file row fy is raster row 63 - fy), and the depth it read from the z buffer: the plane
    // z = 0 seen from z = 5 is at camera depth 5 at the centre, off the plane 0.
    const int fr = channel(r.after, "fb0.R"), fg = channel(r.after, "fb0.G"), fb = channel(r.after, "fb0.B");
    ASSERT_GE(fr, 0) << r.log;
    ASSERT_GE(fg, 0);
    for (auto [x, fy] : {std::pair{0, 0}, {10, 20}, {63, 63}}) {
        EXPECT_FLOAT_EQ(r.after.getchannel(x, fy, 0, fr), (float(x) + 0.5f) / 64) << x << "," << fy;
        EXPECT_FLOAT_EQ(r.after.getchannel(x, fy, 0, fg), (float(63 - fy) + 0.5f) / 64) << x << "," << fy;
    }
    EXPECT_NEAR(r.after.getchannel(32, 32, 0, fb), 5.0f, 1e-4);
    EXPECT_EQ(r.after.getchannel(2, 2, 0, fb), 0.0f);
    EXPECT_EQ(r.after.spec().get_string_attribute("mirage:camera"), "cam");
}

}  // namespace
}  // namespace mirage::test

// User frame buffers filled by a material's mi_fb_put, and the motion output, through the mirage
// program (scenes/framebuffer_motion.mi, shader shaders/fb_writer.c).
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <string>

#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace {

OIIO::ImageBuf read(const fs::path& p) {
    OIIO::ImageBuf img(p.string());
    img.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return img;
}

}  // namespace

// Frame buffer 0 is the filtered (box 1 1) mean of the hit points of each pixel's 16
// stratified samples: at raster pixel (i, j) about world x = (i + 0.5 - 32) / 12.8, y = (j + 0.5 -
// 32) / 12.8 (the samples' mean lies within 1/32 pixel of the centre: 0.003 in world units).
// Off the plane nothing writes the buffer: 0. The motion output is the hit's raster motion,
// (6.4, -3.2) on the plane and 0 off it.
TEST(RenderFramebuffer, MaterialShadersFillUserBuffersAndMotionIsInRasterPixels) {
    const fs::path dir = fs::temp_directory_path() / "mirage_framebuffer_tests";
    fs::create_directories(dir);
    const fs::path scene = fs::path(MIRAGE_TESTS_DIR) / "render/scenes/framebuffer_motion.mi";
    fs::copy_file(scene, dir / "framebuffer_motion.mi", fs::copy_options::overwrite_existing);
    // Outputs are written relative to the working folder, as mental ray's are.
    const auto r = mirage::test::run_mirage({(dir / "framebuffer_motion.mi").string(), "-L", MIRAGE_FB_SHADER_DIR},
                                            dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    OIIO::ImageBuf colour = read(dir / "colour.exr"), fb = read(dir / "fb0.exr"), motion = read(dir / "motion.exr");
    ASSERT_TRUE(colour.initialized() && fb.initialized() && motion.initialized()) << r.output;
    // mi_fb_put succeeded on every sample (green 1).
    EXPECT_EQ(colour.getchannel(32, 32, 0, 1), 1.0f);
    for (auto [i, j] : {std::pair{32, 32}, {10, 20}, {50, 45}, {7, 56}}) {
        const int row = 63 - j;  // file rows run top-down
        EXPECT_NEAR(fb.getchannel(i, row, 0, 0), (i + 0.5 - 32) / 12.8, 0.004) << i << "," << j;
        EXPECT_NEAR(fb.getchannel(i, row, 0, 1), (j + 0.5 - 32) / 12.8, 0.004) << i << "," << j;
        EXPECT_EQ(fb.getchannel(i, row, 0, 2), 1.0f);
        EXPECT_NEAR(motion.getchannel(i, row, 0, 0), 6.4f, 1e-3);
        EXPECT_NEAR(motion.getchannel(i, row, 0, 1), -3.2f, 1e-3);
    }
    EXPECT_EQ(fb.getchannel(2, 2, 0, 0), 0.0f);  // off the plane: nothing written
    EXPECT_EQ(fb.getchannel(2, 2, 0, 2), 0.0f);
    EXPECT_EQ(motion.getchannel(2, 2, 0, 0), 0.0f);
}

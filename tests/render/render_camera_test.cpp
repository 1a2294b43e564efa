// Camera projection through the whole program, both dialects: constant-coloured markers at known
// world (mi3) or camera-space (mi1) positions must land on the pixels derived by hand from
// focal, aperture, aspect, resolution, offset, window, clip and `focal infinity`. Each scene in
// tests/render/scenes/camera_*.mi carries its derivation in its head comment; the numbers are
// repeated here where they are asserted.
//
// Every marker is a square 2.8 pixels across centred on a pixel centre, rendered at one sample
// per pixel with a one-pixel box filter: its centre pixel is fully covered (the marker's colour
// exactly, alpha 1) wherever the sample falls, the pixels around it are partly covered, and every
// pixel two or more away is empty. So a projection off by one pixel fails.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../test_support.h"

namespace mirage::test {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(MIRAGE_TESTS_DIR) + "/render/scenes/";

struct Marker {
    const char* name;
    int x, y;           // raster pixel: origin at the lower left
    float r, g, b;
};

OIIO::ImageBuf render_scene(const std::string& scene, std::string* log) {
    const fs::path dir = fs::temp_directory_path() / "mirage_camera_tests";
    fs::create_directories(dir);
    const std::string out = (dir / (fs::path(scene).stem().string() + ".exr")).string();
    RunResult r = run_mirage({kScenes + scene, "-o", out, "--threads", "2"});
    *log = r.output;
    if (r.exit_code != 0) return {};
    OIIO::ImageBuf img(out);
    img.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return img;
}

// A channel of raster pixel (x, y) (the file's row 0 is the top row).
float at(const OIIO::ImageBuf& img, int x, int y, int channel) {
    return img.getchannel(x, img.spec().height - 1 - y, 0, channel);
}

bool empty(const OIIO::ImageBuf& img, int x, int y) {
    for (int c = 0; c < 4; ++c)
        if (at(img, x, y, c) != 0) return false;
    return true;
}

// Pixel (x, y) shows only the grey 0.25 backdrop (opaque), or is empty when `grey` is 0.
bool only_backdrop(const OIIO::ImageBuf& img, int x, int y, float grey) {
    if (grey == 0) return empty(img, x, y);
    for (int c = 0; c < 3; ++c)
        if (std::abs(at(img, x, y, c) - grey) > 1e-3f) return false;
    return at(img, x, y, 3) == 1;
}

// The marker's pixel has its colour; the ring of pixels two away shows what is behind: nothing,
// or a backdrop of grey `backdrop`.
void expect_marker(const OIIO::ImageBuf& img, const Marker& m, float backdrop = 0) {
    SCOPED_TRACE(std::string("marker ") + m.name + " at pixel " + std::to_string(m.x) + "," + std::to_string(m.y));
    EXPECT_NEAR(at(img, m.x, m.y, 0), m.r, 1e-3);
    EXPECT_NEAR(at(img, m.x, m.y, 1), m.g, 1e-3);
    EXPECT_NEAR(at(img, m.x, m.y, 2), m.b, 1e-3);
    EXPECT_EQ(at(img, m.x, m.y, 3), 1.0f);
    const int w = img.spec().width, h = img.spec().height;
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
            if (std::abs(dx) != 2 && std::abs(dy) != 2) continue;
            const int x = m.x + dx, y = m.y + dy;
            if (x < 0 || y < 0 || x >= w || y >= h) continue;
            EXPECT_TRUE(only_backdrop(img, x, y, backdrop)) << "pixel " << x << "," << y << " shows the marker";
        }
}

// Nothing is drawn but the markers: every covered pixel is within one pixel of a marker.
void expect_only_markers(const OIIO::ImageBuf& img, const std::vector<Marker>& markers) {
    int stray = 0;
    for (int y = 0; y < img.spec().height; ++y)
        for (int x = 0; x < img.spec().width; ++x) {
            if (empty(img, x, y)) continue;
            bool near = false;
            for (const Marker& m : markers) near = near || (std::abs(x - m.x) <= 1 && std::abs(y - m.y) <= 1);
            if (!near && ++stray <= 5) ADD_FAILURE() << "pixel " << x << "," << y << " is drawn but no marker is there";
        }
    EXPECT_EQ(stray, 0);
}

TEST(RenderCamera, Mi3PerspectivePlacedAndTurnedByItsInstance) {
    std::string log;
    OIIO::ImageBuf img = render_scene("camera_mi3_perspective.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    ASSERT_EQ(img.spec().width, 81);
    ASSERT_EQ(img.spec().height, 61);
    // Eye (10, 1, 0) looking along -x: p_cam = (-z, y - 1, x - 10), depth d = 10 - x; a pixel is
    // 0.025 square, the centre (40.5, 30.5):
    //   rx = 40.5 + (2 (-z) / d) / 0.025,  ry = 30.5 + (2 (y - 1) / d) / 0.025.
    const std::vector<Marker> markers = {
        {"red (0, 1, 0), d 10", 40, 30, 1, 0, 0},
        {"green (0, 3, -2.5), d 10: rx 40.5 + 20, ry 30.5 + 16", 60, 46, 0, 1, 0},
        {"blue (0, -1, 3), d 10: rx 40.5 - 24, ry 30.5 - 16", 16, 14, 0, 0, 1},
        {"yellow (5, 2, 1.5), d 5: rx 40.5 - 24, ry 30.5 + 16", 16, 46, 1, 1, 0},
    };
    for (const Marker& m : markers) expect_marker(img, m);
    // The white square behind the eye (x = 15) is drawn nowhere.
    expect_only_markers(img, markers);
}

TEST(RenderCamera, Mi3AspectOffsetAndWindow) {
    std::string log;
    OIIO::ImageBuf img = render_scene("camera_mi3_window.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    ASSERT_EQ(img.spec().width, 80);
    ASSERT_EQ(img.spec().height, 40);
    // Pixels 0.05 wide and 0.1 high (aperture 4, aspect 1, 80 x 40), offset (3, -2), depth 10:
    //   rx = 40 + (2x/10) / 0.05 + 3 = 43 + 4x,  ry = 20 + (2y/10) / 0.1 - 2 = 18 + 2y.
    expect_marker(img, {"red (0.125, 0.25): rx 43.5, ry 18.5", 43, 18, 1, 0, 0}, 0.25f);
    expect_marker(img, {"green (4.125, 5.25): rx 59.5, ry 28.5", 59, 28, 0, 1, 0}, 0.25f);
    // Blue (-9.875, 0.25) projects to pixel (3, 18), left of the window (10 5 70 35): empty, as
    // is everything outside the window, while the grey backdrop fills the inside. (Pixels two
    // away from the window's edges: which edge pixels a window includes is not asserted.)
    EXPECT_TRUE(empty(img, 3, 18));
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 80; ++x) {
            const bool outside = x < 8 || x >= 72 || y < 3 || y >= 37;
            const bool inside = x >= 12 && x < 68 && y >= 7 && y < 33;
            if (outside) {
                EXPECT_TRUE(empty(img, x, y)) << "outside the window: " << x << "," << y;
            }
            const bool by_marker = (std::abs(x - 43) <= 1 && std::abs(y - 18) <= 1) ||
                                   (std::abs(x - 59) <= 1 && std::abs(y - 28) <= 1);
            if (inside && !by_marker) {
                EXPECT_TRUE(only_backdrop(img, x, y, 0.25f)) << "inside the window: " << x << "," << y;
            }
        }
}

TEST(RenderCamera, Mi3ClipPlanesHideWhatIsNearerOrFarther) {
    std::string log;
    OIIO::ImageBuf img = render_scene("camera_mi3_clip.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    ASSERT_EQ(img.spec().width, 41);
    // Eye (0, 0, 2), d = 2 - z, pixel 0.05, centre (20.5, 20.5): rx = 20.5 + 40x/d, ry = 20.5 + 40y/d.
    // clip 4 8 bounds camera-space depth: green (d 6) and yellow (d 7.5, though 8.22 away along
    // its ray) are drawn ...
    const std::vector<Marker> drawn = {
        {"green (0, 0, -4), d 6", 20, 20, 0, 1, 0},
        {"yellow (0, -3.375, -5.5), d 7.5: ry 20.5 - 18", 20, 2, 1, 1, 0},
    };
    for (const Marker& m : drawn) expect_marker(img, m);
    // ... red (d 3, pixel 10 20), white (d 3.8 though 4.09 away, pixel 20 36) and blue (d 10,
    // pixel 30 20) are not.
    EXPECT_TRUE(empty(img, 10, 20));
    EXPECT_TRUE(empty(img, 20, 36));
    EXPECT_TRUE(empty(img, 30, 20));
    expect_only_markers(img, drawn);
}

TEST(RenderCamera, Mi3OrthographicKeepsSizeAtEveryDepth) {
    std::string log;
    OIIO::ImageBuf img = render_scene("camera_mi3_ortho.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    ASSERT_EQ(img.spec().width, 40);
    // focal infinity, aperture 4 over 40 pixels: 0.1 world units a pixel at any depth; the plane
    // is centred on (1, 0): rx = 20 + (x - 1) / 0.1, ry = 20 + y / 0.1.
    const std::vector<Marker> markers = {
        {"red (1.05, 0.05, 0)", 20, 20, 1, 0, 0},
        {"green (2.55, -1.05, -20): rx 35.5, ry 9.5", 35, 9, 0, 1, 0},
        {"blue (-0.45, 1.45, -2): rx 5.5, ry 34.5", 5, 34, 0, 0, 1},
    };
    for (const Marker& m : markers) expect_marker(img, m);
    // The white square behind the camera plane hides nothing.
    expect_only_markers(img, markers);
}

TEST(RenderCamera, Mi1ViewInCameraSpaceWithOffset) {
    std::string log;
    OIIO::ImageBuf img = render_scene("camera_mi1_view.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    ASSERT_EQ(img.spec().width, 60);
    ASSERT_EQ(img.spec().height, 40);
    // Pixel 0.05 square (aperture 3, aspect 1.5, 60 x 40), focal 3, offset (0.5, 0.5):
    //   rx = 30 + 0.5 + (3x/d) / 0.05,  ry = 20 + 0.5 + (3y/d) / 0.05.
    const std::vector<Marker> markers = {
        {"red (0, 0, -6)", 30, 20, 1, 0, 0},
        {"green (1.5, -1.2, -6): rx 30.5 + 15, ry 20.5 - 12", 45, 8, 0, 1, 0},
        {"blue (-1, 0.5, -3): rx 30.5 - 20, ry 20.5 + 10", 10, 30, 0, 0, 1},
    };
    for (const Marker& m : markers) expect_marker(img, m);
    expect_only_markers(img, markers);
}

}  // namespace
}  // namespace mirage::test

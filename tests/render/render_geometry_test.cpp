// Refined geometry through the whole program (engine/refine): subdivision surfaces reach the
// picture with their limit shape and limit normals; degenerate faces are left out with a
// located warning. The numbers are derived in the scenes' head comments.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../test_support.h"

namespace mirage::test {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(MIRAGE_TESTS_DIR) + "/render/scenes/";

fs::path scratch() {
    const fs::path dir = fs::temp_directory_path() / "mirage_geometry_tests";
    fs::create_directories(dir);
    return dir;
}

// A channel of raster pixel (x, y) (the file's row 0 is the top row).
float at(const OIIO::ImageBuf& img, int x, int y, int channel) {
    return img.getchannel(x, img.spec().height - 1 - y, 0, channel);
}

TEST(RefinedGeometry, SubdivisionCubeShowsItsLimitSilhouetteAndNormals) {
    const std::string out = (scratch() / "subdiv_cube.exr").string();
    const RunResult r = run_mirage({kScenes + "subdiv_cube.mi", "-o", out, "--threads", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    OIIO::ImageBuf img(out);
    ASSERT_TRUE(img.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << img.geterror();
    double covered = 0;
    for (int x = 0; x < 128; ++x) covered += at(img, x, 64, 3);
    EXPECT_NEAR(covered, 2 * 32 * 68.0 / 81.0, 0.35);
    // The top centre faces the light down -z: lambert 0.5 * cos 0 (limit normal (0, 0, 1)).
    EXPECT_NEAR(at(img, 64, 64, 0), 0.5, 0.005);
    EXPECT_NEAR(at(img, 64, 64, 3), 1, 1e-6);
    // Off-centre the limit normal tilts: (1 - 68/81 ...) shading falls toward the silhouette.
    EXPECT_LT(at(img, 64 + 24, 64, 0), 0.4);
}

TEST(RefinedGeometry, DegenerateSubdivisionFacesAreLeftOutWithALocatedWarning) {
    const fs::path scene = scratch() / "subdiv_degenerate.mi";
    {
        std::ofstream f(scene);
        // The second face meets vertex 0 three times: nothing to refine there.
        f << "options \"opt\" end options\n"
             "camera \"cam\" resolution 8 8 end camera\n"
             "instance \"cam_i\" \"cam\" transform 1 0 0 0 0 1 0 0 0 0 1 0 0 0 -10 1 end instance\n"
             "object \"bad\" visible on\n group\n  0 0 0  1 0 0  1 1 0  0 1 0\n  v 0 v 1 v 2 v 3\n"
             "  ccmesh \"cc\" polygon 2 vertex 4\n   p 0 1 2 3\n   p 0 0 0\n  end ccmesh\n end group\nend object\n"
             "instance \"bad_i\" \"bad\" end instance\n"
             "instgroup \"root\" \"cam_i\" \"bad_i\" end instgroup\n"
             "render \"root\" \"cam_i\" \"opt\"\n";
    }
    const std::string out = (scratch() / "subdiv_degenerate.exr").string();
    const RunResult r = run_mirage({scene.string(), "-o", out});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("subdiv_degenerate.mi:8:10: warning: surface \"cc\": polygon 1 meets the same position "
                            "twice (corners 0 and 1); left out [subdivision]"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("geometry  32 triangles"), std::string::npos) << r.output;  // the quad, level 2
}

TEST(RefinedGeometry, DisplacementByAKnownTextureMovesTheHitPoint) {
    const fs::path dir = scratch() / "displace";
    fs::create_directories(dir);
    const RunResult r = run_mirage({kScenes + "displace_plane.mi", "--threads", "2"}, dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("geometry  512 triangles"), std::string::npos) << r.output;  // 2 x 4^4
    OIIO::ImageBuf z((dir / "displace_plane_z.exr").string());
    ASSERT_TRUE(z.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << z.geterror();
    for (int y : {10, 16, 21}) {
        EXPECT_NEAR(at(z, 12, y, 0), 5, 1e-4) << "row " << y;      // x = -0.5: not displaced
        EXPECT_NEAR(at(z, 20, y, 0), 4.75, 1e-4) << "row " << y;   // x = +0.5: raised 0.25
        // Pixel 15 covers the ramp: its sample (wherever it falls) sees a height in between.
        EXPECT_GT(at(z, 15, y, 0), 4.75 + 1e-3) << "row " << y;
        EXPECT_LT(at(z, 15, y, 0), 5 - 1e-3) << "row " << y;
    }
}

// A trimmed and holed B-spline patch (scenes/freeform_trimmed.mi): its lit area is the circle
// of radius 1.5 less the unit square hole, pi 1.5^2 - 1 = 6.0686 of the image's 25 square units
// (the regression camera: 5 x 5 units on z = 0); the surface's value is 0.05 + 0.5 = 0.55.
TEST(RefinedGeometry, TrimmedAndHoledPatchCoversTheAnalyticArea) {
    const std::string out = (scratch() / "freeform_trimmed.exr").string();
    const RunResult r = run_mirage({kScenes + "freeform_trimmed.mi", "-o", out, "--threads", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    OIIO::ImageBuf img(out);
    ASSERT_TRUE(img.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << img.geterror();
    double alpha = 0, red = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) alpha += at(img, x, y, 3), red += at(img, x, y, 0);
    const double area = 3.14159265358979 * 1.5 * 1.5 - 1;
    EXPECT_NEAR(alpha / 4096, area / 25, 0.002);
    EXPECT_NEAR(red / 4096, 0.55 * area / 25, 0.0012);
    EXPECT_EQ(at(img, 32, 32, 3), 0) << "the hole";
    EXPECT_NEAR(at(img, 32 + 13, 32, 0), 0.55, 5e-4);  // x = 1 on the ring (a half-float file)
    EXPECT_EQ(at(img, 32 + 22, 32, 3), 0) << "outside the trim circle";  // x = 1.7
}

// scenes/freeform_patches.mi: the NURBS half cylinder's ridge (x = 1.4, z = 0.8, seen at depth
// 4.2: raster x = 32 + 64 * 1.4 / 4.2 = 53.3) faces the light: 0.05 + 0.5 n_z with n_z > 0.999
// over the pixel; the Bezier dome's top likewise; the connected pair's seam (x = 0) shows no
// background anywhere along it.
TEST(RefinedGeometry, FreeFormPatchesShadeByTheirExactNormalsAndTheSeamIsClosed) {
    const std::string out = (scratch() / "freeform_patches.exr").string();
    const RunResult r = run_mirage({kScenes + "freeform_patches.mi", "-o", out, "--threads", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
    OIIO::ImageBuf img(out);
    ASSERT_TRUE(img.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << img.geterror();
    for (int y : {42, 50, 58}) EXPECT_NEAR(at(img, 53, y, 0), 0.55, 0.001) << "ridge row " << y;
    // Rows across the pair (y from -2 to -0.4): both pixels beside x = 0 fully covered.
    for (int y = 8; y <= 26; ++y)
        for (int x : {31, 32}) EXPECT_EQ(at(img, x, y, 3), 1) << "seam pixel " << x << ", " << y;
}

}  // namespace
}  // namespace mirage::test

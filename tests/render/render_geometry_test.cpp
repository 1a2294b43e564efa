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

}  // namespace
}  // namespace mirage::test

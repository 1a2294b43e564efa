// Textures through the program: the footprint mirage derives for lookups (hand-derived numbers),
// MIP-mapping against aliasing on a receding checkerboard (RMS against a supersampled
// reference), missing texture files (the message, every folder searched; the fallback), and
// --make-tx. Textures are written here with OpenImageIO into a temporary folder.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/test_support.h"

namespace fs = std::filesystem;
using mirage::test::run_mirage;
using mirage::test::write_text;

namespace {

fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("mirage_texture_render_" + std::to_string(::getpid())) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

OIIO::ImageBuf read(const fs::path& p) {
    OIIO::ImageBuf img(p.string());
    img.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return img;
}

// The top-down camera of the regression scenes: eye (0, 0, 5) looking down -z, aperture 2,
// focal 2, 64 x 64, so a pixel is 5 * 2 / (2 * 64) = 0.078125 units on the plane z = 0.
const char* kTopDown = R"(
camera "cam" resolution 64 64 aperture 2 focal 2 aspect 1 end camera
instance "cam_i" "cam" transform 1 0 0 0  0 1 0 0  0 0 1 0  0 0 -5 1 end instance
light "sun" "mib_light_infinite" ("color" 1 1 1, "shadow" off, "factor" 0) direction 0 0 -1 end light
instance "sun_i" "sun" end instance
)";

// A plane -2..2 in x and y at z = 0, texture space 0 = ((x + 2) / 4, (y + 2) / 4).
const char* kPlane = R"(
object "plane" visible on shadow on trace on
    group
        -2 -2 0  2 -2 0  2 2 0  -2 2 0
        0 0 0  1 0 0  1 1 0  0 1 0
        v 0 t 4  v 1 t 5  v 2 t 6  v 3 t 7
        p "m" 0 1 2 3
    end group
end object
instance "plane_i" "plane" end instance
instgroup "root" "cam_i" "sun_i" "plane_i" end instgroup
render "root" "cam_i" "opt"
)";

std::string textured_scene(const std::string& texture_statement) {
    return std::string("link \"base.so\"\n$include <base.mi>\noptions \"opt\" samples 0 0 shadow off end options\n") +
           kTopDown + texture_statement +
           "\nshader \"look\" \"mib_texture_lookup2\" (\"tex\" \"img\", \"factor\" 1)\n"
           "material \"m\" \"mib_illum_lambert\" (\"ambience\" 0 0 0, \"diffuse\" = \"look\", \"lights\" [\"sun_i\"]) "
           "end material\n" +
           kPlane;
}

}  // namespace

// mi_raster_unit and mi_texture_filter_project on the plane z = 0 seen from z = 5: one pixel is
// 0.078125 units in x and y everywhere (the plane is parallel to the image plane), and texture
// space 0 changes by 1/4 per unit, so du per pixel is 0.01953125.
TEST(TextureFootprint, RasterUnitAndProjectedDiscOnAPlane) {
    const fs::path dir = temp_dir("footprint");
    write_text((dir / "probe.mi").string(),
               std::string("link \"footprint_probe.so\"\n"
                           "declare shader color \"footprint_probe\" () version 1 apply material end declare\n"
                           "link \"base.so\"\n$include <base.mi>\n"
                           "options \"opt\" samples 0 0 shadow off end options\n") +
                   kTopDown + "material \"m\" \"footprint_probe\" () end material\n" + kPlane);
    const auto r = run_mirage({(dir / "probe.mi").string(), "-L", MIRAGE_TEXTURE_SHADER_DIR, "-o", (dir / "probe.exr").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    OIIO::ImageBuf img = read(dir / "probe.exr");
    ASSERT_TRUE(img.initialized());
    int checked = 0;
    for (int y = 8; y < 56; y += 4)
        for (int x = 8; x < 56; x += 4) {
            EXPECT_NEAR(img.getchannel(x, y, 0, 0), 0.078125, 1e-5) << x << "," << y;
            EXPECT_NEAR(img.getchannel(x, y, 0, 1), 0.078125, 1e-5) << x << "," << y;
            EXPECT_NEAR(img.getchannel(x, y, 0, 2), 0.01953125, 1e-6) << x << "," << y;
            EXPECT_EQ(img.getchannel(x, y, 0, 3), 1.0f) << x << "," << y;
            ++checked;
        }
    EXPECT_EQ(checked, 144);
}

// A checkerboard floor receding to the horizon. The reference: the unfiltered texture at 256
// samples per pixel. At 1 sample per pixel, the `filter` (MIP-mapped) texture must be clearly
// closer to it than the same texture without `filter` (bilinear at the finest level, which
// aliases into noise toward the horizon).
TEST(TextureMipmap, ReducesAliasingOnARecedingCheckerboard) {
    const fs::path dir = temp_dir("mipmap");
    {
        OIIO::ImageBuf chk(OIIO::ImageSpec(64, 64, 3, OIIO::TypeDesc::FLOAT));
        const float black[3] = {0, 0, 0}, white[3] = {1, 1, 1};
        ASSERT_TRUE(OIIO::ImageBufAlgo::checker(chk, 8, 8, 1, black, white));
        ASSERT_TRUE(chk.write((dir / "checker.exr").string()));
    }
    // filter: the texture says `filter`; elliptical: looked up by mib_texture_filter_lookup;
    // x_width >= 0: looked up by mi_lookup_color_texture_x with that filter width.
    auto scene = [&](bool filter, bool elliptical = false, double x_width = -1) {
        std::string look = elliptical ? "shader \"look\" \"mib_texture_filter_lookup\" (\"tex\" \"img\", \"coord\" = \"uv\", "
                                        "\"bilinear\" on)\n"
                                      : "shader \"look\" \"mib_texture_lookup2\" (\"tex\" \"img\", \"factor\" 1)\n";
        if (x_width >= 0)
            look = "shader \"look\" \"texture_x_lookup\" (\"tex\" \"img\", \"filter\" " + std::to_string(x_width) + ")\n";
        return std::string("link \"footprint_probe.so\"\n"
                           "declare shader color \"texture_x_lookup\" (color texture \"tex\", scalar \"filter\") "
                           "version 1 apply texture, material end declare\n"
                           "link \"base.so\"\n$include <base.mi>\n"
                           "options \"opt\" samples 0 0 shadow off end options\n"
                           "camera \"cam\" resolution 96 64 aperture 2 focal 1 aspect 1.5 end camera\n"
                           "instance \"cam_i\" \"cam\" end instance\n"
                           "light \"sun\" \"mib_light_infinite\" (\"color\" 1 1 1, \"shadow\" off, \"factor\" 0) "
                           "direction 0 -1 0 end light\n"
                           "instance \"sun_i\" \"sun\" end instance\n") +
               (filter ? "filter " : "") +
               "color texture \"img\" \"checker.exr\"\n"
               "shader \"uv\" \"mib_texture_vector\" (\"select\" 0)\n" + look +
               "material \"m\" \"mib_illum_lambert\" (\"ambience\" 0 0 0, \"diffuse\" = \"look\", \"lights\" "
               "[\"sun_i\"]) end material\n"
               "object \"floor\" visible on shadow on trace on\n  group\n"
               "    -60 -1 -0.5  60 -1 -0.5  60 -1 -400  -60 -1 -400\n"
               "    -30 0.25 0  30 0.25 0  30 200 0  -30 200 0\n"
               "    v 0 t 4  v 1 t 5  v 2 t 6  v 3 t 7\n    p \"m\" 0 1 2 3\n  end group\nend object\n"
               "instance \"floor_i\" \"floor\" end instance\n"
               "instgroup \"root\" \"cam_i\" \"sun_i\" \"floor_i\" end instgroup\n"
               "render \"root\" \"cam_i\" \"opt\"\n";
    };
    write_text((dir / "plain.mi").string(), scene(false));
    write_text((dir / "filtered.mi").string(), scene(true));
    write_text((dir / "elliptical.mi").string(), scene(false, true));
    write_text((dir / "x0.mi").string(), scene(false, false, 0));
    write_text((dir / "x1.mi").string(), scene(false, false, 1));
    auto render = [&](const std::string& mi, const std::string& out, int level) {
        const auto r = run_mirage({(dir / mi).string(), "-L", MIRAGE_TEXTURE_SHADER_DIR, "--samples", std::to_string(level),
                                   std::to_string(level), "-o", (dir / out).string()});
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return read(dir / out);
    };
    OIIO::ImageBuf ref = render("plain.mi", "ref.exr", 4);  // 4^4 = 256 samples per pixel
    OIIO::ImageBuf point = render("plain.mi", "point.exr", 0);
    OIIO::ImageBuf mip = render("filtered.mi", "mip.exr", 0);
    OIIO::ImageBuf ell = render("elliptical.mi", "elliptical.exr", 0);
    ASSERT_TRUE(ref.initialized() && point.initialized() && mip.initialized() && ell.initialized());
    const auto c_point = OIIO::ImageBufAlgo::compare(point, ref, 0.05f, 0.05f);
    const auto c_mip = OIIO::ImageBufAlgo::compare(mip, ref, 0.05f, 0.05f);
    const auto c_ell = OIIO::ImageBufAlgo::compare(ell, ref, 0.05f, 0.05f);
    std::printf("receding checkerboard, RMS against 256 spp: unfiltered 1 spp %.4f, MIP-mapped 1 spp %.4f, "
                "mib_texture_filter_lookup 1 spp %.4f\n",
                c_point.rms_error, c_mip.rms_error, c_ell.rms_error);
    EXPECT_GT(c_point.rms_error, 0.05);  // the unfiltered render does alias
    EXPECT_LT(c_mip.rms_error, 0.6 * c_point.rms_error);
    EXPECT_LT(c_ell.rms_error, 0.6 * c_point.rms_error);
    // mi_lookup_color_texture_x on the texture without `filter`: width 1 MIP-maps exactly as
    // the `filter` texture does; width 0 is the unfiltered lookup.
    OIIO::ImageBuf x0 = render("x0.mi", "x0.exr", 0), x1 = render("x1.mi", "x1.exr", 0);
    EXPECT_EQ(OIIO::ImageBufAlgo::compare(x1, mip, 0.0f, 0.0f).maxerror, 0.0);
    EXPECT_EQ(OIIO::ImageBufAlgo::compare(x0, point, 0.0f, 0.0f).maxerror, 0.0);
    // The same picture for any thread count (OpenImageIO's lookups are pure functions).
    const auto one = run_mirage({(dir / "filtered.mi").string(), "-L", MIRAGE_TEXTURE_SHADER_DIR, "--threads", "1", "-o",
                                 (dir / "t1.exr").string()});
    const auto two = run_mirage({(dir / "filtered.mi").string(), "-L", MIRAGE_TEXTURE_SHADER_DIR, "--threads", "2", "-o",
                                 (dir / "t2.exr").string()});
    ASSERT_EQ(one.exit_code, 0) << one.output;
    ASSERT_EQ(two.exit_code, 0) << two.output;
    const auto same = OIIO::ImageBufAlgo::compare(read(dir / "t1.exr"), read(dir / "t2.exr"), 0.0f, 0.0f);
    EXPECT_EQ(same.maxerror, 0.0);
}

TEST(TextureFiles, MissingFileNamesEveryFolderSearched) {
    const fs::path dir = temp_dir("missing");
    write_text((dir / "scene.mi").string(), textured_scene("color texture \"img\" \"nowhere/wood.png\"\n"));
    ::setenv("MI_TEXTURE_PATH", "/nonexistent/env_a:/nonexistent/env_b", 1);
    const auto r = run_mirage({(dir / "scene.mi").string(), "-T", "/nonexistent/t1", "-T", "/nonexistent/t2", "-o",
                               (dir / "out.exr").string()});
    ::unsetenv("MI_TEXTURE_PATH");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    // The texture statement is on line 9 of the scene (after the options, the camera and the light).
    const std::string expected = "scene.mi:9:15: error: texture \"img\": file \"nowhere/wood.png\" not found (searched " +
                                 dir.string() + ", /nonexistent/t1, /nonexistent/t2, /nonexistent/env_a, " +
                                 "/nonexistent/env_b; add folders with -T DIR or MI_TEXTURE_PATH) [missing-texture]";
    EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "out.exr"));
}

TEST(TextureFiles, FallbackRendersTheStandInAndWarns) {
    const fs::path dir = temp_dir("fallback");
    write_text((dir / "scene.mi").string(), textured_scene("color texture \"img\" \"wood.png\"\n"));
    const auto r = run_mirage({(dir / "scene.mi").string(), "--texture-fallback", "-o", (dir / "out.exr").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("warning: texture \"img\": file \"wood.png\" not found"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("[missing-texture]"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("renders as the fallback colour"), std::string::npos) << r.output;
    OIIO::ImageBuf img = read(dir / "out.exr");
    ASSERT_TRUE(img.initialized());
    // (The EXR holds half floats: 0.8 is 0.7998.)
    EXPECT_NEAR(img.getchannel(32, 32, 0, 0), 1.0, 1e-3);
    EXPECT_NEAR(img.getchannel(32, 32, 0, 1), 0.0, 1e-3);
    EXPECT_NEAR(img.getchannel(32, 32, 0, 2), 0.8, 1e-3);
}

// Found through -T; --make-tx writes a tiled MIP-mapped .tx beside the file; the summary counts
// it and shows --texture-cache; --texture-stats adds OpenImageIO's report; the colour decision
// is logged once per texture at -v 5.
TEST(TextureFiles, MakeTxAndSummary) {
    const fs::path dir = temp_dir("maketx");
    fs::create_directories(dir / "maps");
    {
        OIIO::ImageBuf img(OIIO::ImageSpec(128, 128, 3, OIIO::TypeDesc::UINT8));
        const float grey[3] = {0.5f, 0.5f, 0.5f};
        OIIO::ImageBufAlgo::fill(img, grey);
        ASSERT_TRUE(img.write((dir / "maps" / "grey.png").string()));
    }
    write_text((dir / "scene.mi").string(), textured_scene("color texture \"img\" \"grey.png\"\n"));
    auto plain = run_mirage({(dir / "scene.mi").string(), "-T", (dir / "maps").string(), "-o", (dir / "a.exr").string()});
    ASSERT_EQ(plain.exit_code, 0) << plain.output;
    EXPECT_NE(plain.output.find("is untiled and without MIP levels; --make-tx would make a tiled, MIP-mapped"),
              std::string::npos)
        << plain.output;
    auto made = run_mirage({(dir / "scene.mi").string(), "-T", (dir / "maps").string(), "--make-tx", "-v", "5",
                            "--texture-cache", "64", "--texture-stats", "-o", (dir / "b.exr").string()});
    ASSERT_EQ(made.exit_code, 0) << made.output;
    EXPECT_TRUE(fs::exists(dir / "maps" / "grey.tx"));
    EXPECT_NE(made.output.find("1 file, 0 inline, 0 fallback; 1 converted"), std::string::npos) << made.output;
    EXPECT_NE(made.output.find(" of 64 MB, "), std::string::npos) << made.output;  // --texture-cache
    EXPECT_NE(made.output.find("mirage:   texture stats: "), std::string::npos) << made.output;
    EXPECT_NE(made.output.find("grey.tx"), std::string::npos) << made.output;  // the file read
    const std::string decision = "colour: sRGB (file metadata oiio:ColorSpace \"sRGB\"), converted to Linear Rec.709 (sRGB) after the lookup";
    const size_t first = made.output.find(decision);
    EXPECT_NE(first, std::string::npos) << made.output;
    EXPECT_EQ(made.output.find(decision, first + 1), std::string::npos) << "logged once";
    // Both renders read the same texels (0.5 encoded -> 0.214 linear).
    OIIO::ImageBuf a = read(dir / "a.exr"), b = read(dir / "b.exr");
    ASSERT_TRUE(a.initialized() && b.initialized());
    EXPECT_NEAR(a.getchannel(32, 32, 0, 0), 0.2140, 2e-3);
    EXPECT_NEAR(b.getchannel(32, 32, 0, 0), a.getchannel(32, 32, 0, 0), 1e-6);
}

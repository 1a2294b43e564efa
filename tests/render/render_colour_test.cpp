// Colour management through the program: a flat texture of known linear colour seen straight on,
// written as float EXR and 8-bit PNG; the working space, per-texture colour space, display, the
// options' gamma and colorprofile change the numbers as hand-derived values say; bad names are
// located errors. Textures are written here with OpenImageIO into a temporary folder.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/test_support.h"

namespace fs = std::filesystem;
using mirage::test::run_mirage;
using mirage::test::write_text;

namespace {

fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("mirage_colour_render_" + std::to_string(::getpid())) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

// The linear colour of the texture (a float EXR, so linear by its metadata and by the rule).
const float kColour[3] = {0.5f, 0.25f, 0.125f};

// The sRGB and BT.709 encodings by hand, as bytes.
int srgb8(double v) { return int(std::lround((v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055) * 255)); }
int rec709_8(double v) { return int(std::lround((v < 0.018 ? 4.5 * v : 1.099 * std::pow(v, 0.45) - 0.099) * 255)); }

// Linear Rec.709 -> ACEScg (primaries and Bradford D65 -> ACES white, derived by hand; see
// engine/colour/colour_config_test.cpp).
const double kToAP1[3][3] = {{0.6130974024, 0.3395231462, 0.0473794514},
                             {0.0701937225, 0.9163538791, 0.0134523985},
                             {0.0206155929, 0.1095697729, 0.8698146342}};

struct Frame {
    mirage::test::RunResult run;
    float exr[4] = {0, 0, 0, 0};
    int png[3] = {0, 0, 0};
    std::string exr_space, png_space;
};

// Renders a 16 x 16 view of the textured plane (a texture-lookup material, no lighting) with
// `options_extra` in the options block and `args` on the command line; reads the centre pixel.
Frame render(const std::string& name, const std::vector<std::string>& args, const std::string& options_extra = "",
             const std::string& texture_extra = "", const std::string& prelude = "") {
    const fs::path dir = temp_dir(name);
    {
        OIIO::ImageBuf buf(OIIO::ImageSpec(8, 8, 3, OIIO::TypeDesc::FLOAT));
        OIIO::ImageBufAlgo::fill(buf, kColour);
        EXPECT_TRUE(buf.write((dir / "flat.exr").string()));
    }
    const std::string exr = (dir / "out.exr").string(), png = (dir / "out.png").string();
    write_text((dir / "scene.mi").string(),
               "link \"base.so\"\n$include <base.mi>\n" + prelude +
               "options \"opt\" samples 0 0 shadow off " + options_extra + " end options\n"
               "camera \"cam\" resolution 16 16 aperture 2 focal 2 aspect 1\n"
               "  output \"rgba_fp\" \"exr\" \"" + exr + "\"\n"
               "  output \"rgb\" \"png\" \"" + png + "\"\n"
               "end camera\n"
               "instance \"cam_i\" \"cam\" transform 1 0 0 0  0 1 0 0  0 0 1 0  0 0 -5 1 end instance\n"
               "color texture \"img\" " + texture_extra + " \"flat.exr\"\n"
               "material \"m\" \"mib_texture_lookup2\" (\"tex\" \"img\", \"factor\" 1) end material\n"
               "object \"plane\" visible on\n  group\n"
               "    -4 -4 0  4 -4 0  4 4 0  -4 4 0\n    0 0 0  1 0 0  1 1 0  0 1 0\n"
               "    v 0 t 4  v 1 t 5  v 2 t 6  v 3 t 7\n    p \"m\" 0 1 2 3\n  end group\nend object\n"
               "instance \"plane_i\" \"plane\" end instance\n"
               "instgroup \"root\" \"cam_i\" \"plane_i\" end instgroup\n"
               "render \"root\" \"cam_i\" \"opt\"\n");
    std::vector<std::string> all = args;
    all.push_back((dir / "scene.mi").string());
    Frame f;
    f.run = run_mirage(all, dir.string());
    if (f.run.exit_code != 0) return f;
    OIIO::ImageBuf e(exr), p(png);
    e.getpixel(8, 8, f.exr, 4);
    f.exr_space = e.spec().get_string_attribute("colorspace");
    float pf[3];
    p.getpixel(8, 8, pf, 3);
    for (int c = 0; c < 3; ++c) f.png[c] = int(std::lround(pf[c] * 255));
    f.png_space = p.spec().get_string_attribute("oiio:ColorSpace");
    return f;
}

class RenderColour : public ::testing::Test {
protected:
    void SetUp() override { ::unsetenv("OCIO"); }
};

}  // namespace

TEST_F(RenderColour, DefaultLinearWorkingSpaceAndSrgbPng) {
    const Frame f = render("default", {"-v", "5"});
    ASSERT_EQ(f.run.exit_code, 0) << f.run.output;
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(f.exr[c], kColour[c], 1e-6) << c;  // float output: the working space, unchanged
        EXPECT_EQ(f.png[c], srgb8(kColour[c])) << c;    // 188 137 99
    }
    EXPECT_EQ(f.exr_space, "Linear Rec.709 (sRGB)");
    EXPECT_EQ(f.png_space, "sRGB");
    EXPECT_NE(f.run.output.find("mirage:   colour    config mirage-builtin ("), std::string::npos) << f.run.output;
    EXPECT_NE(f.run.output.find("mirage's own), working space Linear Rec.709 (sRGB), 8/16-bit outputs sRGB (display "
                                "sRGB, view Standard)"),
              std::string::npos)
        << f.run.output;
    // The texture's decision, logged once at -v 5.
    const std::string decision = "colour: Linear Rec.709 (sRGB) (file metadata oiio:ColorSpace \"Linear\"), used as stored";
    const size_t at = f.run.output.find(decision);
    EXPECT_NE(at, std::string::npos) << f.run.output;
    EXPECT_EQ(f.run.output.find(decision, at + 1), std::string::npos);
}

// ACEScg: the texture goes through the matrix; the EXR holds the ACEScg numbers; the PNG goes
// back through the display transform to the same bytes.
TEST_F(RenderColour, ACEScgWorkingSpace) {
    const Frame f = render("acescg", {"--working-space", "ACEScg"});
    ASSERT_EQ(f.run.exit_code, 0) << f.run.output;
    for (int r = 0; r < 3; ++r) {
        const double want = kToAP1[r][0] * kColour[0] + kToAP1[r][1] * kColour[1] + kToAP1[r][2] * kColour[2];
        EXPECT_NEAR(f.exr[r], want, 1e-6) << r;
        EXPECT_EQ(f.png[r], srgb8(kColour[r])) << r;
    }
    EXPECT_EQ(f.exr_space, "ACEScg");
    EXPECT_NE(f.run.output.find("working space ACEScg"), std::string::npos) << f.run.output;
}

// The options' colorprofile names the working space when --working-space does not: through a
// colorprofile element's `color space`, or as the name itself.
TEST_F(RenderColour, OptionsColorprofileSetsTheWorkingSpace) {
    const Frame f = render("element", {}, "colorprofile \"wide\"", "",
                           "colorprofile \"wide\" color space \"lin_ap1\" end colorprofile\n");
    ASSERT_EQ(f.run.exit_code, 0) << f.run.output;
    EXPECT_EQ(f.exr_space, "ACEScg");
    EXPECT_NEAR(f.exr[0], kToAP1[0][0] * 0.5 + kToAP1[0][1] * 0.25 + kToAP1[0][2] * 0.125, 1e-6);
    const Frame g = render("name", {}, "colorprofile \"ACEScg\"");
    ASSERT_EQ(g.run.exit_code, 0) << g.run.output;
    EXPECT_EQ(g.exr_space, "ACEScg");
    const Frame h = render("cli_wins", {"--working-space", "linear"}, "colorprofile \"ACEScg\"");
    ASSERT_EQ(h.run.exit_code, 0) << h.run.output;
    EXPECT_EQ(h.exr_space, "Linear Rec.709 (sRGB)");
}

// A per-texture colour space beats the file's metadata: the float file read as sRGB-encoded.
TEST_F(RenderColour, TextureColorspaceOverride) {
    const Frame f = render("override", {"--texture-colorspace", "flat.*=sRGB"});
    ASSERT_EQ(f.run.exit_code, 0) << f.run.output;
    EXPECT_NEAR(f.exr[0], 0.214041, 1e-5);  // ((0.5 + 0.055) / 1.055)^2.4
    EXPECT_EQ(f.png[0], 128);               // and back: sRGB 0.5 is 127.5 of 255, rounded up
    // The texture's own colorprofile does the same when no option matches.
    const Frame g = render("texture_profile", {}, "", "colorprofile \"srgb_tx\"");
    ASSERT_EQ(g.run.exit_code, 0) << g.run.output;
    EXPECT_NEAR(g.exr[0], 0.214041, 1e-5);
}

TEST_F(RenderColour, DisplayAndGamma) {
    const Frame f = render("display", {"--display", "Rec.709"});
    ASSERT_EQ(f.run.exit_code, 0) << f.run.output;
    for (int c = 0; c < 3; ++c) EXPECT_EQ(f.png[c], rec709_8(kColour[c])) << c;  // 180 120 77
    EXPECT_EQ(f.png_space, "Rec.709");
    EXPECT_NEAR(f.exr[0], 0.5, 1e-6);  // float outputs are not display-encoded
    const Frame g = render("gamma", {}, "gamma 2.2");
    ASSERT_EQ(g.run.exit_code, 0) << g.run.output;
    for (int c = 0; c < 3; ++c) EXPECT_EQ(g.png[c], std::lround(std::pow(kColour[c], 1 / 2.2) * 255)) << c;
    EXPECT_EQ(g.png_space, "Gamma2.2");
    EXPECT_NE(g.run.output.find("8/16-bit outputs gamma 2.2 (the options' gamma)"), std::string::npos) << g.run.output;
    // --display given: the display wins over the scene's gamma.
    const Frame h = render("gamma_display", {"--display", "sRGB"}, "gamma 2.2");
    ASSERT_EQ(h.run.exit_code, 0) << h.run.output;
    EXPECT_EQ(h.png[0], srgb8(0.5));
}

TEST_F(RenderColour, BadNamesAreErrors) {
    Frame f = render("bad_working", {"--working-space", "ACEScc"});
    EXPECT_EQ(f.run.exit_code, 1);
    EXPECT_NE(f.run.output.find("mirage: error: working space 'ACEScc' (--working-space): the OpenColorIO config "
                                "'mirage-builtin' has no such colour space"),
              std::string::npos)
        << f.run.output;
    f = render("bad_config", {"--ocio-config", "/nonexistent/studio.ocio"});
    EXPECT_EQ(f.run.exit_code, 1);
    EXPECT_NE(f.run.output.find("cannot read the OpenColorIO config '/nonexistent/studio.ocio' (--ocio-config): no "
                                "such file [colour-config]"),
              std::string::npos)
        << f.run.output;
    f = render("bad_texture", {}, "", "colorprofile \"AdobeRGB\"");
    EXPECT_EQ(f.run.exit_code, 1);
    EXPECT_NE(f.run.output.find("scene.mi:9:15: error: texture \"img\": colorprofile \"AdobeRGB\": the OpenColorIO "
                                "config 'mirage-builtin' has no such colour space"),
              std::string::npos)
        << f.run.output;
    EXPECT_NE(f.run.output.find("[colour-space]"), std::string::npos);
    f = render("bad_rule", {"--texture-colorspace", "nonsense"});
    EXPECT_EQ(f.run.exit_code, 2);
    EXPECT_NE(f.run.output.find("expected PATTERN=SPACE"), std::string::npos) << f.run.output;
}

#include "engine/render/image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/build_info.h"

using namespace mirage;
namespace fs = std::filesystem;
namespace OIIO = OIIO_NAMESPACE;

namespace {

class ImageWrite : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir = fs::temp_directory_path() /
              ("mirage_image_test_" + std::to_string(::getpid()) + "_" + info->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
        // 4x3, raster order (row 0 at the bottom): pixel (x, y) = (x/4, y/3, 0.5, alpha).
        img.resize(4, 3);
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 4; ++x) {
                const size_t i = img.index(x, y);
                img.color[i] = {float(x) / 4, float(y) / 3, 0.5f, 0.25f * float(x + 1)};
                img.depth[i] = float(10 * y + x) + 0.5f;
                img.normal[i] = {float(x), float(y), -1};
                img.label[i] = 100000u + uint32_t(10 * y + x);
                img.coverage[i] = float(x) / 3;
            }
    }
    void TearDown() override { fs::remove_all(dir); }

    std::string path(const char* name) const { return (dir / name).string(); }
    Output output(std::string type, std::string format, std::string file) const {
        Output o;
        o.loc = {1, 7, 5, 0};
        o.type = std::move(type);
        o.format = std::move(format);
        o.file = std::move(file);
        return o;
    }
    bool write(const Camera& cam, std::string override_path = "") {
        OutputOptions opt;
        opt.override_path = std::move(override_path);
        opt.scene_path = "scene.mi";
        return write_outputs(cam, img, opt, diags);
    }
    bool write(const Camera& cam, const OutputOptions& opt) { return write_outputs(cam, img, opt, diags); }
    std::vector<std::string> ids() const {
        std::vector<std::string> r;
        for (const Diagnostic& d : diags.all()) r.push_back(d.id);
        return r;
    }
    // Files in the folder other than the expected ones (temporaries left behind).
    std::vector<std::string> listing() const {
        std::vector<std::string> r;
        for (const auto& e : fs::directory_iterator(dir)) r.push_back(e.path().filename().string());
        std::sort(r.begin(), r.end());
        return r;
    }

    fs::path dir;
    FrameImage img;
    SourceFiles files;
    Diagnostics diags{files};
};

struct Read {
    OIIO::ImageSpec spec;
    std::vector<float> f;       // as float
    std::vector<uint8_t> u8;    // as 8 bit (for integer files)
    std::vector<uint32_t> u32;  // as uint32 (for tag files)
};

// `straight`: keep unassociated alpha as stored (OpenImageIO premultiplies on reading by default).
Read read(const std::string& p, bool straight = false) {
    Read r;
    OIIO::ImageSpec config;
    if (straight) config.attribute("oiio:UnassociatedAlpha", 1);
    auto in = OIIO::ImageInput::open(p, &config);
    EXPECT_TRUE(in) << p << ": " << OIIO::geterror();
    if (!in) return r;
    r.spec = in->spec();
    const size_t n = size_t(r.spec.width) * size_t(r.spec.height) * size_t(r.spec.nchannels);
    r.f.resize(n);
    EXPECT_TRUE(in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::FLOAT, r.f.data()));
    if (r.spec.format == OIIO::TypeDesc::UINT8) {
        r.u8.resize(n);
        EXPECT_TRUE(in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::UINT8, r.u8.data()));
    }
    if (r.spec.format == OIIO::TypeDesc::UINT32) {
        r.u32.resize(n);
        EXPECT_TRUE(in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::UINT32, r.u32.data()));
    }
    in->close();
    return r;
}

std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

// The sRGB encoding (IEC 61966-2-1) by hand, clamped to [0, 1] as integer files are.
float linear_to_srgb(float linear) {
    const float x = std::clamp(linear, 0.0f, 1.0f);
    if (!(x > 0.0031308f)) return x > 0 ? 12.92f * x : 0.0f;
    return 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

uint8_t srgb8(float linear) { return uint8_t(std::lround(linear_to_srgb(linear) * 255)); }

}  // namespace

TEST(Srgb, HandFormula) {
    EXPECT_NEAR(linear_to_srgb(0.5f), 0.735357f, 1e-5f);
    EXPECT_NEAR(linear_to_srgb(0.18f), 0.461356f, 1e-5f);
    EXPECT_EQ(srgb8(0.5f), 188);
    EXPECT_EQ(srgb8(0.2159f), 128);  // sRGB 128/255 = 0.50196
    EXPECT_EQ(srgb8(1.0f / 255), 13);
}

// The default display transform (OpenColorIO, mirage's config) gives the bytes of the sRGB
// formula for a ramp of linear values, including out-of-range ones and NaN (0).
TEST_F(ImageWrite, PngBytesAreTheSrgbEncoding) {
    const float values[] = {0, 0.001f, 0.0031308f, 0.01f, 0.05f, 0.18f, 0.2159f, 0.5f, 0.9f, 1, 7, -0.5f};
    img.resize(12, 1);
    for (int x = 0; x < 12; ++x) img.color[img.index(x, 0)] = {values[x], values[x], x == 0 ? std::nanf("") : values[x], 1};
    Camera cam;
    cam.outputs.push_back(output("rgb", "png", path("ramp.png")));
    ASSERT_TRUE(write(cam));
    const Read r = read(path("ramp.png"));
    ASSERT_EQ(r.u8.size(), 36u);
    for (int x = 0; x < 12; ++x) {
        EXPECT_EQ(r.u8[size_t(x) * 3], srgb8(values[x])) << values[x];
        EXPECT_EQ(r.u8[size_t(x) * 3 + 2], x == 0 ? 0 : srgb8(values[x])) << values[x];
    }
    EXPECT_EQ(r.spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
}

TEST_F(ImageWrite, PngRgbIsSrgbAndTopRowFirst) {
    Camera cam;
    cam.outputs.push_back(output("rgb", "png", path("a.png")));
    ASSERT_TRUE(write(cam)) << (diags.all().empty() ? "" : diags.all()[0].message);
    const Read r = read(path("a.png"));
    EXPECT_EQ(r.spec.width, 4);
    EXPECT_EQ(r.spec.height, 3);
    ASSERT_EQ(r.spec.nchannels, 3);
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::UINT8);
    ASSERT_EQ(r.u8.size(), 36u);
    for (int fy = 0; fy < 3; ++fy)
        for (int x = 0; x < 4; ++x) {
            const int ry = 2 - fy;  // the bottom raster row is the last file row
            const size_t o = size_t(fy * 4 + x) * 3;
            EXPECT_EQ(r.u8[o], srgb8(float(x) / 4)) << x << "," << fy;
            EXPECT_EQ(r.u8[o + 1], srgb8(float(ry) / 3)) << x << "," << fy;
            EXPECT_EQ(r.u8[o + 2], 188);
        }
    EXPECT_EQ(r.spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
    EXPECT_EQ(listing(), std::vector<std::string>{"a.png"});
}

TEST_F(ImageWrite, PngRgbaIsStraightAlpha) {
    img.color[img.index(0, 2)] = {0.125f, 0.0625f, 0, 0.25f};  // premultiplied: straight (0.5, 0.25, 0)
    img.color[img.index(1, 2)] = {0.5f, 0.5f, 0.5f, 0};        // alpha 0: colour kept (additive)
    Camera cam;
    cam.outputs.push_back(output("rgba", "png", path("a.png")));
    ASSERT_TRUE(write(cam));
    const Read r = read(path("a.png"), true);
    ASSERT_EQ(r.spec.nchannels, 4);
    EXPECT_EQ(r.spec.alpha_channel, 3);
    // File row 0 is raster row 2. Colour is divided by alpha, then sRGB-encoded; alpha is linear.
    EXPECT_EQ(r.u8[0], 188);
    EXPECT_EQ(r.u8[1], srgb8(0.25f));
    EXPECT_EQ(r.u8[2], 0);
    EXPECT_EQ(r.u8[3], 64);
    EXPECT_EQ(r.u8[4], 188);
    EXPECT_EQ(r.u8[7], 0);
    for (int x = 2; x < 4; ++x) EXPECT_EQ(r.u8[size_t(x) * 4 + 3], uint8_t(std::lround(0.25 * (x + 1) * 255)));
}

// An output's colorprofile replaces the display transform (integer files) or the working space
// (float files); the metadata names the space.
TEST_F(ImageWrite, OutputColorprofile) {
    Camera cam;
    cam.outputs.push_back(output("rgb", "png", path("video.png")));
    cam.outputs.back().colorprofile = "Rec709";  // an alias
    cam.outputs.push_back(output("rgb_fp", "exr", path("ap1.exr")));
    cam.outputs.back().colorprofile = "cg";
    OutputOptions opt;
    opt.profile_space = [](const std::string& p) { return p == "cg" ? std::string("ACEScg") : p; };
    ASSERT_TRUE(write(cam, opt)) << (diags.all().empty() ? "" : diags.all()[0].message);
    const Read v = read(path("video.png"));
    EXPECT_EQ(v.spec.get_string_attribute("oiio:ColorSpace"), "Rec.709");
    // BT.709 OETF of 0.5: 1.099 * 0.5^0.45 - 0.099 = 0.705515 -> 180 of 255.
    EXPECT_EQ(v.u8[2], 180);
    const Read a = read(path("ap1.exr"));
    EXPECT_EQ(a.spec.get_string_attribute("colorspace"), "ACEScg");  // EXR: see set_colour_space
    // File pixel (1, 2) is raster (1, 0): (0.25, 0, 0.5) through the Rec.709 -> ACEScg matrix.
    const float* p = &a.f[(2 * 4 + 1) * 3];
    EXPECT_NEAR(p[0], 0.6130974 * 0.25 + 0.0473795 * 0.5, 1e-6);
    EXPECT_NEAR(p[1], 0.0701937 * 0.25 + 0.0134524 * 0.5, 1e-6);
    EXPECT_NEAR(p[2], 0.0206156 * 0.25 + 0.8698146 * 0.5, 1e-6);

    Camera bad;
    bad.outputs.push_back(output("rgb", "png", path("bad.png")));
    bad.outputs.back().colorprofile = "AdobeRGB";
    EXPECT_FALSE(write(bad));
    EXPECT_EQ(ids(), std::vector<std::string>{"colour-space"});
    EXPECT_NE(diags.all()[0].message.find("colorprofile \"AdobeRGB\": the OpenColorIO config 'mirage-builtin' has "
                                          "no such colour space"),
              std::string::npos)
        << diags.all()[0].message;
    EXPECT_EQ(diags.all()[0].location.line, 7u);
}

// In an ACEScg working space the frame's values are ACEScg: float files keep them, 8-bit files go
// through ACEScg -> sRGB display, so the colour that is (0.5, 0.25, 0.125) in linear Rec.709 gives
// the same bytes as it does in the default working space.
TEST_F(ImageWrite, WorkingSpaceACEScg) {
    ColourSettings cs;
    cs.use_environment = false;
    cs.working_space = "ACEScg";
    auto config = ColourConfig::load(cs, diags);
    ASSERT_TRUE(config);
    float c[3] = {0.5f, 0.25f, 0.125f};
    std::string error;
    ColourConfig::builtin().from_working("ACEScg", &error)->apply_rgb(c);
    for (miColor& px : img.color) px = {c[0], c[1], c[2], 1};
    Camera cam;
    cam.outputs.push_back(output("rgb", "png", path("a.png")));
    cam.outputs.push_back(output("rgb_fp", "exr", path("a.exr")));
    OutputOptions opt;
    opt.colour = config.get();
    ASSERT_TRUE(write(cam, opt));
    const Read png = read(path("a.png"));
    EXPECT_EQ(png.spec.get_string_attribute("oiio:ColorSpace"), "sRGB");
    EXPECT_EQ(png.u8[0], srgb8(0.5f));
    EXPECT_EQ(png.u8[1], srgb8(0.25f));
    EXPECT_EQ(png.u8[2], srgb8(0.125f));
    const Read exr = read(path("a.exr"));
    EXPECT_EQ(exr.spec.get_string_attribute("colorspace"), "ACEScg");
    EXPECT_FLOAT_EQ(exr.f[0], c[0]);
    EXPECT_FLOAT_EQ(exr.f[2], c[2]);
}

// The integer encoding can be replaced (the options' gamma: a power 1 / gamma).
TEST_F(ImageWrite, IntegerEncodingGamma) {
    Camera cam;
    cam.outputs.push_back(output("rgb", "png", path("g.png")));
    OutputOptions opt;
    std::string error;
    opt.integer_encoding = ColourConfig::builtin().gamma(2.2, &error);
    opt.integer_space = opt.integer_encoding->target();
    ASSERT_TRUE(write(cam, opt));
    const Read r = read(path("g.png"));
    EXPECT_EQ(r.spec.get_string_attribute("oiio:ColorSpace"), "Gamma2.2");
    EXPECT_EQ(r.u8[2], std::lround(std::pow(0.5, 1 / 2.2) * 255));  // 186, where sRGB gives 188
}

TEST_F(ImageWrite, Png16Bit) {
    Camera cam;
    cam.outputs.push_back(output("rgb_16", "png", path("a.png")));
    ASSERT_TRUE(write(cam));
    const Read r = read(path("a.png"));
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::UINT16);
    EXPECT_NEAR(r.f[2], linear_to_srgb(0.5f), 1.0f / 65535);
}

TEST_F(ImageWrite, ExrFloatRoundTripsExactly) {
    img.color[img.index(1, 0)] = {-0.125f, 3.14159f, 1e-7f, 12345.678f};  // outside [0, 1] stays
    Camera cam;
    cam.outputs.push_back(output("rgba_fp", "exr", path("a.exr")));
    ASSERT_TRUE(write(cam));
    const Read r = read(path("a.exr"));
    ASSERT_EQ(r.spec.nchannels, 4);
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::FLOAT);
    for (int fy = 0; fy < 3; ++fy)
        for (int x = 0; x < 4; ++x) {
            const miColor& c = img.color[img.index(x, 2 - fy)];
            const size_t o = size_t(fy * 4 + x) * 4;
            EXPECT_EQ(r.f[o], c.r);
            EXPECT_EQ(r.f[o + 1], c.g);
            EXPECT_EQ(r.f[o + 2], c.b);
            EXPECT_EQ(r.f[o + 3], c.a);
        }
    EXPECT_EQ(r.spec.get_string_attribute("colorspace"), "Linear Rec.709 (sRGB)");
    EXPECT_EQ(r.spec.get_string_attribute("mirage:scene"), "scene.mi");
    EXPECT_EQ(r.spec.get_string_attribute("Software"), std::string("mirage ") + version_string());
}

TEST_F(ImageWrite, ExrDefaultIsHalfRgbIsThreeChannels) {
    Camera cam;
    cam.outputs.push_back(output("rgb", "exr", path("a.exr")));
    ASSERT_TRUE(write(cam));
    const Read r = read(path("a.exr"));
    EXPECT_EQ(r.spec.nchannels, 3);
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::HALF);
    EXPECT_EQ(r.f[2], 0.5f);  // linear, exact in half
}

TEST_F(ImageWrite, DataChannels) {
    Camera cam;
    cam.outputs.push_back(output("z", "exr", path("z.exr")));
    cam.outputs.push_back(output("n", "exr", path("n.exr")));
    cam.outputs.push_back(output("tag", "exr", path("t.exr")));
    cam.outputs.push_back(output("tag", "tif", path("t.tif")));
    cam.outputs.push_back(output("coverage", "exr", path("c.exr")));
    cam.outputs.push_back(output("coverage", "png", path("c.png")));
    ASSERT_TRUE(write(cam)) << (diags.all().empty() ? "" : diags.all()[0].message);
    const Read z = read(path("z.exr"));
    ASSERT_EQ(z.spec.nchannels, 1);
    EXPECT_EQ(z.spec.format, OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(z.f[0], 20.5f);   // file (0, 0) is raster (0, 2)
    EXPECT_EQ(z.f[11], 3.5f);   // file (3, 2) is raster (3, 0)
    const Read n = read(path("n.exr"));
    ASSERT_EQ(n.spec.nchannels, 3);
    EXPECT_EQ(n.f[3 * 5 + 0], 1.0f);  // file (1, 1) is raster (1, 1)
    EXPECT_EQ(n.f[3 * 5 + 1], 1.0f);
    EXPECT_EQ(n.f[3 * 5 + 2], -1.0f);
    for (const char* t : {"t.exr", "t.tif"}) {
        const Read tag = read(path(t));
        ASSERT_EQ(tag.spec.nchannels, 1) << t;
        EXPECT_EQ(tag.spec.format, OIIO::TypeDesc::UINT32) << t;
        ASSERT_EQ(tag.u32.size(), 12u);
        EXPECT_EQ(tag.u32[0], 100020u) << t;
        EXPECT_EQ(tag.u32[11], 100003u) << t;
    }
    const Read c = read(path("c.exr"));
    ASSERT_EQ(c.spec.nchannels, 1);
    EXPECT_EQ(c.f[3], 1.0f);
    const Read c8 = read(path("c.png"));
    ASSERT_EQ(c8.spec.nchannels, 1);
    EXPECT_NEAR(c8.f[1], 1.0f / 3, 1.0f / 65535);  // linear, not sRGB
}

TEST_F(ImageWrite, JpgDropsAlpha) {
    Camera cam;
    cam.outputs.push_back(output("rgba", "jpg", path("a.jpg")));
    ASSERT_TRUE(write(cam));
    EXPECT_EQ(read(path("a.jpg")).spec.nchannels, 3);
}

TEST_F(ImageWrite, OtherFormats) {
    Camera cam;
    cam.outputs.push_back(output("rgba", "rgb", path("a.rgb")));
    cam.outputs.push_back(output("rgb", "ppm", path("a.ppm")));
    cam.outputs.push_back(output("rgba_fp", "tif", path("a.tif")));
    cam.outputs.push_back(output("rgb_fp", "hdr", path("a.hdr")));
    cam.outputs.push_back(output("rgba", "iff", path("a.iff")));
    ASSERT_TRUE(write(cam)) << (diags.all().empty() ? "" : diags.all()[0].message);
    EXPECT_EQ(read(path("a.rgb")).spec.nchannels, 4);
    EXPECT_EQ(read(path("a.ppm")).spec.nchannels, 3);
    EXPECT_EQ(read(path("a.tif")).spec.format, OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(read(path("a.hdr")).spec.nchannels, 3);
    EXPECT_EQ(read(path("a.iff")).spec.nchannels, 4);
    EXPECT_EQ(listing().size(), 5u);
}

TEST_F(ImageWrite, UnknownFormatIsLocated) {
    Camera cam;
    cam.outputs.push_back(output("rgba", "pic", path("a.pic")));
    EXPECT_FALSE(write(cam));
    ASSERT_EQ(ids(), std::vector<std::string>{"output-format"});
    const Diagnostic& d = diags.all()[0];
    EXPECT_EQ(d.location.line, 7u);
    EXPECT_EQ(d.location.column, 5u);
    EXPECT_NE(d.message.find("'pic'"), std::string::npos);
    EXPECT_NE(d.message.find("exr, png"), std::string::npos);
    EXPECT_TRUE(listing().empty());
}

TEST_F(ImageWrite, FormatThatCannotHoldTheData) {
    Camera cam;
    cam.outputs.push_back(output("z", "png", path("z.png")));
    cam.outputs.push_back(output("rgb", "exr", path("ok.exr")));  // later outputs still written
    EXPECT_FALSE(write(cam));
    EXPECT_EQ(ids(), std::vector<std::string>{"output-format"});
    EXPECT_EQ(listing(), std::vector<std::string>{"ok.exr"});
}

TEST_F(ImageWrite, FailedWriteKeepsTheOldFileAndNoTemporary) {
    const std::string target = path("a.hdr");
    { std::ofstream(target) << "old image"; }
    // Radiance files hold three channels: OpenImageIO refuses one, after mirage chose the path.
    Camera cam;
    cam.outputs.push_back(output("z", "hdr", target));
    EXPECT_FALSE(write(cam));
    EXPECT_EQ(ids(), std::vector<std::string>{"output-write"});
    EXPECT_NE(diags.all()[0].message.find(target), std::string::npos);
    EXPECT_EQ(slurp(target), "old image");
    EXPECT_EQ(listing(), std::vector<std::string>{"a.hdr"});
}

TEST_F(ImageWrite, RenameOntoAFolderFailsCleanly) {
    fs::create_directories(dir / "a.png" / "inside");
    Camera cam;
    cam.outputs.push_back(output("rgb", "png", path("a.png")));
    EXPECT_FALSE(write(cam));
    EXPECT_EQ(ids(), std::vector<std::string>{"output-write"});
    EXPECT_TRUE(fs::is_directory(dir / "a.png" / "inside"));
    EXPECT_EQ(listing(), std::vector<std::string>{"a.png"});
}

TEST_F(ImageWrite, ParentIsARegularFile) {
    { std::ofstream(path("file")) << "x"; }
    Camera cam;
    cam.outputs.push_back(output("rgb", "png", path("file") + "/a.png"));
    EXPECT_FALSE(write(cam));
    ASSERT_EQ(ids(), std::vector<std::string>{"output-write"});
    EXPECT_NE(diags.all()[0].message.find("file/a.png"), std::string::npos);
    EXPECT_EQ(diags.all()[0].location.line, 7u);
    EXPECT_EQ(listing(), std::vector<std::string>{"file"});
}

TEST_F(ImageWrite, OverwritesAnExistingImage) {
    Camera cam;
    cam.outputs.push_back(output("rgb", "png", path("a.png")));
    ASSERT_TRUE(write(cam));
    img.color.assign(img.color.size(), miColor{1, 1, 1, 1});
    ASSERT_TRUE(write(cam));
    EXPECT_EQ(read(path("a.png")).u8[0], 255);
    EXPECT_EQ(listing(), std::vector<std::string>{"a.png"});
}

TEST_F(ImageWrite, OverrideReplacesFirstColourOutput) {
    Camera cam;
    cam.outputs.push_back(output("z", "exr", path("z.exr")));
    cam.outputs.push_back(output("rgb", "png", path("a.png")));
    cam.outputs.push_back(output("rgba", "png", path("b.png")));
    ASSERT_TRUE(write(cam, path("o.exr")));
    // The first colour output went to o.exr, as EXR (its extension); the others are unchanged.
    EXPECT_EQ(listing(), (std::vector<std::string>{"b.png", "o.exr", "z.exr"}));
    const Read r = read(path("o.exr"));
    EXPECT_EQ(r.spec.nchannels, 3);
    EXPECT_EQ(r.spec.format, OIIO::TypeDesc::HALF);
}

TEST_F(ImageWrite, OverrideCreatesAnOutput) {
    Camera cam;
    Output shader;
    shader.is_shader = true;
    shader.type = "rgba";
    cam.outputs.push_back(shader);  // output shaders are skipped here
    ASSERT_TRUE(write(cam, path("o.png")));
    EXPECT_EQ(listing(), std::vector<std::string>{"o.png"});
    EXPECT_EQ(read(path("o.png")).spec.nchannels, 4);

    Camera none;
    EXPECT_FALSE(write(none, path("o.xyz")));
    EXPECT_EQ(ids(), std::vector<std::string>{"output-format"});
}

TEST_F(ImageWrite, UnproducedTypeIsAWarning) {
    Camera cam;
    cam.outputs.push_back(output("rgbx", "exr", path("m.exr")));
    cam.outputs.push_back(output("fb0", "exr", path("f.exr")));  // no user buffer 0
    EXPECT_TRUE(write(cam));
    EXPECT_EQ(ids(), (std::vector<std::string>{"output-type", "output-type"}));
    EXPECT_EQ(diags.all()[0].severity, Severity::warning);
    EXPECT_TRUE(listing().empty());
}

TEST_F(ImageWrite, NoOutputsWritesNothing) {
    Camera cam;
    EXPECT_TRUE(write(cam));
    EXPECT_TRUE(diags.all().empty());
    EXPECT_TRUE(listing().empty());
}

// ---------------------------------------------------------------- motion, user buffers, layers

namespace {

// Adds user buffers to the fixture's image: fb0 rgba_fp "fb0" and "diffuse" (rgb_h), "ids" (tag).
void add_users(FrameImage& img) {
    UserBuffer a;
    a.name = "fb0";
    a.index = 0;
    parse_fb_type("rgba_fp", a.type);
    UserBuffer d;
    d.name = "diffuse";
    d.index = 1;
    parse_fb_type("rgb_h", d.type);
    UserBuffer t;
    t.name = "ids";
    t.index = 2;
    parse_fb_type("tag", t.type);
    img.user = {a, d, t};
    const int w = img.width, h = img.height;
    std::vector<miColor> keep = img.color;
    std::vector<float> depth = img.depth;
    std::vector<miVector> normal = img.normal;
    std::vector<uint32_t> label = img.label;
    std::vector<float> coverage = img.coverage;
    img.resize(w, h);
    img.color = keep, img.depth = depth, img.normal = normal, img.label = label, img.coverage = coverage;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = img.index(x, y);
            img.motion[i] = {float(x) - 1.5f, 0.25f * float(y), 0};
            for (int c = 0; c < 4; ++c) img.user[0].data[i * 4 + size_t(c)] = float(c) + 0.125f * float(x);
            for (int c = 0; c < 3; ++c) img.user[1].data[i * 3 + size_t(c)] = 0.5f * float(c) + float(y);
            img.user[2].labels[i] = 7000000u + uint32_t(i);  // > 2^24: exact only as uint32
        }
}

int channel(const OIIO::ImageSpec& spec, const std::string& name) {
    for (size_t i = 0; i < spec.channelnames.size(); ++i)
        if (spec.channelnames[i] == name) return int(i);
    return -1;
}

}  // namespace

TEST_F(ImageWrite, MotionAndUserBuffers) {
    add_users(img);
    Camera cam;
    cam.outputs.push_back(output("m", "exr", path("m.exr")));
    cam.outputs.push_back(output("fb0", "exr", path("fb0.exr")));
    cam.outputs.push_back(output("diffuse", "exr", path("d.exr")));
    cam.outputs.push_back(output("ids", "exr", path("ids.exr")));
    ASSERT_TRUE(write(cam)) << (diags.all().empty() ? "" : diags.all()[0].message);
    const Read m = read(path("m.exr"));
    ASSERT_EQ(m.spec.nchannels, 3);
    EXPECT_EQ(m.spec.channelnames, (std::vector<std::string>{"M.X", "M.Y", "M.Z"}));
    EXPECT_EQ(m.spec.format, OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(m.f[0], -1.5f);  // file (0, 0) is raster (0, 2): (0 - 1.5, 0.25 * 2, 0)
    EXPECT_EQ(m.f[1], 0.5f);
    const Read a = read(path("fb0.exr"));
    ASSERT_EQ(a.spec.nchannels, 4);
    EXPECT_EQ(a.spec.format, OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(a.f[3 * 4 + 2], 2.375f);  // file (3, 0): component 2 + 0.125 * 3
    const Read d = read(path("d.exr"));
    ASSERT_EQ(d.spec.nchannels, 3);
    EXPECT_EQ(d.spec.format, OIIO::TypeDesc::HALF);
    EXPECT_EQ(d.f[(2 * 4 + 1) * 3 + 2], 1.0f);  // file (1, 2) is raster row 0: 0.5 * 2 + 0
    const Read t = read(path("ids.exr"));
    ASSERT_EQ(t.spec.format, OIIO::TypeDesc::UINT32);
    EXPECT_EQ(t.u32[0], 7000000u + 8u);  // raster (0, 2)
}

TEST_F(ImageWrite, OutputsNamingOneExrAreOneLayeredFile) {
    add_users(img);
    Camera cam;
    cam.outputs.push_back(output("rgba_h", "exr", path("all.exr")));
    cam.outputs.push_back(output("z", "exr", path("all.exr")));
    cam.outputs.push_back(output("n", "exr", path("all.exr")));
    cam.outputs.push_back(output("png", "png", path("other.png")));  // between: not part of it
    cam.outputs.push_back(output("diffuse", "exr", path("all.exr")));
    cam.outputs.push_back(output("ids", "exr", path("all.exr")));
    cam.outputs.push_back(output("coverage", "exr", path("all.exr")));
    EXPECT_TRUE(write(cam));  // "png" is not a type: a warning; other.png is not written
    EXPECT_EQ(ids(), std::vector<std::string>{"output-type"});
    EXPECT_EQ(listing(), std::vector<std::string>{"all.exr"});
    const Read r = read(path("all.exr"));
    const std::vector<std::string> names = {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "diffuse.R",
                                            "diffuse.G", "diffuse.B", "ids", "coverage"};
    ASSERT_EQ(r.spec.channelnames.size(), names.size());
    for (const std::string& n : names) EXPECT_GE(channel(r.spec, n), 0) << n;
    EXPECT_EQ(r.spec.alpha_channel, channel(r.spec, "A"));
    EXPECT_EQ(r.spec.z_channel, channel(r.spec, "Z"));
    // Per-channel types: half colour, float data, uint32 labels.
    ASSERT_EQ(r.spec.channelformats.size(), names.size());
    EXPECT_EQ(r.spec.channelformats[size_t(channel(r.spec, "R"))], OIIO::TypeDesc::HALF);
    EXPECT_EQ(r.spec.channelformats[size_t(channel(r.spec, "Z"))], OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(r.spec.channelformats[size_t(channel(r.spec, "diffuse.R"))], OIIO::TypeDesc::HALF);
    EXPECT_EQ(r.spec.channelformats[size_t(channel(r.spec, "ids"))], OIIO::TypeDesc::UINT32);
    const size_t nch = names.size();
    auto at = [&](int fx, int fy, const char* name) { return r.f[(size_t(fy) * 4 + size_t(fx)) * nch + size_t(channel(r.spec, name))]; };
    // File (1, 0) is raster (1, 2): colour (0.25, 2/3, 0.5, 0.5), depth 21.5, normal (1, 2, -1),
    // diffuse (2, 2.5, 3), coverage 1/3.
    EXPECT_EQ(at(1, 0, "R"), 0.25f);
    EXPECT_EQ(at(1, 0, "B"), 0.5f);
    EXPECT_EQ(at(1, 0, "A"), 0.5f);
    EXPECT_EQ(at(1, 0, "Z"), 21.5f);
    EXPECT_EQ(at(1, 0, "N.Y"), 2.0f);
    EXPECT_EQ(at(1, 0, "N.Z"), -1.0f);
    EXPECT_EQ(at(1, 0, "diffuse.G"), 2.5f);
    EXPECT_EQ(at(1, 0, "diffuse.B"), 3.0f);
    EXPECT_FLOAT_EQ(at(1, 0, "coverage"), 1.0f / 3);
    // Labels exactly, read in their own type.
    auto in = OIIO::ImageInput::open(path("all.exr"));
    ASSERT_TRUE(in);
    const int ic = channel(in->spec(), "ids");
    std::vector<uint32_t> labels(12);
    ASSERT_TRUE(in->read_image(0, 0, ic, ic + 1, OIIO::TypeDesc::UINT32, labels.data()));
    EXPECT_EQ(labels[1], 7000000u + 9u);  // raster (1, 2): index 9
    EXPECT_EQ(labels[11], 7000000u + 3u);
}

TEST_F(ImageWrite, TwoLayersWithOneChannelNameFail) {
    Camera cam;
    cam.outputs.push_back(output("z", "exr", path("a.exr")));
    cam.outputs.push_back(output("z", "exr", path("a.exr")));
    EXPECT_FALSE(write(cam));
    EXPECT_EQ(ids(), std::vector<std::string>{"output-write"});
    EXPECT_NE(diags.all()[0].message.find("'Z'"), std::string::npos);
    EXPECT_TRUE(listing().empty());
}

TEST_F(ImageWrite, MetadataInEveryHeader) {
    Camera cam;
    cam.outputs.push_back(output("rgba_fp", "exr", path("a.exr")));
    cam.outputs.push_back(output("rgb", "tif", path("a.tif")));
    cam.outputs.push_back(output("rgb", "png", path("a.png")));
    cam.outputs.push_back(output("z", "exr", path("b.exr")));
    cam.outputs.push_back(output("rgba", "exr", path("b.exr")));  // layered files too
    OutputOptions opt;
    opt.scene_path = "/scenes/x.mi";
    opt.camera_name = "cam1";
    opt.filter = "gauss 2 2";
    opt.samples = "min 0 max 2";
    opt.render_seconds = 12.5;
    opt.date_time = "2026:12:13 19:00:00";
    ASSERT_TRUE(write_outputs(cam, img, opt, diags));
    // Every format: software, date and a one-line description (TIFF, PNG, JPEG keep no others).
    const std::string description =
        "mirage render of /scenes/x.mi, camera cam1, 12.5 s, samples min 0 max 2, filter gauss 2 2";
    for (const char* f : {"a.exr", "a.tif", "a.png", "b.exr"}) {
        const Read r = read(path(f));
        EXPECT_EQ(r.spec.get_string_attribute("Software"), std::string("mirage ") + version_string()) << f;
        EXPECT_EQ(r.spec.get_string_attribute("DateTime"), "2026:12:13 19:00:00") << f;
        EXPECT_EQ(r.spec.get_string_attribute("ImageDescription"), description) << f;
    }
    // EXR: each field as its own attribute.
    for (const char* f : {"a.exr", "b.exr"}) {
        const Read r = read(path(f));
        EXPECT_EQ(r.spec.get_string_attribute("mirage:scene"), "/scenes/x.mi") << f;
        EXPECT_EQ(r.spec.get_string_attribute("mirage:camera"), "cam1") << f;
        EXPECT_EQ(r.spec.get_string_attribute("mirage:filter"), "gauss 2 2") << f;
        EXPECT_EQ(r.spec.get_string_attribute("mirage:samples"), "min 0 max 2") << f;
        EXPECT_FLOAT_EQ(r.spec.get_float_attribute("mirage:render_seconds"), 12.5f) << f;
    }
    const Read now = [&] {
        Camera c2;
        c2.outputs.push_back(output("rgb", "exr", path("c.exr")));
        write(c2);  // no date given: now, in the EXIF form
        return read(path("c.exr"));
    }();
    const std::string dt = now.spec.get_string_attribute("DateTime");
    ASSERT_EQ(dt.size(), 19u);
    EXPECT_EQ(dt[4], ':');
    EXPECT_EQ(dt[10], ' ');
}

// Each format the issue names: written, read back, a pixel checked (integer files: sRGB).
class EveryFormat : public ImageWrite, public ::testing::WithParamInterface<const char*> {};

TEST_P(EveryFormat, WritesAndReadsBack) {
    const std::string fmt = GetParam();
    const std::string file = path(("a." + fmt).c_str());
    // One colour everywhere (JPEG's chroma subsampling would blur a gradient this small);
    // raster row 0 differs so that the flip is seen: its file row is the last.
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x)
            img.color[img.index(x, y)] = y == 0 ? miColor{1, 1, 1, 1} : miColor{0.5f, 0.25f, 0.125f, 1};
    Camera cam;
    cam.outputs.push_back(output(fmt == "hdr" ? "rgb_fp" : "rgb", fmt, file));
    ASSERT_TRUE(write(cam)) << fmt << ": " << (diags.all().empty() ? "" : diags.all()[0].message);
    const Read r = read(file);
    EXPECT_EQ(r.spec.width, 4) << fmt;
    EXPECT_EQ(r.spec.height, 3) << fmt;
    ASSERT_EQ(r.spec.nchannels, 3) << fmt;
    const bool linear = fmt == "exr" || fmt == "hdr";
    auto enc = [&](float v) { return linear ? v : linear_to_srgb(v); };
    // 8-bit: half a step; JPEG: its quantisation; RGBE: a shared exponent, 8-bit mantissas.
    const float tol = fmt == "jpg" ? 0.03f : (fmt == "hdr" ? 0.004f : (fmt == "exr" ? 1e-3f : 0.5f / 255));
    for (const float* p : {&r.f[0], &r.f[(1 * 4 + 3) * 3]}) {  // file (0, 0) and (3, 1): raster rows 2, 1
        EXPECT_NEAR(p[0], enc(0.5f), tol) << fmt;
        EXPECT_NEAR(p[1], enc(0.25f), tol) << fmt;
        EXPECT_NEAR(p[2], enc(0.125f), tol) << fmt;
    }
    EXPECT_NEAR(r.f[(2 * 4 + 2) * 3 + 2], 1.0f, tol) << fmt;  // file row 2 is raster row 0
    EXPECT_EQ(listing(), std::vector<std::string>{"a." + fmt});
}

INSTANTIATE_TEST_SUITE_P(Formats, EveryFormat, ::testing::Values("exr", "tif", "png", "jpg", "hdr", "rgb", "ppm"));

TEST_F(ImageWrite, MentalRayOnlyFormatsAreLocatedErrors) {
    Camera cam;
    cam.outputs.push_back(output("rgba", "ct", path("a.ct")));
    cam.outputs.push_back(output("rgba", "qntpal", path("a.yuv")));
    EXPECT_FALSE(write(cam));
    ASSERT_EQ(ids(), (std::vector<std::string>{"output-format", "output-format"}));
    EXPECT_EQ(diags.all()[0].location.line, 7u);
    EXPECT_NE(diags.all()[0].message.find("'ct'"), std::string::npos);
    EXPECT_TRUE(listing().empty());
}

TEST_F(ImageWrite, OutputShadersRunBetweenFileOutputs) {
    Camera cam;
    cam.outputs.push_back(output("rgba_fp", "exr", path("before.exr")));
    Output shader;
    shader.is_shader = true;
    cam.outputs.push_back(shader);
    cam.outputs.push_back(output("rgba_fp", "exr", path("after.exr")));
    cam.outputs.push_back(shader);
    OutputOptions opt;
    std::vector<size_t> calls;
    opt.run_output_shader = [&](size_t ordinal) {
        calls.push_back(ordinal);
        // What an inverting output shader does: c = 1 - c (alpha kept).
        for (miColor& c : img.color) c = {1 - c.r, 1 - c.g, 1 - c.b, c.a};
        return ordinal == 0;  // the second "fails"
    };
    EXPECT_FALSE(write_outputs(cam, img, opt, diags));
    EXPECT_EQ(calls, (std::vector<size_t>{0, 1}));
    const Read before = read(path("before.exr")), after = read(path("after.exr"));
    // File (1, 0) is raster (1, 2): red 0.25 before, 0.75 after.
    EXPECT_EQ(before.f[4], 0.25f);
    EXPECT_EQ(after.f[4], 0.75f);
    EXPECT_EQ(after.f[7], 0.5f);  // alpha unchanged
}

TEST_F(ImageWrite, FramebufferStatementFilesAreWrittenLast) {
    add_users(img);
    Camera cam;
    Framebuffer fb;
    fb.name = "diffuse";
    fb.loc = {1, 9, 3, 0};
    Setting name;
    name.key = "filename";
    Value v;
    v.kind = ValueKind::string;
    v.text = path("diffuse.exr");
    name.args.push_back(v);
    fb.attributes.push_back(name);
    cam.framebuffers.push_back(fb);
    Output shader;
    shader.is_shader = true;
    cam.outputs.push_back(shader);
    OutputOptions opt;
    bool ran = false;
    opt.run_output_shader = [&](size_t) {
        ran = true;
        img.user[1].data[0] = 42;  // raster (0, 0): the last file row
        return true;
    };
    ASSERT_TRUE(write_outputs(cam, img, opt, diags)) << (diags.all().empty() ? "" : diags.all()[0].message);
    EXPECT_TRUE(ran);
    const Read r = read(path("diffuse.exr"));
    ASSERT_EQ(r.spec.nchannels, 3);
    EXPECT_EQ(r.f[size_t(2 * 4) * 3], 42.0f);  // after output shading
}

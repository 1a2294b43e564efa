#include "engine/render/image.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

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

uint8_t srgb8(float linear) { return uint8_t(std::lround(linear_to_srgb(linear) * 255)); }

}  // namespace

TEST(Srgb, KnownValues) {
    EXPECT_FLOAT_EQ(linear_to_srgb(0), 0);
    EXPECT_FLOAT_EQ(linear_to_srgb(1), 1);
    EXPECT_NEAR(linear_to_srgb(0.5f), 0.735357f, 1e-5f);
    EXPECT_NEAR(linear_to_srgb(0.18f), 0.461356f, 1e-5f);
    EXPECT_NEAR(linear_to_srgb(0.001f), 0.01292f, 1e-6f);     // linear segment
    EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.04045f, 1e-5f);  // the knee, both sides agree
    EXPECT_NEAR(linear_to_srgb(0.0031309f), 0.04045f, 1e-5f);
    EXPECT_FLOAT_EQ(linear_to_srgb(-0.5f), 0);
    EXPECT_FLOAT_EQ(linear_to_srgb(7), 1);
    EXPECT_FLOAT_EQ(linear_to_srgb(std::nanf("")), 0);
    EXPECT_EQ(srgb8(0.5f), 188);
    EXPECT_EQ(srgb8(0.2159f), 128);  // sRGB 128/255 = 0.50196
    EXPECT_EQ(srgb8(1.0f / 255), 13);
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
    EXPECT_EQ(r.spec.get_string_attribute("oiio:ColorSpace"), "Linear");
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

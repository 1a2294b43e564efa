// The texture system against hand-derived texel values: inline pixels (8- and 16-bit, origin and
// channel order), image files written here with OpenImageIO (closest, bilinear, MIP-mapped,
// wrapping, origin), the colour decision, the search path, missing files, --make-tx.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "engine/texture/texture_maketx.h"
#include "engine/texture/texture_search.h"
#include "engine/texture/texture_store.h"

using namespace mirage;
namespace fs = std::filesystem;

namespace {

struct Fixture {
    SourceFiles files;
    Diagnostics diags{files};
    std::vector<std::pair<TextureMessage, std::string>> messages;
    TextureSettings settings;
    Fixture() {
        settings.use_environment = false;
        settings.log = [this](TextureMessage l, const std::string& t) { messages.emplace_back(l, t); };
    }
    bool said(const std::string& part) const {
        for (const auto& m : messages)
            if (m.second.find(part) != std::string::npos) return true;
        return false;
    }
};

fs::path temp_dir(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("mirage_texture_tests_" + std::to_string(::getpid())) / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

Texture inline_texture(Texture::Type type, std::vector<int64_t> size, std::vector<uint8_t> bytes) {
    Texture t;
    t.name = "inline";
    t.type = type;
    t.source = Texture::Source::bytes;
    t.size = std::move(size);
    t.bytes = std::move(bytes);
    return t;
}

Texture file_texture(const std::string& file, bool filter = false) {
    Texture t;
    t.name = "img";
    t.source = Texture::Source::file;
    t.file = file;
    t.filter = filter;
    return t;
}

// A 4 x 2 float RGBA image, written top row first as files are: the file's pixel (x, y) has
// R = x / 4, G = y (0 top row, 1 bottom row), B = 0.25, A = 1.
void write_4x2(const fs::path& path, OIIO::TypeDesc format = OIIO::TypeDesc::FLOAT) {
    OIIO::ImageSpec spec(4, 2, 4, format);
    OIIO::ImageBuf buf(spec);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            const float px[4] = {float(x) / 4.0f, float(y), 0.25f, 1.0f};
            buf.setpixel(x, y, px);
        }
    ASSERT_TRUE(buf.write(path.string())) << buf.geterror();
}

const float kEps = 1e-5f;

}  // namespace

TEST(TexturePixels, Inline8BitRgbFirstRowIsTheBottom) {
    // [2 2]: 4 pixels x 3 bytes. Bottom row: red, green; top row: blue, white.
    const std::vector<uint8_t> b = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
    PixelImage img;
    std::string error;
    ASSERT_TRUE(decode_inline_pixels({2, 2}, b, img, error)) << error;
    EXPECT_EQ(img.channels, 3);
    EXPECT_EQ(img.bits, 8);
    float out[4];
    lookup_inline_pixels(img, 0.25f, 0.25f, false, out);  // lower left
    EXPECT_FLOAT_EQ(out[0], 1);
    EXPECT_FLOAT_EQ(out[1], 0);
    lookup_inline_pixels(img, 0.75f, 0.25f, false, out);  // lower right
    EXPECT_FLOAT_EQ(out[1], 1);
    lookup_inline_pixels(img, 0.25f, 0.75f, false, out);  // upper left
    EXPECT_FLOAT_EQ(out[2], 1);
    EXPECT_FLOAT_EQ(out[0], 0);
    lookup_inline_pixels(img, 1.75f, -0.25f, false, out);  // wraps to (0.75, 0.75): white
    EXPECT_FLOAT_EQ(out[0] + out[1] + out[2], 3);
}

TEST(TexturePixels, Inline16BitBigEndian) {
    // [2 1 2]: 2 pixels, one 16-bit component each: 0x8000, 0xffff.
    PixelImage img;
    std::string error;
    ASSERT_TRUE(decode_inline_pixels({2, 1, 2}, {0x80, 0x00, 0xff, 0xff}, img, error)) << error;
    EXPECT_EQ(img.channels, 1);
    EXPECT_EQ(img.bits, 16);
    float out[1];
    lookup_inline_pixels(img, 0.1f, 0.5f, false, out);
    EXPECT_NEAR(out[0], 32768.0 / 65535.0, 1e-7);
    lookup_inline_pixels(img, 0.9f, 0.5f, false, out);
    EXPECT_FLOAT_EQ(out[0], 1);
    // Bilinear half way between the texel centres (0.25 and 0.75), and across the wrap at u = 0.
    lookup_inline_pixels(img, 0.5f, 0.5f, true, out);
    EXPECT_NEAR(out[0], 0.5 * (32768.0 / 65535.0 + 1), 1e-6);
    lookup_inline_pixels(img, 0.0f, 0.5f, true, out);
    EXPECT_NEAR(out[0], 0.5 * (32768.0 / 65535.0 + 1), 1e-6);
}

TEST(TexturePixels, SizesThatDisagreeAreErrors) {
    PixelImage img;
    std::string error;
    EXPECT_FALSE(decode_inline_pixels({2, 1}, {1, 2, 3}, img, error));  // 1.5 bytes a pixel
    EXPECT_NE(error.find("found 3 bytes"), std::string::npos) << error;
    EXPECT_FALSE(decode_inline_pixels({1, 1, 3}, {1, 2, 3}, img, error));
    EXPECT_FALSE(decode_inline_pixels({1, 1}, {1, 2, 3, 4, 5}, img, error));  // 5 components
}

TextureColour decided(const TextureColourFacts& f, const std::vector<TextureSpaceRule>& rules = {}) {
    TextureColour c;
    std::string error;
    EXPECT_TRUE(decide_texture_colour(ColourConfig::builtin(), rules, f, c, error)) << error;
    return c;
}

TextureColourFacts facts(int bits, bool integer, std::string metadata = {}, int kind = 0) {
    TextureColourFacts f;
    f.name = "tex";
    f.file = "maps/wood_albedo.png";
    f.kind = kind;
    f.bits = bits;
    f.is_integer = integer;
    f.metadata = std::move(metadata);
    return f;
}

// The rule, when nothing else speaks: 8-bit integer is sRGB, anything else linear; data never.
TEST(TextureColour, TheRule) {
    TextureColour c = decided(facts(8, true));
    EXPECT_EQ(c.space, "sRGB");
    ASSERT_TRUE(c.transform);
    float v[4] = {128.0f / 255, 1, 0, 0.5f};
    apply_texture_colour(c, v);
    EXPECT_NEAR(v[0], 0.2158605, 1e-6);  // ((128/255 + 0.055) / 1.055)^2.4
    EXPECT_NEAR(v[1], 1, 1e-6);
    EXPECT_EQ(v[3], 0.5f);  // alpha stays linear
    for (auto [bits, integer] : {std::pair{16, true}, {16, false}, {32, false}}) {
        c = decided(facts(bits, integer));
        EXPECT_EQ(c.space, "Linear Rec.709 (sRGB)") << bits;
        EXPECT_FALSE(c.transform) << bits;  // already the working space
    }
    for (int kind : {1, 2}) {
        c = decided(facts(8, true, "sRGB", kind));  // scalar, vector: data, whatever the file says
        EXPECT_TRUE(c.space.empty());
        EXPECT_FALSE(c.transform);
    }
}

// The file's metadata beats the rule; a name the config does not know is passed over.
TEST(TextureColour, MetadataThenRule) {
    TextureColour c = decided(facts(8, true, "Linear"));
    EXPECT_EQ(c.space, "Linear Rec.709 (sRGB)");
    EXPECT_FALSE(c.transform);
    EXPECT_EQ(c.reason, "file metadata oiio:ColorSpace \"Linear\"");
    c = decided(facts(32, false, "sRGB"));  // an sRGB-encoded float file
    EXPECT_EQ(c.space, "sRGB");
    EXPECT_TRUE(c.transform);
    c = decided(facts(8, true, "Gamma2.2"));
    EXPECT_EQ(c.space, "sRGB");
    EXPECT_EQ(c.reason, "8-bit integer: sRGB-encoded; the file's oiio:ColorSpace \"Gamma2.2\" is not in the config");
    c = decided(facts(8, true, "raw"));
    EXPECT_EQ(c.space, "raw");
    EXPECT_FALSE(c.transform);  // a data space: as stored
}

// A per-texture choice beats the metadata: the first matching --texture-colorspace rule, then the
// element's colorprofile.
TEST(TextureColour, PerTextureChoiceFirst) {
    TextureColourFacts f = facts(8, true, "sRGB");
    f.profile = "cp";
    f.profile_space = "ACEScg";
    TextureColour c = decided(f);
    EXPECT_EQ(c.space, "ACEScg");
    EXPECT_EQ(c.reason, "colorprofile \"cp\"");
    ASSERT_TRUE(c.transform);
    float v[4] = {1, 0, 0, 1};
    apply_texture_colour(c, v);
    EXPECT_NEAR(v[0], 1.7050509, 1e-5);  // AP1 red in Rec.709: outside the Rec.709 gamut
    std::vector<TextureSpaceRule> rules(3);
    ASSERT_TRUE(rules[0].pattern.empty());
    std::string error;
    ASSERT_TRUE(parse_texture_space_rule("*_normal.png=raw", rules[0], error));
    ASSERT_TRUE(parse_texture_space_rule("wood_*.png=Linear", rules[1], error));  // the file's last component
    ASSERT_TRUE(parse_texture_space_rule("*=Rec.709", rules[2], error));
    c = decided(f, rules);
    EXPECT_EQ(c.space, "Linear Rec.709 (sRGB)");
    EXPECT_EQ(c.reason, "--texture-colorspace wood_*.png=Linear");
    f.name = "grain";
    f.file = "grain.tif";
    EXPECT_EQ(decided(f, rules).space, "Rec.709");
    EXPECT_FALSE(parse_texture_space_rule("sRGB", rules[0], error));
    EXPECT_NE(error.find("expected PATTERN=SPACE"), std::string::npos);
    EXPECT_FALSE(parse_texture_space_rule("=sRGB", rules[0], error));
}

TEST(TextureColour, UnknownNamesAreErrors) {
    TextureColourFacts f = facts(8, true);
    f.profile = "cp";
    f.profile_space = "Adobe RGB";
    TextureColour c;
    std::string error;
    EXPECT_FALSE(decide_texture_colour(ColourConfig::builtin(), {}, f, c, error));
    EXPECT_EQ(error, "colorprofile \"cp\" (color space \"Adobe RGB\"): the OpenColorIO config 'mirage-builtin' has "
                     "no such colour space (it has: Linear Rec.709 (sRGB), sRGB, Rec.709, ACEScg, raw)");
    std::vector<TextureSpaceRule> rules{{"*", "P3"}};
    EXPECT_FALSE(decide_texture_colour(ColourConfig::builtin(), rules, facts(8, true), c, error));
    EXPECT_NE(error.find("--texture-colorspace '*=P3': the OpenColorIO config 'mirage-builtin' has no colour space 'P3'"),
              std::string::npos)
        << error;
}

TEST(TextureStore, InlineColourIsLinearisedScalarIsNot) {
    Fixture f;
    TextureStore store(f.settings, f.diags);
    Texture c = inline_texture(Texture::Type::color, {1, 1}, {128, 128, 128, 128});
    Texture s = inline_texture(Texture::Type::scalar, {1, 1}, {128});
    const ImageTexture* ci = store.prepare(c, "");
    const ImageTexture* si = store.prepare(s, "");
    ASSERT_TRUE(ci && si);
    EXPECT_EQ(store.prepare(c, ""), ci);  // once per element
    float rgba[4];
    ASSERT_TRUE(store.lookup(*ci, nullptr, 0.5f, 0.5f, {}, TextureFilterMode::automatic, rgba));
    EXPECT_NEAR(rgba[0], 0.2158605, 1e-6);
    EXPECT_NEAR(rgba[3], 128.0 / 255, 1e-6);  // alpha stays linear
    ASSERT_TRUE(store.lookup(*si, nullptr, 0.5f, 0.5f, {}, TextureFilterMode::automatic, rgba));
    EXPECT_NEAR(rgba[0], 128.0 / 255, 1e-6);
    EXPECT_NEAR(rgba[2], 128.0 / 255, 1e-6);  // grey replicated
    EXPECT_FLOAT_EQ(rgba[3], 1);
    // The decision is logged (progress level).
    EXPECT_TRUE(f.said("colour: sRGB (8-bit integer: sRGB-encoded), converted to Linear Rec.709 (sRGB) after the lookup"));
    EXPECT_TRUE(f.said("colour: data, used as stored (a scalar texture: data)"));
}

TEST(TextureStore, FileTexelsOriginWrapAndFilters) {
    Fixture f;
    const fs::path dir = temp_dir("texels");
    write_4x2(dir / "grid.exr");
    TextureStore store(f.settings, f.diags);
    Texture t = file_texture("grid.exr");
    const ImageTexture* img = store.prepare(t, dir.string());
    ASSERT_TRUE(img) << (f.diags.all().empty() ? "" : f.diags.all()[0].message);
    EXPECT_EQ(img->width, 4);
    EXPECT_EQ(img->height, 2);
    EXPECT_EQ(img->colour.space, "Linear Rec.709 (sRGB)");
    EXPECT_FALSE(img->colour.transform);
    void* th = store.create_thread_data();
    float rgba[4];
    // Texel (i, j) counted from the lower left is the file's pixel (i, 1 - j).
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) {
            const float u = (float(i) + 0.5f) / 4, v = (float(j) + 0.5f) / 2;
            ASSERT_TRUE(store.lookup(*img, th, u, v, {}, TextureFilterMode::closest, rgba));
            EXPECT_NEAR(rgba[0], float(i) / 4.0f, kEps) << i << " " << j;
            EXPECT_NEAR(rgba[1], float(1 - j), kEps) << i << " " << j;
            EXPECT_NEAR(rgba[2], 0.25f, kEps);
            // Repetition: the integer part is dropped, negative coordinates too.
            ASSERT_TRUE(store.lookup(*img, th, u + 3.0f, v - 2.0f, {}, TextureFilterMode::closest, rgba));
            EXPECT_NEAR(rgba[0], float(i) / 4.0f, kEps);
            EXPECT_NEAR(rgba[1], float(1 - j), kEps);
        }
    // Bilinear: half way between texel centres (u 0.375 between texels 1 and 2 at v 0.25).
    ASSERT_TRUE(store.lookup(*img, th, 0.5f, 0.25f, {}, TextureFilterMode::bilinear, rgba));
    EXPECT_NEAR(rgba[0], (0.25f + 0.5f) / 2, kEps);
    EXPECT_NEAR(rgba[1], 1.0f, kEps);
    // v = 0.5 lies between the two rows: G is their mean.
    ASSERT_TRUE(store.lookup(*img, th, 0.125f, 0.5f, {}, TextureFilterMode::bilinear, rgba));
    EXPECT_NEAR(rgba[1], 0.5f, kEps);
    // A footprint covering the whole image reads the coarsest MIP level: the image's mean.
    TextureFootprint whole{4, 0, 0, 4};
    // (At the centre of the lower-left texel, whose own value is R 0, G 1.)
    ASSERT_TRUE(store.lookup(*img, th, 0.125f, 0.25f, whole, TextureFilterMode::mipmap, rgba));
    EXPECT_NEAR(rgba[0], (0 + 0.25f + 0.5f + 0.75f) / 4, 1e-3);
    EXPECT_NEAR(rgba[1], 0.5f, 1e-3);
    // The same with a zero footprint is the finest level: the texel itself.
    ASSERT_TRUE(store.lookup(*img, th, 0.125f, 0.25f, {}, TextureFilterMode::mipmap, rgba));
    EXPECT_NEAR(rgba[0], 0.0f, kEps);
    EXPECT_NEAR(rgba[1], 1.0f, kEps);
}

// `filter SCALE` widens the footprint: on a checker, a wider footprint reads a coarser level,
// closer to the mean 0.5 (one texel wide at scale 1, four at scale 4).
TEST(TextureStore, FilterScaleWidensTheFootprint) {
    Fixture f;
    const fs::path dir = temp_dir("scale");
    {
        OIIO::ImageBuf buf(OIIO::ImageSpec(64, 64, 1, OIIO::TypeDesc::FLOAT));
        const float a[1] = {0}, b[1] = {1};
        ASSERT_TRUE(OIIO::ImageBufAlgo::checker(buf, 2, 2, 1, a, b));
        ASSERT_TRUE(buf.write((dir / "chk.exr").string()));
    }
    TextureStore store(f.settings, f.diags);
    Texture one = file_texture("chk.exr", true), four = file_texture("chk.exr", true);
    four.filter_scale = 4.0;
    const ImageTexture* a = store.prepare(one, dir.string());
    const ImageTexture* b = store.prepare(four, dir.string());
    ASSERT_TRUE(a && b);
    EXPECT_FLOAT_EQ(b->filter_scale, 4.0f);
    void* th = store.create_thread_data();
    const TextureFootprint texel{1.0f / 64, 0, 0, 1.0f / 64};
    float ra[4], rb[4];
    ASSERT_TRUE(store.lookup(*a, th, 0.5f / 64, 0.5f / 64, texel, TextureFilterMode::automatic, ra));
    ASSERT_TRUE(store.lookup(*b, th, 0.5f / 64, 0.5f / 64, texel, TextureFilterMode::automatic, rb));
    EXPECT_LT(std::fabs(rb[0] - 0.5f), std::fabs(ra[0] - 0.5f)) << ra[0] << " " << rb[0];
}

TEST(TextureStore, EightBitFileIsLinearised) {
    Fixture f;
    const fs::path dir = temp_dir("png");
    OIIO::ImageBuf buf(OIIO::ImageSpec(128, 128, 3, OIIO::TypeDesc::UINT8));
    const float grey[3] = {128 / 255.0f, 128 / 255.0f, 128 / 255.0f};
    OIIO::ImageBufAlgo::fill(buf, grey);
    ASSERT_TRUE(buf.write((dir / "grey.png").string()));
    TextureStore store(f.settings, f.diags);
    Texture t = file_texture("grey.png");
    const ImageTexture* img = store.prepare(t, dir.string());
    ASSERT_TRUE(img);
    EXPECT_EQ(img->colour.space, "sRGB");
    // An untiled file without MIP levels (larger than one tile) gets the one-line note.
    EXPECT_TRUE(f.said("grey.png is untiled and without MIP levels; --make-tx would make a tiled, MIP-mapped"));
    float rgba[4];
    ASSERT_TRUE(store.lookup(*img, store.create_thread_data(), 0.3f, 0.3f, {}, TextureFilterMode::closest, rgba));
    EXPECT_NEAR(rgba[0], 0.2158605, 1e-5);
    EXPECT_FLOAT_EQ(rgba[3], 1);
}

// A file's oiio:ColorSpace decides how it is decoded; a per-texture choice beats it; a space the
// config does not have is an error located at the texture.
TEST(TextureStore, FileMetadataOverrideAndBadName) {
    Fixture f;
    const fs::path dir = temp_dir("metadata");
    {
        OIIO::ImageSpec spec(8, 8, 3, OIIO::TypeDesc::UINT8);
        spec.attribute("oiio:ColorSpace", "Linear");
        OIIO::ImageBuf buf(spec);
        const float grey[3] = {128 / 255.0f, 128 / 255.0f, 128 / 255.0f};
        OIIO::ImageBufAlgo::fill(buf, grey);
        ASSERT_TRUE(buf.write((dir / "lin8.png").string()));
    }
    ASSERT_EQ(inspect_image((dir / "lin8.png").string()).colour_space, "Linear");
    float rgba[4];
    {
        TextureStore store(f.settings, f.diags);
        Texture t = file_texture("lin8.png");
        const ImageTexture* img = store.prepare(t, dir.string());
        ASSERT_TRUE(img);
        EXPECT_EQ(img->colour.space, "Linear Rec.709 (sRGB)");
        ASSERT_TRUE(store.lookup(*img, store.create_thread_data(), 0.3f, 0.3f, {}, TextureFilterMode::closest, rgba));
        EXPECT_NEAR(rgba[0], 128.0 / 255, 1e-5);  // as stored: the metadata says linear
        EXPECT_TRUE(f.said("colour: Linear Rec.709 (sRGB) (file metadata oiio:ColorSpace \"Linear\"), used as stored"));
    }
    {
        Fixture g;
        g.settings.colour_rules = {{"lin8.*", "sRGB"}};
        TextureStore store(g.settings, g.diags);
        Texture t = file_texture("lin8.png");
        const ImageTexture* img = store.prepare(t, dir.string());
        ASSERT_TRUE(img);
        EXPECT_EQ(img->colour.space, "sRGB");
        ASSERT_TRUE(store.lookup(*img, store.create_thread_data(), 0.3f, 0.3f, {}, TextureFilterMode::closest, rgba));
        EXPECT_NEAR(rgba[0], 0.2158605, 1e-5);
    }
    {
        Fixture g;
        TextureStore store(g.settings, g.diags);
        Texture t = file_texture("lin8.png");
        const uint32_t file = g.files.add("scene.mi", {}, SourceBuffer::from_string("color texture \"img\" colorprofile \"p3\" \"lin8.png\"\n"));
        t.loc = SourceLocation{file, 1, 15};
        t.colorprofile = "p3";
        EXPECT_EQ(store.prepare(t, dir.string()), nullptr);
        ASSERT_EQ(g.diags.all().size(), 1u);
        EXPECT_EQ(g.diags.format_head(g.diags.all()[0]),
                  "scene.mi:1:15: error: texture \"img\": colorprofile \"p3\": the OpenColorIO config "
                  "'mirage-builtin' has no such colour space (it has: Linear Rec.709 (sRGB), sRGB, Rec.709, ACEScg, "
                  "raw) [colour-space]");
    }
}

// In an ACEScg working space an 8-bit sRGB texel is linearised, then taken to AP1 primaries.
TEST(TextureStore, WorkingSpaceACEScg) {
    SourceFiles files;
    Diagnostics diags(files);
    ColourSettings cs;
    cs.use_environment = false;
    cs.working_space = "ACEScg";
    auto config = ColourConfig::load(cs, diags);
    ASSERT_TRUE(config);
    Fixture f;
    f.settings.colour = config.get();
    TextureStore store(f.settings, f.diags);
    Texture c = inline_texture(Texture::Type::color, {1, 1}, {255, 0, 0, 255});
    const ImageTexture* img = store.prepare(c, "");
    ASSERT_TRUE(img);
    float rgba[4];
    ASSERT_TRUE(store.lookup(*img, nullptr, 0.5f, 0.5f, {}, TextureFilterMode::closest, rgba));
    EXPECT_NEAR(rgba[0], 0.6130974, 1e-6);
    EXPECT_NEAR(rgba[1], 0.0701937, 1e-6);
    EXPECT_NEAR(rgba[2], 0.0206156, 1e-6);
    EXPECT_FLOAT_EQ(rgba[3], 1);
}

TEST(TextureStore, MissingFileNamesEveryFolderSearched) {
    Fixture f;
    const fs::path dir = temp_dir("missing");
    f.settings.dirs = {"/nonexistent/a", "/nonexistent/b"};
    f.settings.use_environment = true;
    ::setenv("MI_TEXTURE_PATH", "/nonexistent/env1:/nonexistent/env2", 1);
    TextureStore store(f.settings, f.diags);
    Texture t = file_texture("wood.png");
    EXPECT_EQ(store.prepare(t, dir.string()), nullptr);
    ::unsetenv("MI_TEXTURE_PATH");
    ASSERT_EQ(f.diags.error_count(), 1u);
    const Diagnostic& d = f.diags.all()[0];
    EXPECT_EQ(d.id, "missing-texture");
    EXPECT_NE(d.message.find("\"wood.png\" not found"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("searched " + dir.string() + ", /nonexistent/a, /nonexistent/b, /nonexistent/env1, "
                             "/nonexistent/env2"),
              std::string::npos)
        << d.message;
}

TEST(TextureStore, FallbackIsAWarningAndTheStandInColour) {
    Fixture f;
    f.settings.fallback = true;
    const fs::path dir = temp_dir("fallback");
    std::ofstream(dir / "broken.png") << "not a png";
    TextureStore store(f.settings, f.diags);
    Texture missing = file_texture("nothing.exr");
    Texture broken = file_texture("broken.png");
    const ImageTexture* a = store.prepare(missing, dir.string());
    const ImageTexture* b = store.prepare(broken, dir.string());
    ASSERT_TRUE(a && b);
    EXPECT_EQ(f.diags.error_count(), 0u);
    ASSERT_EQ(f.diags.warning_count(), 2u);
    EXPECT_EQ(f.diags.all()[0].id, "missing-texture");
    EXPECT_EQ(f.diags.all()[1].id, "texture-read");
    float rgba[4];
    ASSERT_TRUE(store.lookup(*a, nullptr, 0.5f, 0.5f, {}, TextureFilterMode::automatic, rgba));
    EXPECT_FLOAT_EQ(rgba[0], 1);
    EXPECT_FLOAT_EQ(rgba[1], 0);
    EXPECT_FLOAT_EQ(rgba[2], 0.8f);
    EXPECT_EQ(store.stats().fallbacks, 2);
}

TEST(TextureStore, MakeTxConvertsAndIsPreferred) {
    Fixture f;
    f.settings.make_tx = true;
    const fs::path dir = temp_dir("maketx");
    write_4x2(dir / "grid.exr");
    EXPECT_FALSE(inspect_image((dir / "grid.exr").string()).mipmapped);
    {
        TextureStore store(f.settings, f.diags);
        Texture t = file_texture("grid.exr");
        const ImageTexture* img = store.prepare(t, dir.string());
        ASSERT_TRUE(img);
        EXPECT_EQ(img->path, (dir / "grid.tx").string());
        EXPECT_TRUE(img->tiled);
        EXPECT_TRUE(img->mipmapped);
        EXPECT_EQ(store.stats().converted, 1);
        float rgba[4];
        ASSERT_TRUE(store.lookup(*img, store.create_thread_data(), 0.625f, 0.25f, {}, TextureFilterMode::closest, rgba));
        EXPECT_NEAR(rgba[0], 0.5f, kEps);
        EXPECT_NEAR(rgba[1], 1.0f, kEps);
    }
    // Without --make-tx the .tx beside the file is used.
    Fixture g;
    TextureStore store(g.settings, g.diags);
    Texture t = file_texture("grid.exr");
    const ImageTexture* img = store.prepare(t, dir.string());
    ASSERT_TRUE(img);
    EXPECT_EQ(img->path, (dir / "grid.tx").string());
    EXPECT_FALSE(g.said("--make-tx would"));
}

TEST(TextureSearch, Order) {
    ::setenv("MI_TEXTURE_PATH", "/e1::/e2", 1);
    EXPECT_EQ(texture_search_folders("/scene", {"/t1", "/t2"}, true),
              (std::vector<std::string>{"/scene", "/t1", "/t2", "/e1", "/e2"}));
    EXPECT_EQ(texture_search_folders("/scene", {"/t1"}, false), (std::vector<std::string>{"/scene", "/t1"}));
    ::unsetenv("MI_TEXTURE_PATH");
    EXPECT_EQ(tx_path_for("/a/b.png"), "/a/b.tx");
    EXPECT_EQ(tx_path_for("/a/b.tx"), "/a/b.tx");
}

// The cost of a lookup (printed, not asserted; run with --gtest_also_run_disabled_tests):
// 1M lookups on a 1024 x 1024 float RGBA .tx, scattered coordinates, one thread.
TEST(TextureStore, DISABLED_LookupCost) {
    Fixture f;
    const fs::path dir = temp_dir("cost");
    {
        OIIO::ImageBuf buf(OIIO::ImageSpec(1024, 1024, 4, OIIO::TypeDesc::FLOAT));
        const float a[4] = {0, 0, 0, 1}, b[4] = {1, 1, 1, 1};
        OIIO::ImageBufAlgo::checker(buf, 16, 16, 1, a, b);
        ASSERT_TRUE(buf.write((dir / "big.exr").string()));
        std::string error;
        ASSERT_TRUE(make_tx((dir / "big.exr").string(), (dir / "big.tx").string(), error)) << error;
    }
    TextureStore store(f.settings, f.diags);
    Texture t = file_texture("big.tx");
    const ImageTexture* img = store.prepare(t, dir.string());
    ASSERT_TRUE(img);
    void* th = store.create_thread_data();
    const int n = 1000000;
    for (auto [mode, name] : {std::pair{TextureFilterMode::closest, "closest"}, {TextureFilterMode::bilinear, "bilinear"},
                              {TextureFilterMode::mipmap, "MIP-mapped (footprint 2 x 1 texels)"}}) {
        float sum = 0, rgba[4];
        const TextureFootprint fp{2.0f / 1024, 0, 0, 1.0f / 1024};
        const auto start = std::chrono::steady_clock::now();
        uint32_t h = 12345;
        for (int i = 0; i < n; ++i) {
            h = h * 1664525u + 1013904223u;
            const float u = float(h >> 8) / 16777216.0f;
            h = h * 1664525u + 1013904223u;
            const float v = float(h >> 8) / 16777216.0f;
            store.lookup(*img, th, u, v, fp, mode, rgba);
            sum += rgba[0];
        }
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("%s: %.0f ns per lookup (checksum %.1f)\n", name, s / n * 1e9, double(sum));
    }
}

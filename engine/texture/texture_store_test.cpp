// The texture system against hand-derived texel values: inline pixels (8- and 16-bit, origin and
// channel order), image files written here with OpenImageIO (closest, bilinear, MIP-mapped,
// wrapping, origin), the colour rule, the search path, missing files, --make-tx.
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

TEST(TextureColour, OneRule) {
    EXPECT_EQ(texture_colour_rule(0, 8, true), TextureColourRule::srgb);
    EXPECT_EQ(texture_colour_rule(0, 16, true), TextureColourRule::linear);
    EXPECT_EQ(texture_colour_rule(0, 16, false), TextureColourRule::linear);  // half
    EXPECT_EQ(texture_colour_rule(0, 32, false), TextureColourRule::linear);
    EXPECT_EQ(texture_colour_rule(1, 8, true), TextureColourRule::linear);  // scalar: data
    EXPECT_EQ(texture_colour_rule(2, 8, true), TextureColourRule::linear);  // vector: data
    EXPECT_NEAR(srgb_to_linear(128.0f / 255), 0.2158605, 1e-6);
    EXPECT_NEAR(srgb_to_linear(0.04f), 0.04 / 12.92, 1e-7);
    EXPECT_FLOAT_EQ(srgb_to_linear(1), 1);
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
    EXPECT_TRUE(f.said("linearised"));  // the decision is logged (progress level)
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
    EXPECT_EQ(img->colour, TextureColourRule::linear);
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
    EXPECT_EQ(img->colour, TextureColourRule::srgb);
    // An untiled file without MIP levels (larger than one tile) gets the one-line note.
    EXPECT_TRUE(f.said("grey.png is untiled and without MIP levels; --make-tx would make a tiled, MIP-mapped"));
    float rgba[4];
    ASSERT_TRUE(store.lookup(*img, store.create_thread_data(), 0.3f, 0.3f, {}, TextureFilterMode::closest, rgba));
    EXPECT_NEAR(rgba[0], 0.2158605, 1e-5);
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

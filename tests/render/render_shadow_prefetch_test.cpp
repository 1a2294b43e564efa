// The shadow prefetch (engine/render/shadow_prefetch.h) changes where a shadow answer comes from,
// never the picture: scenes/shadow_prefetch.mi.in rendered with "shadow prefetch" on and off
// gives the same image bit for bit, in every channel, with fixed and adaptive sampling, for one
// and two threads and for a region split; and the summary says how many rays were traced ahead.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <filesystem>
#include <regex>
#include <string>

#include "tests/test_support.h"

namespace fs = std::filesystem;

namespace {

struct Render {
    OIIO::ImageBuf image;
    std::string log;
};

Render render(const std::string& prefetch, const std::string& samples, const std::vector<std::string>& extra = {},
              bool instanced = false, bool lights_cast_shadows = true) {
    const fs::path dir = fs::temp_directory_path() / "mirage_shadow_prefetch_tests";
    fs::create_directories(dir);
    std::string text = mirage::test::read_text(std::string(MIRAGE_TESTS_DIR) + "/render/scenes/shadow_prefetch.mi.in");
    text = std::regex_replace(text, std::regex("@PREFETCH@"), prefetch);
    text = std::regex_replace(text, std::regex("@SAMPLES@"), samples);
    text = std::regex_replace(text, std::regex("@EXTRA@"), instanced ? "\"pyramid_b\"" : "");
    if (!lights_cast_shadows) text = std::regex_replace(text, std::regex("\"shadow\" on"), "\"shadow\" off");
    std::string name = prefetch + "_" + std::regex_replace(samples, std::regex(" "), "_") + (instanced ? "_instanced" : "") +
                       (lights_cast_shadows ? "" : "_no_shadows");
    for (const std::string& e : extra) name += "_" + e;
    const fs::path scene = dir / (name + ".mi"), out = dir / (name + ".exr");
    mirage::test::write_text(scene.string(), text);
    std::vector<std::string> args = {scene.string(), "-o", out.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = mirage::test::run_mirage(args);
    Render result;
    result.log = r.output;
    EXPECT_EQ(r.exit_code, 0) << r.output;
    if (r.exit_code != 0) return result;
    result.image = OIIO::ImageBuf(out.string());
    result.image.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return result;
}

// "mirage:   shadows   N traced ahead in packets, M of them used": {N, M}, or {-1, -1} without the line.
std::pair<long long, long long> prefetch_counts(const std::string& log) {
    std::smatch m;
    if (!std::regex_search(log, m, std::regex("mirage:   shadows   ([0-9]+) traced ahead in packets, ([0-9]+) of them used")))
        return {-1, -1};
    return {std::stoll(m[1]), std::stoll(m[2])};
}

// Shadow rays of the summary's rays line.
long long shadow_rays(const std::string& log) {
    std::smatch m;
    return std::regex_search(log, m, std::regex("eye, ([0-9]+) shadow,")) ? std::stoll(m[1]) : -1;
}

void expect_same(const OIIO::ImageBuf& a, const OIIO::ImageBuf& b) {
    ASSERT_TRUE(a.initialized() && b.initialized());
    const OIIO::ImageBufAlgo::CompareResults cr = OIIO::ImageBufAlgo::compare(a, b, 0.0f, 0.0f);
    EXPECT_EQ(cr.nfail, 0u);
    EXPECT_EQ(cr.maxerror, 0.0);
}

}  // namespace

TEST(RenderShadowPrefetch, SameImageWithAndWithoutIt) {
    for (const char* samples : {"1 1", "0 2"}) {
        SCOPED_TRACE(samples);
        const Render on = render("on", samples), off = render("off", samples);
        expect_same(on.image, off.image);
        // The same shadow queries either way; with the prefetch most first-hit ones come from
        // packets (not the mirror's reflections, not refinement samples, not unused lights).
        EXPECT_EQ(shadow_rays(on.log), shadow_rays(off.log)) << on.log << off.log;
        const auto [ahead, used] = prefetch_counts(on.log);
        EXPECT_GT(used, shadow_rays(on.log) / 3) << on.log;
        EXPECT_LT(used, shadow_rays(on.log)) << on.log;
        // The objects' material uses one light of three: their other two go unused.
        EXPECT_LT(used, ahead) << on.log;
        EXPECT_EQ(prefetch_counts(off.log).first, -1) << off.log;
    }
}

TEST(RenderShadowPrefetch, DeterministicForThreadsAndRegions) {
    const Render two = render("on", "1 1", {"--threads", "2"}), one = render("on", "1 1", {"--threads", "1"});
    expect_same(two.image, one.image);
    // Two regions that split the prefetch's pixel groups (4 pixels of 4 samples) down the middle.
    const Render left = render("on", "1 1", {"--region", "0", "0", "46", "96"});
    const Render right = render("on", "1 1", {"--region", "46", "0", "96", "96"});
    ASSERT_TRUE(left.image.initialized() && right.image.initialized());
    expect_same(OIIO::ImageBufAlgo::add(left.image, right.image), two.image);
}

// An object placed twice (an Embree instance) turns the prefetch off (shadow_prefetch.h): no
// shadows line, and the picture is the one single rays give.
TEST(RenderShadowPrefetch, OffWhenTheSceneHasEmbreeInstances) {
    const Render on = render("on", "1 1", {}, true), off = render("off", "1 1", {}, true);
    expect_same(on.image, off.image);
    EXPECT_EQ(prefetch_counts(on.log).first, -1) << on.log;
    EXPECT_GT(shadow_rays(on.log), 0) << on.log;
}

// Rays are traced ahead toward a light only once a shader asks for its shadow: lights whose
// shaders cast none (mib_light_* with "shadow" off) cost nothing.
TEST(RenderShadowPrefetch, LightsThatCastNoShadowsTraceNothingAhead) {
    const Render on = render("on", "1 1", {}, false, false), off = render("off", "1 1", {}, false, false);
    expect_same(on.image, off.image);
    EXPECT_EQ(shadow_rays(on.log), 0) << on.log;
    EXPECT_EQ(prefetch_counts(on.log).first, -1) << on.log;  // no shadows line: none traced ahead
}

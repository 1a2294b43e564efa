// Pixel filters and sampling modes, through the mirage program: a step edge weighed by each
// filter against values integrated by hand, tiling independence of filtered images, and
// unified sampling spending samples where a pixel varies.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace fs = std::filesystem;
using mirage::test::read_text;
using mirage::test::run_mirage;
using mirage::test::write_text;

namespace {

const std::string kScenes = std::string(MIRAGE_TESTS_DIR) + "/render/scenes/";

fs::path temp_dir() {
    fs::path dir = fs::temp_directory_path() / "mirage_sampling_tests";
    fs::create_directories(dir);
    return dir;
}

// The step scene with `options` in its options block and the plane's edge at world x = `edge`.
std::string step_scene(const std::string& name, const std::string& options, const std::string& edge = "0") {
    std::string text = read_text(kScenes + "filter_step.mi.in");
    text = std::regex_replace(text, std::regex("@OPTIONS@"), options);
    text = std::regex_replace(text, std::regex("@EDGE@"), edge);
    const std::string path = (temp_dir() / (name + ".mi")).string();
    write_text(path, text);
    // The scene links base.so by name: the program searches the scene's folder, then its own.
    return path;
}

struct Rendered {
    OIIO::ImageBuf image;
    std::string log;
};

Rendered render(const std::string& scene, const std::string& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {scene, "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    mirage::test::RunResult r = run_mirage(args);
    Rendered result;
    result.log = r.output;
    if (r.exit_code != 0) return result;
    result.image.reset(out);
    result.image.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return result;
}

// Red at raster column x of the middle row (rows are uniform there).
float at_column(const OIIO::ImageBuf& img, int x) { return img.getchannel(x, 32, 0, 0); }

// The "N samples/pixel" figure of the end-of-render summary.
double samples_per_pixel(const std::string& log) {
    std::smatch m;
    if (!std::regex_search(log, m, std::regex("([0-9.]+) samples/pixel"))) return -1;
    return std::stod(m[1]);
}

struct StepCase {
    const char* filter;
    float column[4];  // raster columns 30, 31, 32, 33
};

// Expected values: with the edge on a pixel boundary every pixel's samples are pure (white
// left of x = 32, black right of it) and rows are uniform, so a pixel centred at c is
//   integral of f over the white part of [c - r, c + r] / integral of f over all of it
// in one dimension, f the filter's profile (pixel_filter.h) and r half its width. Column 31
// (centre 31.5) is white for offsets d < 0.5, column 32 for d < -0.5, column 30 for d < 1.5.
// Triangle, r = 1: column 31 = (1/2 + (1/2 - 1/8)) / 1 = 0.875; column 32 = 1/8 = 0.125.
// triangle 4, r = 2: column 31 = (1 + (1/2 - 1/16)) / 2 = 0.71875; column 30 = (2 - 1/16)/2 = 0.96875.
// Gauss, r = 1.5, f = exp(-2 u^2) - exp(-2), and Mitchell (B = C = 1/3) and Lanczos (2 lobes),
// r = 2: the integrals evaluated by the midpoint rule (2e5 intervals), 5 digits. Mitchell and
// Lanczos overshoot past 1 and below 0 by their negative lobes; the clip variant clamps to the
// samples' range [0, 1]. 64 stratified samples per pixel estimate these to about 1e-3.
const StepCase kStepCases[] = {
    {"box", {1, 1, 0, 0}},
    {"box 2", {1, 0.75f, 0.25f, 0}},  // r = 1 flat: column 31 sees [-1, 0.5) white of [-1, 1)
    {"triangle", {1, 0.875f, 0.125f, 0}},
    {"triangle 4", {0.96875f, 0.71875f, 0.28125f, 0.03125f}},
    {"gauss", {1, 0.7864f, 0.2136f, 0}},
    {"mitchell", {1.00781f, 0.87934f, 0.12066f, -0.00781f}},
    {"clip mitchell", {1, 0.87934f, 0.12066f, 0}},
    {"lanczos", {1.01133f, 0.91919f, 0.08081f, -0.01133f}},
};

}  // namespace

TEST(RenderSampling, FiltersWeighAStepEdgeAsIntegratedByHand) {
    for (const StepCase& c : kStepCases) {
        SCOPED_TRACE(c.filter);
        const std::string name = std::regex_replace(std::string(c.filter), std::regex(" "), "_");
        Rendered r = render(step_scene("step_" + name, std::string("samples 3 3 filter ") + c.filter),
                            (temp_dir() / ("step_" + name + ".exr")).string());
        ASSERT_TRUE(r.image.initialized()) << r.log;
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(at_column(r.image, 30 + i), c.column[i], 4e-3) << "column " << 30 + i;
        // Far from the edge the filters are normalised: exactly white and exactly black.
        EXPECT_NEAR(at_column(r.image, 20), 1.0f, 1e-3);
        EXPECT_EQ(at_column(r.image, 44), 0.0f);
    }
}

// A filtered image must not depend on the tiling: a pixel at a tile or region edge needs the
// samples of its neighbours beyond it. Mitchell 4 reaches two pixels out; the halves split at
// the edge itself and at a row, with 1 and 2 threads.
TEST(RenderSampling, FilteredImagesAreTheSameForAnyThreadsAndRegions) {
    std::string cornell = read_text(std::string(MIRAGE_TESTS_DIR) + "/../examples/cornell_mi3.mi");
    // The last setting of a key wins: appended at the end of the options block.
    cornell = std::regex_replace(cornell, std::regex("end options"), "filter mitchell 4 4 samples 1 1\nend options",
                                 std::regex_constants::format_first_only);
    ASSERT_NE(cornell.find("filter mitchell"), std::string::npos);
    const std::string scene = (temp_dir() / "cornell_mitchell.mi").string();
    write_text(scene, cornell);
    const std::string dir = temp_dir().string();
    Rendered one = render(scene, dir + "/m1.exr", {"--threads", "1", "--resolution", "96", "72"});
    Rendered two = render(scene, dir + "/m2.exr", {"--threads", "2", "--resolution", "96", "72"});
    ASSERT_TRUE(one.image.initialized()) << one.log;
    ASSERT_TRUE(two.image.initialized()) << two.log;
    auto diff = OIIO::ImageBufAlgo::compare(one.image, two.image, 0, 0);
    EXPECT_EQ(diff.maxerror, 0) << "1 vs 2 threads";

    // Four regions (raster, origin lower left), each rendered alone: inside its region each
    // must equal the whole image.
    const int regions[4][4] = {{0, 0, 41, 30}, {41, 0, 96, 30}, {0, 30, 41, 72}, {41, 30, 96, 72}};
    for (int k = 0; k < 4; ++k) {
        const int* g = regions[k];
        Rendered part = render(scene, dir + "/part" + std::to_string(k) + ".exr",
                               {"--threads", "2", "--resolution", "96", "72", "--region",
                                std::to_string(g[0]), std::to_string(g[1]), std::to_string(g[2]), std::to_string(g[3])});
        ASSERT_TRUE(part.image.initialized()) << part.log;
        // File rows run top-down: raster rows y0..y1 are file rows 72-y1 .. 72-y0.
        const OIIO::ROI roi(g[0], g[2], 72 - g[3], 72 - g[1], 0, 1, 0, 4);
        diff = OIIO::ImageBufAlgo::compare(one.image, part.image, 0, 0, roi);
        EXPECT_EQ(diff.maxerror, 0) << "region " << k << " vs the whole image";
        EXPECT_GT(OIIO::ImageBufAlgo::computePixelStats(part.image, roi).max[3], 0) << "region " << k << " is empty";
    }
}

// Unified sampling: flat pixels stop at the first batch of 4 (their error is 0); pixels an edge
// crosses vary and go to "samples max" 64. The plane covers raster x 6.4 .. 32.5 (its right
// edge moved to world x = 0.5 / 12.8) and y 6.4 .. 57.6: columns 6 and 32 over rows 6..57
// (2 x 52) and rows 6 and 57 over columns 7..31 (2 x 25) are crossed, 154 pixels:
// (3942 * 4 + 154 * 64) / 4096 = 6.256 samples per pixel. The first 4 samples of a crossed
// pixel are stratified (one per quadrant), so both sides are nearly always seen (here every
// crossed pixel refines; the figure checks it). A very low quality accepts any error: 4 everywhere.
TEST(RenderSampling, UnifiedSamplingSpendsSamplesWhereAPixelVaries) {
    const std::string unified = "\"unified sampling\" on \"samples min\" 1 \"samples max\" 64 ";
    const std::string dir = temp_dir().string();
    Rendered edge = render(step_scene("unified_edge", unified + "\"samples quality\" 1", "0.0390625"), dir + "/u1.exr");
    ASSERT_TRUE(edge.image.initialized()) << edge.log;
    EXPECT_NEAR(samples_per_pixel(edge.log), 6.256, 0.01) << edge.log;
    EXPECT_NEAR(at_column(edge.image, 32), 0.5f, 0.03f);  // half covered, 64 samples
    EXPECT_NEAR(at_column(edge.image, 31), 1.0f, 1e-3);
    Rendered coarse = render(step_scene("unified_coarse", unified + "\"samples quality\" 0.001", "0.0390625"),
                             dir + "/u2.exr");
    ASSERT_TRUE(coarse.image.initialized()) << coarse.log;
    EXPECT_NEAR(samples_per_pixel(coarse.log), 4.0, 1e-6) << coarse.log;
    // A lower "samples max" caps the edge column.
    Rendered capped = render(step_scene("unified_capped", unified + "\"samples quality\" 1 \"samples max\" 16", "0.0390625"),
                             dir + "/u3.exr");
    ASSERT_TRUE(capped.image.initialized()) << capped.log;
    EXPECT_NEAR(samples_per_pixel(capped.log), (3942 * 4 + 154 * 16) / 4096.0, 0.01) << capped.log;
}

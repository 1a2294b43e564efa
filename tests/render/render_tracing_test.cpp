// The tracer's features in rendered pictures, each against numbers derived by hand from the
// scene (tests/render/scenes/trace_*.mi, whose head comments give the geometry): ray types and
// child states, mirror reflection, refraction through a slab (Snell), trace depth limits, the
// spot cone, the shadow modes, volumes, and lens chains. The test shaders are
// tests/render/shaders/trace_shaders.c.
//
// Most scenes use the top-down camera: eye (0, 0, 5) looking down -z, aperture 2, focal 2, so at
// 64 x 64 pixel column x covers world X in [(x - 32) / 12.8, (x - 31) / 12.8] on z = 0, and file
// row r covers raster rows [63 - r, 64 - r] (raster y is up, world +y).
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "../test_support.h"

namespace mirage::test {
namespace {

namespace fs = std::filesystem;
const std::string kScenes = std::string(MIRAGE_TESTS_DIR) + "/render/scenes/";

std::string temp_image(const std::string& name) {
    fs::path dir = fs::temp_directory_path() / "mirage_tracing_tests";
    fs::create_directories(dir);
    return (dir / name).string();
}

// Renders `scene` (with the test shader folder on the library path) to an EXR.
OIIO::ImageBuf render(const std::string& scene, std::string* log, std::vector<std::string> extra = {}) {
    const std::string out = temp_image(fs::path(scene).stem().string() + ".exr");
    std::vector<std::string> args = {kScenes + scene, "-L", MIRAGE_TRACE_SHADER_DIR, "-o", out};
    args.insert(args.end(), extra.begin(), extra.end());
    RunResult r = run_mirage(args);
    *log = r.output;
    if (r.exit_code != 0) return {};
    OIIO::ImageBuf img(out);
    img.read(0, 0, true, OIIO::TypeDesc::FLOAT);
    return img;
}

float ch(const OIIO::ImageBuf& img, int x, int y, int c) { return img.getchannel(x, y, 0, c); }

// The lines of `log` containing `key`, in order.
std::vector<std::string> lines_with(const std::string& log, const std::string& key) {
    std::vector<std::string> out;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);)
        if (const size_t at = line.find("] " + key); at != std::string::npos) out.push_back(line.substr(at + 2));
    return out;
}

// ---------------------------------------------------------------- ray types

TEST(Tracing, EveryRayKindSetsItsTypeAndParent) {
    std::string log;
    ASSERT_TRUE(render("trace_types.mi", &log, {"--threads", "1"}).initialized()) << log;
    // miRAY_EYE 0, TRANSPARENT 1, REFLECT 2, REFRACT 3, LIGHT 4, SHADOW 5, ENVIRONMENT 6,
    // PROBE 25 (shader.h). The eye ray has no parent (-1); the light state's parent is the
    // shaded (eye) state, the shadow state's the light state. Reflection raises the reflection
    // level, refraction and transparency the refraction level; a probe's child changes neither.
    const std::vector<std::string> expected = {
        "trace_type material type=0 parent=-1",
        "trace_record type=2 ior_in=1 refl=1 refr=0",
        "trace_type child reflection=2",
        "trace_record type=3 ior_in=1 refl=0 refr=1",
        "trace_type child refraction=3",
        "trace_record type=1 ior_in=1 refl=0 refr=1",
        "trace_type child transparent=1",
        "trace_type environment type=6",
        "trace_type child environment=6",
        "trace_type child probe=25",
        "trace_record type=25 ior_in=1 refl=0 refr=0",
        "trace_type shadow type=25 parent=0",  // mi_call_shadow_material on the probe's child
        "trace_type environment type=25",      // mi_call_environment_material
        "trace_type call volume=1",            // mi_call_volume_material ran B's volume shader
        "trace_type light type=4 parent=0",
        "trace_type shadow type=5 parent=4",
    };
    std::vector<std::string> got;
    std::istringstream in(log);
    for (std::string line; std::getline(in, line);) {
        const size_t at = line.find("] ");  // "mirage: info: [shader "instance"] message"
        if (at == std::string::npos) continue;
        const std::string message = line.substr(at + 2);
        if (message.rfind("trace_type ", 0) == 0 || message.rfind("trace_record ", 0) == 0) got.push_back(message);
    }
    EXPECT_EQ(got, expected) << log;
}

// ---------------------------------------------------------------- reflection and refraction

TEST(Tracing, MirrorShowsTheMarkerWhereGeometryPredicts) {
    std::string log;
    OIIO::ImageBuf img = render("trace_mirror.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    // Marker seen at columns 40.53 .. 44.80 and file rows 23.47 .. 27.73 (see the scene): the
    // pixels wholly inside are pure red (reflect 1 of a constant red), those wholly outside black.
    for (int x = 41; x <= 43; ++x)
        for (int y = 24; y <= 26; ++y) {
            EXPECT_NEAR(ch(img, x, y, 0), 1.0, 1e-3) << x << "," << y;
            EXPECT_EQ(ch(img, x, y, 1), 0) << x << "," << y;
        }
    for (int y = 22; y <= 28; ++y) {
        EXPECT_EQ(ch(img, 39, y, 0), 0) << y;
        EXPECT_EQ(ch(img, 45, y, 0), 0) << y;
    }
    for (int x = 39; x <= 45; ++x) {
        EXPECT_EQ(ch(img, x, 22, 0), 0) << x;
        EXPECT_EQ(ch(img, x, 28, 0), 0) << x;
    }
    // The edge pixels are partly covered (x = 40: 47 %, 44: 80 %; 4 samples each).
    EXPECT_GT(ch(img, 40, 25, 0), 0.2);
    EXPECT_LT(ch(img, 40, 25, 0), 0.8);
    EXPECT_GT(ch(img, 44, 25, 0), 0.5);
    EXPECT_LT(ch(img, 44, 25, 0), 1.0);
    // The mirrored view keeps orientation: the image of the marker is not at the opposite side.
    EXPECT_EQ(ch(img, 22, 38, 0), 0);
}

// The floor x of an eye ray through (X, 0, 0) in trace_slab.mi: tan t1 = X / 5 above and below
// the slab, 1.5 sin t2 = sin t1 inside it (2 thick), then 2 more to the floor.
double slab_floor_x(double X) {
    const double s1 = X / std::sqrt(X * X + 25), s2 = s1 / 1.5;
    return X + 2 * s2 / std::sqrt(1 - s2 * s2) + 2 * (X / 5);
}

TEST(Tracing, RefractionThroughASlabFollowsSnell) {
    std::string log;
    OIIO::ImageBuf img = render("trace_slab.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    // Where the floor's boundary x = 2.5 is seen: bisection on the monotonic slab_floor_x.
    double lo = 0, hi = 2.5;
    for (int i = 0; i < 60; ++i) ((slab_floor_x((lo + hi) / 2) < 2.5) ? lo : hi) = (lo + hi) / 2;
    const double column = 32 + 12.8 * lo;
    ASSERT_NEAR(column, 51.27, 0.01);  // the number in the scene's comment
    const int edge = int(column);
    // Row 31 (Y about 0.04: its effect on the columns is below 1e-3 pixels).
    for (int x = edge - 3; x < edge; ++x) {
        EXPECT_GT(ch(img, x, 31, 1), 0.8) << x;  // green, dimmed only by the Fresnel split
        EXPECT_LT(ch(img, x, 31, 0), 0.01) << x;
    }
    for (int x = edge + 1; x <= edge + 3; ++x) {
        EXPECT_GT(ch(img, x, 31, 0), 0.8) << x;
        EXPECT_LT(ch(img, x, 31, 1), 0.01) << x;
    }
    EXPECT_GT(ch(img, edge, 31, 0), 0.1);  // the edge pixel is mixed
    EXPECT_GT(ch(img, edge, 31, 1), 0.1);
    // Entering, mib_dielectric sets ior 1.5 for the ray inside; leaving, ior 1: the floor's
    // rays (refraction level 2) see ior_in = 1, never 1.5.
    const std::vector<std::string> floor_calls = lines_with(log, "trace_record type=3 ior_in=");
    ASSERT_FALSE(floor_calls.empty()) << log.substr(0, 2000);
    size_t leaving = 0;
    for (const std::string& l : floor_calls) {
        EXPECT_EQ(l.find("ior_in=1.5"), std::string::npos) << l;
        if (l.find("ior_in=1 refl=0 refr=2") != std::string::npos) ++leaving;
    }
    EXPECT_GT(leaving, 64u * 64u);  // at least one straight-through ray per pixel
}

TEST(Tracing, TraceDepthStopsTheHallOfMirrorsExactlyAtTheLimit) {
    // c = 1 - 0.5^(N + 1) with N reflection rays allowed (trace_hall_body.mi).
    struct Case {
        const char* scene;
        double expected;
    };
    for (const Case& c : {Case{"trace_hall_2.mi", 0.875}, Case{"trace_hall_3.mi", 0.9375}, Case{"trace_hall_sum.mi", 0.75}}) {
        std::string log;
        OIIO::ImageBuf img = render(c.scene, &log);
        ASSERT_TRUE(img.initialized()) << log;
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) ASSERT_NEAR(ch(img, x, y, 0), c.expected, 1e-3) << c.scene << " " << x << "," << y;
    }
}

// ---------------------------------------------------------------- lights and shadows

TEST(Tracing, SpotConeEdgeFallsWhereItsSpreadSays) {
    std::string log;
    OIIO::ImageBuf img = render("trace_spot.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    // Spread cos 30 deg from height 2: radius 2 tan 30 deg = 1.1547. A pixel wholly inside is lit
    // (Lambert: cos of incidence >= 2 / sqrt(4 + 1.1547^2) = 0.866), wholly outside it is black.
    const double radius = 2 * std::tan(M_PI / 6);
    int inside = 0, outside = 0;
    for (int r = 0; r < 64; ++r)
        for (int x = 0; x < 64; ++x) {
            const double x0 = (x - 32) / 12.8, x1 = (x - 31) / 12.8;
            const double y0 = (32 - r - 1) / 12.8 + 0.0, y1 = (32 - r) / 12.8;
            auto closest = [](double a, double b) { return (a <= 0 && b >= 0) ? 0.0 : std::min(std::fabs(a), std::fabs(b)); };
            const double rmin = std::hypot(closest(x0, x1), closest(y0, y1));
            const double rmax = std::hypot(std::max(std::fabs(x0), std::fabs(x1)), std::max(std::fabs(y0), std::fabs(y1)));
            if (rmax < radius) {
                ++inside;
                EXPECT_GT(ch(img, x, r, 0), 0.866 - 1e-3) << x << "," << r;
            } else if (rmin > radius) {
                ++outside;
                EXPECT_EQ(ch(img, x, r, 0), 0) << x << "," << r;
            }
        }
    EXPECT_GT(inside, 600);   // pi 14.78^2 = 686 pixels in the disc
    EXPECT_GT(outside, 3200);
}

struct ShadowPixel {
    float r, g, b;
};
ShadowPixel centre(const std::string& scene) {
    std::string log;
    OIIO::ImageBuf img = render(scene, &log);
    EXPECT_TRUE(img.initialized()) << log;
    if (!img.initialized()) return {-1, -1, -1};
    return {ch(img, 8, 8, 0), ch(img, 8, 8, 1), ch(img, 8, 8, 2)};
}

TEST(Tracing, ShadowModesOrderTheShadowShaders) {
    // trace_shadow_body.mi: the white light reaches the floor through A (red tint, nearer the
    // point) and B (green tint, nearer the light). With the same eye sample in every mode the
    // unshadowed value w = cos of incidence (about 0.997) scales everything.
    const ShadowPixel off = centre("trace_shadow_off.mi");
    ASSERT_GT(off.r, 0.99);  // off: no shadow rays, the light is unoccluded and untinted
    EXPECT_EQ(off.r, off.g);
    EXPECT_EQ(off.r, off.b);
    const float third = off.r / 3;
    // sort: light-closest first: B then A: (1,1,1) -> (0,1,0) -> (1/3,0,0).
    const ShadowPixel sort = centre("trace_shadow_sort.mi");
    EXPECT_NEAR(sort.r, third, 1e-3);
    EXPECT_EQ(sort.g, 0);
    EXPECT_EQ(sort.b, 0);
    // The mi1 view form `shadow sort on` is the same mode.
    const ShadowPixel sort_on = centre("trace_shadow_sort_on.mi");
    EXPECT_EQ(sort_on.r, sort.r);
    EXPECT_EQ(sort_on.g, 0);
    // segments: A's shader first calls mi_trace_shadow_seg, which reaches B, whose own call
    // reaches the light; the tints then apply on the way back: B then A, as sorted.
    const ShadowPixel seg = centre("trace_shadow_segments.mi");
    EXPECT_NEAR(seg.r, third, 1e-3);
    EXPECT_EQ(seg.g, 0);
    // on: no guaranteed order; mirage calls them from the point outward: A then B -> green.
    const ShadowPixel on = centre("trace_shadow_on.mi");
    EXPECT_EQ(on.r, 0);
    EXPECT_NEAR(on.g, third, 1e-3);
}

TEST(Tracing, VolumesApplyOnShadowSegmentsOnly) {
    // With the camera fog (density 0.1, black) the eye ray (length 5 to the floor centre) keeps
    // exp(-0.5) in both modes. In segments mode the shadow segments (point -> A -> B -> light,
    // 4 in all, each in the camera's medium: the occluders have no volume shaders) absorb
    // exp(-0.1 * 4) more; sorted shadows are not segmented and not absorbed.
    const ShadowPixel sort = centre("trace_shadow_sort.mi");
    const ShadowPixel sort_fog = centre("trace_shadow_sort_fog.mi");
    const ShadowPixel seg_fog = centre("trace_shadow_segments_fog.mi");
    ASSERT_GT(sort.r, 0.3);
    EXPECT_NEAR(sort_fog.r / sort.r, std::exp(-0.5), 2e-3);
    EXPECT_NEAR(seg_fog.r / sort_fog.r, std::exp(-0.4), 2e-3);
    EXPECT_EQ(seg_fog.g, 0);
}

// ---------------------------------------------------------------- volumes

// The length of the eye ray from (0, 0, 5) to (X, Y, 0).
double eye_length(double X, double Y) { return std::sqrt(X * X + Y * Y + 25); }

TEST(Tracing, CameraAndMaterialVolumesModifyTheColour) {
    std::string log;
    OIIO::ImageBuf img = render("trace_fog_camera.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    // Left half, pixel (19, 31): centre X = -0.977, Y = 0.039. Camera fog only:
    // 0.8 a + (0, 0, 1, 1) (1 - a), a = exp(-0.2 d), d the eye ray's length.
    {
        const double a = std::exp(-0.2 * eye_length(-0.977, 0.039));
        EXPECT_NEAR(ch(img, 19, 31, 0), 0.8 * a, 2e-3);
        EXPECT_NEAR(ch(img, 19, 31, 2), 0.8 * a + (1 - a), 2e-3);
        EXPECT_NEAR(ch(img, 19, 31, 3), 1.0, 1e-3);
    }
    // Off the floor on the left (pixel (2, 31)): the ray leaves the scene, dist 0 (infinite):
    // the fog colour itself.
    EXPECT_EQ(ch(img, 2, 31, 0), 0);
    EXPECT_EQ(ch(img, 2, 31, 2), 1);
    EXPECT_EQ(ch(img, 2, 31, 3), 1);
    // Right half, pixel (44, 31): X = 0.977. The transparency ray below the pane (length d / 5)
    // runs through the pane's fog (density 0.5, red): f = 0.8 a2 + (1, 0, 0) (1 - a2); the eye
    // segment above it (length 4 d / 5) through the camera's: f a1 + (0, 0, 1) (1 - a1).
    {
        const double d = eye_length(0.977, 0.039);
        const double a2 = std::exp(-0.5 * d / 5), a1 = std::exp(-0.2 * 4 * d / 5);
        EXPECT_NEAR(ch(img, 44, 31, 0), (0.8 * a2 + (1 - a2)) * a1, 2e-3);
        EXPECT_NEAR(ch(img, 44, 31, 1), 0.8 * a2 * a1, 2e-3);
        EXPECT_NEAR(ch(img, 44, 31, 2), 0.8 * a2 * a1 + (1 - a1), 2e-3);
    }
    // Right, off the floor (pixel (60, 31), X = 2.227): the transparency ray leaves the scene, so
    // the pane's fog gives its colour (1, 0, 0, 1), then the camera fog over 4 d / 5.
    {
        const double a1 = std::exp(-0.2 * 4 * eye_length(2.227, 0.039) / 5);
        EXPECT_NEAR(ch(img, 60, 31, 0), a1, 2e-3);
        EXPECT_EQ(ch(img, 60, 31, 1), 0);
        EXPECT_NEAR(ch(img, 60, 31, 2), 1 - a1, 2e-3);
    }
    // `volume off`: the plain floor colour; black where nothing is hit.
    OIIO::ImageBuf off = render("trace_fog_off.mi", &log);
    ASSERT_TRUE(off.initialized()) << log;
    for (int x : {19, 44}) {
        EXPECT_NEAR(ch(off, x, 31, 0), 0.8, 1e-3) << x;
        EXPECT_NEAR(ch(off, x, 31, 2), 0.8, 1e-3) << x;
    }
    EXPECT_EQ(ch(off, 2, 31, 2), 0);
    EXPECT_EQ(ch(off, 60, 31, 0), 0);
}

// ---------------------------------------------------------------- lens chains

TEST(Tracing, LensChainComposesInListOrder) {
    std::string log;
    OIIO::ImageBuf img = render("trace_lens.mi", &log);
    ASSERT_TRUE(img.initialized()) << log;
    // 2 (c + 0.1): 0.7 on the grey (0.25) floor, 0.2 on the black part and off the floor. The
    // edge (world x = 1) moves by the summed offsets 0.75 to X = 0.25, column 35.2.
    for (int x : {5, 20, 34}) EXPECT_NEAR(ch(img, x, 31, 0), 0.7, 1e-3) << x;
    for (int x : {36, 45, 62}) EXPECT_NEAR(ch(img, x, 31, 0), 0.2, 1e-3) << x;
    EXPECT_GT(ch(img, 35, 31, 0), 0.2 + 1e-3);  // 20 % of column 35 left of the edge
    EXPECT_LT(ch(img, 35, 31, 0), 0.7 - 1e-3);
}

TEST(Tracing, SameImageForOneAndTwoThreads) {
    for (const char* scene : {"trace_shadow_segments_fog.mi", "trace_lens.mi", "trace_slab.mi"}) {
        std::string log;
        OIIO::ImageBuf one = render(scene, &log, {"--threads", "1"});
        ASSERT_TRUE(one.initialized()) << log;
        OIIO::ImageBuf copy;
        copy.copy(one);
        OIIO::ImageBuf two = render(scene, &log, {"--threads", "2"});
        ASSERT_TRUE(two.initialized()) << log;
        EXPECT_EQ(OIIO::ImageBufAlgo::compare(copy, two, 0.0f, 0.0f).nfail, 0u) << scene;
    }
}

}  // namespace
}  // namespace mirage::test

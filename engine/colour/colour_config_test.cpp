// The colour config against OpenColorIO itself (processors built here from the same file) and
// against values derived by hand.
#include "engine/colour/colour_config.h"

#include <gtest/gtest.h>
#include <OpenColorIO/OpenColorIO.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mirage {
namespace {

namespace OCIO = OCIO_NAMESPACE;
namespace fs = std::filesystem;

const float kColours[][3] = {{0, 0, 0},       {1, 1, 1},         {0.5f, 0.5f, 0.5f}, {1, 0, 0},
                             {0, 1, 0},       {0, 0, 1},         {0.18f, 0.02f, 0.9f}, {0.001f, 0.04f, 0.3f},
                             {2.5f, 0.7f, 4}, {-0.1f, 0.25f, 0.0031308f}};

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

struct Loaded {
    SourceFiles files;
    Diagnostics diags{files};
    std::unique_ptr<ColourConfig> config;
};

std::unique_ptr<Loaded> load(ColourSettings s) {
    auto l = std::make_unique<Loaded>();
    if (s.config_file.empty()) s.config_file = MIRAGE_OCIO_CONFIG_SRC;
    l->config = ColourConfig::load(s, l->diags);
    return l;
}

void expect_same(const float* got, const float* want, const char* what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 1e-6f) << what << " channel " << c;
}

TEST(ColourConfig, CompiledInTextIsTheShippedFile) {
    EXPECT_EQ(std::string(ColourConfig::builtin_text()), read_text(MIRAGE_OCIO_CONFIG_SRC));
    const ColourConfig& b = ColourConfig::builtin();
    EXPECT_EQ(b.name(), "mirage-builtin");
    EXPECT_EQ(b.working_space(), "Linear Rec.709 (sRGB)");
    EXPECT_EQ(b.display(), "sRGB");
    EXPECT_EQ(b.view(), "Standard");
    EXPECT_EQ(b.display_space(), "sRGB");
    EXPECT_EQ(b.srgb_space(), "sRGB");
}

// Every shipped space, both directions, for both selectable working spaces: mirage's cached
// transform gives what OpenColorIO's own processor gives.
TEST(ColourConfig, EveryShippedSpaceMatchesOpenColorIO) {
    OCIO::ConstConfigRcPtr ref = OCIO::Config::CreateFromFile(MIRAGE_OCIO_CONFIG_SRC);
    const int n = ref->getNumColorSpaces();
    ASSERT_EQ(n, 5);
    for (const char* working : {"Linear Rec.709 (sRGB)", "ACEScg"}) {
        ColourSettings s;
        s.working_space = working;
        auto l = load(s);
        ASSERT_TRUE(l->config) << working;
        for (int i = 0; i < n; ++i) {
            const std::string space = ref->getColorSpaceNameByIndex(i);
            std::string error;
            const ColourTransform* in = l->config->to_working(space, &error);
            const ColourTransform* out = l->config->from_working(space, &error);
            ASSERT_TRUE(in && out) << space << ": " << error;
            auto in_ref = ref->getProcessor(space.c_str(), working)->getDefaultCPUProcessor();
            auto out_ref = ref->getProcessor(working, space.c_str())->getDefaultCPUProcessor();
            for (const auto& c : kColours) {
                float a[3] = {c[0], c[1], c[2]}, b[3] = {c[0], c[1], c[2]};
                in->apply_rgb(a);
                in_ref->applyRGB(b);
                expect_same(a, b, (space + " to " + working).c_str());
                float d[4] = {c[0], c[1], c[2], 0.25f}, e[3] = {c[0], c[1], c[2]};
                out->apply(d, 1, 4);
                out_ref->applyRGB(e);
                expect_same(d, e, (working + std::string(" to ") + space).c_str());
                EXPECT_EQ(d[3], 0.25f);  // alpha untouched
            }
        }
        for (int d = 0; d < ref->getNumDisplays(); ++d) {
            const char* display = ref->getDisplay(d);
            for (int v = 0; v < ref->getNumViews(display); ++v) {
                const char* view = ref->getView(display, v);
                std::string error;
                const ColourTransform* t = l->config->to_display(display, view, &error);
                ASSERT_TRUE(t) << error;
                auto t_ref = ref->getProcessor(working, display, view, OCIO::TRANSFORM_DIR_FORWARD)->getDefaultCPUProcessor();
                for (const auto& c : kColours) {
                    float a[3] = {c[0], c[1], c[2]}, b[3] = {c[0], c[1], c[2]};
                    t->apply(a, 1, 3);
                    t_ref->applyRGB(b);
                    expect_same(a, b, display);
                }
            }
        }
    }
}

// By hand: sRGB's curve ((v + 0.055) / 1.055)^2.4 above 0.04045; BT.709's inverse OETF
// ((v + 0.099) / 1.099)^(1 / 0.45) above 0.081.
TEST(ColourConfig, TransferCurvesMatchHandValues) {
    auto l = load({});
    ASSERT_TRUE(l->config);
    std::string error;
    const ColourTransform* srgb_in = l->config->to_working("sRGB", &error);
    const ColourTransform* srgb_out = l->config->from_working("sRGB", &error);
    const ColourTransform* rec709_in = l->config->to_working("Rec.709", &error);
    ASSERT_TRUE(srgb_in && srgb_out && rec709_in);
    float v[3] = {0.5f, 1.0f, 0.0f};
    srgb_in->apply_rgb(v);
    EXPECT_NEAR(v[0], 0.214041, 1e-6);
    EXPECT_NEAR(v[1], 1.0, 1e-6);
    EXPECT_NEAR(v[2], 0.0, 1e-7);
    float w[3] = {0.18f, 0.5f, 0.001f};
    srgb_out->apply_rgb(w);
    EXPECT_NEAR(w[0], 0.461356, 1e-5);
    EXPECT_NEAR(w[1], 0.735357, 1e-5);
    EXPECT_NEAR(w[2], 0.01292, 1e-5);  // the linear segment (slope 12.92)
    float r[3] = {0.5f, 1.0f, 0.04f};
    rec709_in->apply_rgb(r);
    EXPECT_NEAR(r[0], 0.259589, 1e-5);
    EXPECT_NEAR(r[1], 1.0, 1e-6);
    EXPECT_NEAR(r[2], 0.04 / 4.5, 1e-4);  // the linear segment (slope 4.5)
}

// Linear Rec.709 -> ACEScg: the primaries (Rec.709 / sRGB at D65; AP1 at ACES white
// x 0.32168 y 0.33767) to XYZ, with a Bradford adaptation D65 -> ACES white, worked out in
// double precision; the first column is where (1, 0, 0) goes, and each row sums to 1.
TEST(ColourConfig, Rec709ToACEScgMatrix) {
    auto l = load({});
    ASSERT_TRUE(l->config);
    std::string error;
    const ColourTransform* t = l->config->from_working("ACEScg", &error);
    ASSERT_TRUE(t) << error;
    float red[3] = {1, 0, 0};
    t->apply_rgb(red);
    EXPECT_NEAR(red[0], 0.6130974024, 1e-6);
    EXPECT_NEAR(red[1], 0.0701937225, 1e-6);
    EXPECT_NEAR(red[2], 0.0206155929, 1e-6);
    float green[3] = {0, 1, 0};
    t->apply_rgb(green);
    EXPECT_NEAR(green[0], 0.3395231462, 1e-6);
    EXPECT_NEAR(green[1], 0.9163538791, 1e-6);
    EXPECT_NEAR(green[2], 0.1095697729, 1e-6);
    float white[3] = {1, 1, 1};
    t->apply_rgb(white);
    for (float c : white) EXPECT_NEAR(c, 1.0f, 1e-6f);
}

// Every 8-bit value survives sRGB -> linear -> sRGB, through the input transform and through
// the default display (what 8-bit textures and 8-bit outputs use).
TEST(ColourConfig, EightBitSrgbRoundTripIsLossless) {
    const ColourConfig& c = ColourConfig::builtin();
    std::string error;
    const ColourTransform* in = c.to_working(c.srgb_space(), &error);
    const ColourTransform* out = c.from_working(c.srgb_space(), &error);
    const ColourTransform* display = c.to_display("", "", &error);
    ASSERT_TRUE(in && out && display);
    for (int v = 0; v < 256; ++v) {
        float a[3] = {float(v) / 255, float(v) / 255, float(v) / 255};
        in->apply_rgb(a);
        float b[3] = {a[0], a[1], a[2]};
        out->apply_rgb(a);
        display->apply_rgb(b);
        EXPECT_EQ(std::lround(a[0] * 255), v);
        EXPECT_EQ(std::lround(b[0] * 255), v);
    }
}

TEST(ColourConfig, NamesAliasesAndRoles) {
    const ColourConfig& c = ColourConfig::builtin();
    EXPECT_EQ(c.resolve("Linear"), "Linear Rec.709 (sRGB)");  // OpenImageIO's tag for float files
    EXPECT_EQ(c.resolve("lin_srgb"), "Linear Rec.709 (sRGB)");
    EXPECT_EQ(c.resolve("scene_linear"), "Linear Rec.709 (sRGB)");
    EXPECT_EQ(c.resolve("Rec709"), "Rec.709");  // OpenImageIO's tag for PNM-derived files
    EXPECT_EQ(c.resolve("srgb_tx"), "sRGB");
    EXPECT_EQ(c.resolve("lin_ap1"), "ACEScg");
    EXPECT_EQ(c.resolve("data"), "raw");
    EXPECT_EQ(c.resolve("Gamma2.2"), "");
    EXPECT_TRUE(c.is_data("raw"));
    EXPECT_FALSE(c.is_data("sRGB"));
    EXPECT_EQ(c.space_list(), "Linear Rec.709 (sRGB), sRGB, Rec.709, ACEScg, raw");
    EXPECT_EQ(c.display_list(), "sRGB (Standard, Raw), Rec.709 (Standard, Raw)");
}

TEST(ColourConfig, OptionsGammaIsAPower) {
    std::string error;
    const ColourTransform* g = ColourConfig::builtin().gamma(2.2, &error);
    ASSERT_TRUE(g) << error;
    EXPECT_EQ(g->target(), "Gamma2.2");
    float v[3] = {0.5f, 0.25f, 1.0f};
    g->apply_rgb(v);
    EXPECT_NEAR(v[0], std::pow(0.5, 1 / 2.2), 1e-6);
    EXPECT_NEAR(v[1], std::pow(0.25, 1 / 2.2), 1e-6);
    EXPECT_NEAR(v[2], 1.0, 1e-6);
    EXPECT_TRUE(ColourConfig::builtin().to_working("Linear Rec.709 (sRGB)", &error)->identity());
}

TEST(ColourConfig, DisplayAndViewChoices) {
    ColourSettings s;
    s.display = "Rec.709";
    auto l = load(s);
    ASSERT_TRUE(l->config);
    EXPECT_EQ(l->config->view(), "Standard");
    EXPECT_EQ(l->config->display_space(), "Rec.709");
    s.view = "Raw";
    l = load(s);
    ASSERT_TRUE(l->config);
    EXPECT_EQ(l->config->display_space(), "raw");
    std::string error;
    float v[3] = {0.3f, 0.6f, 2.0f};
    l->config->to_display("", "", &error)->apply_rgb(v);
    EXPECT_FLOAT_EQ(v[0], 0.3f);
    EXPECT_FLOAT_EQ(v[2], 2.0f);
}

std::string only_error(const Loaded& l) {
    if (l.diags.all().size() != 1) return "(" + std::to_string(l.diags.all().size()) + " diagnostics)";
    return l.diags.format_head(l.diags.all()[0]);
}

TEST(ColourConfig, Errors) {
    ColourSettings s;
    s.config_file = "/nonexistent/config.ocio";
    auto l = load(s);
    EXPECT_FALSE(l->config);
    EXPECT_EQ(only_error(*l),
              "mirage: error: cannot read the OpenColorIO config '/nonexistent/config.ocio' (--ocio-config): no "
              "such file [colour-config]");

    const fs::path broken = fs::temp_directory_path() / ("mirage_broken_" + std::to_string(::getpid()) + ".ocio");
    std::ofstream(broken) << "ocio_profile_version: 2.1\nroles: [nonsense\n";
    s.config_file = broken.string();
    l = load(s);
    EXPECT_FALSE(l->config);
    EXPECT_NE(only_error(*l).find("cannot use the OpenColorIO config '" + broken.string() + "' (--ocio-config): "),
              std::string::npos)
        << only_error(*l);
    EXPECT_NE(only_error(*l).find("[colour-config]"), std::string::npos);
    fs::remove(broken);

    s = {};
    s.working_space = "ACEScc";
    l = load(s);
    EXPECT_FALSE(l->config);
    EXPECT_EQ(only_error(*l),
              "mirage: error: working space 'ACEScc' (--working-space): the OpenColorIO config 'mirage-builtin' has no such colour "
              "space (it has: Linear Rec.709 (sRGB), sRGB, Rec.709, ACEScg, raw) [colour-space]");
    s = {};
    s.display = "P3";
    l = load(s);
    EXPECT_NE(only_error(*l).find("display 'P3': "), std::string::npos) << only_error(*l);
    EXPECT_NE(only_error(*l).find("[colour-space]"), std::string::npos);
    s = {};
    s.view = "Filmic";
    l = load(s);
    EXPECT_NE(only_error(*l).find("view 'Filmic' of display 'sRGB': "), std::string::npos) << only_error(*l);
}

TEST(ColourConfig, EnvironmentConfig) {
    const fs::path copy = fs::temp_directory_path() / ("mirage_env_" + std::to_string(::getpid()) + ".ocio");
    std::string text = read_text(MIRAGE_OCIO_CONFIG_SRC);
    text.replace(text.find("name: mirage-builtin"), 20, "name: from-env");
    std::ofstream(copy) << text;
    ::setenv("OCIO", copy.c_str(), 1);
    SourceFiles files;
    Diagnostics diags(files);
    auto c = ColourConfig::load({}, diags);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->name(), "from-env");
    EXPECT_EQ(c->origin(), copy.string() + ", $OCIO");
    ColourSettings no_env;
    no_env.use_environment = false;
    c = ColourConfig::load(no_env, diags);
    ASSERT_TRUE(c);
    EXPECT_EQ(c->name(), "mirage-builtin");
    ::unsetenv("OCIO");
    fs::remove(copy);
}

}  // namespace
}  // namespace mirage

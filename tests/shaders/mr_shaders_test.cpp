// Mental-ray-style shaders written in C against shader.h alone (a material, a light, a texture and
// a lens), each built by exactly the documented command line with no link library, loaded by the
// host and checked against values derived by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "engine/host/shader_bench.h"
#include "engine/host/shader_runtime.h"

namespace mirage {
namespace {

const char* kScene = R"(
link "mr_material.so"
link "mr_light.so"
link "mr_texture.so"
link "mr_lens.so"
link "mr1_lambert.so"
declare shader color "mr_phong" (color "ambient", color "diffuse", color "specular", scalar "exponent",
                                 scalar "reflect", integer "mode", array light "lights")
    version 1 apply material end declare
declare shader color "mr_point" (color "color", scalar "intensity", boolean "shadow") version 1 apply light end declare
declare shader color "mr_checker" (color "even", color "odd", scalar "repeat") version 1 apply texture end declare
declare shader color "mr_fisheye" (scalar "fov") version 1 apply lens end declare
declare shader color "mr_dir_env" () version 1 apply environment end declare
declare shader color "mr1_lambert" (color "ambient", color "diffuse", array light "lights") version 1 apply material end declare

# A light at world (0, 2, 0) of intensity 4: 1 at distance 2 (inverse square).
light "pl" "mr_point" ("color" 1 1 1, "intensity" 4, "shadow" on) origin 0 0 0 end light
instance "pl_i" "pl" transform 1 0 0 0  0 1 0 0  0 0 1 0  0 -2 0 1 end instance
# A second one at 60 degrees from the +y normal, also at distance 2: (2 sin 60, 2 cos 60, 0).
light "pl2" "mr_point" ("color" 1 1 1, "intensity" 4) origin 1.7320508 1 0 end light
instance "pl2_i" "pl2" end instance

shader "chk" "mr_checker" ("even" 1 0 0 1, "odd" 0 0 1 1, "repeat" 2)
material "matte" "mr_phong" ("ambient" 0.1 0 0, "diffuse" 0.5 0.5 0.5, "lights" ["pl_i"]) end material
material "shiny" "mr_phong" ("diffuse" 0 0 0, "specular" 1 1 1, "exponent" 10, "lights" ["pl_i"]) end material
material "two" "mr_phong" ("diffuse" 1 1 1, "lights" ["pl_i", "pl2_i"]) end material
material "none" "mr_phong" ("ambient" 0.1 0.2 0.3, "diffuse" 1 1 1, "mode" 2, "lights" ["pl_i", "pl2_i"]) end material
material "textured" "mr_phong" ("diffuse" = "chk", "lights" ["pl_i"]) end material
material "mirror" "mr_phong" ("reflect" 1) end material
material "old_style" "mr1_lambert" ("ambient" 0.1 0 0, "diffuse" 0.5 0.5 0.5, "lights" ["pl_i", "pl2_i"]) end material

camera "cam" resolution 100 50 aperture 1 focal 1
    lens "mr_fisheye" ("fov" 180)
    environment "mr_dir_env" ()
end camera
instance "cam_i" "cam" end instance
instgroup "root" "cam_i" "pl_i" "pl2_i" end instgroup
options "opt" trace depth 1 end options
render "root" "cam_i" "opt"
)";

class MrShaders : public ::testing::Test {
protected:
    void SetUp() override {
        ShaderBenchOptions o;
        o.library_dirs.push_back(MIRAGE_MR_SHADER_DIR);
        bench = std::make_unique<ShaderBench>(o);
        ASSERT_TRUE(bench->load(kScene)) << bench->diagnostics();
        // A hit at the origin on the y = 0 plane (normal +y), seen from (0, 1, 1).
        bench->hit({0, 0, 0}, {0, 1, 0}, {0, 1, 1});
    }
    miColor material(const char* name) {
        miColor c{-1, -1, -1, -1};
        EXPECT_TRUE(bench->call_material(bench->tag(name), &c)) << name;
        return c;
    }
    std::unique_ptr<ShaderBench> bench;
};

TEST_F(MrShaders, LambertWithOneLight) {
    // ambient + diffuse * light * N.L = (0.1, 0, 0) + 0.5 * 1 * 1
    const miColor c = material("matte");
    EXPECT_NEAR(c.r, 0.6, 1e-6);
    EXPECT_NEAR(c.g, 0.5, 1e-6);
    EXPECT_NEAR(c.b, 0.5, 1e-6);
    EXPECT_FLOAT_EQ(c.a, 1);
}

// A mental ray 1.x shader's mi_trace_light: both lights deliver 1 at distance 2; N.L is 1 for
// the light straight above and cos 60 = 0.5 for the other: ambient + 0.5 * (1 + 0.5).
TEST_F(MrShaders, OldStyleLambertThroughMiTraceLight) {
    const miColor c = material("old_style");
    EXPECT_NEAR(c.r, 0.1 + 0.75, 1e-5);
    EXPECT_NEAR(c.g, 0.75, 1e-5);
    EXPECT_NEAR(c.b, 0.75, 1e-5);
    EXPECT_FLOAT_EQ(c.a, 1);
    // Below the surface (the normal turned away from both lights) nothing is lit.
    bench->hit({0, 0, 0}, {0, -1, 0}, {0, -1, 1});
    const miColor dark = material("old_style");
    EXPECT_NEAR(dark.r, 0.1, 1e-6);
    EXPECT_NEAR(dark.g, 0, 1e-6);
}

TEST_F(MrShaders, PhongHighlight) {
    // The eye ray (0,-1,-1)/sqrt2 mirrors to (0,1,-1)/sqrt2; with L = (0,1,0), R.L = 1/sqrt2 and
    // (1/sqrt2)^10 = 1/32.
    const miColor c = material("shiny");
    EXPECT_NEAR(c.r, 1.0 / 32, 1e-6);
    EXPECT_NEAR(c.b, 1.0 / 32, 1e-6);
}

TEST_F(MrShaders, TwoLightsAdd) {
    // 1 * cos 0 + 1 * cos 60 = 1.5 (both lights give 1 at distance 2)
    EXPECT_NEAR(material("two").g, 1.5, 1e-5);
}

TEST_F(MrShaders, ExclusiveModeLeavesOnlyAmbient) {
    // mode 2 excludes both listed lights, and the scene has no others.
    const miColor c = material("none");
    EXPECT_NEAR(c.r, 0.1, 1e-6);
    EXPECT_NEAR(c.g, 0.2, 1e-6);
    EXPECT_NEAR(c.b, 0.3, 1e-6);
}

TEST_F(MrShaders, TextureConnectedToDiffuse) {
    // repeat 2: tex (0.1, 0.1, 0) is an even cell (red), (0.6, 0.1, 0) an odd one (blue).
    bench->state().tex_list[0] = {0.1f, 0.1f, 0};
    miColor c = material("textured");
    EXPECT_NEAR(c.r, 1, 1e-6);
    EXPECT_NEAR(c.b, 0, 1e-6);
    bench->hit({0, 0, 0}, {0, 1, 0}, {0, 1, 1});
    bench->state().tex_list[0] = {0.6f, 0.1f, 0};
    c = material("textured");
    EXPECT_NEAR(c.r, 0, 1e-6);
    EXPECT_NEAR(c.b, 1, 1e-6);
}

TEST_F(MrShaders, TextureInitBuildsPerInstanceData) {
    bench->state().tex_list[0] = {0.6f, 0.6f, 0.6f};  // 1 + 1 + 1: odd
    miColor c{};
    ASSERT_TRUE(bench->call_shader(bench->tag("chk"), &c, miSHADER_TEXTURE));
    EXPECT_FLOAT_EQ(c.b, 1);
}

TEST_F(MrShaders, MirrorReflectsTheEnvironment) {
    // No geometry: the reflected ray (0,1,-1)/sqrt2 leaves the scene and the camera's
    // environment returns its direction.
    const miColor c = material("mirror");
    EXPECT_NEAR(c.r, 0, 1e-6);
    EXPECT_NEAR(c.g, M_SQRT1_2, 1e-6);
    EXPECT_NEAR(c.b, -M_SQRT1_2, 1e-6);
}

TEST_F(MrShaders, FisheyeLensMapsRasterToDirections) {
    const miFunction* lens = bench->runtime().lens();
    ASSERT_NE(lens, nullptr);
    miState& s = bench->state();
    s.type = miRAY_EYE;
    s.raster_x = 50;  // the centre: straight down the camera axis
    s.raster_y = 25;
    miColor c{};
    ASSERT_TRUE(bench->call_shader(lens->tag, &c, miSHADER_LENS));  // nothing is hit: the environment answers
    EXPECT_NEAR(c.r, 0, 1e-6);
    EXPECT_NEAR(c.b, -1, 1e-6);
    s.raster_x = 100;  // the right edge: 90 degrees off the axis, along +x
    bench->call_shader(lens->tag, &c, miSHADER_LENS);
    EXPECT_NEAR(c.r, 1, 1e-6);
    EXPECT_NEAR(c.b, 0, 1e-6);
    s.raster_x = 75;  // halfway: 45 degrees
    bench->call_shader(lens->tag, &c, miSHADER_LENS);
    EXPECT_NEAR(c.r, M_SQRT1_2, 1e-6);
    EXPECT_NEAR(c.b, -M_SQRT1_2, 1e-6);
}

}  // namespace
}  // namespace mirage

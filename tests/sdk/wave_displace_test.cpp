// The displacement example (sdk/examples/wave_displace) called the way mental ray calls a
// displacement shader: state->type miRAY_DISPLACE, the point and normal of a vertex in object
// space, its first texture coordinate in tex_list[0]; the shader returns a scalar, the distance
// along the normal. mirage does not render displacement yet, so this is the example's check until
// it does (the example's README.md). The library is built by the plain shader author's command.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "engine/host/shader_bench.h"

namespace mirage {
namespace {

// The example's own declaration file, and a material using the shader in its displace slot as
// the example's scene does.
const char* kScene = R"(
link "wave_displace.so"
$include <wave_displace.mi>
shader "waves" "wave_displace" ("amplitude" 0.5, "frequency" 2)
material "m"
    displace "wave_displace" ("amplitude" 0.25, "frequency" 1)
end material
)";

class WaveDisplace : public ::testing::Test {
protected:
    void SetUp() override {
        ShaderBenchOptions o;
        o.library_dirs.push_back(MIRAGE_WAVE_DISPLACE_DIR);
        o.include_dirs.push_back(MIRAGE_WAVE_DISPLACE_MI_DIR);
        bench_ = std::make_unique<ShaderBench>(o);
        ASSERT_TRUE(bench_->load(kScene)) << bench_->diagnostics();
    }
    // The state of a displacement call at object point p with normal n and texture u.
    miState& displace_state(miVector p, miVector n, float u) {
        miState& s = bench().hit(p, n, {p.x + n.x, p.y + n.y, p.z + n.z});
        s.type = miRAY_DISPLACE;
        s.tex_list[0] = {u, 0.5f, 0};
        return s;
    }
    ShaderBench& bench() { return *bench_; }
    std::unique_ptr<ShaderBench> bench_;
};

TEST_F(WaveDisplace, ReturnsAmplitudeTimesSineOfTheFirstTextureCoordinate) {
    const miTag waves = bench().tag("waves");
    ASSERT_NE(waves, miNULLTAG);
    // amplitude 0.5, frequency 2: 0.5 sin(4 pi u). By hand: u = 0.125 is a crest (0.5), 0.375 a
    // trough (-0.5), 0 and 0.25 nodes, 0.1 gives 0.5 sin(0.4 pi) = 0.4755283.
    const struct { float u; double want; } cases[] = {
        {0.0f, 0.0}, {0.125f, 0.5}, {0.25f, 0.0}, {0.375f, -0.5}, {0.625f, 0.5}, {0.1f, 0.4755283}};
    for (const auto& c : cases) {
        displace_state({1, 2, 0}, {0, 0, 1}, c.u);
        miScalar d = 99;
        ASSERT_TRUE(bench().call_shader(waves, &d, miSHADER_DISPLACE)) << "u = " << c.u;
        EXPECT_NEAR(d, c.want, 1e-6) << "u = " << c.u;
    }
}

TEST_F(WaveDisplace, DependsOnTheTextureCoordinateOnly) {
    // The same u at another point, with another normal: the same distance.
    const miTag waves = bench().tag("waves");
    miScalar a = 0, b = 0;
    displace_state({0, 0, 0}, {0, 0, 1}, 0.1f);
    ASSERT_TRUE(bench().call_shader(waves, &a, miSHADER_DISPLACE));
    displace_state({-3, 7, 2}, {1, 0, 0}, 0.1f);
    ASSERT_TRUE(bench().call_shader(waves, &b, miSHADER_DISPLACE));
    EXPECT_FLOAT_EQ(a, b);
}

TEST_F(WaveDisplace, TheMaterialsDisplaceSlotHoldsItsOwnParameters) {
    // The material's displace slot, found as a displacement-capable renderer finds it.
    miState& s = displace_state({0, 0, 0}, {0, 0, 1}, 0.25f);  // amplitude 0.25, frequency 1: a crest
    miTag slot = miNULLTAG;
    ASSERT_TRUE(mi_query(miQ_MTL_DISPLACE, &s, bench().tag("m"), &slot));
    ASSERT_NE(slot, miNULLTAG);
    miScalar d = 0;
    ASSERT_TRUE(bench().call_shader(slot, &d, miSHADER_DISPLACE));
    EXPECT_NEAR(d, 0.25, 1e-6);
}

}  // namespace
}  // namespace mirage

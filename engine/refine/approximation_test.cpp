#include "engine/refine/approximation.h"

#include <gtest/gtest.h>

namespace mirage {
namespace {

Setting setting(std::string key, std::vector<double> numbers = {}) {
    Setting s;
    s.key = std::move(key);
    for (double n : numbers) {
        Value v;
        v.kind = ValueKind::number;
        v.numbers.push_back(n);
        s.args.push_back(v);
    }
    return s;
}

TEST(Approximation, ParametricFactorsAndDefaultLevels) {
    Approximation a;
    a.target = "surface";
    a.technique = {setting("parametric", {2, 3})};
    SourceFiles files;
    Diagnostics d{files};
    const ResolvedApproximation r = resolve_approximation(a, d);
    EXPECT_EQ(r.method, ResolvedApproximation::Method::parametric);
    EXPECT_EQ(r.u, 2);
    EXPECT_EQ(r.v, 3);
    EXPECT_EQ(r.min_subdivisions, 0);
    EXPECT_EQ(r.max_subdivisions, 5);
    EXPECT_EQ(d.error_count(), 0u);
}

TEST(Approximation, AdaptiveCriteriaViewAndLevels) {
    Approximation a;
    a.target = "surface";
    a.technique = {setting("view"), setting("length", {0.5}), setting("angle", {10}), setting("grid"),
                   setting("subdivisions", {1, 9})};
    SourceFiles files;
    Diagnostics d{files};
    const ResolvedApproximation r = resolve_approximation(a, d);
    EXPECT_EQ(r.method, ResolvedApproximation::Method::adaptive);
    EXPECT_TRUE(r.view);
    EXPECT_EQ(r.length, 0.5);
    EXPECT_EQ(r.angle_degrees, 10);
    EXPECT_EQ(r.refinement, ResolvedApproximation::Refinement::grid);
    EXPECT_EQ(r.min_subdivisions, 1);
    EXPECT_EQ(r.max_subdivisions, 9);
}

TEST(Approximation, FineRaisesTheDefaultMaximumAndLevelsAreBounded) {
    Approximation fine;
    fine.technique = {setting("fine"), setting("spatial view", {1})};
    SourceFiles files;
    Diagnostics d{files};
    EXPECT_EQ(resolve_approximation(fine, d).max_subdivisions, 7);
    EXPECT_TRUE(resolve_approximation(fine, d).view);
    Approximation huge;
    huge.technique = {setting("parametric", {1}), setting("subdivisions", {40, 100})};
    const ResolvedApproximation r = resolve_approximation(huge, d);
    EXPECT_LE(r.max_subdivisions, 12);  // 4^12 per patch at most, whatever the file says
    EXPECT_LE(r.min_subdivisions, r.max_subdivisions);
}

TEST(Approximation, TheLastMatchingStatementWins) {
    Group g;
    Approximation all, named;
    all.target = "surface";
    all.technique = {setting("parametric", {1})};
    named.target = "surface";
    named.names = {"s2"};
    named.technique = {setting("parametric", {4})};
    g.approximations = {all, named};
    EXPECT_EQ(approximation_for(g, "surface", "s1"), &g.approximations[0]);
    EXPECT_EQ(approximation_for(g, "surface", "s2"), &g.approximations[1]);
    EXPECT_EQ(approximation_for(g, "ccmesh", "s2"), nullptr);
}

TEST(Approximation, StatementsFlaggedForOtherRaysYieldToTheEyesOnes) {
    Group g;
    Approximation plain, shadow_only, visible;
    plain.target = shadow_only.target = visible.target = "surface";
    shadow_only.flags = {"shadow"};
    visible.flags = {"visible", "shadow"};
    g.approximations = {plain, shadow_only};
    EXPECT_EQ(approximation_for(g, "surface", "s"), &g.approximations[0]);
    g.approximations = {shadow_only};
    EXPECT_EQ(approximation_for(g, "surface", "s"), &g.approximations[0]);
    g.approximations = {plain, shadow_only, visible};
    EXPECT_EQ(approximation_for(g, "surface", "s"), &g.approximations[2]);
}

}  // namespace
}  // namespace mirage

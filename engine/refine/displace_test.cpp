// Displacement geometry against hand-derived numbers, with a displacer standing in for shaders:
// levels, the offset along the normal, recomputed normals, max displace, materials that do not
// displace, and shared positions that stay shared (no tears).
#include "engine/refine/displace.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <tuple>

#include "engine/scene/elements.h"
#include "parser/reader.h"

namespace mirage {
namespace {

// Moves a vertex along its normal by slope * x (materials named "flat" do not displace).
class SlopeDisplacer : public Displacer {
public:
    explicit SlopeDisplacer(double slope) : slope_(slope) {}
    bool displaces(const MaterialRef& m) const override { return !(m.name && *m.name == "flat"); }
    bool displace(const MaterialRef&, const DisplacementInput& in, double out[3]) override {
        ++calls;
        const double d = slope_ * in.point[0];
        for (int c = 0; c < 3; ++c) out[c] = in.point[c] + d * in.normal[c];
        last_tex_count = in.tex_count;
        if (in.tex_count) last_u = in.tex[0];
        return true;
    }
    int calls = 0, last_tex_count = -1;
    double last_u = -1;

private:
    double slope_;
};

struct Displaced {
    SourceFiles files;
    Diagnostics diags{files};
    Database db;
    std::vector<RefinedMesh> meshes;
    bool ok = false;
    Displaced(const std::string& text, Displacer& d, DisplaceSettings settings = {}) {
        ReaderOptions opt;
        opt.use_env_include_path = false;
        Reader r(db, files, diags, opt);
        if (!r.read_string("t.mi", text)) return;
        const Object* o = db.find_as<Object>("obj", ElementKind::object);
        if (!o) return;
        ok = true;
        for (const Group& g : o->groups) ok &= displace_group(*o, g, d, RefineView{}, settings, meshes, diags);
    }
};

std::string plane(const std::string& material, const std::string& approx) {
    return "object \"obj\" visible on\n group\n  0 0 0  1 0 0  1 1 0  0 1 0\n"
           "  0 0 0  1 0 0  1 1 0  0 1 0\n  v 0 t 4 v 1 t 5 v 2 t 6 v 3 t 7\n  p " + material +
           " 0 1 2 3\n  " + approx + "\n end group\nend object\n";
}

TEST(Displacement, PlaneSplitAndMovedAlongItsNormalWithNormalsRecomputed) {
    SlopeDisplacer d(0.5);
    Displaced r(plane("\"m\"", "approximate displace parametric 2 \"obj\""), d);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.meshes.size(), 1u);
    const RefinedMesh& m = r.meshes[0];
    EXPECT_NE(m.replaces, nullptr);
    EXPECT_EQ(m.triangle_count(), 2u * 16u);  // 2 triangles, 4^2 each
    EXPECT_EQ(m.vertex_count(), 25u);          // a 5 x 5 grid: shared midpoints
    EXPECT_EQ(d.calls, 25);                    // every vertex once
    EXPECT_EQ(d.last_tex_count, 1);
    const uint32_t f = m.floats_per_vertex();
    // The plane z = 0.5 x: normal (-0.5, 0, 1) / |.| everywhere (a plane stays a plane).
    const double l = std::sqrt(1.25);
    for (uint32_t v = 0; v < m.vertex_count(); ++v) {
        const float* p = m.vertex_data.data() + size_t(v) * f;
        EXPECT_NEAR(p[2], 0.5 * p[0], 1e-6);
        EXPECT_NEAR(p[3], -0.5 / l, 1e-5);
        EXPECT_NEAR(p[4], 0, 1e-6);
        EXPECT_NEAR(p[5], 1 / l, 1e-5);
        EXPECT_NEAR(p[6], p[0], 1e-6);  // texture u = x, interpolated at the midpoints
    }
}

TEST(Displacement, MaxDisplaceClampsWithAWarning) {
    SlopeDisplacer d(2);
    DisplaceSettings s;
    s.max_displace = 0.5;
    Displaced r(plane("\"m\"", ""), d, s);
    ASSERT_TRUE(r.ok);
    const RefinedMesh& m = r.meshes[0];
    const uint32_t f = m.floats_per_vertex();
    double highest = 0;
    for (uint32_t v = 0; v < m.vertex_count(); ++v) highest = std::max<double>(highest, m.vertex_data[size_t(v) * f + 2]);
    EXPECT_NEAR(highest, 0.5, 1e-6);  // 2 * x = 2 at x = 1, clamped
    ASSERT_FALSE(r.diags.all().empty());
    EXPECT_EQ(r.diags.all().back().id, "displacement");
    EXPECT_NE(r.diags.all().back().message.find("clamped"), std::string::npos);
}

TEST(Displacement, GroupsWithoutDisplacingMaterialsAreLeftAlone) {
    SlopeDisplacer d(1);
    Displaced r(plane("\"flat\"", "approximate displace parametric 3 \"obj\""), d);
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.meshes.empty());
    EXPECT_EQ(d.calls, 0);
}

TEST(Displacement, TheOptionsApproximationWinsAndLevelsAreBounded) {
    SlopeDisplacer d(0);
    DisplaceSettings s;
    ResolvedApproximation a;
    a.u = 1;
    s.approximation = a;
    Displaced one(plane("\"m\"", "approximate displace parametric 3 \"obj\""), d, s);
    ASSERT_TRUE(one.ok);
    EXPECT_EQ(one.meshes[0].triangle_count(), 2u * 4u);
    DisplaceSettings bounded;
    bounded.max_triangles = 40;
    Displaced two(plane("\"m\"", "approximate displace parametric 5 \"obj\""), d, bounded);
    ASSERT_TRUE(two.ok);
    EXPECT_EQ(two.meshes[0].triangle_count(), 2u * 16u);  // 32 <= 40 < 128
}

TEST(Displacement, SharedPositionsStaySharedAcrossTextureSeams) {
    // Two quads sharing the edge x = 1 through different vertices (a texture seam): after
    // splitting and displacing, the seam's positions on both sides are the same floats.
    SlopeDisplacer d(0.3);
    Displaced r(R"(
object "obj" visible on
 group
  0 0 0  1 0 0  1 1 0  0 1 0  2 0 0  2 1 0
  0 0 0  1 0 0  0.5 0 0
  v 0 t 6  v 1 t 7  v 2 t 7  v 3 t 6  v 1 t 8  v 4 t 7  v 5 t 7  v 2 t 8
  p "m" 0 1 2 3
  p "m" 4 5 6 7
  approximate displace parametric 2 "obj"
 end group
end object
)", d);
    ASSERT_TRUE(r.ok);
    const RefinedMesh& m = r.meshes[0];
    const uint32_t f = m.floats_per_vertex();
    std::map<float, std::vector<std::tuple<float, float>>> seam;  // y -> (x, z) of vertices at x = 1
    for (uint32_t v = 0; v < m.vertex_count(); ++v) {
        const float* p = m.vertex_data.data() + size_t(v) * f;
        if (std::fabs(p[0] - 1) < 1e-6) seam[p[1]].emplace_back(p[0], p[2]);
    }
    ASSERT_EQ(seam.size(), 5u);  // y = 0, 0.25, ..., 1
    for (const auto& [y, points] : seam) {
        ASSERT_EQ(points.size(), 2u) << "y " << y;  // one from each side of the seam
        EXPECT_EQ(points[0], points[1]) << "y " << y;
    }
}

}  // namespace
}  // namespace mirage

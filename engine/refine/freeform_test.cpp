// Free-form surfaces from .mi text to RefinedMesh: counts per approximation, normals and
// winding, derivatives and texture surfaces, trimmed areas, shared edges and hostile input.
#include "engine/refine/freeform.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <set>

#include "engine/refine/trim.h"
#include "parser/reader.h"

namespace mirage {
namespace {

struct Refined {
    SourceFiles files;
    Diagnostics diags{files};
    Database db;
    std::vector<RefinedMesh> meshes;
    bool read_ok = false, ok = false;
    std::vector<std::string> ids;  // errors and warnings of refinement, in order

    // Reads `text` and refines the groups of the objects named (by default "o").
    explicit Refined(const std::string& text, RefineView view = {}, std::vector<std::string> objects = {"o"}) {
        diags.set_max_errors(100);
        ReaderOptions opt;
        opt.use_env_include_path = false;
        opt.include_dirs = {std::string(MIRAGE_SOURCE_DIR) + "/plugins/base"};
        Reader r(db, files, diags, opt);
        read_ok = r.read_string("t.mi", text);
        const size_t before = diags.all().size();
        for (const std::string& name : objects) {
            const Object* o = db.find_as<Object>(name, ElementKind::object);
            if (!o) return;
            ok = true;
            for (const Group& g : o->groups) ok &= refine_surfaces(*o, g, view, meshes, diags);
        }
        for (size_t i = before; i < diags.all().size(); ++i) ids.push_back(diags.all()[i].id);
    }
};

struct P3 {
    double x, y, z;
};
P3 position(const RefinedMesh& m, uint32_t v) {
    const float* f = &m.vertex_data[size_t(v) * m.floats_per_vertex()];
    return {f[0], f[1], f[2]};
}
P3 attribute(const RefinedMesh& m, uint32_t v, uint32_t offset) {
    const float* f = &m.vertex_data[size_t(v) * m.floats_per_vertex() + offset];
    return {f[0], f[1], f[2]};
}
P3 sub(P3 a, P3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
P3 crossp(P3 a, P3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
double dot(P3 a, P3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double length(P3 a) { return std::sqrt(dot(a, a)); }

double area(const RefinedMesh& m) {
    double a = 0;
    for (uint32_t t = 0; t < m.triangle_count(); ++t) {
        const P3 p0 = position(m, m.triangles[3 * t]), p1 = position(m, m.triangles[3 * t + 1]),
                 p2 = position(m, m.triangles[3 * t + 2]);
        a += length(crossp(sub(p1, p0), sub(p2, p0))) / 2;
    }
    return a;
}

// Undirected edge -> number of triangles using it.
std::map<std::pair<uint32_t, uint32_t>, int> edge_uses(const RefinedMesh& m) {
    std::map<std::pair<uint32_t, uint32_t>, int> e;
    for (uint32_t t = 0; t < m.triangle_count(); ++t)
        for (int k = 0; k < 3; ++k) {
            uint32_t a = m.triangles[3 * t + uint32_t(k)], b = m.triangles[3 * t + uint32_t((k + 1) % 3)];
            ++e[{std::min(a, b), std::max(a, b)}];
        }
    return e;
}

// Every triangle's geometric normal agrees with its vertices' shading normals.
void expect_consistent_winding(const RefinedMesh& m) {
    for (uint32_t t = 0; t < m.triangle_count(); ++t) {
        const uint32_t a = m.triangles[3 * t], b = m.triangles[3 * t + 1], c = m.triangles[3 * t + 2];
        const P3 g = crossp(sub(position(m, b), position(m, a)), sub(position(m, c), position(m, a)));
        if (length(g) < 1e-12) continue;
        EXPECT_GT(dot(g, attribute(m, a, m.normal_offset())), 0) << "triangle " << t;
    }
}

const char* kPlane = R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  4 0 0  0 2 0  4 2 0
    v 0 v 1 v 2 v 3
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
    %s
  end group
end object
)";

std::string with(const char* scene, const std::string& extra) {
    std::string s = scene;
    const size_t at = s.find("%s");
    return s.replace(at, 2, extra);
}

TEST(Freeform, BilinearPatchFromTextIsTwoTrianglesFacingItsNormal) {
    Refined r(with(kPlane, ""));
    ASSERT_TRUE(r.read_ok);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.meshes.size(), 1u);
    const RefinedMesh& m = r.meshes[0];
    EXPECT_EQ(m.triangle_count(), 2u);
    EXPECT_EQ(m.vertex_count(), 4u);
    EXPECT_TRUE(m.has_normal);
    EXPECT_FALSE(m.has_derivs);
    EXPECT_TRUE(m.tex_dims.empty());
    EXPECT_EQ(m.replaces, nullptr);
    EXPECT_EQ(m.material_names, std::vector<std::string>{"m"});
    ASSERT_EQ(m.materials.size(), 2u);
    EXPECT_EQ(m.materials[0], 0u);
    EXPECT_NEAR(area(m), 8, 1e-6);
    for (uint32_t v = 0; v < m.vertex_count(); ++v) {
        const P3 n = attribute(m, v, m.normal_offset());
        EXPECT_NEAR(n.z, 1, 1e-6);  // dP/du x dP/dv = +x cross +y
    }
    expect_consistent_winding(m);
    EXPECT_EQ(r.meshes[0].loc.line, 7u);  // the surface's name
}

TEST(Freeform, ParametricStepsAreTheFactorTimesTheDegreePerPatch) {
    // A bicubic B-spline with two knot spans in u and one in v: parametric 2 1 gives 6 steps per
    // u span and 3 in v.
    const std::string text = R"(
object "o" visible on
  basis "b3" bspline 3
  group
    0 0 0  1 0 0  2 0 0  3 0 0  4 0 0
    0 1 0  1 1 0  2 1 0  3 1 0  4 1 0
    0 2 0  1 2 0  2 2 0  3 2 0  4 2 0
    0 3 0  1 3 0  2 3 0  3 3 0  4 3 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11 v 12 v 13 v 14 v 15 v 16 v 17 v 18 v 19
    surface "s" "m" "b3" 0. 2. 0. 0. 0. 0. 1. 2. 2. 2. 2.
                    "b3" 0. 1. 0. 0. 0. 0. 1. 1. 1. 1.
      0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19
    approximate surface parametric 2 1 "s"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok) << (r.ids.empty() ? "" : r.ids[0]);
    ASSERT_EQ(r.meshes.size(), 1u);
    EXPECT_EQ(r.meshes[0].vertex_count(), 13u * 4u);
    EXPECT_EQ(r.meshes[0].triangle_count(), 12u * 3u * 2u);
    // Linear precision of the B-spline: the grid of control points x = 0..4 maps to u = 0..2
    // non-linearly, but the surface stays in the plane z = 0 and inside its control hull.
    for (uint32_t v = 0; v < r.meshes[0].vertex_count(); ++v) {
        const P3 p = position(r.meshes[0], v);
        EXPECT_NEAR(p.z, 0, 1e-6);
        EXPECT_GE(p.x, -1e-6);
        EXPECT_LE(p.x, 4 + 1e-6);
    }
    const auto e = edge_uses(r.meshes[0]);
    for (const auto& [edge, n] : e) EXPECT_LE(n, 2);
}

TEST(Freeform, RegularParametricIsUByVInAll) {
    Refined r(with(kPlane, R"(approximate surface regular parametric 5 3 "s")"));
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.meshes[0].triangle_count(), 30u);
    EXPECT_EQ(r.meshes[0].vertex_count(), 24u);
    EXPECT_NEAR(area(r.meshes[0]), 8, 1e-6);
}

const char* kCylinder = R"(
object "o" visible on
  basis "r2" rational bspline 2
  basis "b1" bezier 1
  group
    1 0 0  1 1 0  0 1 0  -1 1 0  -1 0 0  -1 -1 0  0 -1 0  1 -1 0
    1 0 2  1 1 2  0 1 2  -1 1 2  -1 0 2  -1 -1 2  0 -1 2  1 -1 2
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11 v 12 v 13 v 14 v 15
    surface "s" "m" "r2" 0. 1. 0. 0. 0. .25 .25 .5 .5 .75 .75 1. 1. 1.
                    "b1" 0. 1. 0. 1.
      0 1 w 0.70710678 2 3 w 0.70710678 4 5 w 0.70710678 6 7 w 0.70710678 0
      8 9 w 0.70710678 10 11 w 0.70710678 12 13 w 0.70710678 14 15 w 0.70710678 8
      %s
  end group
end object
)";

TEST(Freeform, AdaptiveAngleRefinesTheCylinderAndStaysOnIt) {
    Refined coarse(with(kCylinder, R"(approximate surface angle 40 0 6 "s")"));
    Refined fine(with(kCylinder, R"(approximate surface angle 5 0 6 "s")"));
    ASSERT_TRUE(coarse.ok);
    ASSERT_TRUE(fine.ok);
    const RefinedMesh& c = coarse.meshes[0];
    const RefinedMesh& f = fine.meshes[0];
    // Four quarter spans; 40 degrees needs 4 steps per span (22.5), 5 degrees needs 32 (2.8).
    EXPECT_EQ(c.triangle_count(), 4u * 4u * 4u * 2u);
    EXPECT_EQ(f.triangle_count(), 4u * 32u * 32u * 2u);
    for (const RefinedMesh* m : {&c, &f}) {
        for (uint32_t v = 0; v < m->vertex_count(); ++v) {
            const P3 p = position(*m, v);
            EXPECT_NEAR(std::hypot(p.x, p.y), 1, 1e-5);
            const P3 n = attribute(*m, v, m->normal_offset());
            EXPECT_NEAR(n.x * p.x + n.y * p.y, 1, 1e-4);  // outwards: u runs counter-clockwise, v up
        }
        expect_consistent_winding(*m);
        // Closed in u: the seam's vertices coincide, every other edge is shared.
        for (const auto& [edge, n] : edge_uses(*m)) EXPECT_LE(n, 2);
    }
    // The area approaches the cylinder's (2 pi r h = 4 pi).
    EXPECT_NEAR(area(f), 4 * M_PI, 4 * M_PI * 2e-3);
    // Min subdivisions are honoured; max bounds them.
    Refined capped(with(kCylinder, R"(approximate surface angle 0.01 0 2 "s")"));
    EXPECT_EQ(capped.meshes[0].triangle_count(), 4u * 4u * 4u * 2u);
}

TEST(Freeform, ViewDependentLengthFollowsThePixelsCovered) {
    // The plane seen by a camera 10 units away (film 1 wide, focal 1, 100 pixels): 10 pixels
    // per unit; length 2 pixels needs edges of 0.2 units: 4/0.2 = 20 -> level 5 (32 steps).
    RefineView view;
    view.available = true;
    view.object_to_camera.m = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -10, 1};
    view.focal = 1;
    view.aperture = 1;
    view.x_resolution = 100;
    Refined near(with(kPlane, R"(approximate surface view length 2 0 8 "s")"), view);
    view.object_to_camera.m[14] = -40;
    Refined far(with(kPlane, R"(approximate surface view length 2 0 8 "s")"), view);
    ASSERT_TRUE(near.ok && far.ok);
    EXPECT_EQ(near.meshes[0].triangle_count(), 32u * 32u * 2u);
    EXPECT_EQ(far.meshes[0].triangle_count(), 8u * 8u * 2u);
    // Without view the length is in object units: edges of at most 2 on a 4 x 2 plane.
    Refined object_space(with(kPlane, R"(approximate surface length 2 0 8 "s")"));
    EXPECT_EQ(object_space.meshes[0].triangle_count(), 2u * 2u * 2u);
}

TEST(Freeform, DerivativesAndTextureSurfacesReachTheVertices) {
    // mrLiquid's texture surface: degree-1 B-spline over the same domain, corners 0/1.
    const std::string text = R"(
object "o" visible on
  basis "b1" bezier 1
  basis "l" bspline 1
  group
    0 0 0  4 0 0  0 2 1  4 2 1
    0 0 0  1 0 0  0 1 0  1 1 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7
    surface "s" "m" "l" 2. 4. 2. 2. 4. 4.  "l" 0. 1. 0. 0. 1. 1.  0 1 2 3
      volume vector texture "l" 2. 2. 4. 4. "l" 0. 0. 1. 1. 4 5 6 7
      derivative 1
    approximate surface regular parametric 2 2 "s"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    const RefinedMesh& m = r.meshes[0];
    ASSERT_TRUE(m.has_derivs);
    ASSERT_EQ(m.tex_dims, std::vector<uint8_t>{3});
    EXPECT_EQ(m.vertex_count(), 9u);
    for (uint32_t v = 0; v < m.vertex_count(); ++v) {
        const P3 p = position(m, v), t = attribute(m, v, m.tex_offset(0));
        EXPECT_NEAR(t.x, p.x / 4, 1e-6);  // u = 2 + p.x / 2 over [2, 4]
        EXPECT_NEAR(t.y, p.y / 2, 1e-6);
        const P3 du = attribute(m, v, m.derivs_offset()), dv = attribute(m, v, m.derivs_offset() + 3);
        EXPECT_NEAR(du.x, 2, 1e-6);  // 4 units over a parameter length of 2
        EXPECT_NEAR(dv.y, 2, 1e-6);
        EXPECT_NEAR(dv.z, 1, 1e-6);
    }
}

// The paraboloid P = (u, v, u^2 + uv + v^2) over [0, 1]^2, as a biquadratic Bezier patch
// (z control values [i = 2] + [j = 2] + ij/4) and as a bicubic Taylor patch (the power-basis
// coefficients: OpenSubdiv inside, mirage's own code on the border). Its second derivatives are
// constant: d2P/du2 = d2P/dv2 = (0, 0, 2), d2P/dudv = (0, 0, 1).
std::string paraboloid(bool cubic, const std::string& derivative) {
    std::string t = "object \"o\" visible on\n basis \"b2\" bezier 2\n basis \"t3\" taylor 3\n group\n";
    if (!cubic) {
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i)
                t += std::to_string(i / 2.0) + " " + std::to_string(j / 2.0) + " " +
                     std::to_string((i == 2) + (j == 2) + i * j / 4.0) + "\n";
        for (int k = 0; k < 9; ++k) t += "v " + std::to_string(k) + "\n";
        t += "surface \"s\" \"m\" \"b2\" 0. 1. 0. 1. \"b2\" 0. 1. 0. 1.\n 0 1 2 3 4 5 6 7 8\n";
    } else {
        // Vectors: 0, x, y, z; coefficient c_ij of u^i v^j at index j*4 + i.
        t += "0 0 0  1 0 0  0 1 0  0 0 1\n v 0 v 1 v 2 v 3\n";
        t += "surface \"s\" \"m\" \"t3\" 0. 1. 0. 1. \"t3\" 0. 1. 0. 1.\n";
        int c[16] = {};
        c[1] = 1, c[4] = 2, c[2] = 3, c[5] = 3, c[8] = 3;
        for (int k = 0; k < 16; ++k) t += std::to_string(c[k]) + " ";
        t += "\n";
    }
    t += derivative + "\napproximate surface regular parametric 4 4 \"s\"\n end group\nend object\n";
    return t;
}

TEST(Freeform, SecondDerivativesOfTheParaboloidAreConstant) {
    for (bool cubic : {false, true}) {
        Refined r(paraboloid(cubic, "derivative 1 2"));
        ASSERT_TRUE(r.ok) << cubic;
        const RefinedMesh& m = r.meshes[0];
        ASSERT_TRUE(m.has_derivs);
        ASSERT_TRUE(m.has_derivs2);
        EXPECT_EQ(m.floats_per_vertex(), 3u + 3u + 6u + 9u);
        EXPECT_EQ(m.vertex_count(), 25u);
        for (uint32_t v = 0; v < m.vertex_count(); ++v) {
            const P3 p = position(m, v);
            EXPECT_NEAR(p.z, p.x * p.x + p.x * p.y + p.y * p.y, 1e-6);
            const P3 du = attribute(m, v, m.derivs_offset());
            EXPECT_NEAR(du.z, 2 * p.x + p.y, 1e-5);
            const P3 uu = attribute(m, v, m.derivs2_offset()), vv = attribute(m, v, m.derivs2_offset() + 3),
                     uv = attribute(m, v, m.derivs2_offset() + 6);
            for (const P3& d : {uu, vv, uv}) EXPECT_NEAR(std::hypot(d.x, d.y), 0, 1e-5) << cubic;
            EXPECT_NEAR(uu.z, 2, 1e-5) << cubic;
            EXPECT_NEAR(vv.z, 2, 1e-5) << cubic;
            EXPECT_NEAR(uv.z, 1, 1e-5) << cubic;
        }
    }
    // `derivative 2` alone: only the second derivatives.
    Refined only(paraboloid(false, "derivative 2"));
    ASSERT_TRUE(only.ok);
    const RefinedMesh& m = only.meshes[0];
    EXPECT_FALSE(m.has_derivs);
    ASSERT_TRUE(m.has_derivs2);
    EXPECT_EQ(m.derivs2_offset(), 6u);
    EXPECT_EQ(m.floats_per_vertex(), 3u + 3u + 9u);
    EXPECT_NEAR(attribute(m, 7, m.derivs2_offset() + 6).z, 1, 1e-5);
    // `derivative 1`: only the first.
    Refined first(paraboloid(false, "derivative 1"));
    EXPECT_TRUE(first.meshes[0].has_derivs);
    EXPECT_FALSE(first.meshes[0].has_derivs2);
}

// The planar patch [0,4] x [0,2] trimmed by an octagon (degree-1 curve) with a square hole.
const char* kTrimmed = R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  4 0 0  0 2 0  4 2 0
    0.3 0.2 0  0.7 0.2 0  0.9 0.5 0  0.9 0.7 0  0.7 0.9 0  0.3 0.9 0  0.1 0.7 0  0.1 0.5 0
    0.4 0.4 0  0.6 0.4 0  0.6 0.6 0  0.4 0.6 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11 v 12 v 13 v 14 v 15
    curve "oct" "b1" 0. 1. 2. 3. 4. 5. 6. 7. 8. 4 5 6 7 8 9 10 11 4
    curve "sq" "b1" 0. 1. 2. 3. 4. 12 13 14 15 12
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      trim "oct" 0. 8.
      hole "sq" 0. 4.
    approximate surface regular parametric %s "s"
  end group
end object
)";

// kTrimmed's region in (u, v): its octagon (by the shoelace formula) minus the 0.2 x 0.2 square
// hole. The surface maps (u, v) to (4u, 2v), so its 3-D area is 8 times this.
double trimmed_param_area() {
    const double oct[8][2] = {{.3, .2}, {.7, .2}, {.9, .5}, {.9, .7}, {.7, .9}, {.3, .9}, {.1, .7}, {.1, .5}};
    double a = 0;
    for (int i = 0; i < 8; ++i) a += oct[i][0] * oct[(i + 1) % 8][1] - oct[(i + 1) % 8][0] * oct[i][1];
    return a / 2 - 0.04;
}

TEST(Freeform, TrimmedAndHoledAreaIsTheAnalyticArea) {
    const double param_area = trimmed_param_area();
    for (const char* steps : {"1 1", "3 2", "10 10", "37 23"}) {
        Refined r(with(kTrimmed, steps));
        ASSERT_TRUE(r.ok) << steps;
        ASSERT_EQ(r.meshes.size(), 1u);
        const RefinedMesh& m = r.meshes[0];
        EXPECT_NEAR(area(m), param_area * 8, 1e-5) << steps;  // the surface scales area by 4 x 2
        expect_consistent_winding(m);
        // No vertex of the mesh lies in the hole or outside the octagon; every edge is used at
        // most twice and edges used once lie on the trim loops.
        for (uint32_t v = 0; v < m.vertex_count(); ++v) {
            const P3 p = position(m, v);
            const double u = p.x / 4, w = p.y / 2;
            EXPECT_FALSE(u > 0.4 + 1e-6 && u < 0.6 - 1e-6 && w > 0.4 + 1e-6 && w < 0.6 - 1e-6) << steps;
            EXPECT_TRUE(u > 0.1 - 1e-6 && u < 0.9 + 1e-6 && w > 0.2 - 1e-6 && w < 0.9 + 1e-6) << steps;
        }
        int boundary = 0;
        for (const auto& [edge, n] : edge_uses(m)) {
            EXPECT_LE(n, 2);
            boundary += n == 1;
        }
        EXPECT_GE(boundary, 12);
    }
}

TEST(Freeform, DelaunayTrimsTheOctagonAtTheAnalyticArea) {
    std::string text = kTrimmed;
    text.replace(text.find("regular parametric %s"), 21, "delaunay length 0.3 0 8");
    Refined r(text);
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.ids.empty());
    const RefinedMesh& m = r.meshes[0];
    EXPECT_NEAR(area(m), trimmed_param_area() * 8, 1e-5);
    expect_consistent_winding(m);
    TrimRegion region;
    region.loops = {{.3, .2, .7, .2, .9, .5, .9, .7, .7, .9, .3, .9, .1, .7, .1, .5}, {.4, .4, .4, .6, .6, .6, .6, .4}};
    for (uint32_t t = 0; t < m.triangle_count(); ++t) {
        P3 c{0, 0, 0};
        for (int k = 0; k < 3; ++k) {
            const P3 p = position(m, m.triangles[3 * t + uint32_t(k)]);
            c.x += p.x / 3, c.y += p.y / 3;
        }
        EXPECT_TRUE(trim_inside(region, c.x / 4, c.y / 2));
    }
    // The criterion holds: no edge longer than 0.3.
    for (const auto& [e, n] : edge_uses(m)) {
        EXPECT_LE(n, 2);
        EXPECT_LE(length(sub(position(m, e.first), position(m, e.second))), 0.3 + 1e-6);
    }
}

TEST(Freeform, DelaunayMeetsTheAngleCriterionOnTheCylinder) {
    Refined r(with(kCylinder, R"(approximate surface delaunay angle 10 0 8 "s")"));
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.ids.empty());
    const RefinedMesh& m = r.meshes[0];
    for (uint32_t v = 0; v < m.vertex_count(); ++v) {
        const P3 p = position(m, v);
        EXPECT_NEAR(std::hypot(p.x, p.y), 1, 1e-5);
    }
    expect_consistent_winding(m);
    for (const auto& [e, n] : edge_uses(m)) {
        const P3 a = attribute(m, e.first, m.normal_offset()), b = attribute(m, e.second, m.normal_offset());
        EXPECT_LE(std::acos(std::clamp(dot(a, b), -1.0, 1.0)) * 180 / M_PI, 10 + 1e-3);
    }
    EXPECT_NEAR(area(m), 4 * M_PI, 4 * M_PI * 2e-2);
}

TEST(Freeform, DelaunaySpecialPointsAndCurvesAreVerticesAndEdges) {
    const std::string text = R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  1 0 0  0 1 0  1 1 0  0.3 0.7 0  0.2 0.3 0  0.8 0.6 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6
    curve "sc" "b1" 0. 1. 5 6
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      special 4
      special "sc" 0. 1.
    approximate surface delaunay length 0.2 0 6 "s"
    approximate trim parametric 3 "s"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.ids.empty());
    const RefinedMesh& m = r.meshes[0];
    bool found = false;
    for (uint32_t v = 0; v < m.vertex_count(); ++v) {
        const P3 p = position(m, v);
        found |= std::fabs(p.x - 0.3) < 1e-6 && std::fabs(p.y - 0.7) < 1e-6;
    }
    EXPECT_TRUE(found);
    // The special curve (sampled in 3 steps) is a chain of edges: the edges on it cover it.
    double covered = 0;
    for (const auto& [e, n] : edge_uses(m)) {
        auto on = [](P3 p) { return std::fabs((0.6) * (p.y - 0.3) - (0.3) * (p.x - 0.2)) < 1e-6 && p.x > 0.2 - 1e-6 && p.x < 0.8 + 1e-6; };
        const P3 a = position(m, e.first), b = position(m, e.second);
        if (on(a) && on(b)) covered += length(sub(a, b));
    }
    EXPECT_NEAR(covered, std::hypot(0.6, 0.3), 1e-5);
    EXPECT_NEAR(area(m), 1, 1e-6);
}

TEST(Freeform, SpecialCurvesTakeTheDelaunayStyleOrAreReportedMissing) {
    auto scene = [](const std::string& approximation) {
        return R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  1 0 0  0 1 0  1 1 0  0.2 0.3 0  0.8 0.6 0
    v 0 v 1 v 2 v 3 v 4 v 5
    curve "sc" "b1" 0. 1. 4 5
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      special "sc" 0. 1.
    approximate surface )" + approximation + R"( "s"
    approximate trim parametric 3 "s"
  end group
end object
)";
    };
    auto covered = [](const RefinedMesh& m) {
        double c = 0;
        for (const auto& [e, n] : edge_uses(m)) {
            auto on = [](P3 p) { return std::fabs(0.6 * (p.y - 0.3) - 0.3 * (p.x - 0.2)) < 1e-6 && p.x > 0.2 - 1e-6 && p.x < 0.8 + 1e-6; };
            const P3 a = position(m, e.first), b = position(m, e.second);
            if (on(a) && on(b)) c += length(sub(a, b));
        }
        return c;
    };
    // Adaptive tree and grid: triangulated with delaunay, the curve a chain of edges.
    for (const char* style : {"tree length 0.2 0 6", "grid length 0.2 0 6"}) {
        Refined r(scene(style));
        ASSERT_TRUE(r.ok) << style;
        EXPECT_EQ(r.ids, std::vector<std::string>{"freeform-special"}) << style;
        EXPECT_NEAR(covered(r.meshes[0]), std::hypot(0.6, 0.3), 1e-5) << style;
        EXPECT_NEAR(area(r.meshes[0]), 1, 1e-6) << style;
    }
    // Parametric: left out, and said.
    Refined p(scene("parametric 2 2"));
    ASSERT_TRUE(p.ok);
    EXPECT_EQ(p.ids, std::vector<std::string>{"freeform-special"});
    EXPECT_LT(covered(p.meshes[0]), 0.5);
}

TEST(Freeform, SpecialPointsInCrossedCellsTakeTheDelaunayStyleOrAreReportedMissing) {
    // (0.32, 0.22) lies inside the octagon, just above its bottom edge v = 0.2, which crosses the
    // coarse cell around it; (0.6, 0.5) and (0.65, 0.55) share an uncrossed cell.
    auto scene = [](const std::string& approximation) {
        return R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  1 0 0  0 1 0  1 1 0
    0.3 0.2 0  0.7 0.2 0  0.9 0.5 0  0.9 0.7 0  0.7 0.9 0  0.3 0.9 0  0.1 0.7 0  0.1 0.5 0
    0.32 0.22 0  0.6 0.5 0  0.65 0.55 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11 v 12 v 13 v 14
    curve "oct" "b1" 0. 1. 2. 3. 4. 5. 6. 7. 8. 4 5 6 7 8 9 10 11 4
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      trim "oct" 0. 8.
      special 12 13 14
    approximate surface )" + approximation + R"( "s"
  end group
end object
)";
    };
    auto is_vertex = [](const RefinedMesh& m, double x, double y) {
        for (uint32_t v = 0; v < m.vertex_count(); ++v) {
            const P3 p = position(m, v);
            if (std::fabs(p.x - x) < 1e-6 && std::fabs(p.y - y) < 1e-6) return true;
        }
        return false;
    };
    for (const char* style : {"tree length 0.3 0 2", "grid length 0.3 0 2"}) {
        Refined r(scene(style));
        ASSERT_TRUE(r.ok) << style;
        EXPECT_EQ(r.ids, std::vector<std::string>{"freeform-special"}) << style;
        EXPECT_TRUE(is_vertex(r.meshes[0], 0.32, 0.22)) << style;
        EXPECT_TRUE(is_vertex(r.meshes[0], 0.6, 0.5)) << style;
        EXPECT_TRUE(is_vertex(r.meshes[0], 0.65, 0.55)) << style;
    }
    // Parametric: the grid places what it can and says how many it left out.
    Refined p(scene("parametric 2 2"));
    ASSERT_TRUE(p.ok);
    EXPECT_EQ(p.ids, std::vector<std::string>{"freeform-special"});
    EXPECT_FALSE(is_vertex(p.meshes[0], 0.32, 0.22));
}

TEST(Freeform, CentroidsOfTrimmedTrianglesAreInsideTheRegion) {
    Refined r(with(kTrimmed, "16 16"));
    ASSERT_TRUE(r.ok);
    TrimRegion region;
    region.loops = {{.3, .2, .7, .2, .9, .5, .9, .7, .7, .9, .3, .9, .1, .7, .1, .5}, {.4, .4, .4, .6, .6, .6, .6, .4}};
    const RefinedMesh& m = r.meshes[0];
    for (uint32_t t = 0; t < m.triangle_count(); ++t) {
        // Slivers along the loops (vertices moved off grid lines by 1e-9) are left out.
        const P3 p0 = position(m, m.triangles[3 * t]), p1 = position(m, m.triangles[3 * t + 1]),
                 p2 = position(m, m.triangles[3 * t + 2]);
        if (length(crossp(sub(p1, p0), sub(p2, p0))) < 1e-6) continue;
        P3 c{0, 0, 0};
        for (int k = 0; k < 3; ++k) {
            const P3 p = position(m, m.triangles[3 * t + uint32_t(k)]);
            c.x += p.x / 3, c.y += p.y / 3;
        }
        EXPECT_TRUE(trim_inside(region, c.x / 4, c.y / 2)) << c.x / 4 << " " << c.y / 2;
    }
    EXPECT_TRUE(trim_inside(region, 0.3, 0.3));
    EXPECT_FALSE(trim_inside(region, 0.5, 0.5));
    EXPECT_FALSE(trim_inside(region, 0.95, 0.5));
}

TEST(Freeform, CircularTrimApproachesTheDiscArea) {
    // A rational quadratic circle of radius 0.3 around (0.5, 0.5) trims the unit-square patch;
    // `approximate trim` samples it, the grid clips to it.
    const std::string text = R"(
object "o" visible on
  basis "b1" bezier 1
  basis "r2" rational bspline 2
  group
    0 0 0  1 0 0  0 1 0  1 1 0
    0.8 0.5 0  0.8 0.8 0  0.5 0.8 0  0.2 0.8 0  0.2 0.5 0  0.2 0.2 0  0.5 0.2 0  0.8 0.2 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11
    curve "c" rational "r2" 0. 0. 0. .25 .25 .5 .5 .75 .75 1. 1. 1.
      4 5 w 0.70710678 6 7 w 0.70710678 8 9 w 0.70710678 10 11 w 0.70710678 4
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      trim "c" 0. 1.
    approximate surface regular parametric 12 12 "s"
    approximate trim parametric 32 "s"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    const double n = 4 * 64;  // 64 steps per quarter span
    const double polygon = n / 2 * 0.09 * std::sin(2 * M_PI / n);
    EXPECT_NEAR(area(r.meshes[0]), polygon, 2e-4);
    EXPECT_NEAR(area(r.meshes[0]), M_PI * 0.09, 1e-3);
}

TEST(Freeform, HolesOnlyCutTheWholeRange) {
    const std::string text = R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  1 0 0  0 1 0  1 1 0
    0.25 0.25 0  0.75 0.25 0  0.75 0.75 0  0.25 0.75 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7
    curve "sq" "b1" 0. 1. 2. 3. 4. 4 5 6 7 4
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      hole "sq" 0. 4.
    approximate surface regular parametric 3 3 "s"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(area(r.meshes[0]), 0.75, 1e-6);
}

TEST(Freeform, TrimAlongTheRangeBorderKeepsTheWholePatch) {
    // Exporters write an outer trim loop on the domain's border: it must not cut slivers.
    const std::string text = R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  1 0 0  0 1 0  1 1 0
    v 0 v 1 v 2 v 3
    curve "border" "b1" 0. 1. 2. 3. 4. 0 1 3 2 0
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      trim "border" 0. 4.
    approximate surface regular parametric 4 4 "s"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    EXPECT_NEAR(area(r.meshes[0]), 1, 1e-6);
    EXPECT_EQ(r.meshes[0].triangle_count(), 32u);
}

TEST(Freeform, SpecialPointsBecomeVertices) {
    const std::string text = R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  1 0 0  0 1 0  1 1 0  0.3 0.7 0
    v 0 v 1 v 2 v 3 v 4
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      special 4
    approximate surface regular parametric 2 2 "s"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    const RefinedMesh& m = r.meshes[0];
    EXPECT_EQ(m.triangle_count(), 3u * 2u + 4u);
    bool found = false;
    for (uint32_t v = 0; v < m.vertex_count(); ++v) {
        const P3 p = position(m, v);
        found |= std::fabs(p.x - 0.3) < 1e-6 && std::fabs(p.y - 0.7) < 1e-6;
    }
    EXPECT_TRUE(found);
    EXPECT_NEAR(area(m), 1, 1e-6);
    expect_consistent_winding(m);
    // The tree's leaves too: 2 x 2 leaves (edges of 0.5), the one holding the point fanned.
    std::string tree = text;
    tree.replace(tree.find("regular parametric 2 2"), 22, "tree length 0.6 0 4");
    Refined t(tree);
    ASSERT_TRUE(t.ok);
    EXPECT_EQ(t.meshes[0].triangle_count(), 3u * 2u + 4u);
    found = false;
    for (uint32_t v = 0; v < t.meshes[0].vertex_count(); ++v) {
        const P3 p = position(t.meshes[0], v);
        found |= std::fabs(p.x - 0.3) < 1e-6 && std::fabs(p.y - 0.7) < 1e-6;
    }
    EXPECT_TRUE(found);
    EXPECT_NEAR(area(t.meshes[0]), 1, 1e-6);
}

TEST(Freeform, AdaptiveSearchStopsAtItsBudget) {
    Refined r(with(kCylinder, R"(approximate surface grid angle 0.0001 0 12 "s")"));
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.ids, std::vector<std::string>{"freeform-limit"});
    EXPECT_LE(int64_t(r.meshes[0].triangle_count()), kMaxSurfaceTriangles);
    EXPECT_GE(r.meshes[0].triangle_count(), 4u * 256u * 256u * 2u);  // it got far before stopping
    // The tree: at most kMaxAdaptiveEvaluations / 5 cell tests, each split adds 3 leaves.
    Refined t(with(kCylinder, R"(approximate surface tree angle 0.0001 0 12 "s")"));
    ASSERT_TRUE(t.ok);
    EXPECT_EQ(t.ids, std::vector<std::string>{"freeform-limit"});
    EXPECT_GE(t.meshes[0].triangle_count(), 2u * 3u * uint32_t(kMaxAdaptiveEvaluations / 5) * 9u / 10u);
    EXPECT_LE(t.meshes[0].triangle_count(), 4u * (4u + 3u * uint32_t(kMaxAdaptiveEvaluations / 5)));
}

// A flat bicubic B-spline sheet over [0, 8]^2 (6 x 6 knot spans) with one control point raised:
// detail in one corner only.
std::string bump_sheet(const std::string& approximation) {
    std::string t = "object \"o\" visible on\n basis \"b3\" bspline 3\n group\n";
    for (int j = 0; j < 9; ++j)
        for (int i = 0; i < 9; ++i) t += std::to_string(i) + " " + std::to_string(j) + " " + (i == 2 && j == 2 ? "1" : "0") + "\n";
    for (int k = 0; k < 81; ++k) t += "v " + std::to_string(k) + "\n";
    const std::string knots = "0. 6. 0. 0. 0. 0. 1. 2. 3. 4. 5. 6. 6. 6. 6.";
    t += "surface \"s\" \"m\" \"b3\" " + knots + " \"b3\" " + knots + "\n";
    for (int k = 0; k < 81; ++k) t += std::to_string(k) + " ";
    t += "\napproximate surface " + approximation + " \"s\"\n end group\nend object\n";
    return t;
}

// Edges used once (the mesh's boundary) that do not lie on the sheet's border: cracks or
// T-junctions.
int inner_boundary_edges(const RefinedMesh& m, double lo, double hi) {
    int n = 0;
    auto on = [&](double x) { return std::fabs(x - lo) < 1e-6 || std::fabs(x - hi) < 1e-6; };
    for (const auto& [e, uses] : edge_uses(m)) {
        if (uses != 1) continue;
        const P3 a = position(m, e.first), b = position(m, e.second);
        if (!((on(a.x) && on(b.x) && a.x == b.x) || (on(a.y) && on(b.y) && a.y == b.y))) ++n;
    }
    return n;
}

TEST(Freeform, TreeRefinesOnlyWhereTheSurfaceBendsAndHasNoCracks) {
    Refined grid(bump_sheet("grid distance 0.002 0 6"));
    Refined tree(bump_sheet("tree distance 0.002 0 6"));
    ASSERT_TRUE(grid.ok && tree.ok);
    EXPECT_TRUE(tree.ids.empty());
    const RefinedMesh& g = grid.meshes[0];
    const RefinedMesh& t = tree.meshes[0];
    // The grid refines the bump's rows and columns of patches across the whole sheet, the tree
    // only around the bump.
    std::cout << "bump sheet, distance 0.002: grid " << g.triangle_count() << " triangles, tree " << t.triangle_count()
              << "\n";
    EXPECT_LT(t.triangle_count() * 2, g.triangle_count());  // 10466 vs 32768 when written
    EXPECT_EQ(inner_boundary_edges(t, 0, 8), 0);
    EXPECT_EQ(inner_boundary_edges(g, 0, 8), 0);
    for (const auto& [e, n] : edge_uses(t)) EXPECT_LE(n, 2);
    expect_consistent_winding(t);
    EXPECT_NEAR(area(t), area(g), 1e-3 * area(g));
}

TEST(Freeform, TreeLeavesClipToTrimsAtTheAnalyticArea) {
    // The octagon with a square hole on the plane, seen at a slant: the view-dependent length
    // refines the near side (small v) more than the far one.
    RefineView view;
    view.available = true;
    const double c = std::cos(1.0), sn = std::sin(1.0);  // tilted by a radian about x
    view.object_to_camera.m = {1, 0, 0, 0, 0, c, sn, 0, 0, -sn, c, 0, -2, -1, -3, 1};
    view.focal = 1;
    view.aperture = 1;
    view.x_resolution = 100;
    std::string text = kTrimmed;
    text.replace(text.find("regular parametric %s"), 21, "tree view length 4 0 7");
    Refined r(text, view);
    ASSERT_TRUE(r.ok);
    const RefinedMesh& m = r.meshes[0];
    EXPECT_NEAR(area(m), trimmed_param_area() * 8, 1e-5);
    expect_consistent_winding(m);
    for (const auto& [e, n] : edge_uses(m)) EXPECT_LE(n, 2);
    // The leaves are of several sizes: triangle edge lengths differ near and far.
    double shortest = 1e9, longest = 0;
    for (const auto& [e, n] : edge_uses(m)) {
        const double l = length(sub(position(m, e.first), position(m, e.second)));
        if (n == 2) shortest = std::min(shortest, l), longest = std::max(longest, l);
    }
    EXPECT_GT(longest, 3 * shortest);
}

TEST(Freeform, HostileTrimSamplingIsAnError) {
    std::string text = kTrimmed;
    text.replace(text.find("%s"), 2, "4 4");
    text.replace(text.find("  end group"), 0, "    approximate trim parametric 1e12 \"s\"\n");
    Refined r(text);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.ids, std::vector<std::string>{"freeform-limit"});
    EXPECT_TRUE(r.meshes.empty());
}

TEST(Freeform, AdjacentSurfacesSharingAnEdgeHaveIdenticalEdgeVertices) {
    // Two bicubic Bezier patches sharing the column x = 3; the second is written with its u
    // running the other way, and both are refined at the same rate along the edge.
    const std::string text = R"(
object "o" visible on
  basis "b3" bezier 3
  group
    0 0 0  1 0 1  2 0 -1  3 0 0.5  4 0 0  5 0 1  6 0 0
    0 1 1  1 1 2  2 1 0   3 1 1    4 1 1  5 1 0  6 1 1
    0 2 0  1 2 1  2 2 1   3 2 2    4 2 0  5 2 1  6 2 0
    0 3 1  1 3 0  2 3 1   3 3 0    4 3 1  5 3 0  6 3 1
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11 v 12 v 13
    v 14 v 15 v 16 v 17 v 18 v 19 v 20 v 21 v 22 v 23 v 24 v 25 v 26 v 27
    surface "a" "m" "b3" 0. 1. 0. 1.  "b3" 0. 1. 0. 1.
      0 1 2 3  7 8 9 10  14 15 16 17  21 22 23 24
    surface "b" "m" "b3" 0. 1. 0. 1.  "b3" 0. 1. 0. 1.
      6 5 4 3  13 12 11 10  20 19 18 17  27 26 25 24
    approximate surface parametric 3 3 "a" "b"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    ASSERT_EQ(r.meshes.size(), 2u);
    auto edge = [](const RefinedMesh& m) {
        std::set<std::tuple<float, float, float>> s;
        for (uint32_t v = 0; v < m.vertex_count(); ++v) {
            const float* f = &m.vertex_data[size_t(v) * m.floats_per_vertex()];
            if (std::fabs(f[0] - 3) < 1e-6) s.insert({f[0], f[1], f[2]});
        }
        return s;
    };
    const auto ea = edge(r.meshes[0]), eb = edge(r.meshes[1]);
    EXPECT_EQ(ea.size(), 10u);
    EXPECT_EQ(ea, eb);  // bit-identical positions
    // Both face +z... the second mirrors u, so its normal flips: still consistent per mesh.
    expect_consistent_winding(r.meshes[0]);
    expect_consistent_winding(r.meshes[1]);
}

TEST(Freeform, ConnectedSurfacesGetTheUnionOfTheirSharedBoundary) {
    // "a": the unit square, trimmed along its border by four lines; "b": a bicubic Bezier
    // patch from x = 1 to 2 bulging in z, flat along x = 1, untrimmed. Refined at different
    // rates (3 and 7 steps along the shared edge), connected along a's right and b's left line
    // (b's runs downwards: min2 > max2).
    const std::string text = R"(
object "o" visible on
  basis "b1" bezier 1
  basis "b3" bezier 3
  group
    0 0 0  1 0 0  0 1 0  1 1 0
    1 0 0  1.3333 0 0.5  1.6667 0 0.5  2 0 0
    1 0.3333 0  1.3333 0.3333 1  1.6667 0.3333 1  2 0.3333 0
    1 0.6667 0  1.3333 0.6667 1  1.6667 0.6667 1  2 0.6667 0
    1 1 0  1.3333 1 0.5  1.6667 1 0.5  2 1 0
    0 1 0  0 0 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11 v 12 v 13 v 14 v 15 v 16 v 17 v 18 v 19
    v 20 v 21
    curve "bottom" "b1" 0. 1. 0 1
    curve "right" "b1" 0. 1. 1 3
    curve "top" "b1" 0. 1. 3 2
    curve "left" "b1" 0. 1. 2 0
    curve "bleft" "b1" 0. 1. 20 21
    surface "a" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      trim "bottom" 0. 1. "right" 0. 1. "top" 0. 1. "left" 0. 1.
    surface "b" "m" "b3" 0. 1. 0. 1.  "b3" 0. 1. 0. 1.
      4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19
    connect "a" "right" 0. 1. "b" "bleft" 1. 0.
    approximate surface regular parametric 3 3 "a"
    approximate surface regular parametric 5 7 "b"
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.ids.empty()) << r.ids.size();
    ASSERT_EQ(r.meshes.size(), 2u);
    auto edge = [](const RefinedMesh& m) {
        std::set<std::tuple<float, float, float>> s;
        for (uint32_t v = 0; v < m.vertex_count(); ++v) {
            const float* f = &m.vertex_data[size_t(v) * m.floats_per_vertex()];
            if (std::fabs(f[0] - 1) < 1e-4) s.insert({f[0], f[1], f[2]});
        }
        return s;
    };
    const auto ea = edge(r.meshes[0]), eb = edge(r.meshes[1]);
    EXPECT_EQ(ea.size(), 10u);  // 4 + 8 - the two shared corners
    EXPECT_EQ(ea, eb);
    EXPECT_NEAR(area(r.meshes[0]), 1, 1e-6);
    for (const RefinedMesh& m : r.meshes) {
        for (const auto& [e, n] : edge_uses(m)) EXPECT_LE(n, 2);
        expect_consistent_winding(m);
        EXPECT_EQ(m.materials.size(), m.triangle_count());
    }
    // A connection naming a missing surface is a warning, nothing else changes.
    std::string bad = text;
    bad.replace(bad.find("connect \"a\""), 11, "connect \"x\"");
    Refined w(bad);
    EXPECT_EQ(w.ids, std::vector<std::string>{"freeform-connect"});
}

TEST(Freeform, MismatchedCountsAndBadKnotsAreLocatedErrors) {
    const std::string text = R"(
object "o" visible on
  basis "b3" bspline 3
  basis "b1" bezier 1
  group
    0 0 0  1 0 0  0 1 0  1 1 0
    v 0 v 1 v 2 v 3
    surface "few" "m" "b1" 0. 1. 0. 1. 2.  "b1" 0. 1. 0. 1.  0 1 2 3
    surface "knots" "m" "b3" 0. 1. 0. 0. 0. 2. 1. 1. 1. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
    surface "good" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
  end group
end object
)";
    Refined r(text);
    ASSERT_TRUE(r.read_ok);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.ids, (std::vector<std::string>{"freeform-count", "freeform-params"}));
    ASSERT_EQ(r.meshes.size(), 1u);  // the good surface is still made
    EXPECT_EQ(r.meshes[0].triangle_count(), 2u);
    const auto& all = r.diags.all();
    EXPECT_EQ(all[all.size() - 2].location.line, 8u);
    EXPECT_EQ(all.back().location.line, 9u);
}

TEST(Freeform, HostileDegreeAndSubdivisionsAreBounded) {
    // Degree 21 by 1, parametric 100000: clamped to mirage's triangle bound.
    std::string text = "object \"o\" visible on\n basis \"b\" bezier 21\n basis \"l\" bezier 1\n group\n";
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 22; ++i) text += std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(i % 3) + "\n";
    for (int k = 0; k < 44; ++k) text += "v " + std::to_string(k) + "\n";
    text += "surface \"s\" \"m\" \"b\" 0. 1. 0. 1. \"l\" 0. 1. 0. 1.\n";
    for (int k = 0; k < 44; ++k) text += std::to_string(k) + " ";
    text += "\napproximate surface parametric 100000 100000 \"s\"\n end group\nend object\n";
    Refined r(text);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.ids, std::vector<std::string>{"freeform-limit"});
    ASSERT_EQ(r.meshes.size(), 1u);
    EXPECT_LE(int64_t(r.meshes[0].triangle_count()), kMaxSurfaceTriangles);
    EXPECT_GT(int64_t(r.meshes[0].triangle_count()), kMaxSurfaceTriangles / 2);
    // `max n` bounds the triangles too.
    std::string capped = text;
    capped.replace(capped.find("100000 100000"), 13, "100 100 max 5000");
    Refined c(capped);
    EXPECT_LE(c.meshes[0].triangle_count(), 5000u);
}

// Two square trim loops, [.1, .6]^2 and [.4, .9]^2, crossing at (.6, .4) and (.4, .6), on a
// bilinear unit patch approximated by `approximation` (an `approximate surface` statement's body).
std::string crossing_squares(const std::string& approximation) {
    return R"(
object "o" visible on
  basis "b1" bezier 1
  group
    0 0 0  1 0 0  0 1 0  1 1 0
    .1 .1 0  .6 .1 0  .6 .6 0  .1 .6 0  .4 .4 0  .9 .4 0  .9 .9 0  .4 .9 0
    v 0 v 1 v 2 v 3 v 4 v 5 v 6 v 7 v 8 v 9 v 10 v 11
    curve "a" "b1" 0. 1. 2. 3. 4. 4 5 6 7 4
    curve "b" "b1" 0. 1. 2. 3. 4. 8 9 10 11 8
    surface "s" "m" "b1" 0. 1. 0. 1.  "b1" 0. 1. 0. 1.  0 1 2 3
      trim "a" 0. 4.
      trim "b" 0. 4.
    approximate surface )" + approximation + R"( "s"
  end group
end object
)";
}

TEST(Freeform, DelaunayOnTheBumpSheetAndCrossingLoopsFallBack) {
    Refined grid(bump_sheet("grid distance 0.002 0 6"));
    Refined dl(bump_sheet("delaunay distance 0.002 0 6"));
    ASSERT_TRUE(dl.ok);
    EXPECT_TRUE(dl.ids.empty());
    std::cout << "bump sheet, distance 0.002: grid " << grid.meshes[0].triangle_count() << " triangles, delaunay "
              << dl.meshes[0].triangle_count() << "\n";
    EXPECT_LT(dl.meshes[0].triangle_count() * 2, grid.meshes[0].triangle_count());
    EXPECT_EQ(inner_boundary_edges(dl.meshes[0], 0, 8), 0);
    EXPECT_NEAR(area(dl.meshes[0]), area(grid.meshes[0]), 1e-3 * area(grid.meshes[0]));
    // Two trim loops crossing each other: the triangulation cannot hold both; the tree takes over.
    const std::string crossing = crossing_squares("delaunay length 0.1 0 6");
    Refined c(crossing);
    ASSERT_TRUE(c.ok);
    EXPECT_EQ(c.ids, (std::vector<std::string>{"freeform-trim-crossing", "freeform-delaunay"}));
    ASSERT_EQ(c.meshes.size(), 1u);
    EXPECT_GT(c.meshes[0].triangle_count(), 0u);
    // The same loops under the tree, with two special points in one tree cell (the tree places
    // one): the tree sends the surface to delaunay once, delaunay fails on the loops, and the
    // tree's result stands (no second pass, no endless one).
    std::string with_special = crossing;
    with_special.replace(with_special.find(".4 .9 0\n"), 8, ".4 .9 0  .12 .3 0  .2 .3 0\n");
    with_special.replace(with_special.find("v 11\n"), 5, "v 11 v 12 v 13\n");
    with_special.replace(with_special.find("      trim \"b\" 0. 4.\n"), 21, "      trim \"b\" 0. 4.\n      special 12 13\n");
    with_special.replace(with_special.find("delaunay length 0.1 0 6"), 23, "tree length 0.5 0 1");
    Refined t(with_special);
    ASSERT_TRUE(t.ok);
    EXPECT_EQ(t.ids, (std::vector<std::string>{"freeform-trim-crossing", "freeform-special", "freeform-delaunay"}));
    ASSERT_EQ(t.meshes.size(), 1u);
    EXPECT_GT(t.meshes[0].triangle_count(), 0u);
}

// Crossing trim loops are reported whatever the style; the surface is still tessellated.
TEST(Freeform, CrossingTrimLoopsAreReportedInEveryStyle) {
    for (const char* style : {"parametric 8 8", "grid length 0.1 0 6", "tree length 0.1 0 6", "delaunay length 0.1 0 6"}) {
        SCOPED_TRACE(style);
        Refined r(crossing_squares(style));
        ASSERT_TRUE(r.ok);
        ASSERT_FALSE(r.ids.empty());
        EXPECT_EQ(r.ids[0], "freeform-trim-crossing");
        ASSERT_EQ(r.meshes.size(), 1u);
        EXPECT_GT(r.meshes[0].triangle_count(), 0u);
    }
    // The same loops apart: nothing to say.
    std::string apart = crossing_squares("tree length 0.1 0 6");
    const std::string second = ".4 .4 0  .9 .4 0  .9 .9 0  .4 .9 0";
    apart.replace(apart.find(second), second.size(), ".7 .7 0  .9 .7 0  .9 .9 0  .7 .9 0");
    Refined r(apart);
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.ids.empty());
}

std::string scene(const std::string& name) {
    std::ifstream f(std::string(MIRAGE_SOURCE_DIR) + "/tests/render/scenes/" + name);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

TEST(Freeform, ExampleScenesRefineAsTheirCommentsSay) {
    Refined t(scene("freeform_trimmed.mi"), {}, {"trimmed"});
    ASSERT_TRUE(t.read_ok);
    ASSERT_TRUE(t.ok);
    EXPECT_TRUE(t.ids.empty());
    ASSERT_EQ(t.meshes.size(), 1u);
    EXPECT_NEAR(area(t.meshes[0]), M_PI * 2.25 - 1, 0.01);
    for (uint32_t v = 0; v < t.meshes[0].vertex_count(); ++v) {
        const P3 p = position(t.meshes[0], v);
        EXPECT_NEAR(p.z, 0, 1e-6);
        EXPECT_LE(std::hypot(p.x, p.y), 1.5 + 1e-5);
        EXPECT_FALSE(std::fabs(p.x) < 0.5 - 1e-5 && std::fabs(p.y) < 0.5 - 1e-5);
    }
    Refined p(scene("freeform_patches.mi"), {}, {"dome", "halfcyl", "pair"});
    ASSERT_TRUE(p.read_ok);
    ASSERT_TRUE(p.ok);
    EXPECT_TRUE(p.ids.empty());
    ASSERT_EQ(p.meshes.size(), 4u);
    EXPECT_TRUE(p.meshes[0].has_derivs);
    for (const RefinedMesh& m : p.meshes) {
        expect_consistent_winding(m);
        for (uint32_t v = 0; v < m.vertex_count(); ++v) EXPECT_GT(attribute(m, v, m.normal_offset()).z, -1e-5);
    }
    // The connected pair: the seam x = 0 has the same vertices on both sides.
    auto seam = [](const RefinedMesh& m) {
        std::set<std::tuple<float, float, float>> s;
        for (uint32_t v = 0; v < m.vertex_count(); ++v) {
            const float* f = &m.vertex_data[size_t(v) * m.floats_per_vertex()];
            if (std::fabs(f[0]) < 1e-5) s.insert({f[0], f[1], f[2]});
        }
        return s;
    };
    EXPECT_EQ(seam(p.meshes[2]), seam(p.meshes[3]));
    EXPECT_EQ(seam(p.meshes[2]).size(), 6u + 15u - 2u);  // 2 x 3 and 5 x 3 steps, corners shared
}

}  // namespace
}  // namespace mirage

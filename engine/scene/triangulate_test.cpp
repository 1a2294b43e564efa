#include "engine/scene/triangulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace mirage {
namespace {

struct Poly {
    std::vector<Vec3f> points;
    std::vector<uint32_t> ends;
    Poly& loop(std::initializer_list<std::pair<float, float>> xy) {
        for (auto [x, y] : xy) points.push_back({x, y, 0});
        ends.push_back(static_cast<uint32_t>(points.size()));
        return *this;
    }
};

double loop_area(const Poly& p, size_t loop) {  // |signed area| of loop `loop` in the xy plane
    const uint32_t b = loop ? p.ends[loop - 1] : 0, e = p.ends[loop];
    double a = 0;
    for (uint32_t i = b; i < e; ++i) {
        const Vec3f& u = p.points[i];
        const Vec3f& v = p.points[i + 1 < e ? i + 1 : b];
        a += double(u.x) * v.y - double(v.x) * u.y;
    }
    return std::fabs(a) / 2;
}

double polygon_area(const Poly& p) {
    double a = loop_area(p, 0);
    for (size_t h = 1; h < p.ends.size(); ++h) a -= loop_area(p, h);
    return a;
}

struct Result {
    uint32_t count = 0;
    double area = 0;         // sum of |triangle areas|
    bool same_winding = true;  // every triangle wound like the outer loop (counter-clockwise here)
    std::vector<uint32_t> tris;
};

struct D3 {
    double x, y, z;
};
D3 sub(const Vec3f& a, const Vec3f& b) { return {double(a.x) - b.x, double(a.y) - b.y, double(a.z) - b.z}; }
D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

// Triangle areas in 3D; winding against the outer loop's Newell normal.
Result run(const Poly& p) {
    D3 n{0, 0, 0};
    for (uint32_t i = 0; i < p.ends[0]; ++i) {
        const Vec3f& a = p.points[i];
        const Vec3f& b = p.points[(i + 1) % p.ends[0]];
        n.x += (double(a.y) - b.y) * (double(a.z) + b.z);
        n.y += (double(a.z) - b.z) * (double(a.x) + b.x);
        n.z += (double(a.x) - b.x) * (double(a.y) + b.y);
    }
    TriangulateScratch scratch;
    Result r;
    r.count = triangulate(p.points, p.ends, scratch, r.tris);
    EXPECT_EQ(r.tris.size(), size_t(r.count) * 3);
    for (size_t t = 0; t + 2 < r.tris.size(); t += 3) {
        const Vec3f& a = p.points[r.tris[t]];
        const D3 c = cross(sub(p.points[r.tris[t + 1]], a), sub(p.points[r.tris[t + 2]], a));
        const double len = std::sqrt(c.x * c.x + c.y * c.y + c.z * c.z);
        EXPECT_TRUE(std::isfinite(len));
        EXPECT_GT(len, 0.0) << "zero-area triangle " << t / 3;
        if (c.x * n.x + c.y * n.y + c.z * n.z < 0) r.same_winding = false;
        r.area += len / 2;
    }
    return r;
}

// n - 2 + sum(m_i + 2) triangles, the polygon's area, all wound like the outer loop.
void expect_exact(const Poly& p) {
    uint32_t want = p.ends[0] - 2;
    for (size_t h = 1; h < p.ends.size(); ++h) want += p.ends[h] - p.ends[h - 1] + 2;
    Result r = run(p);
    EXPECT_EQ(r.count, want);
    EXPECT_NEAR(r.area, polygon_area(p), 1e-9 * (1 + polygon_area(p)));
    EXPECT_TRUE(r.same_winding);
}

TEST(Triangulate, Square) { expect_exact(Poly{}.loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}})); }

TEST(Triangulate, ClockwiseSquareKeepsItsWinding) {
    Poly p;
    p.loop({{0, 0}, {0, 1}, {1, 1}, {1, 0}});
    Result r = run(p);
    EXPECT_EQ(r.count, 2u);
    EXPECT_TRUE(r.same_winding);  // clockwise in xy, like the input
    for (size_t t = 0; t < r.tris.size(); t += 3) {
        const Vec3f &a = p.points[r.tris[t]], &b = p.points[r.tris[t + 1]], &c = p.points[r.tris[t + 2]];
        EXPECT_LT((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x), 0);
    }
}

TEST(Triangulate, LShape) { expect_exact(Poly{}.loop({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}})); }

TEST(Triangulate, UShape) {
    expect_exact(Poly{}.loop({{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}));
}

TEST(Triangulate, Star) {
    Poly p;
    for (int i = 0; i < 10; ++i) {
        const double a = std::numbers::pi / 2 + i * std::numbers::pi / 5;
        const double r = i % 2 ? 0.4 : 1.0;
        p.points.push_back({static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), 0});
    }
    p.ends.push_back(10);
    expect_exact(p);
}

TEST(Triangulate, SquareWithSquareHole) {
    Poly p;
    p.loop({{0, 0}, {4, 0}, {4, 4}, {0, 4}}).loop({{1, 1}, {3, 1}, {3, 3}, {1, 3}});
    expect_exact(p);
    EXPECT_DOUBLE_EQ(polygon_area(p), 12);
}

TEST(Triangulate, TwoHolesEitherWinding) {
    Poly p;
    p.loop({{0, 0}, {10, 0}, {10, 4}, {0, 4}})
        .loop({{1, 1}, {1, 3}, {3, 3}, {3, 1}})       // clockwise
        .loop({{6, 1}, {8, 1}, {8, 3}, {7, 2}, {6, 3}});  // counter-clockwise, concave
    expect_exact(p);
}

TEST(Triangulate, HoleInConcavePolygonInXzPlane) {
    // A U shape in the xz plane with a triangular hole in its base: exercises the projection.
    Poly p;
    for (auto [x, z] : std::initializer_list<std::pair<float, float>>{{0, 0}, {0, 3}, {1, 3}, {1, 1}, {2, 1}, {2, 3}, {3, 3}, {3, 0}})
        p.points.push_back({x, 5, z});
    p.ends.push_back(8);
    for (auto [x, z] : std::initializer_list<std::pair<float, float>>{{0.5f, 0.25f}, {2.5f, 0.25f}, {1.5f, 0.75f}})
        p.points.push_back({x, 5, z});
    p.ends.push_back(11);
    Result r = run(p);
    EXPECT_EQ(r.count, 8u - 2 + 5);
    EXPECT_NEAR(r.area, 7 - 0.5, 1e-6);
    EXPECT_TRUE(r.same_winding);
}

TEST(Triangulate, TwoHolesBridgedToOneVertex) {
    // Both holes see only the outer loop's tip at (10, 5): the second bridge must pick the copy
    // of the tip whose corner opens towards it.
    Poly p;
    p.loop({{0, 0}, {10, 5}, {0, 10}})
        .loop({{3, 3}, {4, 3}, {4, 4}, {3, 4}})
        .loop({{3, 6}, {4, 6}, {4, 7}, {3, 7}});
    expect_exact(p);
}

TEST(Triangulate, CollinearPointsOnAnEdge) {
    expect_exact(Poly{}.loop({{0, 0}, {1, 0}, {2, 0}, {3, 0}, {3, 1}, {0, 1}}));
    expect_exact(Poly{}.loop({{0, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}}));
}

TEST(Triangulate, DuplicateVerticesAreDropped) {
    Poly p;
    p.loop({{0, 0}, {1, 0}, {1, 0}, {1, 1}, {1, 1}, {0, 1}, {0, 0}});
    Result r = run(p);
    EXPECT_EQ(r.count, 2u);
    EXPECT_NEAR(r.area, 1, 1e-12);
}

TEST(Triangulate, AllCollinearGivesNothing) {
    EXPECT_EQ(run(Poly{}.loop({{0, 0}, {1, 1}, {2, 2}, {3, 3}})).count, 0u);
    EXPECT_EQ(run(Poly{}.loop({{0, 0}, {0, 0}, {0, 0}})).count, 0u);
    EXPECT_EQ(run(Poly{}.loop({{0, 0}, {1, 0}})).count, 0u);
}

TEST(Triangulate, NonFiniteGivesNothing) {
    EXPECT_EQ(run(Poly{}.loop({{0, 0}, {1, 0}, {NAN, 1}})).count, 0u);
    EXPECT_EQ(run(Poly{}.loop({{0, 0}, {INFINITY, 0}, {1, 1}})).count, 0u);
}

TEST(Triangulate, SelfTouchingAndSelfIntersectingTerminate) {
    // A bow tie (self-intersecting), a figure touching itself at a vertex, a spike.
    Result bow = run(Poly{}.loop({{0, 0}, {1, 1}, {1, 0}, {0, 1}}));
    EXPECT_LE(bow.count, 2u);
    Result touch = run(Poly{}.loop({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}}));
    EXPECT_LE(touch.count, 4u);
    EXPECT_NEAR(touch.area, 2, 1e-9);
    Result spike = run(Poly{}.loop({{0, 0}, {2, 0}, {2, 1}, {3, 1}, {2, 1}, {2, 2}, {0, 2}}));
    EXPECT_NEAR(spike.area, 4, 1e-9);
    // A hole outside the outer loop, a hole with no area.
    Result outside = run(Poly{}.loop({{0, 0}, {1, 0}, {1, 1}, {0, 1}}).loop({{5, 5}, {6, 5}, {6, 6}}));
    EXPECT_EQ(outside.count, 2u);
    Result flat_hole = run(Poly{}.loop({{0, 0}, {4, 0}, {4, 4}, {0, 4}}).loop({{1, 1}, {2, 2}, {3, 3}}));
    EXPECT_NEAR(flat_hole.area, 16, 1e-9);
}

TEST(Triangulate, HoleTouchingTheOuterLoop) {
    Poly p;
    p.loop({{0, 0}, {4, 0}, {4, 4}, {0, 4}}).loop({{2, 1}, {2, 3}, {4, 2}});  // touches at (4, 2)
    Result r = run(p);
    EXPECT_NEAR(r.area, 16 - 2, 1e-9);
}

TEST(Triangulate, RandomStarsPreserveArea) {
    // Star-shaped polygons around the origin with random radii: simple, often very concave.
    uint32_t seed = 12345;
    auto rnd = [&] { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0; };
    for (int k = 0; k < 200; ++k) {
        Poly p;
        const int n = 3 + k % 40;
        for (int i = 0; i < n; ++i) {
            const double a = 2 * std::numbers::pi * i / n;
            const double r = 0.2 + rnd();
            p.points.push_back({static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), 0});
        }
        p.ends.push_back(static_cast<uint32_t>(n));
        Result r = run(p);
        EXPECT_EQ(r.count, uint32_t(n - 2)) << k;
        EXPECT_NEAR(r.area, polygon_area(p), 1e-6) << k;
        EXPECT_TRUE(r.same_winding) << k;
    }
}

TEST(Triangulate, ManyHolesInAGrid) {
    Poly p;
    p.loop({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            const float x = static_cast<float>(1 + 2 * i), y = static_cast<float>(1 + 2 * j);
            p.loop({{x, y}, {x + 1, y}, {x + 1, y + 1}, {x, y + 1}});
        }
    expect_exact(p);
}

}  // namespace
}  // namespace mirage

// The grid clipper on its own: random star-shaped loops with holes over random grids (some loop
// points put exactly on grid lines and corners) keep exactly the loops' area, with every cell
// edge used at most twice.
#include "engine/refine/trim.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

namespace mirage {
namespace {

double loop_area(const std::vector<double>& l) {
    double a = 0;
    const size_t n = l.size() / 2;
    for (size_t i = 0; i < n; ++i) {
        const size_t k = (i + 1) % n;
        a += l[2 * i] * l[2 * k + 1] - l[2 * k] * l[2 * i + 1];
    }
    return a / 2;
}

struct Clipped {
    double area = 0;
    int max_edge_use = 0;
};

Clipped measure(const std::vector<double>& U, const std::vector<double>& V, const ClippedGrid& g) {
    const uint32_t NU = static_cast<uint32_t>(U.size()), base = NU * static_cast<uint32_t>(V.size());
    auto uv = [&](uint32_t id, double& u, double& v) {
        if (id < base) u = U[id % NU], v = V[id / NU];
        else u = g.extra_uv[2 * (id - base)], v = g.extra_uv[2 * (id - base) + 1];
    };
    Clipped c;
    std::map<std::pair<uint32_t, uint32_t>, int> uses;
    for (size_t t = 0; t + 2 < g.triangles.size(); t += 3) {
        double u[3], v[3];
        for (int k = 0; k < 3; ++k) uv(g.triangles[t + size_t(k)], u[k], v[k]);
        const double a = ((u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0])) / 2;
        EXPECT_GE(a, -1e-9);  // counter-clockwise (slivers of the 1e-9 offsets may turn over in float)
        c.area += a;
        for (int k = 0; k < 3; ++k) {
            const uint32_t x = g.triangles[t + size_t(k)], y = g.triangles[t + size_t((k + 1) % 3)];
            c.max_edge_use = std::max(c.max_edge_use, ++uses[{std::min(x, y), std::max(x, y)}]);
        }
    }
    return c;
}

TEST(Trim, RandomLoopsKeepTheirAreaOnRandomGrids) {
    std::mt19937 rng(1234);
    std::uniform_real_distribution<double> r01(0, 1);
    int tested = 0;
    for (int trial = 0; trial < 400; ++trial) {
        // A grid over [0, 1]^2 with random lines.
        std::vector<double> U = {0, 1}, V = {0, 1};
        const int nu = 1 + int(r01(rng) * 12), nv = 1 + int(r01(rng) * 12);
        for (int k = 0; k < nu; ++k) U.push_back(r01(rng));
        for (int k = 0; k < nv; ++k) V.push_back(r01(rng));
        std::sort(U.begin(), U.end());
        std::sort(V.begin(), V.end());
        // A star around the centre, counter-clockwise, inside the unit square; some points moved
        // exactly onto grid lines.
        TrimRegion region;
        std::vector<double> star, hole;
        const int n = 3 + int(r01(rng) * 40);
        for (int k = 0; k < n; ++k) {
            const double a = 2 * M_PI * (k + 0.5 * r01(rng)) / n, rad = 0.2 + 0.28 * r01(rng);
            double u = 0.5 + rad * std::cos(a), v = 0.5 + rad * std::sin(a);
            auto snap = [&](double& x, const std::vector<double>& L) {  // onto a near line
                for (size_t q = 1; q + 1 < L.size(); ++q)
                    if (std::fabs(x - L[q]) < 0.04) x = L[q];
            };
            if (r01(rng) < 0.5) snap(u, U);
            if (r01(rng) < 0.5) snap(v, V);
            star.push_back(u);
            star.push_back(v);
        }
        if (loop_area(star) <= 0) continue;  // the snapping folded it: not a simple loop
        // Star-shaped about the centre only if every point's angle still increases.
        bool simple = true;
        double last = -1;
        for (int k = 0; k < n; ++k) {
            double a = std::atan2(star[2 * size_t(k) + 1] - 0.5, star[2 * size_t(k)] - 0.5);
            if (a < 0) a += 2 * M_PI;
            if (a <= last) simple = false;
            last = a;
        }
        if (!simple) continue;
        region.loops.push_back(star);
        double expect = loop_area(star);
        // Distance from the centre to the star's edges: room for a hole.
        double room = 1;
        for (int k = 0; k < n; ++k) {
            const size_t i = size_t(k), j = size_t((k + 1) % n);
            const double au = star[2 * i] - 0.5, av = star[2 * i + 1] - 0.5, bu = star[2 * j] - 0.5, bv = star[2 * j + 1] - 0.5;
            const double du = bu - au, dv = bv - av, l2 = du * du + dv * dv;
            const double t = l2 > 0 ? std::clamp(-(au * du + av * dv) / l2, 0.0, 1.0) : 0.0;
            room = std::min(room, std::hypot(au + t * du, av + t * dv));
        }
        const double h = 0.02 + 0.1 * r01(rng);
        if (trial % 2 && h * 1.5 < room) {  // a small square hole at the centre, clockwise
            hole = {0.5 - h, 0.5 - h, 0.5 - h, 0.5 + h, 0.5 + h, 0.5 + h, 0.5 + h, 0.5 - h};
            region.loops.push_back(hole);
            expect += loop_area(hole);
        }
        ++tested;
        ClippedGrid out;
        clip_grid(U, V, region, out);
        const Clipped c = measure(U, V, out);
        EXPECT_NEAR(c.area, expect, 1e-7) << "trial " << trial;
        EXPECT_LE(c.max_edge_use, 2) << "trial " << trial;
    }
    EXPECT_GT(tested, 100);
}

TEST(Trim, LoopsAlongGridLinesAndThroughCorners) {
    // A square whose sides lie on interior grid lines, and a diamond through grid corners.
    const std::vector<double> U = {0, 0.25, 0.5, 0.75, 1}, V = U;
    TrimRegion square;
    square.loops = {{0.25, 0.25, 0.75, 0.25, 0.75, 0.75, 0.25, 0.75}};
    ClippedGrid a;
    clip_grid(U, V, square, a);
    EXPECT_NEAR(measure(U, V, a).area, 0.25, 1e-7);
    TrimRegion diamond;
    diamond.loops = {{0.5, 0, 1, 0.5, 0.5, 1, 0, 0.5}};
    ClippedGrid b;
    clip_grid(U, V, diamond, b);
    EXPECT_NEAR(measure(U, V, b).area, 0.5, 1e-6);  // its corners on the border move out by 1e-7
    EXPECT_LE(measure(U, V, b).max_edge_use, 2);
    // Outside the grid entirely: nothing; around it: everything.
    TrimRegion far;
    far.loops = {{2, 2, 3, 2, 3, 3, 2, 3}};
    ClippedGrid c;
    clip_grid(U, V, far, c);
    EXPECT_TRUE(c.triangles.empty());
    TrimRegion around;
    around.loops = {{-1, -1, 2, -1, 2, 2, -1, 2}};
    ClippedGrid d;
    clip_grid(U, V, around, d);
    EXPECT_NEAR(measure(U, V, d).area, 1, 1e-12);
    EXPECT_EQ(d.triangles.size(), 16u * 6u);
}

// Loops that cross or touch are found (and where), loops that only nest or lie apart are not.
TEST(Trim, CrossingAndTouchingLoopsAreFound) {
    auto square = [](double x0, double y0, double x1, double y1) { return std::vector<double>{x0, y0, x1, y0, x1, y1, x0, y1}; };
    double u = -1, v = -1;
    TrimRegion apart;
    apart.loops = {square(0.1, 0.1, 0.4, 0.4), square(0.5, 0.5, 0.9, 0.9)};
    EXPECT_FALSE(trim_loops_cross(apart, &u, &v));
    TrimRegion nested;  // a hole inside a trim loop (clockwise)
    nested.loops = {square(0.1, 0.1, 0.9, 0.9), {0.3, 0.3, 0.3, 0.7, 0.7, 0.7, 0.7, 0.3}};
    EXPECT_FALSE(trim_loops_cross(nested, &u, &v));
    // Two squares overlapping: their edges cross at (0.6, 0.4) and (0.4, 0.6).
    TrimRegion crossing;
    crossing.loops = {square(0.1, 0.1, 0.6, 0.6), square(0.4, 0.4, 0.9, 0.9)};
    ASSERT_TRUE(trim_loops_cross(crossing, &u, &v));
    EXPECT_TRUE((std::fabs(u - 0.6) < 1e-12 && std::fabs(v - 0.4) < 1e-12) ||
                (std::fabs(u - 0.4) < 1e-12 && std::fabs(v - 0.6) < 1e-12))
        << u << " " << v;
    // One loop crossing itself (a figure eight) at (0.5, 0.5).
    TrimRegion eight;
    eight.loops = {{0.1, 0.1, 0.9, 0.9, 0.9, 0.1, 0.1, 0.9}};
    ASSERT_TRUE(trim_loops_cross(eight, &u, &v));
    EXPECT_NEAR(u, 0.5, 1e-12);
    EXPECT_NEAR(v, 0.5, 1e-12);
    // Two squares touching at a corner.
    TrimRegion touching;
    touching.loops = {square(0.1, 0.1, 0.5, 0.5), square(0.5, 0.5, 0.9, 0.9)};
    ASSERT_TRUE(trim_loops_cross(touching, &u, &v));
    EXPECT_EQ(u, 0.5);
    EXPECT_EQ(v, 0.5);
    // A many-sided circle alone: its neighbouring edges share points, nothing else meets.
    TrimRegion circle;
    circle.loops.emplace_back();
    for (int i = 0; i < 4096; ++i) {
        const double a = 2 * 3.14159265358979323846 * i / 4096;
        circle.loops[0].push_back(0.5 + 0.4 * std::cos(a));
        circle.loops[0].push_back(0.5 + 0.4 * std::sin(a));
    }
    EXPECT_FALSE(trim_loops_cross(circle, &u, &v));
}

}  // namespace
}  // namespace mirage

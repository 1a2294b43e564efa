#include "engine/refine/connect.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace mirage {

namespace {

constexpr double kSameParameter = 1e-7;  // in the connection's normalised parameter

struct Side {
    RefinedMesh* mesh = nullptr;
    std::vector<std::pair<double, uint32_t>> points;  // (s in [0, 1], vertex), sorted
};

int32_t curve_index(const Group& g, const std::string& name) {
    for (size_t i = 0; i < g.curves.size(); ++i)
        if (g.curves[i].name == name) return static_cast<int32_t>(i);
    return -1;
}

uint64_t edge_key(uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); }

void set_position(RefinedMesh& m, uint32_t v, const float* p) {
    float* f = &m.vertex_data[size_t(v) * m.floats_per_vertex()];
    f[0] = p[0], f[1] = p[1], f[2] = p[2];
}

const float* position(const RefinedMesh& m, uint32_t v) { return &m.vertex_data[size_t(v) * m.floats_per_vertex()]; }

// Inserts, into the boundary edge (a, b) of `m`, vertices at fractions f (increasing) with the
// given positions; other attributes are interpolated. The triangle on the edge becomes a fan.
void split_edge(RefinedMesh& m, std::unordered_map<uint64_t, uint32_t>& edge_triangle, uint32_t a, uint32_t b,
                const std::vector<std::pair<double, const float*>>& inserts) {
    auto it = edge_triangle.find(edge_key(a, b));
    if (it == edge_triangle.end()) return;
    const uint32_t t = it->second;
    uint32_t tri[3] = {m.triangles[3 * t], m.triangles[3 * t + 1], m.triangles[3 * t + 2]};
    int k = 0;
    while (k < 3 && !((tri[k] == a && tri[(k + 1) % 3] == b) || (tri[k] == b && tri[(k + 1) % 3] == a))) ++k;
    if (k == 3) return;
    const uint32_t from = tri[k], to = tri[(k + 1) % 3], apex = tri[(k + 2) % 3];
    const bool forward = from == a;
    // New vertices, in the triangle's edge direction.
    const uint32_t fpv = m.floats_per_vertex();
    std::vector<uint32_t> chain = {from};
    for (size_t q = 0; q < inserts.size(); ++q) {
        const auto& [f, p] = forward ? inserts[q] : inserts[inserts.size() - 1 - q];
        const uint32_t nv = m.vertex_count();
        for (uint32_t x = 0; x < fpv; ++x) {
            const float va = m.vertex_data[size_t(a) * fpv + x], vb = m.vertex_data[size_t(b) * fpv + x];
            m.vertex_data.push_back(static_cast<float>(va + (vb - va) * f));
        }
        if (m.has_normal) {  // renormalise the interpolated normal
            float* n = &m.vertex_data[size_t(nv) * fpv + m.normal_offset()];
            const float l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            if (l > 0) n[0] /= l, n[1] /= l, n[2] /= l;
        }
        set_position(m, nv, p);
        chain.push_back(nv);
    }
    chain.push_back(to);
    const uint32_t material = m.materials.empty() ? 0 : m.materials[t];
    for (size_t q = 0; q + 1 < chain.size(); ++q) {
        const uint32_t nt = q == 0 ? t : m.triangle_count();
        const uint32_t v3[3] = {chain[q], chain[q + 1], apex};
        if (q == 0) {
            for (int x = 0; x < 3; ++x) m.triangles[3 * t + uint32_t(x)] = v3[x];
        } else {
            m.triangles.insert(m.triangles.end(), v3, v3 + 3);
            if (!m.materials.empty()) m.materials.push_back(material);
        }
        for (int x = 0; x < 3; ++x) edge_triangle[edge_key(v3[x], v3[(x + 1) % 3])] = nt;
    }
}

// Gives `to` every point of `from` it lacks (positions from `from`).
void insert_missing(Side& to, const Side& from) {
    RefinedMesh& m = *to.mesh;
    std::unordered_map<uint64_t, uint32_t> edge_triangle;
    std::unordered_map<uint64_t, int> uses;
    for (uint32_t t = 0; t < m.triangle_count(); ++t)
        for (int x = 0; x < 3; ++x) ++uses[edge_key(m.triangles[3 * t + uint32_t(x)], m.triangles[3 * t + uint32_t((x + 1) % 3)])];
    for (uint32_t t = 0; t < m.triangle_count(); ++t)
        for (int x = 0; x < 3; ++x) {
            const uint64_t k = edge_key(m.triangles[3 * t + uint32_t(x)], m.triangles[3 * t + uint32_t((x + 1) % 3)]);
            if (uses[k] == 1) edge_triangle[k] = t;
        }
    // Group the missing points by the edge of `to` they fall on.
    std::map<size_t, std::vector<std::pair<double, const float*>>> by_edge;
    for (const auto& [s, v] : from.points) {
        auto it = std::lower_bound(to.points.begin(), to.points.end(), std::make_pair(s - kSameParameter, 0u));
        if (it != to.points.end() && std::fabs(it->first - s) <= kSameParameter) continue;  // present
        if (it == to.points.begin() || it == to.points.end()) continue;  // beyond this side's ends
        const size_t k = static_cast<size_t>(it - to.points.begin()) - 1;
        const double s0 = to.points[k].first, s1 = to.points[k + 1].first;
        by_edge[k].push_back({(s - s0) / (s1 - s0), position(*from.mesh, v)});
    }
    const std::vector<std::pair<double, uint32_t>> points = to.points;
    for (auto& [k, inserts] : by_edge) {
        std::sort(inserts.begin(), inserts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        split_edge(m, edge_triangle, points[k].second, points[k + 1].second, inserts);
    }
}

}  // namespace

void connect_surfaces(const Group& g, const std::vector<const Surface*>& surfaces, std::span<RefinedMesh> meshes,
                      std::vector<std::vector<CurveVertex>>& on_curves, Diagnostics& diags) {
    for (size_t ci = 0; ci < g.connections.size(); ++ci) {
        const Connection& c = g.connections[ci];
        int i1 = -1, i2 = -1;
        for (size_t i = 0; i < surfaces.size(); ++i) {
            if (surfaces[i]->name == c.surface1) i1 = static_cast<int>(i);
            if (surfaces[i]->name == c.surface2) i2 = static_cast<int>(i);
        }
        const int32_t c1 = curve_index(g, c.curve1), c2 = curve_index(g, c.curve2);
        if (i1 < 0 || i2 < 0 || c1 < 0 || c2 < 0 || i1 == i2 || c.max1 == c.min1 || c.max2 == c.min2) {
            diags.warning(c.loc, "freeform-connect", "connection of \"" + c.surface1 + "\" and \"" + c.surface2 +
                                                         "\" names a surface or curve that was not tessellated, or an empty range; ignored");
            continue;
        }
        auto side = [&](int i, int which, double lo, double hi) {
            Side s;
            s.mesh = &meshes[size_t(i)];
            const double eps = 1e-9 * std::fabs(hi - lo);
            for (const CurveVertex& cv : on_curves[size_t(i)]) {
                if (cv.connection != ci || cv.side != which) continue;
                const double x = (cv.t - lo) / (hi - lo);
                if (x < -eps || x > 1 + eps) continue;
                s.points.push_back({std::clamp(x, 0.0, 1.0), cv.vertex});
            }
            std::sort(s.points.begin(), s.points.end());
            s.points.erase(std::unique(s.points.begin(), s.points.end()), s.points.end());
            return s;
        };
        Side a = side(i1, 0, c.min1, c.max1), b = side(i2, 1, c.min2, c.max2);
        if (a.points.size() < 2 || b.points.size() < 2) {
            diags.warning(c.loc, "freeform-connect", "connection of \"" + c.surface1 + "\" and \"" + c.surface2 +
                                                         "\": the curves are not trim curves of their surfaces; ignored");
            continue;
        }
        // Shared parameters: the second side takes the first side's positions.
        for (const auto& [s, v] : b.points) {
            auto it = std::lower_bound(a.points.begin(), a.points.end(), std::make_pair(s - kSameParameter, 0u));
            if (it != a.points.end() && std::fabs(it->first - s) <= kSameParameter) set_position(*b.mesh, v, position(*a.mesh, it->second));
        }
        const Side a_before = a;
        insert_missing(a, b);
        insert_missing(b, a_before);
    }
}

}  // namespace mirage

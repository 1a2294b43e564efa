#include "engine/refine/trim.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include "engine/refine/approximation.h"
#include "engine/refine/basis_eval.h"
#include "engine/scene/triangulate.h"

namespace mirage {

namespace {

constexpr int64_t kMaxLoopPoints = int64_t(1) << 18;  // per surface, all loops together

const Basis* find_basis(const Object& o, const std::string& name) {
    for (const Basis& b : o.bases)
        if (b.name == name) return &b;
    return nullptr;
}

const Curve* find_curve(const Group& g, const std::string& name) {
    for (const Curve& c : g.curves)
        if (c.name == name) return &c;
    return nullptr;
}

double signed_area(const std::vector<double>& p) {
    double a = 0;
    const size_t n = p.size() / 2;
    for (size_t i = 0; i < n; ++i) {
        const size_t k = (i + 1) % n;
        a += p[2 * i] * p[2 * k + 1] - p[2 * k] * p[2 * i + 1];
    }
    return a / 2;
}

void reverse_loop(std::vector<double>& p) {
    const size_t n = p.size() / 2;
    for (size_t i = 0; i < n / 2; ++i) {
        std::swap(p[2 * i], p[2 * (n - 1 - i)]);
        std::swap(p[2 * i + 1], p[2 * (n - 1 - i) + 1]);
    }
}

// Steps of one curve segment [t0, t1] under the curve approximation.
int curve_steps(const ResolvedApproximation& r, const BasisDirection& d, const TensorEvaluator& e, double t0, double t1,
                const RefineView& view, const std::function<void(double, double, double*)>& point) {
    using M = ResolvedApproximation::Method;
    if (r.method == M::parametric)
        return static_cast<int>(std::clamp(std::ceil(r.u * d.degree - 1e-9), 1.0, double(kMaxLoopPoints)));
    if (r.method == M::regular_parametric) return 0;  // decided for the whole segment list
    // Adaptive: the first level whose chords meet the criteria.
    for (int level = r.min_subdivisions;; ++level) {
        const int n = 1 << level;
        if (level >= r.max_subdivisions) return n;
        bool ok_len = true, ok_dist = true, ok_angle = true;
        double prev[3] = {}, prevdir[2] = {}, uv0[2];
        e.eval(t0, 0, uv0, nullptr, nullptr);
        point(uv0[0], uv0[1], prev);
        double prevuv[2] = {uv0[0], uv0[1]};
        for (int k = 1; k <= n; ++k) {
            const double ta = t0 + (t1 - t0) * (k - 0.5) / n, tb = t0 + (t1 - t0) * k / n;
            double uvm[2], uvb[2], pm[3], pb[3];
            e.eval(ta, 0, uvm, nullptr, nullptr);
            e.eval(tb, 0, uvb, nullptr, nullptr);
            point(uvm[0], uvm[1], pm);
            point(uvb[0], uvb[1], pb);
            const double scale = r.view && view.available ? view.pixels_per_unit(pm[0], pm[1], pm[2]) : 1.0;
            const double len = std::sqrt((pb[0] - prev[0]) * (pb[0] - prev[0]) + (pb[1] - prev[1]) * (pb[1] - prev[1]) +
                                         (pb[2] - prev[2]) * (pb[2] - prev[2]));
            if (r.length > 0 && len * scale > r.length) ok_len = false;
            double mid[3], dev = 0;
            for (int a = 0; a < 3; ++a) mid[a] = (prev[a] + pb[a]) / 2, dev += (pm[a] - mid[a]) * (pm[a] - mid[a]);
            if (r.distance > 0 && std::sqrt(dev) * scale > r.distance) ok_dist = false;
            const double dir[2] = {uvb[0] - prevuv[0], uvb[1] - prevuv[1]};
            if (r.angle_degrees > 0 && k > 1) {
                const double dot = dir[0] * prevdir[0] + dir[1] * prevdir[1];
                const double crs = dir[0] * prevdir[1] - dir[1] * prevdir[0];
                if (std::atan2(std::fabs(crs), dot) * 180 / M_PI > r.angle_degrees) ok_angle = false;
            }
            std::copy(pb, pb + 3, prev);
            prevdir[0] = dir[0], prevdir[1] = dir[1];
            prevuv[0] = uvb[0], prevuv[1] = uvb[1];
        }
        const bool used_len = r.length > 0, used_dist = r.distance > 0, used_angle = r.angle_degrees > 0;
        const bool all = (!used_len || ok_len) && (!used_dist || ok_dist) && (!used_angle || ok_angle);
        const bool any = (used_len && ok_len) || (used_dist && ok_dist) || (used_angle && ok_angle);
        if (level >= r.min_subdivisions && (r.any ? any : all)) return n;
    }
}

// Appends the samples of `seg` (its first point too) to `out` as (u, v) pairs.
bool sample_segment(const Object& o, const Group& g, const Surface& s, const CurveSegment& seg, const RefineView& view,
                    const std::function<void(double, double, double*)>& point, std::vector<double>& out,
                    int64_t& budget, Diagnostics& diags, std::vector<double>* params = nullptr) {
    const Curve* c = find_curve(g, seg.curve);
    if (!c) {
        diags.error(s.loc, "freeform-trim", "surface \"" + s.name + "\" trims with curve \"" + seg.curve +
                                                "\", which this group does not define");
        return false;
    }
    const Basis* b = find_basis(o, c->basis);
    if (!b) {
        diags.error(c->loc, "undefined-basis", "curve \"" + c->name + "\" uses basis \"" + c->basis + "\", which this object does not define");
        return false;
    }
    BasisDirection d;
    std::string why;
    if (!make_direction(*b, c->rational, c->params, d, why)) {
        diags.error(c->loc, "freeform-params", "curve \"" + c->name + "\": " + why);
        return false;
    }
    if (c->points.size() != d.control_count) {
        diags.error(c->loc, "freeform-count", "curve \"" + c->name + "\" has " + std::to_string(c->points.size()) +
                                                  " control points; its basis and parameter list need " +
                                                  std::to_string(d.control_count));
        return false;
    }
    const uint32_t stride = g.layout.stride();
    std::vector<double> pts, weights;
    for (const ControlPoint& cp : c->points) {
        const size_t slot = size_t(cp.vertex) * stride;
        const uint32_t vi = slot < g.vertices.size() ? g.vertices[slot] : UINT32_MAX;
        if (vi >= g.vectors.size()) {
            diags.error(c->loc, "index-range", "curve \"" + c->name + "\" refers to a missing vertex or vector");
            return false;
        }
        pts.push_back(g.vectors[vi].x);
        pts.push_back(g.vectors[vi].y);
        weights.push_back(cp.weight);
        if (!std::isfinite(pts[pts.size() - 2]) || !std::isfinite(pts.back()) || !std::isfinite(cp.weight) ||
            (d.rational && cp.weight <= 0)) {
            diags.error(c->loc, "freeform-params", "curve \"" + c->name + "\" has a control point or weight that is not finite "
                                                   "(or a weight that is not positive)");
            return false;
        }
    }
    TensorEvaluator e(d, nullptr, 2, std::move(pts), weights);
    const double lo = d.domain_min(), hi = d.domain_max();
    const double t0 = std::clamp(seg.tmin, lo, hi), t1 = std::clamp(seg.tmax, lo, hi);
    if (!std::isfinite(seg.tmin) || !std::isfinite(seg.tmax)) {
        diags.error(s.loc, "freeform-trim", "surface \"" + s.name + "\": a trim curve range is not finite");
        return false;
    }
    ResolvedApproximation r;  // parametric 1
    const Approximation* a = approximation_for(g, "trim", s.name);
    if (!a) a = approximation_for(g, "curve", s.name);
    if (!a) a = approximation_for(g, "trim", c->name);
    if (!a) a = approximation_for(g, "curve", c->name);
    if (a) r = resolve_approximation(*a, diags);
    // The parameters to sample: every segment boundary between t0 and t1 plus steps inside each.
    const double lo_t = std::min(t0, t1), hi_t = std::max(t0, t1);
    std::vector<double> ts;
    if (r.method == ResolvedApproximation::Method::regular_parametric) {
        const int n = static_cast<int>(std::clamp(std::ceil(r.u - 1e-9), 1.0, double(kMaxLoopPoints)));
        for (int k = 0; k < n; ++k) ts.push_back(lo_t + (hi_t - lo_t) * k / n);
    } else {
        for (size_t k = d.segment_at(lo_t); k < d.segments.size(); ++k) {
            const double a0 = std::max(lo_t, d.segments[k].t0), a1 = std::min(hi_t, d.segments[k].t1);
            if (a1 <= a0) {
                if (d.segments[k].t0 >= hi_t) break;
                continue;
            }
            const int n = curve_steps(r, d, e, a0, a1, view, point);
            for (int q = 0; q < n; ++q) ts.push_back(a0 + (a1 - a0) * q / n);
            if (static_cast<int64_t>(ts.size()) > budget) break;
        }
        if (ts.empty()) ts.push_back(lo_t);
    }
    if (static_cast<int64_t>(ts.size()) > budget) {
        diags.error(s.loc, "freeform-limit", "surface \"" + s.name + "\": its trim curves need more than " +
                                                 std::to_string(kMaxLoopPoints) + " points");
        return false;
    }
    budget -= static_cast<int64_t>(ts.size());
    ts.push_back(hi_t);  // the end, dropped below as the next segment's start (or the loop's)
    if (t0 > t1) std::reverse(ts.begin(), ts.end());
    if (params) {  // every sample, the end too
        for (double t : ts) {
            double uv[2];
            e.eval(t, 0, uv, nullptr, nullptr);
            out.push_back(uv[0]);
            out.push_back(uv[1]);
            params->push_back(t);
        }
        return true;
    }
    for (size_t k = 0; k + 1 < ts.size(); ++k) {
        double uv[2];
        e.eval(ts[k], 0, uv, nullptr, nullptr);
        out.push_back(uv[0]);
        out.push_back(uv[1]);
    }
    if (ts.size() == 1 || (ts.size() == 2 && ts[0] == ts[1])) {
        double uv[2];
        e.eval(ts.back(), 0, uv, nullptr, nullptr);
        out.push_back(uv[0]);
        out.push_back(uv[1]);
    }
    return true;
}

// Removes consecutive (and last-to-first) repeated points.
void dedupe(std::vector<double>& p) {
    std::vector<double> q;
    const size_t n = p.size() / 2;
    for (size_t i = 0; i < n; ++i) {
        if (!q.empty() && q[q.size() - 2] == p[2 * i] && q.back() == p[2 * i + 1]) continue;
        q.push_back(p[2 * i]);
        q.push_back(p[2 * i + 1]);
    }
    while (q.size() >= 4 && q[0] == q[q.size() - 2] && q[1] == q.back()) q.resize(q.size() - 2);
    p.swap(q);
}

int winding(const TrimRegion& r, double u, double v) {
    int w = r.holes_only ? 1 : 0;
    for (const std::vector<double>& l : r.loops) {
        const size_t n = l.size() / 2;
        for (size_t i = 0; i < n; ++i) {
            const size_t k = (i + 1) % n;
            const double au = l[2 * i], av = l[2 * i + 1], bu = l[2 * k], bv = l[2 * k + 1];
            const bool up = av <= v && bv > v, down = bv <= v && av > v;
            if (!up && !down) continue;
            const double x = au + (v - av) / (bv - av) * (bu - au);
            if (x > u) w += up ? 1 : -1;
        }
    }
    return w;
}

// A cell's border point, at perimeter position s (0..4 counter-clockwise from the corner
// (u0, v0), one unit per side): a corner or midpoint (kind 0), where a loop piece enters the
// cell (1) or leaves it (2).
struct BorderPoint {
    double s;
    uint32_t id;
    int kind;
};

struct CellScratch {
    std::vector<BorderPoint> border;
    std::vector<std::pair<uint32_t, uint32_t>> edges;  // the loop pieces inside the cell, directed
    std::vector<std::vector<uint32_t>> loops;
    TriangulateScratch tri;
    std::vector<Vec3f> pts;
    std::vector<uint32_t> loop_ends, local, ids;
};

// A cell crossed by loop pieces (cs.edges, cs.border: its corners, midpoints and the pieces'
// border points) becomes the polygons bounded by the pieces and the stretches of its border
// inside the region, triangulated. `corner_inside`: for pieces that never reach the border (a
// loop wholly inside the cell), whether the border itself is inside. False when the pieces do
// not chain into loops (loops crossing each other); nothing is emitted then.
template <class UvOf>
bool clip_crossed_cell(double u0, double v0, double u1, double v1, bool crossed_border, bool corner_inside,
                       const UvOf& uv_of, CellScratch& cs, std::vector<uint32_t>& out) {
    std::vector<BorderPoint>& border = cs.border;
    std::stable_sort(border.begin(), border.end(), [](const BorderPoint& x, const BorderPoint& y) {
        return x.s < y.s || (x.s == y.s && x.kind < y.kind);
    });
    // Directed edges: the pieces, then the border stretches inside the region.
    std::vector<std::pair<uint32_t, uint32_t>>& edges = cs.edges;
    const size_t nb = border.size();
    if (crossed_border) {
        size_t start = 0;
        while (border[start].kind == 0) ++start;
        bool inside = border[start].kind == 2;
        for (size_t q = 1; q <= nb; ++q) {
            const BorderPoint& a = border[(start + q - 1) % nb];
            const BorderPoint& b = border[(start + q) % nb];
            if (inside) edges.push_back({a.id, b.id});
            if (b.kind == 1) inside = false;
            else if (b.kind == 2) inside = true;
        }
    } else if (corner_inside) {
        for (size_t q = 0; q < nb; ++q) edges.push_back({border[q].id, border[(q + 1) % nb].id});
    }
    // Chain the edges into loops.
    std::vector<std::vector<uint32_t>>& loops = cs.loops;
    loops.clear();
    std::vector<bool> used(edges.size(), false);
    for (size_t e0 = 0; e0 < edges.size(); ++e0) {
        if (used[e0]) continue;
        std::vector<uint32_t> loop;
        size_t e = e0;
        for (size_t guard = 0; guard <= edges.size(); ++guard) {
            used[e] = true;
            loop.push_back(edges[e].first);
            const uint32_t to = edges[e].second;
            if (to == edges[e0].first) break;
            size_t f = edges.size();
            for (size_t q = 0; q < edges.size(); ++q)
                if (!used[q] && edges[q].first == to) {
                    f = q;
                    break;
                }
            if (f == edges.size()) return false;
            e = f;
        }
        loops.push_back(std::move(loop));
    }
    // Outer loops (counter-clockwise) with the holes inside them, triangulated.
    auto area = [&](const std::vector<uint32_t>& l) {
        double a = 0;
        for (size_t q = 0; q < l.size(); ++q) {
            double au, av, bu, bv;
            uv_of(l[q], au, av);
            uv_of(l[(q + 1) % l.size()], bu, bv);
            a += au * bv - bu * av;
        }
        return a;
    };
    auto contains = [&](const std::vector<uint32_t>& l, double u, double v) {
        bool in = false;
        for (size_t q = 0, r = l.size() - 1; q < l.size(); r = q++) {
            double au, av, bu, bv;
            uv_of(l[q], au, av);
            uv_of(l[r], bu, bv);
            if ((av > v) != (bv > v) && u < (bu - au) * (v - av) / (bv - av) + au) in = !in;
        }
        return in;
    };
    std::vector<int> owner(loops.size(), -1);
    for (size_t h = 0; h < loops.size(); ++h) {
        if (area(loops[h]) >= 0) continue;
        double hu, hv;
        uv_of(loops[h][0], hu, hv);
        for (size_t q = 0; q < loops.size(); ++q)
            if (area(loops[q]) > 0 && contains(loops[q], hu, hv)) owner[h] = static_cast<int>(q);
    }
    for (size_t q = 0; q < loops.size(); ++q) {
        if (area(loops[q]) <= 0) continue;
        cs.pts.clear();
        cs.loop_ends.clear();
        cs.local.clear();
        cs.ids.clear();
        auto add_loop = [&](const std::vector<uint32_t>& l) {
            for (uint32_t id : l) {
                double u, v;
                uv_of(id, u, v);
                cs.pts.push_back({static_cast<float>((u - u0) / (u1 - u0)), static_cast<float>((v - v0) / (v1 - v0)), 0});
                cs.ids.push_back(id);
            }
            cs.loop_ends.push_back(static_cast<uint32_t>(cs.pts.size()));
        };
        add_loop(loops[q]);
        for (size_t h = 0; h < loops.size(); ++h)
            if (owner[h] == static_cast<int>(q)) add_loop(loops[h]);
        triangulate(cs.pts, cs.loop_ends, cs.tri, cs.local);
        for (uint32_t x : cs.local) out.push_back(cs.ids[x]);
    }
    return true;
}

// The region with no loop vertex exactly on a cell side: those on the outer border of
// [u0, u1] x [v0, v1] go just outside it, all others move by a fixed tiny offset (exact hits of
// interior sides become improbable).
TrimRegion offset_loops(const TrimRegion& in, double u0, double u1, double v0, double v1) {
    TrimRegion region = in;
    const double eu = 1e-9 * (u1 - u0), ev = 1e-9 * (v1 - v0);
    for (std::vector<double>& l : region.loops)
        for (size_t k = 0; k < l.size(); k += 2) {
            double& u = l[k];
            double& v = l[k + 1];
            if (std::fabs(u - u0) <= eu) u = u0 - 100 * eu;
            else if (std::fabs(u - u1) <= eu) u = u1 + 100 * eu;
            else u += 0.314159265 * eu;
            if (std::fabs(v - v0) <= ev) v = v0 - 100 * ev;
            else if (std::fabs(v - v1) <= ev) v = v1 + 100 * ev;
            else v += 0.271828183 * ev;
        }
    return region;
}

}  // namespace

bool trim_inside(const TrimRegion& region, double u, double v) { return winding(region, u, v) != 0; }

bool sample_trim_curve(const Object& o, const Group& g, const Surface& s, const CurveSegment& seg,
                       const RefineView& view, const std::function<void(double, double, double*)>& point,
                       std::vector<double>& uv, std::vector<double>& t, Diagnostics& diags) {
    int64_t budget = kMaxLoopPoints;
    return sample_segment(o, g, s, seg, view, point, uv, budget, diags, &t);
}

bool build_trim_region(const Object& o, const Group& g, const Surface& s, const RefineView& view,
                       const std::function<void(double, double, double*)>& point, TrimRegion& out, Diagnostics& diags) {
    out = TrimRegion{};
    bool any_trim = false;
    int64_t budget = kMaxLoopPoints;
    for (const TrimLoop& loop : s.loops) {
        if (loop.kind == TrimKind::special) {
            const uint32_t stride = g.layout.stride();
            for (const Special& sp : loop.specials) {
                const size_t slot = size_t(sp.vertex) * stride;
                const uint32_t vi = slot < g.vertices.size() ? g.vertices[slot] : UINT32_MAX;
                if (vi >= g.vectors.size() || !std::isfinite(g.vectors[vi].x) || !std::isfinite(g.vectors[vi].y)) {
                    diags.error(s.loc, "freeform-trim", "surface \"" + s.name + "\" has a special point without a finite vector");
                    return false;
                }
                out.specials.push_back(g.vectors[vi].x);
                out.specials.push_back(g.vectors[vi].y);
            }
            // Special curves, sampled like trim curves (open polylines).
            for (const CurveSegment& seg : loop.curves) {
                std::vector<double> uv, ts;
                if (!sample_segment(o, g, s, seg, view, point, uv, budget, diags, &ts)) return false;
                if (!std::all_of(uv.begin(), uv.end(), [](double x) { return std::isfinite(x); })) {
                    diags.error(s.loc, "freeform-trim", "surface \"" + s.name + "\" has a special curve with points that are not finite");
                    return false;
                }
                if (uv.size() >= 4) out.special_curves.push_back(std::move(uv));
            }
            continue;
        }
        std::vector<double> p;
        for (const CurveSegment& seg : loop.curves)
            if (!sample_segment(o, g, s, seg, view, point, p, budget, diags)) return false;
        dedupe(p);
        if (p.size() < 6 || signed_area(p) == 0) {
            diags.warning(s.loc, "freeform-trim", "surface \"" + s.name + "\" has a trim or hole loop without area; ignored");
            continue;
        }
        const bool ccw = signed_area(p) > 0;
        if (ccw != (loop.kind == TrimKind::trim)) reverse_loop(p);
        any_trim |= loop.kind == TrimKind::trim;
        out.loops.push_back(std::move(p));
    }
    out.holes_only = !any_trim && !out.loops.empty();
    // Trim points are finite, or the clipping would mis-sort them.
    for (const std::vector<double>& l : out.loops)
        if (!std::all_of(l.begin(), l.end(), [](double x) { return std::isfinite(x); })) {
            diags.error(s.loc, "freeform-trim", "surface \"" + s.name + "\" has a trim or hole curve with points that are not finite");
            return false;
        }
    return true;
}

void clip_grid(const std::vector<double>& U, const std::vector<double>& V, const TrimRegion& region_in, ClippedGrid& out) {
    out.extra_uv.clear();
    out.triangles.clear();
    const uint32_t NU = static_cast<uint32_t>(U.size()), NV = static_cast<uint32_t>(V.size());
    if (NU < 2 || NV < 2) return;
    auto grid_id = [&](uint32_t i, uint32_t j) { return j * NU + i; };
    const uint32_t base = NU * NV;
    auto cell_of = [](const std::vector<double>& L, double x) -> int64_t {
        if (!(x > L.front() && x < L.back())) return -1;
        return static_cast<int64_t>(std::upper_bound(L.begin(), L.end(), x) - L.begin()) - 1;
    };
    // Special points by cell (the first of a cell is used).
    std::vector<std::pair<uint64_t, uint32_t>> special_cells;
    for (size_t k = 0; k + 1 < region_in.specials.size(); k += 2) {
        const int64_t ci = cell_of(U, region_in.specials[k]), cj = cell_of(V, region_in.specials[k + 1]);
        if (ci >= 0 && cj >= 0) special_cells.push_back({uint64_t(cj) * (NU - 1) + uint64_t(ci), static_cast<uint32_t>(k / 2)});
    }
    std::sort(special_cells.begin(), special_cells.end());
    auto full_cell = [&](uint32_t i, uint32_t j) {
        const uint32_t a = grid_id(i, j), b = grid_id(i + 1, j), c = grid_id(i + 1, j + 1), d = grid_id(i, j + 1);
        const uint64_t cell = uint64_t(j) * (NU - 1) + i;
        auto it = std::lower_bound(special_cells.begin(), special_cells.end(), std::make_pair(cell, 0u));
        if (it == special_cells.end() || it->first != cell) {
            out.triangles.insert(out.triangles.end(), {a, b, c, a, c, d});
            return;
        }
        ++out.specials_placed;
        out.extra_uv.push_back(region_in.specials[2 * it->second]);
        out.extra_uv.push_back(region_in.specials[2 * it->second + 1]);
        const uint32_t p = base + static_cast<uint32_t>(out.extra_uv.size() / 2 - 1);
        out.triangles.insert(out.triangles.end(), {a, b, p, b, c, p, c, d, p, d, a, p});
    };
    if (region_in.empty()) {
        for (uint32_t j = 0; j + 1 < NV; ++j)
            for (uint32_t i = 0; i + 1 < NU; ++i) full_cell(i, j);
        return;
    }
    // No loop vertex exactly on a grid line: those on the outer border go just outside it, all
    // move by a fixed tiny offset (exact hits of interior lines become improbable).
    const TrimRegion region = offset_loops(region_in, U.front(), U.back(), V.front(), V.back());
    auto new_point = [&](double u, double v) {
        out.extra_uv.push_back(u);
        out.extra_uv.push_back(v);
        return base + static_cast<uint32_t>(out.extra_uv.size() / 2 - 1);
    };
    auto uv_of = [&](uint32_t id, double& u, double& v) {
        if (id < base) u = U[id % NU], v = V[id / NU];
        else u = out.extra_uv[2 * (id - base)], v = out.extra_uv[2 * (id - base) + 1];
    };
    // Pieces: loop edges split at grid lines, each inside one cell.
    struct Piece {
        uint32_t a, b;
        int8_t a_line, b_line;  // -1 interior, 0 vertical line, 1 horizontal line
        uint32_t a_index, b_index;  // the line's index
    };
    std::vector<std::pair<uint64_t, uint32_t>> cell_pieces;  // (cell, piece), sorted by cell below
    std::vector<Piece> pieces;
    struct Cross {
        double lambda;
        int8_t line;
        uint32_t index;
    };
    std::vector<Cross> cross;
    for (const std::vector<double>& l : region.loops) {
        const size_t n = l.size() / 2;
        std::vector<uint32_t> ids(n);
        for (size_t k = 0; k < n; ++k) ids[k] = new_point(l[2 * k], l[2 * k + 1]);
        for (size_t k = 0; k < n; ++k) {
            const size_t k2 = (k + 1) % n;
            const double au = l[2 * k], av = l[2 * k + 1], bu = l[2 * k2], bv = l[2 * k2 + 1];
            cross.clear();
            const double ulo = std::min(au, bu), uhi = std::max(au, bu), vlo = std::min(av, bv), vhi = std::max(av, bv);
            for (auto it = std::upper_bound(U.begin(), U.end(), ulo); it != U.end() && *it < uhi; ++it)
                cross.push_back({(*it - au) / (bu - au), 0, static_cast<uint32_t>(it - U.begin())});
            for (auto it = std::upper_bound(V.begin(), V.end(), vlo); it != V.end() && *it < vhi; ++it)
                cross.push_back({(*it - av) / (bv - av), 1, static_cast<uint32_t>(it - V.begin())});
            std::sort(cross.begin(), cross.end(), [](const Cross& x, const Cross& y) { return x.lambda < y.lambda; });
            uint32_t prev = ids[k];
            int8_t prev_line = -1;
            uint32_t prev_index = 0;
            double pu = au, pv = av;
            auto emit = [&](uint32_t to, int8_t to_line, uint32_t to_index, double tu, double tv) {
                const int64_t ci = cell_of(U, (pu + tu) / 2), cj = cell_of(V, (pv + tv) / 2);
                if (ci >= 0 && cj >= 0) {
                    cell_pieces.push_back({uint64_t(cj) * (NU - 1) + uint64_t(ci), static_cast<uint32_t>(pieces.size())});
                    pieces.push_back({prev, to, prev_line, to_line, prev_index, to_index});
                }
                prev = to, prev_line = to_line, prev_index = to_index, pu = tu, pv = tv;
            };
            for (const Cross& c : cross) {
                double cu, cv;
                if (c.line == 0) cu = U[c.index], cv = av + c.lambda * (bv - av);
                else cu = au + c.lambda * (bu - au), cv = V[c.index];
                emit(new_point(cu, cv), c.line, c.index, cu, cv);
            }
            emit(ids[k2], -1, 0, bu, bv);
        }
    }
    std::sort(cell_pieces.begin(), cell_pieces.end());
    size_t next_piece = 0;
    std::vector<uint32_t> cp;
    // Cell status along each row: winding number at the cell centres, by one sweep per row.
    std::vector<std::pair<double, int>> xs;
    CellScratch cs;
    for (uint32_t j = 0; j + 1 < NV; ++j) {
        const double vc = (V[j] + V[j + 1]) / 2;
        xs.clear();
        int w0 = region.holes_only ? 1 : 0;
        for (const std::vector<double>& l : region.loops) {
            const size_t n = l.size() / 2;
            for (size_t k = 0; k < n; ++k) {
                const size_t k2 = (k + 1) % n;
                const double au = l[2 * k], av = l[2 * k + 1], bu = l[2 * k2], bv = l[2 * k2 + 1];
                const bool up = av <= vc && bv > vc, down = bv <= vc && av > vc;
                if (up || down) xs.push_back({au + (vc - av) / (bv - av) * (bu - au), up ? 1 : -1});
            }
        }
        std::sort(xs.begin(), xs.end());
        // winding(u) = w0 + sum of signs of crossings right of u.
        int w = w0;
        for (const auto& x : xs) w += x.second;
        size_t next = 0;
        for (uint32_t i = 0; i + 1 < NU; ++i) {
            const double uc = (U[i] + U[i + 1]) / 2;
            while (next < xs.size() && xs[next].first <= uc) w -= xs[next++].second;
            const uint64_t cell = uint64_t(j) * (NU - 1) + i;
            cp.clear();
            while (next_piece < cell_pieces.size() && cell_pieces[next_piece].first == cell)
                cp.push_back(cell_pieces[next_piece++].second);
            if (cp.empty()) {
                if (w != 0) full_cell(i, j);
                continue;
            }
            // A crossed cell: its border points in counter-clockwise order, with the pieces.
            const double u0 = U[i], u1 = U[i + 1], v0 = V[j], v1 = V[j + 1];
            cs.border = {{0, grid_id(i, j), 0}, {1, grid_id(i + 1, j), 0}, {2, grid_id(i + 1, j + 1), 0},
                         {3, grid_id(i, j + 1), 0}};
            auto perimeter = [&](uint32_t id, int8_t line, uint32_t index) {
                double u, v;
                uv_of(id, u, v);
                if (line == 0) return index == i ? 3 + (v1 - v) / (v1 - v0) : 1 + (v - v0) / (v1 - v0);
                return index == j ? (u - u0) / (u1 - u0) : 2 + (u1 - u) / (u1 - u0);
            };
            bool crossed_border = false;
            cs.edges.clear();
            for (uint32_t pi : cp) {
                const Piece& p = pieces[pi];
                if (p.a_line >= 0) cs.border.push_back({perimeter(p.a, p.a_line, p.a_index), p.a, 1}), crossed_border = true;
                if (p.b_line >= 0) cs.border.push_back({perimeter(p.b, p.b_line, p.b_index), p.b, 2}), crossed_border = true;
                cs.edges.push_back({p.a, p.b});
            }
            const bool corner_inside = !crossed_border && winding(region, u0, v0) != 0;
            if (!clip_crossed_cell(u0, v0, u1, v1, crossed_border, corner_inside, uv_of, cs, out.triangles) && w != 0)
                full_cell(i, j);  // inconsistent loops (crossing each other): keep or drop the cell whole
        }
    }
}

void clip_cells(const std::vector<double>& point_uv, const std::vector<ClipCell>& cells, const TrimRegion& region_in,
                ClippedGrid& out) {
    out.extra_uv.clear();
    out.triangles.clear();
    if (cells.empty()) return;
    const uint32_t base = static_cast<uint32_t>(point_uv.size() / 2);
    double ulo = cells[0].u0, uhi = cells[0].u1, vlo = cells[0].v0, vhi = cells[0].v1;
    for (const ClipCell& c : cells)
        ulo = std::min(ulo, c.u0), uhi = std::max(uhi, c.u1), vlo = std::min(vlo, c.v0), vhi = std::max(vhi, c.v1);
    auto uv_of = [&](uint32_t id, double& u, double& v) {
        if (id < base) u = point_uv[2 * size_t(id)], v = point_uv[2 * size_t(id) + 1];
        else u = out.extra_uv[2 * size_t(id - base)], v = out.extra_uv[2 * size_t(id - base) + 1];
    };
    auto new_point = [&](double u, double v) {
        out.extra_uv.push_back(u);
        out.extra_uv.push_back(v);
        return base + static_cast<uint32_t>(out.extra_uv.size() / 2 - 1);
    };
    // Buckets of cells over the range, for the specials and the loop edges.
    const int64_t B = std::clamp<int64_t>(static_cast<int64_t>(std::sqrt(double(cells.size()))), 1, 512);
    auto bucket = [&](double x, double lo, double hi) {
        return std::clamp<int64_t>(static_cast<int64_t>((x - lo) / (hi - lo) * double(B)), 0, B - 1);
    };
    std::vector<std::vector<uint32_t>> buckets(size_t(B * B));
    for (uint32_t k = 0; k < cells.size(); ++k) {
        const ClipCell& c = cells[k];
        for (int64_t j = bucket(c.v0, vlo, vhi); j <= bucket(c.v1, vlo, vhi); ++j)
            for (int64_t i = bucket(c.u0, ulo, uhi); i <= bucket(c.u1, ulo, uhi); ++i) buckets[size_t(j * B + i)].push_back(k);
    }
    // The first special point strictly inside each cell.
    std::vector<uint32_t> special(cells.size(), kNoPoint);
    for (size_t k = 0; k + 1 < region_in.specials.size(); k += 2) {
        const double u = region_in.specials[k], v = region_in.specials[k + 1];
        if (!(u > ulo && u < uhi && v > vlo && v < vhi)) continue;
        for (uint32_t c : buckets[size_t(bucket(v, vlo, vhi) * B + bucket(u, ulo, uhi))]) {
            const ClipCell& x = cells[c];
            if (u > x.u0 && u < x.u1 && v > x.v0 && v < x.v1 && special[c] == kNoPoint) special[c] = static_cast<uint32_t>(k / 2);
        }
    }
    std::vector<uint32_t> ring;
    auto full_cell = [&](uint32_t k) {
        const ClipCell& c = cells[k];
        ring.clear();
        int first_mid = -1;
        for (int q = 0; q < 4; ++q) {
            ring.push_back(c.corner[q]);
            if (c.mid[q] != kNoPoint) {
                if (first_mid < 0) first_mid = static_cast<int>(ring.size());
                ring.push_back(c.mid[q]);
            }
        }
        const size_t n = ring.size();
        if (special[k] != kNoPoint) {
            ++out.specials_placed;
            const uint32_t p = new_point(region_in.specials[2 * size_t(special[k])], region_in.specials[2 * size_t(special[k]) + 1]);
            for (size_t q = 0; q < n; ++q) out.triangles.insert(out.triangles.end(), {ring[q], ring[(q + 1) % n], p});
            return;
        }
        // From a midpoint: no triangle has three points on one side.
        const size_t f = first_mid < 0 ? 0 : size_t(first_mid);
        for (size_t q = 1; q + 1 < n; ++q) out.triangles.insert(out.triangles.end(), {ring[f], ring[(f + q) % n], ring[(f + q + 1) % n]});
    };
    if (region_in.empty()) {
        for (uint32_t k = 0; k < cells.size(); ++k) full_cell(k);
        return;
    }
    const TrimRegion region = offset_loops(region_in, ulo, uhi, vlo, vhi);
    // Pieces: the loop edges clipped to each cell they cross. A crossing of side line u = X is
    // computed from X and the edge alone (both cells beside the side get the same point) and
    // numbered once per edge and line.
    struct Piece {
        uint32_t a, b;
        int8_t a_side, b_side;  // -1 a loop point inside the cell; else 0 bottom, 1 right, 2 top, 3 left
    };
    std::vector<std::pair<uint32_t, uint32_t>> cell_pieces;  // (cell, piece)
    std::vector<Piece> pieces;
    std::vector<uint32_t> seen(cells.size(), UINT32_MAX), candidates;
    std::unordered_map<uint64_t, uint32_t> crossing_u, crossing_v;  // by the line's coordinate
    // Loop edges by the v buckets they span, for the winding number of uncrossed cells.
    std::vector<std::vector<std::array<double, 4>>> rows(static_cast<size_t>(B));
    uint32_t edge_serial = 0;
    for (const std::vector<double>& l : region.loops) {
        const size_t n = l.size() / 2;
        std::vector<uint32_t> ids(n);
        for (size_t k = 0; k < n; ++k) ids[k] = new_point(l[2 * k], l[2 * k + 1]);
        for (size_t k = 0; k < n; ++k, ++edge_serial) {
            const size_t k2 = (k + 1) % n;
            const double au = l[2 * k], av = l[2 * k + 1], bu = l[2 * k2], bv = l[2 * k2 + 1];
            const double du = bu - au, dv = bv - av;
            for (int64_t j = bucket(std::min(av, bv), vlo, vhi); j <= bucket(std::max(av, bv), vlo, vhi); ++j)
                rows[size_t(j)].push_back({au, av, bu, bv});
            candidates.clear();
            for (int64_t j = bucket(std::min(av, bv), vlo, vhi); j <= bucket(std::max(av, bv), vlo, vhi); ++j)
                for (int64_t i = bucket(std::min(au, bu), ulo, uhi); i <= bucket(std::max(au, bu), ulo, uhi); ++i)
                    for (uint32_t c : buckets[size_t(j * B + i)])
                        if (seen[c] != edge_serial) seen[c] = edge_serial, candidates.push_back(c);
            std::sort(candidates.begin(), candidates.end());
            crossing_u.clear();
            crossing_v.clear();
            auto crossing = [&](int side, const ClipCell& c) {
                // Sides 1, 3: the line u = c.u1 / c.u0; sides 0, 2: v = c.v0 / c.v1.
                const bool vertical = side == 1 || side == 3;
                const double x = side == 0 ? c.v0 : side == 1 ? c.u1 : side == 2 ? c.v1 : c.u0;
                const double lambda = vertical ? (x - au) / du : (x - av) / dv;
                uint64_t bits;
                std::memcpy(&bits, &x, sizeof bits);
                std::unordered_map<uint64_t, uint32_t>& known = vertical ? crossing_u : crossing_v;
                const auto it = known.find(bits);
                if (it != known.end()) return it->second;
                const uint32_t id = vertical ? new_point(x, av + lambda * dv) : new_point(au + lambda * du, x);
                known.emplace(bits, id);
                return id;
            };
            for (uint32_t ci : candidates) {
                const ClipCell& c = cells[ci];
                double lin = 0, lout = 1;
                int in_side = -1, out_side = -1;
                auto bound = [&](double d, double a, double lo, double hi, int lo_side, int hi_side) {
                    if (d == 0) {
                        if (!(a > lo && a < hi)) lin = 2;  // parallel and outside
                        return;
                    }
                    const double t_lo = (lo - a) / d, t_hi = (hi - a) / d;
                    const double t_in = d > 0 ? t_lo : t_hi, t_out = d > 0 ? t_hi : t_lo;
                    if (t_in > lin) lin = t_in, in_side = d > 0 ? lo_side : hi_side;
                    if (t_out < lout) lout = t_out, out_side = d > 0 ? hi_side : lo_side;
                };
                bound(du, au, c.u0, c.u1, 3, 1);
                bound(dv, av, c.v0, c.v1, 0, 2);
                if (!(lin < lout)) continue;
                const uint32_t a = in_side < 0 ? ids[k] : crossing(in_side, c);
                const uint32_t b = out_side < 0 ? ids[k2] : crossing(out_side, c);
                if (a == b) continue;  // through a corner
                cell_pieces.push_back({ci, static_cast<uint32_t>(pieces.size())});
                pieces.push_back({a, b, static_cast<int8_t>(in_side), static_cast<int8_t>(out_side)});
            }
        }
    }
    std::sort(cell_pieces.begin(), cell_pieces.end());
    const int w0 = region.holes_only ? 1 : 0;
    auto winding_at = [&](double u, double v) {
        int w = w0;
        for (const std::array<double, 4>& e : rows[size_t(bucket(v, vlo, vhi))]) {
            const bool up = e[1] <= v && e[3] > v, down = e[3] <= v && e[1] > v;
            if (!up && !down) continue;
            if (e[0] + (v - e[1]) / (e[3] - e[1]) * (e[2] - e[0]) > u) w += up ? 1 : -1;
        }
        return w;
    };
    CellScratch cs;
    size_t next_piece = 0;
    for (uint32_t k = 0; k < cells.size(); ++k) {
        const ClipCell& c = cells[k];
        const size_t first = next_piece;
        while (next_piece < cell_pieces.size() && cell_pieces[next_piece].first == k) ++next_piece;
        if (first == next_piece) {
            if (winding_at((c.u0 + c.u1) / 2, (c.v0 + c.v1) / 2) != 0) full_cell(k);
            continue;
        }
        cs.border.clear();
        for (int q = 0; q < 4; ++q) {
            cs.border.push_back({double(q), c.corner[q], 0});
            if (c.mid[q] != kNoPoint) cs.border.push_back({q + 0.5, c.mid[q], 0});
        }
        auto perimeter = [&](uint32_t id, int side) {
            double u, v;
            uv_of(id, u, v);
            switch (side) {
                case 0: return (u - c.u0) / (c.u1 - c.u0);
                case 1: return 1 + (v - c.v0) / (c.v1 - c.v0);
                case 2: return 2 + (c.u1 - u) / (c.u1 - c.u0);
                default: return 3 + (c.v1 - v) / (c.v1 - c.v0);
            }
        };
        bool crossed_border = false;
        cs.edges.clear();
        for (size_t q = first; q < next_piece; ++q) {
            const Piece& p = pieces[cell_pieces[q].second];
            if (p.a_side >= 0) cs.border.push_back({perimeter(p.a, p.a_side), p.a, 1}), crossed_border = true;
            if (p.b_side >= 0) cs.border.push_back({perimeter(p.b, p.b_side), p.b, 2}), crossed_border = true;
            cs.edges.push_back({p.a, p.b});
        }
        const bool corner_inside = !crossed_border && winding_at(c.u0, c.v0) != 0;
        if (!clip_crossed_cell(c.u0, c.v0, c.u1, c.v1, crossed_border, corner_inside, uv_of, cs, out.triangles) &&
            winding_at((c.u0 + c.u1) / 2, (c.v0 + c.v1) / 2) != 0)
            full_cell(k);
    }
}

bool trim_loops_cross(const TrimRegion& region, double* u, double* v) {
    struct Edge {
        double ax, ay, bx, by;
        uint32_t loop, index, count;  // count: the loop's edges
        double lo() const { return std::min(ax, bx); }
        double hi() const { return std::max(ax, bx); }
    };
    std::vector<Edge> edges;
    for (size_t l = 0; l < region.loops.size(); ++l) {
        const std::vector<double>& p = region.loops[l];
        const size_t n = p.size() / 2;
        for (size_t i = 0; i < n; ++i) {
            const size_t j = (i + 1) % n;
            edges.push_back({p[2 * i], p[2 * i + 1], p[2 * j], p[2 * j + 1], uint32_t(l), uint32_t(i), uint32_t(n)});
        }
    }
    std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.lo() < b.lo(); });
    auto orient = [](double ax, double ay, double bx, double by, double cx, double cy) {
        const double d = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
        return d > 0 ? 1 : d < 0 ? -1 : 0;
    };
    auto on_segment = [](const Edge& e, double x, double y) {
        return std::min(e.ax, e.bx) <= x && x <= std::max(e.ax, e.bx) && std::min(e.ay, e.by) <= y && y <= std::max(e.ay, e.by);
    };
    constexpr uint64_t kMaxPairs = uint64_t(1) << 26;  // a sweep over x; pathological loops stop here
    uint64_t pairs = 0;
    for (size_t i = 0; i < edges.size(); ++i) {
        const Edge& e = edges[i];
        for (size_t k = i + 1; k < edges.size() && edges[k].lo() <= e.hi(); ++k) {
            if (++pairs > kMaxPairs) return false;
            const Edge& f = edges[k];
            if (std::max(e.ay, e.by) < std::min(f.ay, f.by) || std::max(f.ay, f.by) < std::min(e.ay, e.by)) continue;
            if (e.loop == f.loop) {
                const uint32_t d = e.index > f.index ? e.index - f.index : f.index - e.index;
                if (d == 1 || d + 1 == e.count) continue;  // neighbours: they share a point
            }
            const int o1 = orient(e.ax, e.ay, e.bx, e.by, f.ax, f.ay), o2 = orient(e.ax, e.ay, e.bx, e.by, f.bx, f.by);
            const int o3 = orient(f.ax, f.ay, f.bx, f.by, e.ax, e.ay), o4 = orient(f.ax, f.ay, f.bx, f.by, e.bx, e.by);
            bool meet = o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0;
            double x = 0, y = 0;
            if (meet && o1 != 0 && o2 != 0) {
                // A proper crossing, on f where its end points' signed distances to e's line balance.
                const double da = (e.bx - e.ax) * (f.ay - e.ay) - (e.by - e.ay) * (f.ax - e.ax);
                const double db = (e.bx - e.ax) * (f.by - e.ay) - (e.by - e.ay) * (f.bx - e.ax);
                const double t = da / (da - db);
                x = f.ax + t * (f.bx - f.ax);
                y = f.ay + t * (f.by - f.ay);
            } else if (o1 == 0 && on_segment(e, f.ax, f.ay)) {
                meet = true, x = f.ax, y = f.ay;
            } else if (o2 == 0 && on_segment(e, f.bx, f.by)) {
                meet = true, x = f.bx, y = f.by;
            } else if (o3 == 0 && on_segment(f, e.ax, e.ay)) {
                meet = true, x = e.ax, y = e.ay;
            } else if (o4 == 0 && on_segment(f, e.bx, e.by)) {
                meet = true, x = e.bx, y = e.by;
            } else {
                meet = false;
            }
            if (!meet) continue;
            if (u) *u = x;
            if (v) *v = y;
            return true;
        }
    }
    return false;
}

}  // namespace mirage

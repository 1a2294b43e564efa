#include "engine/refine/trim.h"

#include <algorithm>
#include <cmath>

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
            continue;  // special curves: not inserted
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
    TrimRegion region = region_in;
    const double W = U.back() - U.front(), H = V.back() - V.front();
    const double eu = 1e-9 * W, ev = 1e-9 * H;
    for (std::vector<double>& l : region.loops)
        for (size_t k = 0; k < l.size(); k += 2) {
            double& u = l[k];
            double& v = l[k + 1];
            if (std::fabs(u - U.front()) <= eu) u = U.front() - 100 * eu;
            else if (std::fabs(u - U.back()) <= eu) u = U.back() + 100 * eu;
            else u += 0.314159265 * eu;
            if (std::fabs(v - V.front()) <= ev) v = V.front() - 100 * ev;
            else if (std::fabs(v - V.back()) <= ev) v = V.back() + 100 * ev;
            else v += 0.271828183 * ev;
        }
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
    TriangulateScratch scratch;
    std::vector<Vec3f> pts;
    std::vector<uint32_t> loop_ends, local;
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
            struct BorderPoint {
                double s;
                uint32_t id;
                int kind;  // 0 corner, 1 a piece enters, 2 a piece leaves
            };
            std::vector<BorderPoint> border = {{0, grid_id(i, j), 0}, {1, grid_id(i + 1, j), 0},
                                               {2, grid_id(i + 1, j + 1), 0}, {3, grid_id(i, j + 1), 0}};
            auto perimeter = [&](uint32_t id, int8_t line, uint32_t index) {
                double u, v;
                uv_of(id, u, v);
                if (line == 0) return index == i ? 3 + (v1 - v) / (v1 - v0) : 1 + (v - v0) / (v1 - v0);
                return index == j ? (u - u0) / (u1 - u0) : 2 + (u1 - u) / (u1 - u0);
            };
            bool crossed_border = false;
            for (uint32_t pi : cp) {
                const Piece& p = pieces[pi];
                if (p.a_line >= 0) border.push_back({perimeter(p.a, p.a_line, p.a_index), p.a, 1}), crossed_border = true;
                if (p.b_line >= 0) border.push_back({perimeter(p.b, p.b_line, p.b_index), p.b, 2}), crossed_border = true;
            }
            std::stable_sort(border.begin(), border.end(), [](const BorderPoint& x, const BorderPoint& y) {
                return x.s < y.s || (x.s == y.s && x.kind < y.kind);
            });
            // Directed edges: the pieces, then the border stretches inside the region.
            std::vector<std::pair<uint32_t, uint32_t>> edges;
            for (uint32_t pi : cp) edges.push_back({pieces[pi].a, pieces[pi].b});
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
            } else if (winding(region, u0, v0) != 0) {
                for (size_t q = 0; q < nb; ++q) edges.push_back({border[q].id, border[(q + 1) % nb].id});
            }
            // Chain the edges into loops.
            std::vector<std::vector<uint32_t>> loops;
            std::vector<bool> used(edges.size(), false);
            bool broken = false;
            for (size_t e0 = 0; e0 < edges.size() && !broken; ++e0) {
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
                    if (f == edges.size()) {
                        broken = true;
                        break;
                    }
                    e = f;
                }
                loops.push_back(std::move(loop));
            }
            if (broken) {  // inconsistent loops (crossing each other): keep or drop the cell whole
                if (w != 0) full_cell(i, j);
                continue;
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
                pts.clear();
                loop_ends.clear();
                local.clear();
                std::vector<uint32_t> ids;
                auto add_loop = [&](const std::vector<uint32_t>& l) {
                    for (uint32_t id : l) {
                        double u, v;
                        uv_of(id, u, v);
                        pts.push_back({static_cast<float>((u - u0) / (u1 - u0)), static_cast<float>((v - v0) / (v1 - v0)), 0});
                        ids.push_back(id);
                    }
                    loop_ends.push_back(static_cast<uint32_t>(pts.size()));
                };
                add_loop(loops[q]);
                for (size_t h = 0; h < loops.size(); ++h)
                    if (owner[h] == static_cast<int>(q)) add_loop(loops[h]);
                triangulate(pts, loop_ends, scratch, local);
                for (uint32_t x : local) out.triangles.push_back(ids[x]);
            }
        }
    }
}

}  // namespace mirage

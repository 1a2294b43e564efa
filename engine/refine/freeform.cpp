#include "engine/refine/freeform.h"

#include <algorithm>
#include <array>
#include <functional>
#include <unordered_map>
#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/refine/approximation.h"
#include "engine/refine/basis_eval.h"
#include "engine/refine/bspline_patch.h"
#include "engine/refine/connect.h"
#include "engine/refine/param_delaunay.h"
#include "engine/refine/param_tree.h"
#include "engine/refine/trim.h"

namespace mirage {

namespace {

const Basis* find_basis(const Object& o, const std::string& name) {
    for (const Basis& b : o.bases)
        if (b.name == name) return &b;
    return nullptr;
}

// A surface (or texture surface) evaluator: OpenSubdiv for bicubic patches, mirage's own
// evaluation for every other degree (see bspline_patch.h) and on the border of the rendered
// range: there the hand evaluation weighs the border's control points alone (the others get
// exact zeros), so two surfaces sharing border control points get bit-identical vertices,
// whereas the conversion to B-spline form mixes in the interior points' rounding.
struct PatchEvaluator {
    BasisDirection u, v;
    std::unique_ptr<TensorEvaluator> tensor;
    std::unique_ptr<BicubicPatches> bicubic;

    // d2 (with du and dv): d2P/du2, d2P/dv2, d2P/dudv.
    void eval(double pu, double pv, double* p, double* du, double* dv, bool border = false, double* d2 = nullptr) const {
        const size_t su = u.segment_at(pu), sv = v.segment_at(pv);
        if (bicubic && !border) bicubic->eval_in(su, sv, pu, pv, p, du, dv, d2);
        else tensor->eval_in(su, sv, pu, pv, p, du, dv, d2);
    }
};

bool make_evaluator(const Object& o, const Group& g, const Surface& s, const SurfaceDirection& du,
                    const SurfaceDirection& dv, const std::vector<ControlPoint>& cps, const char* what,
                    PatchEvaluator& e, Diagnostics& diags) {
    std::string why;
    const SurfaceDirection* dirs[2] = {&du, &dv};
    BasisDirection* outs[2] = {&e.u, &e.v};
    for (int k = 0; k < 2; ++k) {
        const Basis* b = find_basis(o, dirs[k]->basis);
        if (!b) {
            diags.error(s.loc, "undefined-basis", "surface \"" + s.name + "\" uses basis \"" + dirs[k]->basis +
                                                      "\", which this object does not define");
            return false;
        }
        if (!make_direction(*b, dirs[k]->rational, dirs[k]->params, *outs[k], why)) {
            diags.error(s.loc, "freeform-params", "surface \"" + s.name + "\"" + what + ", " + (k ? "v" : "u") + ": " + why);
            return false;
        }
    }
    const uint64_t want = uint64_t(e.u.control_count) * e.v.control_count;
    if (cps.size() != want) {
        diags.error(s.loc, "freeform-count", "surface \"" + s.name + "\"" + what + " has " + std::to_string(cps.size()) +
                                                 " control points; its bases and parameter lists need " +
                                                 std::to_string(e.u.control_count) + " x " +
                                                 std::to_string(e.v.control_count) + " = " + std::to_string(want));
        return false;
    }
    const uint32_t stride = g.layout.stride();
    std::vector<double> pts, weights;
    pts.reserve(cps.size() * 3);
    for (const ControlPoint& cp : cps) {
        const size_t slot = size_t(cp.vertex) * stride;
        const uint32_t vi = slot < g.vertices.size() ? g.vertices[slot] : UINT32_MAX;
        if (vi >= g.vectors.size()) {
            diags.error(s.loc, "index-range", "surface \"" + s.name + "\"" + what + " refers to a missing vertex or vector");
            return false;
        }
        const Vec3f& p = g.vectors[vi];
        pts.insert(pts.end(), {double(p.x), double(p.y), double(p.z)});
        weights.push_back(cp.weight);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !std::isfinite(cp.weight) ||
            ((e.u.rational || e.v.rational) && cp.weight <= 0)) {
            diags.error(s.loc, "freeform-params", "surface \"" + s.name + "\"" + what +
                                                      " has a control point or weight that is not finite (or a weight that is not positive)");
            return false;
        }
    }
    // OpenSubdiv holds 16 converted points per patch: beyond 64K patches (a file of a million
    // control points) mirage's own evaluation is used instead, which needs no copy.
    if (e.u.degree == 3 && e.v.degree == 3 && e.u.segments.size() * e.v.segments.size() <= 65536)
        e.bicubic = std::make_unique<BicubicPatches>(e.u, e.v, 3, pts, weights);
    e.tensor = std::make_unique<TensorEvaluator>(e.u, &e.v, 3, std::move(pts), weights);
    return true;
}

void cross(const double* a, const double* b, double* c) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

double norm(const double* a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// The segments of d overlapping [lo, hi], clipped to it.
struct Span {
    double a0, a1;
};
std::vector<Span> spans_in(const BasisDirection& d, double lo, double hi) {
    std::vector<Span> out;
    for (size_t k = d.segment_at(lo); k < d.segments.size(); ++k) {
        const double a0 = std::max(lo, d.segments[k].t0), a1 = std::min(hi, d.segments[k].t1);
        if (d.segments[k].t0 >= hi) break;
        if (a1 > a0) out.push_back({a0, a1});
    }
    return out;
}

// Which criteria one cell (a quad, or a triangle with count 3) meets: its corners c (and their
// normals n, unnormalised), the surface point pc at its centre.
struct CellCheck {
    bool length = true, distance = true, angle = true;
};
CellCheck check_cell(const ResolvedApproximation& r, const RefineView& view, const double* const* c,
                     const double* const* nn, const double* pc, int count = 4) {
    CellCheck k;
    double scale = 1;
    if (r.view && view.available) scale = view.pixels_per_unit(pc[0], pc[1], pc[2]);
    if (r.length > 0)
        for (int q = 0; q < count; ++q) {
            const double* x = c[q];
            const double* y = c[(q + 1) % count];
            const double d[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]};
            if (norm(d) * scale > r.length) k.length = false;
        }
    if (r.distance > 0) {
        double d[3];
        for (int a = 0; a < 3; ++a) {
            double mean = 0;
            for (int q = 0; q < count; ++q) mean += c[q][a] / count;
            d[a] = pc[a] - mean;
        }
        double dist = norm(d);
        if (count == 3) {
            // A triangle: the distance from its plane (a flat surface parametrised unevenly
            // is met whatever the parameters).
            const double e1[3] = {c[1][0] - c[0][0], c[1][1] - c[0][1], c[1][2] - c[0][2]};
            const double e2[3] = {c[2][0] - c[0][0], c[2][1] - c[0][1], c[2][2] - c[0][2]};
            double n[3];
            cross(e1, e2, n);
            const double ln = norm(n);
            if (ln > 0) dist = std::fabs(d[0] * n[0] + d[1] * n[1] + d[2] * n[2]) / ln;
        }
        if (dist * scale > r.distance) k.distance = false;
    }
    if (r.angle_degrees > 0)
        for (int q = 0; q < count; ++q) {
            const double* x = nn[q];
            const double* y = nn[(q + 1) % count];
            const double la = norm(x), lb = norm(y);
            if (la == 0 || lb == 0) continue;
            const double cosang = std::clamp((x[0] * y[0] + x[1] * y[1] + x[2] * y[2]) / (la * lb), -1.0, 1.0);
            if (std::acos(cosang) * 180 / M_PI > r.angle_degrees) k.angle = false;
        }
    return k;
}

// The criteria combined: all of those used, or one of them with `any`.
bool meets(const ResolvedApproximation& r, const CellCheck& k) {
    const bool ul = r.length > 0, ud = r.distance > 0, ua = r.angle_degrees > 0;
    if (r.any) return (ul && k.length) || (ud && k.distance) || (ua && k.angle);
    return (!ul || k.length) && (!ud || k.distance) && (!ua || k.angle);
}

// Adaptive level of one patch (the grid style): the first level from min_subdivisions on
// whose cells all meet the criteria; `evaluations` counts down the budget.
int adaptive_level(const PatchEvaluator& e, const ResolvedApproximation& r, const RefineView& view, Span su, Span sv,
                   int64_t& evaluations, bool& out_of_budget) {
    std::vector<double> P, N;
    for (int level = r.min_subdivisions;; ++level) {
        if (level >= r.max_subdivisions) return r.max_subdivisions;
        const int n = 1 << level;
        const int64_t cost = int64_t(n + 1) * (n + 1) + int64_t(n) * n;
        if (cost > evaluations) {
            out_of_budget = true;
            return level;
        }
        evaluations -= cost;
        P.assign(size_t(n + 1) * (n + 1) * 3, 0);
        N.assign(P.size(), 0);
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                const double u = su.a0 + (su.a1 - su.a0) * i / n, v = sv.a0 + (sv.a1 - sv.a0) * j / n;
                double du[3], dv[3];
                double* p = &P[(size_t(j) * (n + 1) + i) * 3];
                e.eval(u, v, p, du, dv);
                cross(du, dv, &N[(size_t(j) * (n + 1) + i) * 3]);
            }
        CellCheck all;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const size_t at[4] = {size_t(j) * (n + 1) + i, size_t(j) * (n + 1) + i + 1, size_t(j + 1) * (n + 1) + i + 1,
                                      size_t(j + 1) * (n + 1) + i};
                const double* c[4] = {&P[at[0] * 3], &P[at[1] * 3], &P[at[2] * 3], &P[at[3] * 3]};
                const double* nn[4] = {&N[at[0] * 3], &N[at[1] * 3], &N[at[2] * 3], &N[at[3] * 3]};
                double pc[3];
                e.eval(su.a0 + (su.a1 - su.a0) * (i + 0.5) / n, sv.a0 + (sv.a1 - sv.a0) * (j + 0.5) / n, pc, nullptr, nullptr);
                const CellCheck k = check_cell(r, view, c, nn, pc);
                all.length &= k.length, all.distance &= k.distance, all.angle &= k.angle;
            }
        if (meets(r, all)) return level;
    }
}

// The tree style's test of one cell: its four corners and centre evaluated.
bool tree_cell_fails(const PatchEvaluator& e, const ResolvedApproximation& r, const RefineView& view, double u0,
                     double v0, double u1, double v1) {
    double P[4][3], N[4][3], pc[3];
    const double cu[4] = {u0, u1, u1, u0}, cv[4] = {v0, v0, v1, v1};
    for (int q = 0; q < 4; ++q) {
        double du[3], dv[3];
        e.eval(cu[q], cv[q], P[q], du, dv);
        cross(du, dv, N[q]);
    }
    e.eval((u0 + u1) / 2, (v0 + v1) / 2, pc, nullptr, nullptr);
    const double* c[4] = {P[0], P[1], P[2], P[3]};
    const double* nn[4] = {N[0], N[1], N[2], N[3]};
    return !meets(r, check_cell(r, view, c, nn, pc));
}

// Parameter lines of one direction: the steps of each span, then the range's end.
std::vector<double> lines(const std::vector<Span>& spans, const std::vector<int64_t>& steps) {
    std::vector<double> out;
    for (size_t k = 0; k < spans.size(); ++k)
        for (int64_t q = 0; q < steps[k]; ++q)
            out.push_back(spans[k].a0 + (spans[k].a1 - spans[k].a0) * double(q) / double(steps[k]));
    out.push_back(spans.back().a1);
    return out;
}

// The boundary vertices of `mesh` on the curves of the connections naming surface s: those
// within a millionth of the range of the curve as its trims sample it, with the parameter there.
void find_curve_vertices(const Object& o, const Group& g, const Surface& s, const RefineView& view,
                         const std::function<void(double, double, double*)>& point, const RefinedMesh& mesh,
                         const std::vector<std::array<double, 2>>& vertex_uv, double width, double height,
                         std::vector<CurveVertex>& out, Diagnostics& diags) {
    std::vector<uint32_t> boundary;
    {
        std::unordered_map<uint64_t, int> uses;
        auto key = [](uint32_t a, uint32_t b) { return (uint64_t(std::min(a, b)) << 32) | std::max(a, b); };
        for (uint32_t t = 0; t < mesh.triangle_count(); ++t)
            for (uint32_t x = 0; x < 3; ++x) ++uses[key(mesh.triangles[3 * t + x], mesh.triangles[3 * t + (x + 1) % 3])];
        for (const auto& [k, n] : uses)
            if (n == 1) boundary.push_back(uint32_t(k >> 32)), boundary.push_back(uint32_t(k));
        std::sort(boundary.begin(), boundary.end());
        boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
    }
    const double tol = 1e-6 * std::max(width, height);
    for (size_t ci = 0; ci < g.connections.size(); ++ci) {
        const Connection& c = g.connections[ci];
        for (int side = 0; side < 2; ++side) {
            if ((side ? c.surface2 : c.surface1) != s.name) continue;
            const std::string& curve = side ? c.curve2 : c.curve1;
            if (std::none_of(g.curves.begin(), g.curves.end(), [&](const Curve& x) { return x.name == curve; })) continue;
            std::vector<double> uv, ts;
            const CurveSegment seg{curve, side ? c.min2 : c.min1, side ? c.max2 : c.max1};
            if (!sample_trim_curve(o, g, s, seg, view, point, uv, ts, diags)) continue;
            for (uint32_t v : boundary) {
                const double pu = vertex_uv[v][0], pv = vertex_uv[v][1];
                double best = tol, best_t = 0;
                bool found = false;
                for (size_t k = 0; k + 1 < ts.size(); ++k) {
                    const double au = uv[2 * k], av = uv[2 * k + 1], bu = uv[2 * k + 2], bv = uv[2 * k + 3];
                    const double du = bu - au, dv = bv - av, l2 = du * du + dv * dv;
                    const double lam = l2 > 0 ? std::clamp(((pu - au) * du + (pv - av) * dv) / l2, 0.0, 1.0) : 0.0;
                    const double d = std::hypot(au + lam * du - pu, av + lam * dv - pv);
                    if (d <= best) best = d, best_t = ts[k] + lam * (ts[k + 1] - ts[k]), found = true;
                }
                if (found) out.push_back({v, static_cast<uint32_t>(ci), side, best_t});
            }
        }
    }
}

// force_delaunay: the adaptive surface is triangulated with the delaunay style whatever its own
// (a second pass, when grid or tree could not place its special points).
bool refine_surface(const Object& o, const Group& g, const Surface& s, const RefineView& view, RefinedMesh& mesh,
                    std::vector<CurveVertex>& on_curves, Diagnostics& diags, bool force_delaunay = false) {
    PatchEvaluator e;
    if (!make_evaluator(o, g, s, s.u, s.v, s.points, "", e, diags)) return false;
    const double umin = std::max(s.u.min, e.u.domain_min()), umax = std::min(s.u.max, e.u.domain_max());
    const double vmin = std::max(s.v.min, e.v.domain_min()), vmax = std::min(s.v.max, e.v.domain_max());
    if (!(umin < umax) || !(vmin < vmax)) {
        diags.error(s.loc, "freeform-params", "surface \"" + s.name + "\": its rendered range is empty or outside the "
                                                  "parameter domain of its bases");
        return false;
    }
    std::vector<PatchEvaluator> textures(s.textures.size());
    for (size_t t = 0; t < s.textures.size(); ++t)
        if (!make_evaluator(o, g, s, s.textures[t].u, s.textures[t].v, s.textures[t].points, " (texture surface)",
                            textures[t], diags))
            return false;

    ResolvedApproximation r;  // parametric 1 1
    if (const Approximation* a = approximation_for(g, "surface", s.name)) r = resolve_approximation(*a, diags);
    using M = ResolvedApproximation::Method;
    const std::vector<Span> su = spans_in(e.u, umin, umax), sv = spans_in(e.v, vmin, vmax);
    // The triangle bound.
    int64_t cap = kMaxSurfaceTriangles;
    if (r.max_triangles > 0) cap = std::min(cap, r.max_triangles);
    bool limited = false;
    // Trims, holes and special points and curves.
    TrimRegion region;
    auto point = [&](double pu, double pv, double* p) { e.eval(std::clamp(pu, umin, umax), std::clamp(pv, vmin, vmax), p, nullptr, nullptr); };
    if (!build_trim_region(o, g, s, view, point, region, diags)) return false;
    // Loops that cross or touch have no clean inside for the grid's and the tree's cells (and
    // delaunay cannot hold them as constraints): said, not left to a wrong-looking surface.
    if (double cu = 0, cv = 0; !force_delaunay && trim_loops_cross(region, &cu, &cv)) {
        char at[64];
        std::snprintf(at, sizeof at, "(%.6g, %.6g)", cu, cv);
        diags.warning(s.loc, "freeform-trim-crossing",
                      "surface \"" + s.name + "\": its trim or hole loops cross or touch at " + at +
                          "; the cells they cross there are kept or dropped whole (by the winding number at their "
                          "centres), so the trimmed edge is only approximate near such points");
    }
    using Style = ResolvedApproximation::Refinement;
    // The patch borders in each direction.
    std::vector<double> bounds_u, bounds_v;
    for (const Span& x : su) bounds_u.push_back(x.a0);
    bounds_u.push_back(su.back().a1);
    for (const Span& x : sv) bounds_v.push_back(x.a0);
    bounds_v.push_back(sv.back().a1);
    // The delaunay style (param_delaunay.h); a triangulation that fails falls back to the tree.
    ParamDelaunay dl;
    bool use_delaunay = r.method == M::adaptive && (r.refinement == Style::delaunay || force_delaunay);
    // Special curves must appear in the tessellation, and only the Delaunay triangulation can
    // hold them (as constraints): an adaptive surface that has some is triangulated that way
    // whatever its style; a parametric one cannot be, and says so.
    if (!region.special_curves.empty() && !use_delaunay) {
        if (r.method == M::adaptive) {
            use_delaunay = true;
            diags.warning(s.loc, "freeform-special", "surface \"" + s.name +
                                                         "\": its special curves need the delaunay style; tessellated "
                                                         "with it instead of " + (r.refinement == Style::grid ? "grid" : "tree"));
        } else {
            diags.warning(s.loc, "freeform-special", "surface \"" + s.name +
                                                         "\": special curves are inserted only by adaptive (delaunay) "
                                                         "approximations; left out of this parametric one");
        }
    }
    if (use_delaunay) {
        std::vector<double> PN;  // per point: position and normal, evaluated as points appear
        auto eval_to = [&](size_t count) {
            while (PN.size() / 6 < count) {
                const size_t id = PN.size() / 6;
                double p[3], du[3], dv[3], n[3];
                e.eval(dl.uv[2 * id], dl.uv[2 * id + 1], p, du, dv);
                cross(du, dv, n);
                PN.insert(PN.end(), {p[0], p[1], p[2], n[0], n[1], n[2]});
            }
        };
        build_param_delaunay(bounds_u, bounds_v, region, r.min_subdivisions, r.max_subdivisions,
                             kMaxAdaptiveEvaluations / 2, cap,
                             [&](uint32_t a, uint32_t b, uint32_t c) {
                                 eval_to(dl.uv.size() / 2);
                                 const double* corners[3] = {&PN[6 * size_t(a)], &PN[6 * size_t(b)], &PN[6 * size_t(c)]};
                                 const double* normals[3] = {corners[0] + 3, corners[1] + 3, corners[2] + 3};
                                 double pc[3];
                                 e.eval((dl.uv[2 * size_t(a)] + dl.uv[2 * size_t(b)] + dl.uv[2 * size_t(c)]) / 3,
                                        (dl.uv[2 * size_t(a) + 1] + dl.uv[2 * size_t(b) + 1] + dl.uv[2 * size_t(c) + 1]) / 3, pc,
                                        nullptr, nullptr);
                                 return !meets(r, check_cell(r, view, corners, normals, pc, 3));
                             },
                             dl);
        if (dl.failed) {
            diags.warning(s.loc, "freeform-delaunay", "surface \"" + s.name + "\": " + dl.why +
                                                          "; tessellated with the tree style instead");
            use_delaunay = false;
        } else if (dl.limited) {
            diags.warning(s.loc, "freeform-limit", "surface \"" + s.name + "\": its approximation asks for more than mirage's "
                                                       "bounds allow; tessellated more coarsely");
        }
    }
    // The tree style (adaptive, `tree`, the default): a balanced quadtree per patch
    // (param_tree.h); surfaces of more patches than the bound has triangles for take the grid.
    const bool use_tree = !use_delaunay && r.method == M::adaptive && r.refinement != Style::grid &&
                          2 * double(su.size()) * double(sv.size()) <= double(cap);
    ParamTree tree;
    std::vector<double> U, V;
    if (use_tree) {
        build_param_tree(bounds_u, bounds_v, r.min_subdivisions, r.max_subdivisions, kMaxAdaptiveEvaluations / 5, cap,
                         [&](double u0, double v0, double u1, double v1) { return tree_cell_fails(e, r, view, u0, v0, u1, v1); },
                         tree);
        if (tree.limited)
            diags.warning(s.loc, "freeform-limit", "surface \"" + s.name + "\": its approximation asks for more than mirage's "
                                                       "bounds allow; tessellated more coarsely");
    } else if (!use_delaunay) {
        std::vector<int64_t> nu(su.size(), 1), nv(sv.size(), 1);
        if (r.method == M::parametric) {
            auto steps = [](double f, int deg) {
                const double x = std::ceil(f * deg - 1e-9);
                return static_cast<int64_t>(std::clamp(x, 1.0, double(kMaxSurfaceTriangles)));
            };
            std::fill(nu.begin(), nu.end(), steps(r.u, e.u.degree));
            std::fill(nv.begin(), nv.end(), steps(r.v, e.v.degree));
        } else if (r.method == M::regular_parametric) {
            // u by v steps over the whole range, one span.
            auto count = [](double f) { return static_cast<int64_t>(std::clamp(std::ceil(f - 1e-9), 1.0, double(kMaxSurfaceTriangles))); };
            nu = {count(r.u)};
            nv = {count(r.v)};
        } else {
            // Each patch gets an equal share of the evaluations (at least 256).
            const int64_t patches = int64_t(su.size()) * int64_t(sv.size());
            const int64_t share = std::max<int64_t>(256, kMaxAdaptiveEvaluations / patches);
            for (size_t j = 0; j < sv.size(); ++j)
                for (size_t i = 0; i < su.size(); ++i) {
                    int64_t budget = share;
                    const int level = adaptive_level(e, r, view, su[i], sv[j], budget, limited);
                    nu[i] = std::max<int64_t>(nu[i], int64_t(1) << level);
                    nv[j] = std::max<int64_t>(nv[j], int64_t(1) << level);
                }
        }
        const std::vector<Span> span_u = r.method == M::regular_parametric ? std::vector<Span>{{umin, umax}} : su;
        const std::vector<Span> span_v = r.method == M::regular_parametric ? std::vector<Span>{{vmin, vmax}} : sv;
        // Counts reduced evenly when the grid would exceed the triangle bound.
        auto total = [&] {
            double a = 0, b = 0;
            for (int64_t x : nu) a += double(x);
            for (int64_t x : nv) b += double(x);
            return 2 * a * b;
        };
        if (total() > double(cap)) {
            const double f = std::sqrt(double(cap) / total());
            for (int64_t& x : nu) x = std::max<int64_t>(1, static_cast<int64_t>(double(x) * f));
            for (int64_t& x : nv) x = std::max<int64_t>(1, static_cast<int64_t>(double(x) * f));
            limited = true;
        }
        if (total() > double(kMaxSurfaceTriangles)) {
            diags.error(s.loc, "freeform-limit", "surface \"" + s.name + "\" has more patches than " +
                                                     std::to_string(kMaxSurfaceTriangles) + " triangles can show");
            return false;
        }
        if (limited)
            diags.warning(s.loc, "freeform-limit", "surface \"" + s.name + "\": its approximation asks for more than mirage's "
                                                       "bounds allow; tessellated more coarsely");
        U = lines(span_u, nu);
        V = lines(span_v, nv);
    }

    // The grid's or the tree's cells clipped to the trims; the Delaunay triangulation is trimmed.
    ClippedGrid clipped;
    if (use_delaunay) clipped.triangles.assign(dl.triangles.begin(), dl.triangles.end());
    else if (use_tree) clip_cells(tree.uv, tree.leaves, region, clipped);
    else clip_grid(U, V, region, clipped);
    // Special points grid and tree could not make vertices (in a cell a loop crosses, or a second
    // one in a cell): an adaptive surface takes the delaunay style, which places them all; a
    // parametric one says how many are left out.
    if (!use_delaunay) {
        uint32_t wanted = 0;
        for (size_t k = 0; k + 1 < region.specials.size(); k += 2) {
            const double pu = region.specials[k], pv = region.specials[k + 1];
            if (pu > umin && pu < umax && pv > vmin && pv < vmax && (region.loops.empty() || trim_inside(region, pu, pv)))
                ++wanted;
        }
        if (clipped.specials_placed < wanted) {
            const std::string missing = std::to_string(wanted - clipped.specials_placed);
            // Once only: a forced delaunay pass that failed (freeform-delaunay) keeps the tree.
            if (r.method == M::adaptive && !force_delaunay) {
                diags.warning(s.loc, "freeform-special", "surface \"" + s.name + "\": " + missing +
                                                             " of its special points fall where the " +
                                                             (use_tree ? "tree" : "grid") +
                                                             " style cannot place them; tessellated with delaunay instead");
                return refine_surface(o, g, s, view, mesh, on_curves, diags, true);
            }
            if (!force_delaunay)
                diags.warning(s.loc, "freeform-special", "surface \"" + s.name + "\": " + missing +
                                                             " of its special points fall in cells a trim crosses or share "
                                                             "a cell; left out of this approximation");
        }
    }

    // Vertices actually used, in id order (deterministic): the grid's (tree's) points, then the
    // clipping's.
    const uint32_t NU = static_cast<uint32_t>(U.size()), NV = static_cast<uint32_t>(V.size());
    const uint32_t base = use_delaunay ? static_cast<uint32_t>(dl.uv.size() / 2)
                          : use_tree   ? static_cast<uint32_t>(tree.uv.size() / 2)
                                       : NU * NV;
    const uint32_t ids = base + static_cast<uint32_t>(clipped.extra_uv.size() / 2);
    std::vector<uint32_t> remap(ids, UINT32_MAX);
    for (uint32_t id : clipped.triangles) remap[id] = 0;
    uint32_t count = 0;
    for (uint32_t& x : remap)
        if (x == 0) x = count++;

    // `derivative` (none listed: 1), `derivative 1`, `derivative 2`, `derivative 1 2`.
    bool want_derivs = false, want_derivs2 = false;
    for (const std::vector<int64_t>& d : s.derivatives) {
        if (d.empty() || std::find(d.begin(), d.end(), 1) != d.end()) want_derivs = true;
        if (std::find(d.begin(), d.end(), 2) != d.end()) want_derivs2 = true;
    }
    mesh.loc = s.loc;
    mesh.has_normal = true;
    mesh.has_derivs = want_derivs;
    mesh.has_derivs2 = want_derivs2;
    mesh.tex_dims.assign(s.textures.size(), 3);
    const uint32_t fpv = mesh.floats_per_vertex();
    mesh.vertex_data.resize(size_t(count) * fpv);
    const double eps_u = (umax - umin) * 1e-4, eps_v = (vmax - vmin) * 1e-4;
    std::vector<std::array<double, 2>> vertex_uv(g.connections.empty() ? 0 : count);
    for (uint32_t id = 0; id < ids; ++id) {
        if (remap[id] == UINT32_MAX) continue;
        double pu, pv;
        if (id >= base) pu = clipped.extra_uv[2 * size_t(id - base)], pv = clipped.extra_uv[2 * size_t(id - base) + 1];
        else if (use_delaunay) pu = dl.uv[2 * size_t(id)], pv = dl.uv[2 * size_t(id) + 1];
        else if (use_tree) pu = tree.uv[2 * size_t(id)], pv = tree.uv[2 * size_t(id) + 1];
        else pu = U[id % NU], pv = V[id / NU];
        pu = std::clamp(pu, umin, umax);
        pv = std::clamp(pv, vmin, vmax);
        double p[3], du[3], dv[3], n[3], d2[9];
        e.eval(pu, pv, p, du, dv, pu == umin || pu == umax || pv == vmin || pv == vmax, want_derivs2 ? d2 : nullptr);
        cross(du, dv, n);
        double len = norm(n);
        if (!(len > 1e-12 * norm(du) * norm(dv)) || !(len > 0)) {
            // A degenerate point (a pole, a collapsed edge): the normal just inside the range.
            double q[3], qu[3], qv[3];
            const double ou = pu + (pu < (umin + umax) / 2 ? eps_u : -eps_u);
            const double ov = pv + (pv < (vmin + vmax) / 2 ? eps_v : -eps_v);
            e.eval(ou, ov, q, qu, qv);
            cross(qu, qv, n);
            len = norm(n);
        }
        if (!g.connections.empty()) vertex_uv[remap[id]] = {pu, pv};
        float* out = &mesh.vertex_data[size_t(remap[id]) * fpv];
        for (int k = 0; k < 3; ++k) out[k] = static_cast<float>(p[k]);
        for (int k = 0; k < 3; ++k) out[3 + k] = static_cast<float>(len > 0 ? n[k] / len : (k == 2 ? 1 : 0));
        if (want_derivs)
            for (int k = 0; k < 3; ++k) {
                out[mesh.derivs_offset() + k] = static_cast<float>(du[k]);
                out[mesh.derivs_offset() + 3 + k] = static_cast<float>(dv[k]);
            }
        if (want_derivs2)
            for (int k = 0; k < 9; ++k) out[mesh.derivs2_offset() + uint32_t(k)] = static_cast<float>(d2[k]);
        for (size_t t = 0; t < textures.size(); ++t) {
            const PatchEvaluator& te = textures[t];
            // The surface's parameter domain mapped linearly onto the texture surface's.
            const double tu = te.u.domain_min() + (pu - e.u.domain_min()) / (e.u.domain_max() - e.u.domain_min()) *
                                                      (te.u.domain_max() - te.u.domain_min());
            const double tv = te.v.domain_min() + (pv - e.v.domain_min()) / (e.v.domain_max() - e.v.domain_min()) *
                                                      (te.v.domain_max() - te.v.domain_min());
            double tx[3];
            te.eval(tu, tv, tx, nullptr, nullptr);
            for (int k = 0; k < 3; ++k) out[mesh.tex_offset(t) + k] = static_cast<float>(tx[k]);
        }
    }
    mesh.triangles.reserve(clipped.triangles.size());
    for (uint32_t id : clipped.triangles) mesh.triangles.push_back(remap[id]);
    if (!g.connections.empty()) find_curve_vertices(o, g, s, view, point, mesh, vertex_uv, umax - umin, vmax - vmin, on_curves, diags);
    const uint32_t tris = mesh.triangle_count();
    if (s.label >= 0) {
        mesh.materials.assign(tris, static_cast<uint32_t>(std::min<int64_t>(s.label, UINT32_MAX - 1)));
    } else if (!s.material.empty()) {
        mesh.material_names = {s.material};
        mesh.materials.assign(tris, 0);
    }
    return true;
}

}  // namespace

bool refine_surfaces(const Object& o, const Group& g, const RefineView& view, std::vector<RefinedMesh>& out,
                     Diagnostics& diags) {
    bool ok = true;
    const size_t first = out.size();
    std::vector<const Surface*> made;
    std::vector<std::vector<CurveVertex>> on_curves;
    for (const Surface& s : g.surfaces) {
        RefinedMesh mesh;
        std::vector<CurveVertex> curve_vertices;
        if (!refine_surface(o, g, s, view, mesh, curve_vertices, diags)) {
            ok = false;
            continue;
        }
        out.push_back(std::move(mesh));
        made.push_back(&s);
        on_curves.push_back(std::move(curve_vertices));
    }
    if (!g.connections.empty())
        connect_surfaces(g, made, std::span<RefinedMesh>(out.data() + first, out.size() - first), on_curves, diags);
    return ok;
}

}  // namespace mirage

#include "engine/refine/freeform.h"

#include <algorithm>
#include <array>
#include <functional>
#include <unordered_map>
#include <cmath>
#include <memory>

#include "engine/refine/approximation.h"
#include "engine/refine/basis_eval.h"
#include "engine/refine/bspline_patch.h"
#include "engine/refine/connect.h"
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

    void eval(double pu, double pv, double* p, double* du, double* dv, bool border = false) const {
        const size_t su = u.segment_at(pu), sv = v.segment_at(pv);
        if (bicubic && !border) bicubic->eval_in(su, sv, pu, pv, p, du, dv);
        else tensor->eval_in(su, sv, pu, pv, p, du, dv);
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

// Adaptive level of one patch: the first level from min_subdivisions on whose cells meet the
// criteria; `evaluations` counts down the budget.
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
        bool ok_len = true, ok_dist = true, ok_angle = true;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const double* c[4] = {&P[(size_t(j) * (n + 1) + i) * 3], &P[(size_t(j) * (n + 1) + i + 1) * 3],
                                      &P[(size_t(j + 1) * (n + 1) + i + 1) * 3], &P[(size_t(j + 1) * (n + 1) + i) * 3]};
                double pc[3];
                e.eval(su.a0 + (su.a1 - su.a0) * (i + 0.5) / n, sv.a0 + (sv.a1 - sv.a0) * (j + 0.5) / n, pc, nullptr, nullptr);
                double scale = 1;
                if (r.view && view.available) scale = view.pixels_per_unit(pc[0], pc[1], pc[2]);
                if (r.length > 0)
                    for (int k = 0; k < 4; ++k) {
                        const double d[3] = {c[(k + 1) % 4][0] - c[k][0], c[(k + 1) % 4][1] - c[k][1], c[(k + 1) % 4][2] - c[k][2]};
                        if (norm(d) * scale > r.length) ok_len = false;
                    }
                if (r.distance > 0) {
                    double d[3];
                    for (int a = 0; a < 3; ++a) d[a] = pc[a] - (c[0][a] + c[1][a] + c[2][a] + c[3][a]) / 4;
                    if (norm(d) * scale > r.distance) ok_dist = false;
                }
                if (r.angle_degrees > 0) {
                    const double* nn[4] = {&N[(size_t(j) * (n + 1) + i) * 3], &N[(size_t(j) * (n + 1) + i + 1) * 3],
                                           &N[(size_t(j + 1) * (n + 1) + i + 1) * 3], &N[(size_t(j + 1) * (n + 1) + i) * 3]};
                    for (int k = 0; k < 4; ++k) {
                        const double* a = nn[k];
                        const double* b = nn[(k + 1) % 4];
                        const double la = norm(a), lb = norm(b);
                        if (la == 0 || lb == 0) continue;
                        const double cosang = std::clamp((a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb), -1.0, 1.0);
                        if (std::acos(cosang) * 180 / M_PI > r.angle_degrees) ok_angle = false;
                    }
                }
            }
        const bool ul = r.length > 0, ud = r.distance > 0, ua = r.angle_degrees > 0;
        const bool all = (!ul || ok_len) && (!ud || ok_dist) && (!ua || ok_angle);
        const bool any = (ul && ok_len) || (ud && ok_dist) || (ua && ok_angle);
        if (r.any ? any : all) return level;
    }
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

bool refine_surface(const Object& o, const Group& g, const Surface& s, const RefineView& view, RefinedMesh& mesh,
                    std::vector<CurveVertex>& on_curves, Diagnostics& diags) {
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
    std::vector<int64_t> nu(su.size(), 1), nv(sv.size(), 1);
    bool limited = false;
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
    // The triangle bound: counts reduced evenly when the grid would exceed it.
    int64_t cap = kMaxSurfaceTriangles;
    if (r.max_triangles > 0) cap = std::min(cap, r.max_triangles);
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
    const std::vector<double> U = lines(span_u, nu), V = lines(span_v, nv);

    // Trims, then the clipped grid.
    TrimRegion region;
    auto point = [&](double pu, double pv, double* p) { e.eval(std::clamp(pu, umin, umax), std::clamp(pv, vmin, vmax), p, nullptr, nullptr); };
    if (!build_trim_region(o, g, s, view, point, region, diags)) return false;
    ClippedGrid clipped;
    clip_grid(U, V, region, clipped);

    // Vertices actually used, in id order (deterministic).
    const uint32_t NU = static_cast<uint32_t>(U.size()), NV = static_cast<uint32_t>(V.size());
    const uint32_t ids = NU * NV + static_cast<uint32_t>(clipped.extra_uv.size() / 2);
    std::vector<uint32_t> remap(ids, UINT32_MAX);
    for (uint32_t id : clipped.triangles) remap[id] = 0;
    uint32_t count = 0;
    for (uint32_t& x : remap)
        if (x == 0) x = count++;

    bool want_derivs = false;
    for (const std::vector<int64_t>& d : s.derivatives)
        if (d.empty() || std::find(d.begin(), d.end(), 1) != d.end()) want_derivs = true;
    mesh.loc = s.loc;
    mesh.has_normal = true;
    mesh.has_derivs = want_derivs;
    mesh.tex_dims.assign(s.textures.size(), 3);
    const uint32_t fpv = mesh.floats_per_vertex();
    mesh.vertex_data.resize(size_t(count) * fpv);
    const double eps_u = (umax - umin) * 1e-4, eps_v = (vmax - vmin) * 1e-4;
    std::vector<std::array<double, 2>> vertex_uv(g.connections.empty() ? 0 : count);
    for (uint32_t id = 0; id < ids; ++id) {
        if (remap[id] == UINT32_MAX) continue;
        double pu, pv;
        if (id < NU * NV) pu = U[id % NU], pv = V[id / NU];
        else pu = clipped.extra_uv[2 * (id - NU * NV)], pv = clipped.extra_uv[2 * (id - NU * NV) + 1];
        pu = std::clamp(pu, umin, umax);
        pv = std::clamp(pv, vmin, vmax);
        double p[3], du[3], dv[3], n[3];
        e.eval(pu, pv, p, du, dv, pu == umin || pu == umax || pv == vmin || pv == vmax);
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

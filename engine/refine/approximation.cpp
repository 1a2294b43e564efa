#include "engine/refine/approximation.h"

#include <algorithm>
#include <cmath>

namespace mirage {

namespace {

double arg(const Setting& s, size_t i, double fallback) {
    return i < s.args.size() && !s.args[i].numbers.empty() ? s.args[i].numbers.front() : fallback;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

}  // namespace

ResolvedApproximation resolve_approximation(const Approximation& a, Diagnostics& diags) {
    ResolvedApproximation r;
    r.loc = a.loc;
    bool adaptive = false, levels_given = false;
    for (const Setting& s : a.technique) {
        const std::string_view k = s.key;
        if (k == "view") r.view = true;
        else if (k == "offscreen") r.offscreen = true;
        else if (k == "any") r.any = true;
        else if (k == "tree") r.refinement = ResolvedApproximation::Refinement::tree;
        else if (k == "grid") r.refinement = ResolvedApproximation::Refinement::grid;
        else if (k == "delaunay") r.refinement = ResolvedApproximation::Refinement::delaunay;
        else if (starts_with(k, "fine")) r.fine = true;
        else if (k == "length") r.length = arg(s, 0, 0), adaptive = true;
        else if (k == "distance") r.distance = arg(s, 0, 0), adaptive = true;
        else if (k == "angle") r.angle_degrees = arg(s, 0, 0), adaptive = true;
        else if (starts_with(k, "spatial")) {
            // An edge-length bound: `spatial view f` in pixels.
            r.length = arg(s, 0, 0);
            r.view |= k == "spatial view";
            r.offscreen |= k == "spatial offscreen";
            adaptive = true;
        } else if (starts_with(k, "curvature")) {
            // Distance and angle bounds together.
            r.distance = arg(s, 0, 0);
            r.angle_degrees = arg(s, 1, 0);
            r.view |= k == "curvature view";
            r.offscreen |= k == "curvature offscreen";
            adaptive = true;
        } else if (starts_with(k, "regular parametric")) {
            r.method = ResolvedApproximation::Method::regular_parametric;
            r.u = arg(s, 0, 1);
            r.v = arg(s, 1, r.u);
        } else if (k == "parametric" || k == "parametric %") {
            r.method = ResolvedApproximation::Method::parametric;
            r.u = arg(s, 0, 1);
            r.v = arg(s, 1, r.u);
        } else if (k == "subdivisions") {
            r.min_subdivisions = static_cast<int>(arg(s, 0, 0));
            r.max_subdivisions = static_cast<int>(arg(s, 1, 5));
            levels_given = true;
        } else if (k == "max") {
            r.max_triangles = static_cast<int64_t>(arg(s, 0, 0));
        } else if (k == "samples" || k == "sharp" || k == "grading" || k == "implicit" || k == "nosmoothing") {
            // Read and kept; they steer refinements mirage does not distinguish.
        } else {
            diags.warning(s.loc, "approximation", "unknown approximation setting \"" + s.key + "\"; ignored");
        }
    }
    if (adaptive) r.method = ResolvedApproximation::Method::adaptive;
    if (!levels_given && r.fine) r.max_subdivisions = 7;
    // Bounds that keep memory finite whatever the file says: 4^max_subdivisions per patch.
    constexpr int kMaxLevels = 12;
    r.min_subdivisions = std::clamp(r.min_subdivisions, 0, kMaxLevels);
    r.max_subdivisions = std::clamp(r.max_subdivisions, r.min_subdivisions, kMaxLevels);
    if (!std::isfinite(r.u) || r.u < 0) r.u = 0;
    if (!std::isfinite(r.v) || r.v < 0) r.v = 0;
    return r;
}

const Approximation* approximation_for(const Group& g, std::string_view target, std::string_view name) {
    // mirage makes one tessellation for every ray type: statements flagged for other rays only
    // (`shadow approximate ...`, `trace approximate ...`) yield to unflagged or `visible` ones.
    const Approximation* found = nullptr;
    const Approximation* flagged = nullptr;
    for (const Approximation& a : g.approximations) {
        if (a.target != target) continue;
        if (!a.names.empty() && std::find(a.names.begin(), a.names.end(), name) == a.names.end()) continue;
        const bool for_eye = a.flags.empty() || std::find(a.flags.begin(), a.flags.end(), "visible") != a.flags.end();
        (for_eye ? found : flagged) = &a;
    }
    return found ? found : flagged;
}

}  // namespace mirage

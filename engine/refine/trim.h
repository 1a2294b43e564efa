// Trim and hole loops of a free-form surface, and the surface's parameter grid clipped to them.
//
// A loop is a chain of curve segments (`"curve" tmin tmax`, curves of the group whose control
// points' vectors are (u, v) points in the surface's parameter space, the same parameters as
// its knot vectors and range), sampled under the `approximate trim` (or `approximate curve`)
// statement naming the surface or the curve (default `parametric 1`: degree steps per
// segment) and closed. Loops are oriented so the kept region is on their left: trim loops
// counter-clockwise, holes clockwise; a point is kept where the loops' winding number is not
// zero (with holes only, the whole range is the outer region).
//
// Special points (vectors (u, v) of the vertices a `special` loop lists) become vertices of the
// grid's and the tree's cells where they fall in a cell no loop crosses (the cell is fanned
// around the first one). Special curves are sampled like trim curves into open polylines;
// the delaunay style inserts them and every special point (param_delaunay.h). The clippers here
// insert neither special curves nor special points in crossed cells: they count the points they
// placed (ClippedGrid::specials_placed), and freeform.cpp takes the delaunay style for an
// adaptive surface whose points or curves they cannot hold.
//
// Clipping: every loop edge is split where it crosses a grid line (each crossing computed once,
// so the two cells beside a grid line share it); a cell no loop crosses is kept or dropped
// whole; a crossed cell becomes the polygons bounded by its loop pieces and the parts of its
// own border inside the region, which are triangulated (engine/scene/triangulate). Loop
// vertices lying on the grid's outer border are moved just outside it and the rest by a tiny
// fixed offset, so that no loop vertex lies exactly on a grid line.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/refine/refine_view.h"
#include "engine/scene/elements.h"

namespace mirage {

struct TrimRegion {
    std::vector<std::vector<double>> loops;  // closed polylines, (u, v) pairs, last != first
    bool holes_only = false;                 // no trim loop: the range itself bounds the region
    std::vector<double> specials;            // `special` points, (u, v) pairs
    std::vector<std::vector<double>> special_curves;  // open polylines, (u, v) pairs
    bool empty() const { return loops.empty(); }
};

// The surface's trim and hole loops sampled. `point` maps (u, v) to object space (for length
// and distance criteria of adaptive curve approximations). False after an error (a missing
// curve or basis, a malformed curve).
bool build_trim_region(const Object& o, const Group& g, const Surface& s, const RefineView& view,
                       const std::function<void(double, double, double*)>& point, TrimRegion& out, Diagnostics& diags);

// One curve segment sampled as the trim loops sample it (the same approximation), end points
// included: (u, v) pairs and the curve parameter of each. For `connect`.
bool sample_trim_curve(const Object& o, const Group& g, const Surface& s, const CurveSegment& seg,
                       const RefineView& view, const std::function<void(double, double, double*)>& point,
                       std::vector<double>& uv, std::vector<double>& t, Diagnostics& diags);

// The triangles of the grid U x V (grid point i + j*U.size()) kept by the region; points that
// are not grid points get ids from U.size()*V.size() on, their (u, v) in extra_uv.
struct ClippedGrid {
    std::vector<double> extra_uv;
    std::vector<uint32_t> triangles;  // counter-clockwise in (u, v)
    uint32_t specials_placed = 0;     // special points made vertices (one per uncrossed cell)
};
void clip_grid(const std::vector<double>& U, const std::vector<double>& V, const TrimRegion& region, ClippedGrid& out);

// Cells of any partition of the range into axis-aligned rectangles whose shared sides have
// bit-identical coordinates (the `tree` style's leaves), clipped as clip_grid clips grid cells.
// A side may carry its midpoint (a finer neighbour's corner). Loop edges are split where they
// cross cell sides, each crossing computed from the side's line alone, so both cells beside a
// side get the same point. Uncrossed cells with a midpoint are fanned from it; with a special
// point, around it. Ids below point_uv.size() / 2 are the caller's points, the others extra_uv
// from there on.
inline constexpr uint32_t kNoPoint = UINT32_MAX;
struct ClipCell {
    double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
    uint32_t corner[4] = {};  // (u0, v0), (u1, v0), (u1, v1), (u0, v1)
    uint32_t mid[4] = {kNoPoint, kNoPoint, kNoPoint, kNoPoint};  // of side k: corner k to k+1
};
void clip_cells(const std::vector<double>& point_uv, const std::vector<ClipCell>& cells, const TrimRegion& region,
                ClippedGrid& out);

// True if (u, v) is inside the region (winding number not zero), for tests and specials.
bool trim_inside(const TrimRegion& region, double u, double v);

// True if two edges of the region's loops (of one loop or of two) cross or touch, other than
// neighbours in a loop at their shared point; *u, *v: a point where they do. The clippers'
// cells assume loops that do not (a crossed cell the loops pass through twice is kept or
// dropped whole). Stops looking, and says false, after a bounded number of edge pairs.
bool trim_loops_cross(const TrimRegion& region, double* u, double* v);

}  // namespace mirage

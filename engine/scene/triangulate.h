// Polygon triangulation: the ray tracer (Embree takes triangles only) and object lights need
// triangles.
//
// A polygon is its outer loop followed by its holes, as 3D points. It is projected onto the
// dominant plane of the outer loop's Newell normal; a strictly convex polygon without holes is
// fanned, anything else is ear-clipped after bridging each hole into the outer loop. The
// triangles keep the outer loop's winding. A simple polygon of n vertices with holes of m_i
// vertices gives n - 2 + sum(m_i + 2) triangles; degenerate input (repeated or collinear points,
// zero area, self-touching loops, non-finite coordinates) gives fewer triangles or none, never a
// zero-area or NaN triangle, and the work is bounded (each step removes a vertex).
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "engine/scene/geometry.h"

namespace mirage {

// Working memory reused between polygons, so a mesh is triangulated without per-polygon
// allocation once the buffers have grown.
struct TriangulateScratch {
    struct Node {
        double x, y;
        uint32_t index;     // into the polygon's points
        uint32_t prev, next;
    };
    std::vector<Node> nodes;
    std::vector<uint32_t> holes;  // a node of each hole ring (its rightmost vertex)
};

// Appends the triangles of one polygon to `out`, three indices into `points` each, and returns
// how many were appended. `loop_ends[i]` is the end of loop i in `points` (outer loop first).
uint32_t triangulate(std::span<const Vec3f> points, std::span<const uint32_t> loop_ends,
                     TriangulateScratch& scratch, std::vector<uint32_t>& out);

// A triangle of a polygon group: three vertex indices of the group and its polygon's material.
struct GroupTriangle {
    uint32_t vertex[3];
    uint32_t material;
};

// Triangulates polygon groups, keeping its working memory between groups.
class GroupTriangulator {
public:
    // Appends the triangles of every polygon of `g`: strips and fans as they are, triangles as
    // they are, other polygons (with their holes) through triangulate(). Polygons that reference
    // missing loops, vertices or vectors are skipped, as are triangles without area.
    void triangulate(const Group& g, std::vector<GroupTriangle>& out);

private:
    TriangulateScratch scratch_;
    std::vector<Vec3f> points_;
    std::vector<uint32_t> loop_ends_, local_;
};

// True if the triangle has a non-zero, finite area.
bool has_area(const Vec3f& a, const Vec3f& b, const Vec3f& c);

}  // namespace mirage

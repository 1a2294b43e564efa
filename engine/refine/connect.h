// `connect surf1 curve1 min1 max1 surf2 curve2 min2 max2`: two surfaces of a group meet along
// a trim curve of each, whose parameter ranges correspond linearly (min1 with min2). After both
// are tessellated, each side's vertices on its curve range are given to the other side too
// (the union): a vertex one side lacks is inserted into that side's boundary edge, splitting
// its triangle, and the vertices of a shared parameter take one position (the first
// surface's), so the two boundaries consist of bit-identical vertices and no ray can pass
// between them.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/refine/refined_mesh.h"

namespace mirage {

// A boundary vertex of a mesh on the curve of side `side` (0, 1) of Group::connections
// [connection], at curve parameter t.
struct CurveVertex {
    uint32_t vertex = 0;
    uint32_t connection = 0;
    int side = 0;
    double t = 0;
};

// surfaces[i] was tessellated into meshes[i], its boundary vertices on connection curves in
// on_curves[i]. Connections naming a surface or curve that is not there are warnings
// (`freeform-connect`).
void connect_surfaces(const Group& g, const std::vector<const Surface*>& surfaces, std::span<RefinedMesh> meshes,
                      std::vector<std::vector<CurveVertex>>& on_curves, Diagnostics& diags);

}  // namespace mirage

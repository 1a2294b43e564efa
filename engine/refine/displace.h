// Displacement: tessellated geometry moved by the materials' displacement shaders.
//
// Polygon groups whose triangles have a displacing material become a RefinedMesh that replaces
// the group: triangulated (engine/scene/triangulate), each triangle split uniformly into 4^L
// (edge midpoints shared, so the mesh stays closed), then every vertex displaced once. Refined
// meshes (subdivision and free-form surfaces) are displaced as they are. The level L comes from
// the `approximate displace` statement (options' `approximate displace ... all` first, then the
// group's): `parametric n` is n levels, adaptive criteria choose the level like subdivision
// surfaces do (engine/refine/subdiv.h); without one L = 0 (the vertices as given are moved).
//
// What a displacement shader sees and does (Displacer): the vertex in object space, its unit
// normal (given, or the area-weighted average of the faces around its position), its texture
// spaces, and the material of the first triangle that uses it (so a vertex between two materials
// moves once and the surface does not tear). The shader returns a scalar offset along the normal
// and/or moves the point itself. With `max displace d` (the object's, else the options') the
// offset is clamped to [-d, d] (warned once per object): it is the bound mental ray sizes its
// boxes by, and mirage honours it the same way, although its bounds come from the moved vertices.
// Afterwards the shading normals are recomputed from the displaced triangles (smooth: averaged
// over the faces around each displaced position); texture spaces are kept; derivatives dropped.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/refine/approximation.h"
#include "engine/refine/refine_view.h"
#include "engine/refine/refined_mesh.h"

namespace mirage {

struct Object;

// A material as a refined mesh names it: by name (untagged objects), by label (tagged objects),
// or neither (the placement's material).
struct MaterialRef {
    const std::string* name = nullptr;
    int64_t label = -1;
};

struct DisplacementInput {
    double point[3];
    double normal[3];
    const float* tex = nullptr;  // the vertex's texture spaces, tex_dims[i] floats each
    const uint8_t* tex_dims = nullptr;
    int tex_count = 0;
};

// Calls displacement shaders; provided by the renderer (engine/render/displacement_shading.h)
// for one placement of an object, or by tests.
class Displacer {
public:
    virtual ~Displacer() = default;
    // True if triangles of this material are displaced (it has a displacement shader).
    virtual bool displaces(const MaterialRef& material) const = 0;
    // The displaced position of the vertex `in` under `material`'s displacement shader; false if
    // the shader failed (the vertex stays).
    virtual bool displace(const MaterialRef& material, const DisplacementInput& in, double out[3]) = 0;
};

struct DisplaceSettings {
    std::optional<ResolvedApproximation> approximation;  // the options' override, if any
    std::optional<double> max_displace;                  // the options' `max displace`
    size_t max_triangles = size_t(1) << 24;              // per mesh (the level is lowered)
};

// The group's displaced mesh (its `replaces` set to `g`), appended to `out`; nothing when no
// triangle of the group is displaced. False after an error.
bool displace_group(const Object& o, const Group& g, Displacer& displacer, const RefineView& view,
                    const DisplaceSettings& settings, std::vector<RefinedMesh>& out, Diagnostics& diags);

// Displaces a refined mesh of `o` in place when any of its triangles is displaced.
bool displace_mesh(const Object& o, RefinedMesh& mesh, Displacer& displacer, const DisplaceSettings& settings,
                   Diagnostics& diags);

}  // namespace mirage

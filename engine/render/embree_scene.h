// The scene's polygon geometry as Embree geometry, and what a hit tells the shading state.
//
// One Embree scene per object (its polygon groups triangulated, trilists as they are) and one
// Embree instance per placement, so memory follows unique geometry; an object placed once is
// put into the top-level scene directly, in world space (EmbreeBuildPolicy). Polygons are triangulated
// robustly (convex, concave, with holes; degenerate and collinear input yields valid triangles or
// none, never garbage). Each triangle keeps its polygon's vertex references, so the shading
// state gets interpolated normals, texture spaces, bump bases and derivatives.
//
// Ray masks select by ray kind and the resolved instance flags (engine/scene/flatten.h):
// visible for eye rays, shadow (cast) for shadow rays, reflection/refraction/transparency
// (cast) for those rays. The renderer passes the mask of the ray it traces.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include <embree3/rtcore.h>

#include "engine/core/diagnostics.h"
#include "engine/scene/database.h"
#include "engine/scene/flatten.h"
#include "shader.h"

namespace mirage {

struct RefinedScene;

// Ray-kind bits of the Embree geometry mask.
enum RayMask : unsigned {
    kMaskEye = 1u << 0,
    kMaskShadow = 1u << 1,
    kMaskReflection = 1u << 2,
    kMaskRefraction = 1u << 3,
    kMaskTransparency = 1u << 4,
    kMaskProbe = 1u << 5,  // mi_trace_probe: every traceable object
};

// Per-hit storage the state's pointers (tex_list, bump lists, derivs) point into. One per
// state that is filled; owned by the caller (renderer), reused. Whole cache lines: each
// render thread writes its own at every hit.
struct alignas(64) HitStorage {
    miVector tex[MAX_TEX];
    miVector bump_x[MAX_TEX], bump_y[MAX_TEX];
    miVector derivs[NO_DERIVS];
};

// How the top-level scene is made.
struct EmbreeBuildPolicy {
    // An object with a single placement puts its triangles into the top-level scene in world
    // space instead of behind an Embree instance: one BVH level less per ray, the same memory
    // (the object's own scene is then not built). Objects placed more than once are instanced.
    bool flatten_single_placements = true;
};

// The hit point fill_state gives state->point: org + t dir, in this order (the shadow prefetch
// computes the same point for its rays and must get the same bits).
inline miVector hit_point(const RTCRayHit& rh) {
    const float t = rh.ray.tfar;
    return {rh.ray.org_x + t * rh.ray.dir_x, rh.ray.org_y + t * rh.ray.dir_y, rh.ray.org_z + t * rh.ray.dir_z};
}
inline miVector hit_point(const RTCRayHit16& p, int i) {
    const float t = p.ray.tfar[i];
    return {p.ray.org_x[i] + t * p.ray.dir_x[i], p.ray.org_y[i] + t * p.ray.dir_y[i], p.ray.org_z[i] + t * p.ray.dir_z[i]};
}

class EmbreeScene {
public:
    // Materials are looked up by name in `db`. The database and the flat scene must outlive this
    // object unchanged: their vector tables and trilists are shared with Embree, not copied.
    // `refined` (may be null) holds the tessellated free-form, subdivision and displaced surfaces
    // of the job (engine/refine); it must outlive this object unchanged, like the database.
    EmbreeScene(RTCDevice device, const Database& db, const FlatScene& scene, Diagnostics& diags,
                EmbreeBuildPolicy policy = {}, const RefinedScene* refined = nullptr);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // Builds every object and instance; false (with diagnostics) on an error. Free-form and
    // subdivision surfaces are rendered from `refined`; without it they are skipped with a warning.
    bool build();
    RTCScene scene() const;

    // Fills the hit fields of `state` from a ray that hit (rayhit.hit.geomID valid): point
    // (org + t dir), dist, normal_geom and normal (unit, world space, facing the ray; inv_normal
    // set when flipped), dot_nd, bary, pri (non-null), pri_idx, instance (the instance tag),
    // material (instance material / per-polygon material, as tag; 0 if none), label, tex_list,
    // bump_x_list, bump_y_list, derivs (pointing into `storage`), motion (the vertices' first motion
    // vector interpolated, world space, per shutter interval; zero without one), and what the
    // hit carries (returned through *facts: the count of texture spaces, whether derivs[0..1] and
    // derivs[2..4] hold the surface's derivatives, for mi_query's miQ_GEO_HAS_DERIVS[2]).
    struct HitFacts {
        int textures = 0;
        bool derivs = false, derivs2 = false;
    };
    void fill_state(const RTCRayHit& rayhit, miState& state, HitStorage& storage, HitFacts* facts) const;
    // The world-space geometric normal of a hit, unnormalized and not yet turned toward the ray
    // (fill_state's normal_geom before those two steps).
    miVector geometric_normal(const RTCRayHit& rayhit) const;
    miVector geometric_normal(const RTCRayHit16& packet, int lane) const;

    size_t triangle_count() const;   // unique triangles (not instanced copies)
    size_t instance_count() const;
    // The `face` flag ('f', 'b' or 'a') of the placement a hit belongs to; culling is the
    // renderer's, against state.inv_normal.
    char face_of(const RTCRayHit& rayhit) const;
    // True if some placement's `face` flag excludes a side (then every query must see hits).
    bool any_face_restriction() const;
    // True if some placement is behind an Embree instance (not flattened into the top level).
    bool any_embree_instance() const;
    // Every material a hit can report (placements', per-polygon and by-label), each once.
    std::vector<miTag> materials() const;
    // The triangle of a hit (state->pri and pri_idx, as fill_state set them) in its object's
    // space: its corners and texture space `space`'s coordinates at them (x, y, z; missing
    // components 0). False for another kind of primitive or a space the triangle does not have.
    static bool triangle_texture(const void* pri, int pri_idx, int space, miVector pos[3], miVector tex[3]);
    // Per-vertex data of a hit's triangle in its object's space (mi_tri_vectors): `which` 'p'
    // positions, 'n' normals, 't' texture space `space`, 'u' / 'v' its bump basis vectors
    // (polygon groups with bump vectors), 'm' the first motion vectors. False when the triangle
    // has no such data.
    static bool triangle_vectors(const void* pri, int pri_idx, int which, int space, miVector out[3]);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mirage

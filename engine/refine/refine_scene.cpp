#include "engine/refine/refine_scene.h"

#include <cmath>
#include <limits>
#include <unordered_map>

#include "engine/refine/subdiv.h"
#include "engine/scene/elements.h"

namespace mirage {

RefineView refine_view_of(const FlatScene& scene, const Placement& placement) {
    RefineView view;
    if (!scene.camera) return view;
    const Camera& c = *scene.camera;
    view.available = true;
    view.object_to_camera = multiply(placement.local_to_world, scene.camera_placement.world_to_local);
    view.focal = c.focal;
    view.aperture = c.aperture;
    view.x_resolution = double(c.xres);
    view.orthographic = c.orthographic;
    return view;
}

bool needs_refinement(const Object& o) {
    for (const Group& g : o.groups)
        if (!g.ccmeshes.empty() || !g.subdivision_surfaces.empty()) return true;
    return false;
}

RefinedScene refine_scene(const FlatScene& scene, Diagnostics& diags) {
    RefinedScene refined;
    // The placement nearest the camera, per object.
    std::unordered_map<const Object*, std::pair<const Placement*, double>> nearest;
    std::vector<const Object*> order;  // first-placement order: deterministic output
    for (const Placement& p : scene.objects) {
        if (!p.item || p.item->kind != ElementKind::object) continue;
        const auto& o = static_cast<const Object&>(*p.item);
        if (!needs_refinement(o)) continue;
        const RefineView v = refine_view_of(scene, p);
        const auto& m = v.object_to_camera.m;
        const double d = v.available ? std::sqrt(m[12] * m[12] + m[13] * m[13] + m[14] * m[14])
                                     : std::numeric_limits<double>::infinity();
        auto [it, added] = nearest.emplace(&o, std::make_pair(&p, d));
        if (added) order.push_back(&o);
        else if (d < it->second.second) it->second = {&p, d};
    }
    for (const Object* o : order) {
        const RefineView view = refine_view_of(scene, *nearest[o].first);
        std::vector<RefinedMesh> meshes;
        for (const Group& g : o->groups) refine_subdivision_surfaces(*o, g, view, meshes, diags);
        refined.objects.emplace(o, std::move(meshes));
    }
    return refined;
}

}  // namespace mirage

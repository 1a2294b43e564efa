#include "engine/refine/refine_scene.h"

#include <cmath>
#include <limits>
#include <unordered_map>

#include "engine/refine/freeform.h"
#include "engine/refine/subdiv.h"
#include "engine/scene/elements.h"

namespace mirage {

namespace {

// The options' displacement settings: `displace on|off`, `max displace f` and
// `approximate displace tech ... all` (kept by the reader as a setting whose arguments are the
// technique's keywords, each followed by its numbers).
struct OptionsDisplacement {
    bool enabled = true;
    DisplaceSettings settings;
};

OptionsDisplacement options_displacement(const Options* options, Diagnostics& diags) {
    OptionsDisplacement d;
    if (!options) return d;
    for (const Setting& s : options->settings) {
        if (s.key == "displace" && !s.args.empty()) {
            const Value& v = s.args.front();
            d.enabled = v.kind == ValueKind::boolean ? v.boolean : v.text != "off";
        } else if (s.key == "max displace" && !s.args.empty() && !s.args.front().numbers.empty()) {
            d.settings.max_displace = s.args.front().numbers.front();
        } else if (s.key == "approximate displace") {
            Approximation a;
            a.loc = s.loc;
            a.target = "displace";
            for (const Value& v : s.args) {
                if (v.kind == ValueKind::string) {
                    Setting t;
                    t.key = v.text;
                    t.loc = v.loc;
                    a.technique.push_back(std::move(t));
                } else if (!a.technique.empty()) {
                    a.technique.back().args.push_back(v);
                }
            }
            d.settings.approximation = resolve_approximation(a, diags);
        }
    }
    return d;
}

}  // namespace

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
        if (!g.ccmeshes.empty() || !g.subdivision_surfaces.empty() || !g.surfaces.empty()) return true;
    return false;
}

RefinedScene refine_scene(const FlatScene& scene, Diagnostics& diags, const DisplacerFor& displacer_for) {
    RefinedScene refined;
    const OptionsDisplacement od = options_displacement(scene.options, diags);
    const bool displacing = od.enabled && displacer_for;
    // The placement nearest the camera, per object, and whether placements differ in material.
    struct Nearest {
        const Placement* placement;
        double distance;
        bool materials_differ;
    };
    std::unordered_map<const Object*, Nearest> nearest;
    std::vector<const Object*> order;  // first-placement order: deterministic output
    for (const Placement& p : scene.objects) {
        if (!p.item || p.item->kind != ElementKind::object) continue;
        const auto& o = static_cast<const Object&>(*p.item);
        if (!needs_refinement(o) && !displacing) continue;
        const RefineView v = refine_view_of(scene, p);
        const auto& m = v.object_to_camera.m;
        const double d = v.available ? std::sqrt(m[12] * m[12] + m[13] * m[13] + m[14] * m[14])
                                     : std::numeric_limits<double>::infinity();
        auto [it, added] = nearest.emplace(&o, Nearest{&p, d, false});
        if (added) {
            order.push_back(&o);
            continue;
        }
        it->second.materials_differ |= p.materials != it->second.placement->materials;
        if (d < it->second.distance) it->second.placement = &p, it->second.distance = d;
    }
    for (const Object* o : order) {
        const Nearest& n = nearest[o];
        const RefineView view = refine_view_of(scene, *n.placement);
        std::vector<RefinedMesh> meshes;
        for (const Group& g : o->groups) {
            refine_surfaces(*o, g, view, meshes, diags);
            refine_subdivision_surfaces(*o, g, view, meshes, diags);
        }
        if (displacing) {
            std::unique_ptr<Displacer> displacer = displacer_for(*o, *n.placement);
            if (displacer) {
                const size_t refined_count = meshes.size();
                for (const Group& g : o->groups) displace_group(*o, g, *displacer, view, od.settings, meshes, diags);
                for (size_t i = 0; i < refined_count; ++i) displace_mesh(*o, meshes[i], *displacer, od.settings, diags);
                if (meshes.size() > refined_count && n.materials_differ)
                    diags.warning(o->loc, "displacement",
                                  "object \"" + o->name + "\" is placed with different materials; it is displaced "
                                  "once, with the materials of its placement nearest the camera");
            }
        }
        if (!meshes.empty() || needs_refinement(*o)) refined.objects.emplace(o, std::move(meshes));
    }
    return refined;
}

}  // namespace mirage

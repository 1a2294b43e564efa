// The refinement step of a render job: every placed object's free-form surfaces, subdivision
// surfaces and ccmeshes made into RefinedMeshes (engine/refine/refined_mesh.h), and displaced
// geometry moved by its displacement shaders, once per object, before the renderer builds its
// Embree scene.
//
// An object is refined once for all its placements. View-dependent approximations, and the
// materials that decide displacement, are those of the object's placement nearest the camera
// (distance from the camera to the object's origin): the one needing the finest tessellation.
// An object whose placements have different displacement materials is warned about once.
//
// The options' `displace off` turns displacement off; their `max displace` and
// `approximate displace ... all` apply to every object (an object's own `max displace` wins).
#pragma once
#include <functional>
#include <memory>

#include "engine/core/diagnostics.h"
#include "engine/refine/displace.h"
#include "engine/refine/refined_mesh.h"
#include "engine/refine/refine_view.h"
#include "engine/scene/flatten.h"

namespace mirage {

struct Object;

// The view of a placement: its local_to_world followed by the job camera's world_to_camera.
RefineView refine_view_of(const FlatScene& scene, const Placement& placement);

// True if `o` has geometry that always needs refinement (free-form and subdivision surfaces).
bool needs_refinement(const Object& o);

// Makes the displacer for one placement of an object (null: nothing displaces there).
using DisplacerFor = std::function<std::unique_ptr<Displacer>(const Object&, const Placement&)>;

// Refines every placed object of the job that needs it, and displaces what the displacer says.
// Errors are reported (the surfaces that failed are left out); the result holds what was made.
RefinedScene refine_scene(const FlatScene& scene, Diagnostics& diags, const DisplacerFor& displacer_for = {});

}  // namespace mirage

// The refinement step of a render job: every placed object's free-form surfaces, subdivision
// surfaces and ccmeshes made into RefinedMeshes (engine/refine/refined_mesh.h), once per
// object, before the renderer builds its Embree scene.
//
// View-dependent approximations use the object's placement nearest the camera (the one
// needing the finest tessellation; distance from the camera to the object's origin).
#pragma once
#include "engine/core/diagnostics.h"
#include "engine/refine/refined_mesh.h"
#include "engine/refine/refine_view.h"
#include "engine/scene/flatten.h"

namespace mirage {

struct Object;

// The view of a placement: its local_to_world followed by the job camera's world_to_camera.
RefineView refine_view_of(const FlatScene& scene, const Placement& placement);

// True if `o` has geometry that needs refinement.
bool needs_refinement(const Object& o);

// Refines every placed object of the job that needs it. Errors are reported (the object's
// surfaces that failed are left out); the result holds what was made.
RefinedScene refine_scene(const FlatScene& scene, Diagnostics& diags);

}  // namespace mirage

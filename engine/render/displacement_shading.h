// The renderer's side of displacement (engine/refine/displace.h): a Displacer that calls the
// materials' displacement shaders through the shader runtime, for one placement of an object.
//
// The state a displacement shader gets, as mental ray gives it: type miRAY_DISPLACE, point and
// normal (= normal_geom) of the vertex in object space, its texture spaces in tex_list, the
// material and the instance of the placement, dist 0, no ray (dir = -normal, org = point). It
// returns a scalar offset along the normal (miScalar result), and may move state->point itself;
// the vertex goes to the final state->point plus the offset along the normal it was given.
// Calls run on the job's main thread, one vertex at a time, in mesh order (deterministic).
#pragma once
#include <memory>

#include "engine/host/shader_runtime.h"
#include "engine/refine/displace.h"
#include "engine/scene/flatten.h"

namespace mirage {

// Null when no material the placement can give `o` has a displacement shader.
std::unique_ptr<Displacer> make_shader_displacer(const ShaderRuntime& runtime, ThreadContext& ctx, const Object& o,
                                                 const Placement& placement);

}  // namespace mirage

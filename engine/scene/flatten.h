// Flattening: a render job's instance tree into world-space placements, with mental ray's
// conventions. Points are row vectors; an instance's `transform` maps its parent's (world) space to
// its local space, so a leaf's local_to_world is the product of the inverses from leaf to root:
//   world_to_local = T_root * ... * T_leaf,   local_to_world = inverse(world_to_local).
// Flags and materials inherit down the tree: the instance nearest the leaf wins, except that an
// upper instance's `override material` wins over those below it.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/scene/database.h"

namespace mirage {

struct ResolvedFlags {
    bool visible = false, shadowmap = false, select = false, hardware = false;
    uint8_t shadow = 0, reflection = 0, refraction = 0, transparency = 0, caustic = 0, globillum = 0,
            finalgather = 0;  // 2-bit modes: bit 0 = cast (seen by these rays), bit 1 = receive
    char face = 'a';          // 'f' front, 'b' back, 'a' both
};

struct Placement {
    std::vector<std::string> path;  // instance names, root first
    const Instance* instance = nullptr;
    const Element* item = nullptr;  // object, light or camera
    Matrix4 world_to_local, local_to_world;
    std::optional<Matrix4> motion_world_to_local;
    ResolvedFlags flags;
    std::vector<std::string> materials;
    bool material_array = false;
    std::optional<LightList> lights, shadow_lights;
};

struct FlatScene {
    const Options* options = nullptr;
    const Camera* camera = nullptr;
    Placement camera_placement;  // world_to_local is world -> camera
    std::vector<Placement> objects;
    std::vector<Placement> lights;
};

// What an object's own `transform` (mi1 objects, legacy camera-space scenes) means. Its
// direction is not confirmed by any source (language reference §16.1, open question 2):
//   world_to_object  like an instance transform: parent (world or camera) space -> object space;
//                    the default, the convention everywhere else in the format
//   object_to_world  the inverse reading
//   ignore           the matrix is not applied (mirage before 0.1 did this)
enum class ObjectTransform : uint8_t { world_to_object, object_to_world, ignore };

struct FlattenPolicy {
    // mental ray's defaults for flags nobody sets are not documented (language reference §16.2):
    // off by default, on with this switch.
    bool unset_flags_on = false;
    // An object's own `transform` is the innermost factor of its placement (see ObjectTransform).
    ObjectTransform object_transform = ObjectTransform::world_to_object;
    uint32_t max_depth = 64;
    uint64_t max_placements = 1ull << 24;
};

// Returns false (with diagnostics) if the job cannot be placed: undefined root, camera or options,
// an instance cycle, or a camera instance outside the root.
bool flatten(const Database& db, const RenderJob& job, const FlattenPolicy& policy, Diagnostics& diags,
             FlatScene& out);

}  // namespace mirage

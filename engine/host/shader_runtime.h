// ShaderRuntime: the scene's shaders made callable. Built once per render job from the database
// and the flattened scene, then read concurrently by every render thread.
//
// build() turns every shader call of the scene into a miFunction (shader_function.h): named
// shaders, the shader lists of materials, lights, cameras, textures and options, and the inner
// shaders of every phenomenon instance. It loads the linked libraries, resolves entry points,
// fills parameter blocks, wires connections (`= "shader"`, `= "shader.member"`,
// `= interface "p"`) and rejects connection cycles and type mismatches with located errors.
// init_shaders() then runs the _init functions; exit_shaders() the _exit functions in reverse.
//
// Tags. Shaders see database elements by tag (miTag). Elements keep their database tags;
// anonymous shader calls, phenomenon inner shaders and interned strings get tags above the
// database's. tag_kind() says what a tag is.
//
// Diagnostic ids (stable; see docs/diagnostics.md):
//   connection-cycle      error    shader connections form a loop
//   connection-type       error    connected result type differs from the parameter type
//   connection-target     error    a connection names no shader (or no such result member)
//   missing-declaration   error    a shader call names no declared shader
//   unsupported-phenomenon error   phenomenon with a material/light root, or nested too deep
//   fallback-shader       warning  a missing shader is replaced (with fallback_shaders)
//   parameter-value       warning  a value of the wrong kind was left zero
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/host/shader_function.h"
#include "engine/host/shader_library.h"
#include "engine/host/thread_context.h"
#include "engine/host/trace_hooks.h"
#include "engine/scene/database.h"
#include "engine/scene/flatten.h"
#include "engine/texture/texture_store.h"
#include "shader.h"

namespace mirage {

struct ThreadContext;

struct RuntimeOptions {
    SearchPath search;              // where `link` looks for libraries
    bool fallback_shaders = false;  // missing libraries/shaders: warn and use a fallback
    int threads = 1;                // render threads (sizes the per-thread shader slots)
    // The texture system for file and inline-pixel textures (engine/texture). Null: their
    // lookups return black and miFALSE (reported once), as in --check-shaders.
    TextureStore* textures = nullptr;
};

// One light instance as shaders see it: placed, in world (internal) space.
struct LightInstance {
    miTag tag = 0;                 // the light instance (what `light` parameters hold)
    const Light* light = nullptr;
    const Placement* placement = nullptr;
    miVector origin{0, 0, 0};      // world space
    miVector direction{0, 0, -1};  // world space, unit: where the light shines
    miVector area_u{0, 0, 0}, area_v{0, 0, 0};  // world space (rectangle edges, disc normal, cylinder axis)
    float area_radius = 0;         // world-space radius (scaled by the placement)
    int samples_u = 1, samples_v = 1;
    const miFunction* shader = nullptr;  // first of the light's shader list
    miMatrix world_to_local{}, local_to_world{};
    // Object lights: the world-space triangles (3 corners each) of the object instance the light
    // names, and the running sum of their areas (the last is the total), for sampling by area.
    std::vector<miVector> object_triangles;
    std::vector<float> object_area_sum;
};

// From the point p toward the light point `at`: the unit direction (0, 0, 1 when they coincide)
// and the distance. mi_sample_light's arithmetic, shared with the renderer's shadow prefetch
// (engine/render/shadow_prefetch.h), whose rays must have the same bits as the ones the light
// shader asks for.
inline void toward_light_point(const miVector& p, const miVector& at, miVector& unit, float& distance) {
    const float dx = at.x - p.x, dy = at.y - p.y, dz = at.z - p.z;
    distance = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (distance > 0) {
        const float inv = 1.0f / distance;
        unit = {dx * inv, dy * inv, dz * inv};
    } else {
        unit = {0, 0, 1};
    }
}

// A material's shader slots (first function of each list; null when empty).
struct MaterialShaders {
    miTag tag = 0;
    const Material* material = nullptr;
    std::array<const miFunction*, static_cast<size_t>(MaterialSlot::count)> slots{};
    const miFunction* slot(MaterialSlot s) const { return slots[static_cast<size_t>(s)]; }
};

struct TextureEntry {
    miTag tag = 0;
    const Texture* texture = nullptr;
    const miFunction* shader = nullptr;  // shader textures
    const ImageTexture* image = nullptr; // file and inline-pixel textures, prepared at build()
};

enum class TagKind : uint8_t { none, function, string, light, material, texture, element };

class ShaderRuntime {
public:
    ShaderRuntime(const Database& db, const FlatScene& scene, ShaderLibraries& libraries,
                  RuntimeOptions options, Diagnostics& diags);
    ~ShaderRuntime();
    ShaderRuntime(const ShaderRuntime&) = delete;
    ShaderRuntime& operator=(const ShaderRuntime&) = delete;

    // Loads libraries and builds every function. False if an error was reported.
    bool build();
    // Runs global and instance _init functions (scene order) on `ctx`'s thread. Once. False if
    // a shader crashed in its init (it is disabled and the crash logged as an error) or called
    // mi_fatal: the render must not start.
    bool init_shaders(ThreadContext& ctx);
    // Runs _exit functions in reverse order of their inits. Once; also run by the destructor.
    void exit_shaders(ThreadContext& ctx);

    // ---- the scene as shaders see it
    // Inline: these are on the shading path (every mi_call_shader, mi_sample_light, material call).
    TagKind tag_kind(miTag tag) const { return tag < tags_.size() ? tags_[tag].kind : TagKind::none; }
    const miFunction* function(miTag tag) const {
        return tag_kind(tag) == TagKind::function ? functions_[tags_[tag].index].get() : nullptr;
    }
    const LightInstance* light(miTag tag) const {
        return tag_kind(tag) == TagKind::light ? &lights_[tags_[tag].index] : nullptr;
    }
    const MaterialShaders* material(miTag tag) const {
        return tag_kind(tag) == TagKind::material ? &materials_[tags_[tag].index] : nullptr;
    }
    const TextureEntry* texture(miTag tag) const;
    const char* string(miTag tag) const;
    const Element* element(miTag tag) const;  // database elements (instances, objects, ...)
    miTag tag_of(std::string_view name) const;  // a database element by name; 0 if none
    const std::vector<miTag>& global_lights() const { return global_lights_; }
    const Placement* placement_of_instance(miTag instance) const;
    // An instance's matrices (world -> local, local -> world) as floats; null if not placed.
    const miScalar* instance_world_to_local(miTag instance) const;
    const miScalar* instance_local_to_world(miTag instance) const;
    // The effective light list of an object instance (its `light` list, inclusive or
    // exclusive), or null when it has none (then every global light applies).
    const std::vector<miTag>* instance_lights(miTag instance) const;
    miCamera& camera() { return camera_; }
    miOptions& options() { return options_; }
    const miMatrix& world_to_camera() const { return world_to_camera_; }
    const miMatrix& camera_to_world() const { return camera_to_world_; }
    miTag camera_instance() const { return camera_instance_; }
    const MaterialShaders* camera_shaders() const { return &camera_slots_; }  // volume/environment slots
    const miFunction* lens() const { return lens_; }
    // The camera's `output` shaders in statement order (null: the shader could not be built).
    const std::vector<const miFunction*>& output_shaders() const { return output_shaders_; }
    const std::vector<std::string>& fallbacks() const { return fallback_report_; }
    const std::vector<std::unique_ptr<miFunction>>& functions() const { return functions_; }
    const FlatScene& scene() const { return scene_; }
    int threads() const { return options_in_.threads; }
    TextureStore* textures() const { return options_in_.textures; }

    // ---- shading (thread safe; `state->ts` must be a ThreadContext of this runtime)
    void set_trace_hooks(const TraceHooks& hooks) { hooks_ = hooks; }
    const TraceHooks& trace_hooks() const { return hooks_; }

    // Calls `f` (and the rest of its shader list) on `state` as a shader of `type`.
    miBoolean call(const miFunction* f, void* result, miState* state, miShader_type type,
                   void* arg = nullptr) const;
    // mi_eval: the value of the parameter at `param` of the shader running on `state`.
    void* eval(miState* state, void* param) const;
    // A fresh state for `ctx`'s thread: version, camera, options, global lock, ts, thread set;
    // type miRAY_NONE; no hit; everything else zero. The renderer fills in the ray and the hit.
    void prepare_state(miState& state, ThreadContext& ctx) const;
    // The lock behind state->global_lock.
    miLock global_lock() const { return global_lock_; }

private:
    struct Scope;  // name scope of a phenomenon instance while it is built
    // Links are wired after every function exists (connections may point forward).
    struct PendingLink {
        miFunction* function;
        ParamLink link;
        Scope* scope;  // owned by scopes_
    };
    // Builds a shader list; the first function gets `first_tag` (0: a new tag).
    const miFunction* build_list(const ShaderList& list, const std::string& owner, Scope* scope, int depth,
                                 miTag first_tag = 0);
    miFunction* build_call(const ShaderCall& call, const std::string& owner, Scope* scope, int depth, miTag tag);
    miFunction* build_phenomenon(const ShaderCall& call, const Declaration& decl, const std::string& owner,
                                 Scope* scope, int depth, miTag tag);
    miFunction& new_function(miTag tag, const Declaration* decl, const std::string& owner, SourceLocation loc);
    void fill_block(miFunction& f, const ShaderCall& call, const Declaration& decl, Scope* scope);
    const ParamLayout& layout_of(const std::vector<ParamDecl>& params);
    void wire_links();
    void wire_one(PendingLink& p);
    void check_cycles();
    void build_lights();
    void build_camera_and_options();
    void load_libraries();
    miTag new_tag(TagKind kind, uint32_t index);
    miTag intern_string(const std::string& text);
    miTag resolve_name(const std::string& name, ParamType type, Scope* scope);
    const miFunction* named_function(const std::string& name, Scope* scope) const;
    void make_fallback(miFunction& f, const std::string& why);
    void report(bool as_error, const SourceLocation& loc, const std::string& id, const std::string& msg);
    bool build_object_light(const Light& light, LightInstance& li);

    const Database& db_;
    const FlatScene& scene_;
    ShaderLibraries& libs_;
    RuntimeOptions options_in_;
    Diagnostics& diags_;

public:
    struct TagEntry {
        TagKind kind = TagKind::none;
        uint32_t index = 0;
    };

private:
    std::vector<TagEntry> tags_;
    std::vector<std::unique_ptr<miFunction>> functions_;
    std::vector<std::unique_ptr<std::string>> strings_;
    std::unordered_map<std::string, miTag> string_tags_;
    std::vector<LightInstance> lights_;
    std::vector<MaterialShaders> materials_;
    std::vector<TextureEntry> textures_;
    std::vector<miTag> global_lights_;
    std::unordered_map<miTag, const Placement*> instance_placements_;
    struct InstanceMatrices {
        miMatrix world_to_local, local_to_world;
    };
    std::unordered_map<miTag, InstanceMatrices> instance_matrices_;
    std::unordered_map<miTag, std::vector<miTag>> instance_lights_;
    std::unordered_map<const Element*, const miFunction*> named_shaders_;  // NamedShader -> first function
    std::vector<ResolvedShader> resolved_;  // kept alive for the functions' entry points
    std::vector<std::string> fallback_report_;

    std::vector<PendingLink> pending_;
    std::vector<std::unique_ptr<Scope>> scopes_;
    std::unordered_map<const void*, std::unique_ptr<ParamLayout>> layouts_;  // by params vector
    std::unordered_map<const Light*, const miFunction*> light_shaders_;

    miCamera camera_{};
    miOptions options_{};
    miMatrix world_to_camera_{}, camera_to_world_{};
    miTag camera_instance_ = 0;
    MaterialShaders camera_slots_{};
    const miFunction* lens_ = nullptr;
    std::vector<const miFunction*> output_shaders_;
    TraceHooks hooks_;
    miLock global_lock_{};

    // Lifecycle bookkeeping: which declarations had their global init, in order.
    struct GlobalInit {
        const miFunction* first = nullptr;
        ShaderInitFn init = nullptr;
        ShaderExitFn exit = nullptr;
        bool wants_instances = false;
    };
    std::vector<GlobalInit> global_inits_;
    std::vector<void*> global_users_;  // USERPTR slots of the global inits, by global_inits_ index
    std::vector<miFunction*> instance_inits_;
    bool inited_ = false, exited_ = false;
    bool lifecycle_fault_ = false;  // a shader crashed in init or exit
};

// The runtime of the state's thread (ThreadContext::runtime); null outside a render.
inline const ShaderRuntime* runtime_of(const miState* state) {
    const ThreadContext* ctx = context_of(state);
    return ctx ? ctx->runtime : nullptr;
}

}  // namespace mirage

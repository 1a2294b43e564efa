// ShaderBench: calls shaders outside a render, on a state the caller builds. For unit tests of
// shaders (mirage's own and authors'), and for the shader test kit.
//
//   ShaderBench bench;
//   ASSERT_TRUE(bench.load(R"(
//       link "base.so"
//       $include <base.mi>
//       light "l" "mib_light_point" ("color" 1 1 1) origin 0 0 0 end light
//       instance "li" "l" end instance
//       material "m" "mib_illum_lambert" ("diffuse" .5 .5 .5, "lights" ["li"]) end material
//   )")) << bench.diagnostics();
//   miState& s = bench.hit({0, 0, -5}, {0, 0, 1}, {0, 0, -10});  // point, normal, ray origin
//   miColor c;
//   bench.call_material(bench.tag("m"), &c);
//
// load() reads the text as a scene file (named `virtual_path`, in the current folder), loads the
// libraries it links (search: scene folder, ShaderBenchOptions::library_dirs, MI_LIBRARY_PATH,
// mirage's shader folder next to the executable) and builds the shader runtime for its first
// render job. A text without a `render` statement gets one: a camera instance "bench_camera"
// at the origin looking down -z, options "bench_options", and a root group "bench_root" holding
// every instance the text defines outside a group. Init shaders run in load(); exit shaders run
// in the destructor (or in finish()).
//
// There is no geometry: rays traced by shaders leave the scene (the environment shader, if any,
// answers), shadow rays are unoccluded and probes miss, unless the caller installs other trace
// hooks (engine/host/trace_hooks.h).
#pragma once
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/host/shader_library.h"
#include "shader.h"

namespace mirage {

class ShaderRuntime;
struct ThreadContext;

struct ShaderBenchOptions {
    std::vector<std::string> library_dirs;  // like -L
    std::vector<std::string> include_dirs;  // like -I
    bool fallback_shaders = false;          // like --fallback-shaders
    bool capture_log = true;                // collect log lines in log() instead of stderr
    int threads = 1;                        // render threads the runtime is built for (TLS slots)
    std::vector<BuiltinShader> builtins;    // shaders compiled into the program (ShaderLibraries::add_builtin)
    // Image textures: found in the scene's folder (that of virtual_path), these (like -T) and
    // MI_TEXTURE_PATH; read through the texture system (engine/texture). Lookups have no
    // footprint (no geometry): they read the finest level.
    std::vector<std::string> texture_dirs;
    bool texture_fallback = false;          // like --texture-fallback
};

class ShaderBench {
public:
    explicit ShaderBench(ShaderBenchOptions options = {});
    ~ShaderBench();
    ShaderBench(const ShaderBench&) = delete;
    ShaderBench& operator=(const ShaderBench&) = delete;

    // Reads and prepares a scene; false with diagnostics() saying why (or, when a shader's init
    // crashed or called mi_fatal, log() saying which).
    bool load(std::string_view mi_text, std::string_view virtual_path = "bench.mi");
    // Every diagnostic so far, formatted ("path:line:col: error: message [id]" lines).
    std::string diagnostics() const;
    // Log lines (shader messages, host messages) captured since construction.
    const std::vector<std::string>& log() const;

    ShaderRuntime& runtime();
    // The tag of a named element: shader, material, texture, light, instance; 0 if none.
    miTag tag(std::string_view name) const;

    // Resets the state to an eye-ray hit: ray from `org` hitting `point` with the shading and
    // geometric normal `normal` (flipped to face the ray if needed), texture space 0 =
    // (0, 0, 0), dist = |point - org|, raster position (0.5, 0.5), thread 0, no instance.
    miState& hit(const miVector& point, const miVector& normal, const miVector& org);
    // The state of the last hit() (or a default one).
    miState& state();

    // Calls a shader by tag on state() as a shader of `type`; returns its result. The result
    // buffer must be large enough for the shader's declared result type.
    miBoolean call_shader(miTag shader, void* result, miShader_type type = miSHADER_MATERIAL);
    // Calls the material shader of a material on state() (state->material set to it).
    miBoolean call_material(miTag material, miColor* result);

    // Runs exit shaders now (the destructor does it otherwise). Idempotent.
    void finish();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mirage

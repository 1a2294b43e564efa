// The ray tracer: intersects rays with the Embree scene and shades what they meet.
//
// The Tracer is the shader runtime's TraceHooks: every mi_trace_* call from a shader lands here.
// Hits call the material's shader; rays that leave the scene get the environment (the
// material's, else the camera's). Faces an instance's `face` flag excludes are passed through.
//
// Shadows: a shadow ray from the shaded point toward the light sample meets occluders in order;
// at each the material's shadow shader (if any) filters the light colour, an occluder without
// one blocks it.
#pragma once
#include <limits>

#include "engine/host/shader_runtime.h"
#include "engine/host/trace_hooks.h"
#include "engine/render/camera_model.h"
#include "engine/render/embree_scene.h"
#include "engine/render/render_worker.h"

namespace mirage {

class Tracer {
public:
    Tracer(const ShaderRuntime& runtime, const EmbreeScene& scene, const CameraModel& camera)
        : runtime_(runtime), scene_(scene), camera_(camera) {}

    // The hooks to install in the runtime (set_trace_hooks) before rendering.
    TraceHooks hooks();

    // The primary ray of an eye sample: s->org, s->dir set by the caller (camera), traced from
    // the near clip and shaded (or given the environment). Counts an eye ray.
    miBoolean trace_primary(miColor* result, miState* s);

    // Intersects s->org/s->dir over [tnear, tfar) with the objects `mask` selects and, on a hit,
    // fills the state's hit fields; false (pri = null) on a miss.
    bool intersect(miState* s, unsigned mask, float tnear, float tfar = std::numeric_limits<float>::infinity());

    // Shades the hit in `s` with its material, or gives the environment when `hit` is false.
    miBoolean shade(miColor* result, miState* s, bool hit);

    // The environment (the state's, else the camera's) for a ray that left the scene.
    miBoolean environment(miColor* result, miState* s);

private:
    miBoolean secondary(miColor* result, miState* parent, miRay_type type, const miVector& dir, unsigned mask);

    static miBoolean hook_eye(void* p, miColor* result, miState* s, const miVector* org, const miVector* dir);
    static miBoolean hook_reflection(void* p, miColor* result, miState* s, const miVector* dir);
    static miBoolean hook_refraction(void* p, miColor* result, miState* s, const miVector* dir);
    static miBoolean hook_transparent(void* p, miColor* result, miState* s);
    static miBoolean hook_continue(void* p, miColor* result, miState* s);
    static miBoolean hook_environment(void* p, miColor* result, miState* s, const miVector* dir);
    static miBoolean hook_probe(void* p, miState* s, const miVector* dir, const miVector* org);
    static miBoolean hook_shadow(void* p, miColor* result, miState* ls);

    const ShaderRuntime& runtime_;
    const EmbreeScene& scene_;
    const CameraModel& camera_;
};

}  // namespace mirage

// The seam between the plugin host and the renderer: how mi_trace_* reach a ray tracer.
//
// The host implements every mi_* function shaders call; those that shoot rays forward to the
// TraceHooks installed in the ShaderRuntime. The renderer (engine/render) installs hooks that
// intersect its Embree scene; without a renderer the runtime uses no_geometry_hooks(), a correct
// empty world: every ray leaves the scene (the environment shader answers), shadow rays are
// unoccluded and probes miss. A table of function pointers, set once before shading starts:
// calling through it costs one predictable indirect branch, like a virtual call without a
// vtable load.
#pragma once
#include "shader.h"

namespace mirage {

struct TraceHooks {
    void* self = nullptr;  // the renderer; passed back as the first argument
    // As the mi_* function of the same name (shader.h §8.1); `state` is the caller's state.
    miBoolean (*trace_eye)(void* self, miColor* result, miState* state, const miVector* org,
                           const miVector* dir) = nullptr;
    miBoolean (*trace_reflection)(void* self, miColor* result, miState* state, const miVector* dir) = nullptr;
    miBoolean (*trace_refraction)(void* self, miColor* result, miState* state, const miVector* dir) = nullptr;
    miBoolean (*trace_transparent)(void* self, miColor* result, miState* state) = nullptr;
    miBoolean (*trace_continue)(void* self, miColor* result, miState* state) = nullptr;
    miBoolean (*trace_environment)(void* self, miColor* result, miState* state, const miVector* dir) = nullptr;
    miBoolean (*trace_probe)(void* self, miState* state, const miVector* dir, const miVector* org) = nullptr;
    // `state` is the light state (type miRAY_LIGHT, parent = the shading state): trace from the
    // shaded point toward state->org, filtering *result through the shadow shaders met.
    miBoolean (*trace_shadow)(void* self, miColor* result, miState* state) = nullptr;
    // Shadow segments mode: the next segment beyond the occluder in `state` (a shadow state),
    // *result holding the light colour on entry. keep_volume false: mi_trace_shadow_seg (the
    // segment's medium is state->refraction_volume); true: mi_continue_shadow_seg
    // (state->volume). Null (the empty world): nothing beyond occludes.
    miBoolean (*trace_shadow_segment)(void* self, miColor* result, miState* state, miBoolean keep_volume) = nullptr;
    // The hit triangle of `state` (state->pri, pri_idx) in its object's space: its three corners
    // `pos` and texture space `space`'s coordinates at them `tex`. False: no hit, no such space,
    // or no renderer (null hook). Used for texture footprints (api_textures.cpp).
    miBoolean (*triangle_texture)(void* self, const miState* state, int space, miVector pos[3], miVector tex[3]) = nullptr;
    // The hit triangle's per-vertex data (mi_tri_vectors; which: 'p', 'n', 't', 'u', 'v', 'm'),
    // object space. False: no hit, no such data, or no renderer (null hook).
    miBoolean (*triangle_vectors)(void* self, const miState* state, int which, int space, miVector out[3]) = nullptr;
};

// Hooks for a world without geometry (see above). They need the runtime of the state's thread.
TraceHooks no_geometry_hooks();

}  // namespace mirage

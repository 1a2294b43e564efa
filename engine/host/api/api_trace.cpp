// shader.h §8.1 and §8.2: tracing, shadow segments and the material calls. Depth limits are enforced here, so every renderer's hooks get them:
// a reflection needs reflection_level < reflection_depth, a refraction or transparency ray
// refraction_level < refraction_depth, and either needs their sum < trace_depth. A refused ray
// returns miFALSE and leaves *result alone (shaders then usually ask the environment).
#include "engine/host/shader_function.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/thread_context.h"
#include "shader.h"

using namespace mirage;

namespace {

const TraceHooks* hooks_of(const miState* state) {
    const ShaderRuntime* rt = runtime_of(state);
    return rt ? &rt->trace_hooks() : nullptr;
}

bool may_reflect(const miState* s) {
    const miOptions* o = s->options;
    if (!o) return true;
    return s->reflection_level < o->reflection_depth && s->reflection_level + s->refraction_level < o->trace_depth;
}

bool may_refract(const miState* s) {
    const miOptions* o = s->options;
    if (!o) return true;
    return s->refraction_level < o->refraction_depth && s->reflection_level + s->refraction_level < o->trace_depth;
}

// The shader in `slot` of the state's material; null without one.
const miFunction* material_slot(const ShaderRuntime* rt, const miState* s, MaterialSlot slot) {
    const MaterialShaders* m = rt ? rt->material(s->material) : nullptr;
    return m ? m->slot(slot) : nullptr;
}

miBoolean shadow_segment(miColor* result, miState* state, miBoolean keep_volume) {
    const TraceHooks* h = hooks_of(state);
    if (!h || !h->trace_shadow_segment) return miTRUE;  // the empty world: nothing beyond
    return h->trace_shadow_segment(h->self, result, state, keep_volume);
}

}  // namespace

extern "C" {

miBoolean mi_trace_eye(miColor* result, miState* state, miVector* org, miVector* dir) {
    const TraceHooks* h = hooks_of(state);
    return h ? h->trace_eye(h->self, result, state, org, dir) : miFALSE;
}

miBoolean mi_trace_reflection(miColor* result, miState* state, miVector* dir) {
    const TraceHooks* h = hooks_of(state);
    if (!h || !may_reflect(state)) return miFALSE;
    return h->trace_reflection(h->self, result, state, dir);
}

miBoolean mi_trace_refraction(miColor* result, miState* state, miVector* dir) {
    const TraceHooks* h = hooks_of(state);
    if (!h || !may_refract(state)) return miFALSE;
    return h->trace_refraction(h->self, result, state, dir);
}

miBoolean mi_trace_transparent(miColor* result, miState* state) {
    const TraceHooks* h = hooks_of(state);
    if (!h || !may_refract(state)) return miFALSE;
    return h->trace_transparent(h->self, result, state);
}

miBoolean mi_trace_continue(miColor* result, miState* state) {
    const TraceHooks* h = hooks_of(state);
    return h ? h->trace_continue(h->self, result, state) : miFALSE;
}

miBoolean mi_trace_environment(miColor* result, miState* state, miVector* dir) {
    const TraceHooks* h = hooks_of(state);
    return h ? h->trace_environment(h->self, result, state, dir) : miFALSE;
}

miBoolean mi_trace_probe(miState* state, const miVector* dir, const miVector* org) {
    const TraceHooks* h = hooks_of(state);
    return h ? h->trace_probe(h->self, state, dir, org) : miFALSE;
}

// Shadows off in the options: every light sample is unoccluded.
miBoolean mi_trace_shadow(miColor* result, miState* state) {
    const TraceHooks* h = hooks_of(state);
    if (!h || (state->options && state->options->shadow == 0)) return miTRUE;
    return h->trace_shadow(h->self, result, state);
}

// Shadow segments mode, from a shadow shader: *result holds the light colour; on return it is
// the light arriving at the occluder from the next segment toward the light (its medium:
// state->refraction_volume; for mi_continue_shadow_seg state->volume, as if the surface were
// absent). miFALSE: fully blocked. Outside segments mode both return miTRUE, result unchanged.
miBoolean mi_trace_shadow_seg(miColor* result, miState* state) { return shadow_segment(result, state, miFALSE); }
miBoolean mi_continue_shadow_seg(miColor* result, miState* state) { return shadow_segment(result, state, miTRUE); }

// The shadow shader of state->material on state (miSHADER_SHADOW). Without one the material is
// opaque to shadows: black, miFALSE.
miBoolean mi_call_shadow_material(miColor* result, miState* state) {
    const ShaderRuntime* rt = runtime_of(state);
    const miFunction* f = material_slot(rt, state, MaterialSlot::shadow);
    if (!f) {
        *result = miColor{0, 0, 0, 0};
        return miFALSE;
    }
    return rt->call(f, result, state, miSHADER_SHADOW);
}

// The environment shader of state->material (else the camera's) for state->dir
// (miSHADER_ENVIRONMENT). Without either: black, miFALSE.
miBoolean mi_call_environment_material(miColor* result, miState* state) {
    const ShaderRuntime* rt = runtime_of(state);
    const miFunction* f = material_slot(rt, state, MaterialSlot::environment);
    if (!f && rt) f = rt->camera_shaders()->slot(MaterialSlot::environment);
    if (!f) {
        *result = miColor{0, 0, 0, 0};
        return miFALSE;
    }
    return rt->call(f, result, state, miSHADER_ENVIRONMENT);
}

// The volume shader of state->material on state (miSHADER_VOLUME), modifying *result over
// state->dist. Without one: result unchanged, miFALSE.
miBoolean mi_call_volume_material(miColor* result, miState* state) {
    const ShaderRuntime* rt = runtime_of(state);
    const miFunction* f = material_slot(rt, state, MaterialSlot::volume);
    if (!f) return miFALSE;
    return rt->call(f, result, state, miSHADER_VOLUME);
}

}  // extern "C"

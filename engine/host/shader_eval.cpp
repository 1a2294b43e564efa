// Shading through the runtime: calling shaders, evaluating connected parameters (mi_eval) with
// one result per upstream shader and shading point, and the trace hooks of an empty world.
#include <algorithm>
#include <cstring>

#include "engine/host/fault_guard.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/shader_trace.h"
#include "engine/host/state_data.h"
#include "engine/host/thread_context.h"

namespace mirage {

namespace {

// What a missing shader does (with --fallback-shaders), by how it is called: visible but
// harmless. Magenta marks surfaces and textures; lights give nothing; filters pass through.
miBoolean call_fallback(const ShaderRuntime& rt, const miFunction* f, void* result, miState* state, miShader_type type) {
    switch (type) {
        case miSHADER_LIGHT: return miFALSE;
        case miSHADER_SHADOW:
        case miSHADER_VOLUME:
        case miSHADER_OUTPUT:
        case miSHADER_STATE: return miTRUE;
        case miSHADER_LENS:
            return rt.trace_hooks().trace_eye(rt.trace_hooks().self, static_cast<miColor*>(result), state, &state->org,
                                              &state->dir);
        case miSHADER_DISPLACE: *static_cast<miScalar*>(result) = 0; return miTRUE;
        default: break;
    }
    const bool colour = !f->decl || f->decl->result.type == ParamType::color;
    if (colour) *static_cast<miColor*>(result) = miColor{1, 0, 1, 1};
    else std::memset(result, 0, f->result_size);
    return miTRUE;
}

// Restores what invoke() changed, also when a shader throws (C++ shaders may).
struct CallFrame {
    miState* state;
    ThreadContext* ctx;
    FaultContext* fault;
    const miFunction* shader;
    const miFunction* current;
    miShader_type type;
    const miState* current_state;
    FaultContext saved_fault;
    ~CallFrame() {
        state->shader = shader;
        if (ctx) {
            ctx->current = current;
            ctx->call_type = type;
            ctx->current_state = current_state;
        }
        *fault = saved_fault;
    }
};

}  // namespace

miBoolean ShaderRuntime::call(const miFunction* f, void* result, miState* state, miShader_type type, void* arg) const {
    miBoolean ok = miFALSE;
    // A lens list is a chain: only its first shader is called here; its mi_trace_eye calls the
    // next one (the renderer's trace_eye hook).
    for (; f; f = type == miSHADER_LENS ? nullptr : f->next) {
        if (f->root) {
            ok = call(f->root, result, state, type, arg);
            continue;
        }
        if (f->fallback || !f->shader) {
            ok = f->fallback ? call_fallback(*this, f, result, state, type) : miFALSE;
            continue;
        }
        ThreadContext* ctx = context_of(state);
        FaultContext& fault = ctx && ctx->fault ? *ctx->fault : thread_fault_context();
        CallFrame frame{state, ctx, &fault, state->shader, ctx ? ctx->current : nullptr,
                        ctx ? ctx->call_type : miSHADER_OTHER, ctx ? ctx->current_state : nullptr, fault};
        state->shader = f;
        if (ctx) {
            ctx->current = f;
            ctx->call_type = type;
            ctx->current_state = state;
        }
        fault.shader = f->decl ? f->decl->name.c_str() : nullptr;
        fault.instance = f->instance_name.c_str();
        fault.raster_x = state->raster_x;
        fault.raster_y = state->raster_y;
        // --debug-pixel: null except on the traced pixel's samples (one test per call).
        ShaderTrace* const trace = ctx ? ctx->trace : nullptr;
        const size_t traced = trace ? trace->enter(f, state, type) : 0;
        if (arg) {
            // The library exports the symbol with the 4-argument signature (mi_call_shader_x);
            // the resolver stored it under the common 3-argument type. Go through void(*)().
            const auto x = reinterpret_cast<miShaderx>(reinterpret_cast<void (*)()>(f->shader));
            ok = x(static_cast<miColor*>(result), state, f->params(), arg);
        }
        else {
            ok = f->shader(static_cast<miColor*>(result), state, f->params());
        }
        if (trace) trace->leave(traced, result, ok);
    }
    return ok;
}

// The state's host data, made in the thread's arena on first need.
StateData* state_data(miState* state) {
    if (state->cache) return static_cast<StateData*>(state->cache);
    ThreadContext* ctx = context_of(state);
    if (!ctx) return nullptr;
    auto* d = static_cast<StateData*>(ctx->arena.allocate(sizeof(StateData), alignof(StateData)));
    *d = StateData{};
    state->cache = d;
    return d;
}

void reset_state_data(miState* state) {
    if (auto* d = static_cast<StateData*>(state->cache)) d->count = 0;
}

namespace {

// The result of `source` for the shading point of `state`: computed on first use, then cached.
void* upstream_result(const ShaderRuntime& rt, miState* state, const miFunction* source) {
    StateData* d = state_data(state);
    ThreadContext* ctx = context_of(state);
    if (!d || !ctx) {
        // No host thread (a shader called outside the host's threads): nothing to cache in.
        alignas(16) thread_local std::byte scratch[1024];
        std::memset(scratch, 0, sizeof scratch);
        if (source->result_size <= sizeof scratch) rt.call(source, scratch, state, miSHADER_TEXTURE);
        return scratch;
    }
    for (uint32_t i = 0; i < d->count; ++i)
        if (d->entries[i].function == source) return d->entries[i].result;
    void* result = ctx->arena.allocate(source->result_size, 16);
    std::memset(result, 0, source->result_size);
    const miBoolean ok = rt.call(source, result, state, miSHADER_TEXTURE);
    // The nested call may have added entries (and grown the array): append now.
    d = static_cast<StateData*>(state->cache);
    if (d->count == d->capacity) {
        const uint32_t cap = std::max<uint32_t>(8, d->capacity * 2);
        auto* grown = static_cast<EvalCacheEntry*>(ctx->arena.allocate(sizeof(EvalCacheEntry) * cap, alignof(EvalCacheEntry)));
        if (d->count) std::memcpy(grown, d->entries, sizeof(EvalCacheEntry) * d->count);
        d->entries = grown;
        d->capacity = cap;
    }
    d->entries[d->count++] = {source, result, ok};
    return result;
}

}  // namespace

void* ShaderRuntime::eval(miState* state, void* param) const {
    if (!state) return param;
    const miFunction* f = state->shader;
    // Interface links hop to the phenomenon instance's block; bounded in case of a corrupt state.
    for (int hops = 0; hops < 64; ++hops) {
        if (!f || f->links.empty() || !f->owns(param)) return param;
        const size_t off = static_cast<size_t>(static_cast<std::byte*>(param) - f->block.data());
        const uint16_t g = f->ghost[off >> 2];
        if (!g) return param;
        const FunctionLink& l = f->links[g - 1u];
        const size_t delta = off - l.block_offset;
        if (l.kind == FunctionLink::Kind::interface) {
            f = l.source;
            param = static_cast<std::byte*>(f->params()) + l.offset + delta;
            continue;
        }
        // The upstream shader runs with the consumer's state; call() switches state->shader.
        return static_cast<std::byte*>(upstream_result(*this, state, l.source)) + l.offset + delta;
    }
    return param;
}

// ------------------------------------------------------------------------------------ no geometry

miState* child_state(miState* parent, miRay_type type) {
    StateData* d = state_data(parent);
    ThreadContext* ctx = context_of(parent);
    if (!d || !ctx) return nullptr;
    if (!d->child) d->child = static_cast<miState*>(ctx->arena.allocate(sizeof(miState), alignof(miState)));
    miState* c = d->child;
    *c = *parent;
    c->parent = parent;
    c->child = nullptr;
    c->type = type;
    c->cache = nullptr;  // a new shading point
    c->pri = nullptr;
    c->pri_idx = 0;
    c->dist = 0;
    c->instance = 0;
    c->material = 0;
    c->user = nullptr;
    c->user_size = 0;
    parent->child = c;
    return c;
}

namespace {

// The environment shader answers a ray that leaves the scene: the material's (state->environment)
// else the camera's.
miBoolean environment_of(miColor* result, miState* state) {
    *result = miColor{0, 0, 0, 0};
    const ShaderRuntime* rt = runtime_of(state);
    if (!rt) return miFALSE;
    const miFunction* env = rt->function(state->environment);
    if (!env) env = rt->camera_shaders()->slot(MaterialSlot::environment);
    if (!env) return miFALSE;  // nothing hit, nothing answers: black
    return rt->call(env, result, state, miSHADER_ENVIRONMENT);
}

miBoolean leave_scene(miColor* result, miState* parent, miRay_type type, const miVector* org, const miVector* dir) {
    miState* c = child_state(parent, type);
    if (!c) {
        *result = miColor{0, 0, 0, 0};
        return miFALSE;
    }
    if (org) c->org = *org;
    else c->org = parent->point;
    c->dir = *dir;
    if (type == miRAY_REFLECT) ++c->reflection_level;
    if (type == miRAY_REFRACT) ++c->refraction_level;
    return environment_of(result, c);
}

miBoolean ng_eye(void*, miColor* r, miState* s, const miVector* org, const miVector* dir) {
    return leave_scene(r, s, miRAY_EYE, org, dir);
}
miBoolean ng_reflection(void*, miColor* r, miState* s, const miVector* dir) {
    return leave_scene(r, s, miRAY_REFLECT, nullptr, dir);
}
miBoolean ng_refraction(void*, miColor* r, miState* s, const miVector* dir) {
    return leave_scene(r, s, miRAY_REFRACT, nullptr, dir);
}
miBoolean ng_transparent(void*, miColor* r, miState* s) { return leave_scene(r, s, miRAY_TRANSPARENT, nullptr, &s->dir); }
miBoolean ng_continue(void*, miColor* r, miState* s) { return leave_scene(r, s, miRAY_TRANSPARENT, nullptr, &s->dir); }
miBoolean ng_environment(void*, miColor* r, miState* s, const miVector* dir) {
    return leave_scene(r, s, miRAY_ENVIRONMENT, nullptr, dir);
}
miBoolean ng_probe(void*, miState* s, const miVector* dir, const miVector* org) {
    miState* c = child_state(s, miRAY_PROBE);
    if (c) {
        c->org = *org;
        c->dir = *dir;
    }
    return miFALSE;
}
miBoolean ng_shadow(void*, miColor*, miState*) { return miTRUE; }

}  // namespace

TraceHooks no_geometry_hooks() {
    TraceHooks h;
    h.trace_eye = ng_eye;
    h.trace_reflection = ng_reflection;
    h.trace_refraction = ng_refraction;
    h.trace_transparent = ng_transparent;
    h.trace_continue = ng_continue;
    h.trace_environment = ng_environment;
    h.trace_probe = ng_probe;
    h.trace_shadow = ng_shadow;
    return h;
}

}  // namespace mirage

#include "engine/host/shader_trace.h"

#include <cstring>

#include "engine/host/shader_function.h"

namespace mirage {

void ShaderTrace::begin_sample(int k, float raster_x, float raster_y) {
    ShaderTraceEntry e;
    e.kind = ShaderTraceEntry::Kind::sample;
    e.sample = k;
    e.raster_x = raster_x;
    e.raster_y = raster_y;
    entries.push_back(e);
    nesting = 0;
}

void ShaderTrace::end_sample(const miColor& color) {
    ShaderTraceEntry e;
    e.kind = ShaderTraceEntry::Kind::sample;
    e.sample = -1;  // the sample's result
    e.done = true;
    e.values = 4;
    e.result[0] = color.r, e.result[1] = color.g, e.result[2] = color.b, e.result[3] = color.a;
    entries.push_back(e);
    nesting = 0;
}

size_t ShaderTrace::enter(const miFunction* f, const miState* state, miShader_type type) {
    ShaderTraceEntry e;
    e.nesting = nesting++;
    e.function = f;
    e.call_type = type;
    e.ray = state->type;
    e.depth = state->reflection_level + state->refraction_level;
    if (type == miSHADER_MATERIAL && state->pri) {
        e.instance = state->instance;
        e.dist = state->dist;
    }
    entries.push_back(e);
    return entries.size() - 1;
}

void ShaderTrace::leave(size_t index, const void* result, miBoolean ok) {
    --nesting;
    ShaderTraceEntry& e = entries[index];
    e.done = true;
    e.ok = ok;
    if (!result || !e.function || !e.function->decl) return;
    switch (e.call_type) {
        case miSHADER_OUTPUT:
        case miSHADER_STATE:
        case miSHADER_GEOMETRY:
        case miSHADER_OTHER: return;  // results are not colours or values to show
        default: break;
    }
    switch (e.function->decl->result.type) {
        case ParamType::color: e.values = 4; break;
        case ParamType::vector: e.values = 3; break;
        case ParamType::scalar: e.values = 1; break;
        case ParamType::boolean:
        case ParamType::integer: e.values = 1, e.integer = true; break;
        default: return;  // structures, tags: not shown
    }
    if (e.call_type == miSHADER_DISPLACE) e.values = 1, e.integer = false;  // a scalar, whatever declared
    if (e.integer) e.result[0] = float(*static_cast<const miInteger*>(result));
    else std::memcpy(e.result, result, sizeof(float) * size_t(e.values));
}

}  // namespace mirage

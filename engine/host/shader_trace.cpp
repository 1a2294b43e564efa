#include "engine/host/shader_trace.h"

#include <cstdio>
#include <cstring>

#include "engine/host/shader_function.h"
#include "engine/host/shader_runtime.h"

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

std::string ray_type_name(miRay_type type) {
    static const char* names[] = {
        "miRAY_EYE", "miRAY_TRANSPARENT", "miRAY_REFLECT", "miRAY_REFRACT", "miRAY_LIGHT", "miRAY_SHADOW",
        "miRAY_ENVIRONMENT", "miRAY_NONE", "miPHOTON_ABSORB", "miPHOTON_LIGHT", "miPHOTON_REFLECT_SPECULAR",
        "miPHOTON_REFLECT_GLOSSY", "miPHOTON_REFLECT_DIFFUSE", "miPHOTON_TRANSMIT_SPECULAR",
        "miPHOTON_TRANSMIT_GLOSSY", "miPHOTON_TRANSMIT_DIFFUSE", "miRAY_DISPLACE", "miRAY_OUTPUT",
        "miPHOTON_SCATTER_VOLUME", "miPHOTON_TRANSPARENT", "miRAY_FINALGATHER", "miRAY_LM_VERTEX",
        "miRAY_LM_MESH", "miPHOTON_EMIT_GLOBILLUM", "miPHOTON_EMIT_CAUSTIC", "miRAY_PROBE", "miRAY_HULL",
        "miPHOTON_HULL"};
    const int i = int(type);
    if (i >= 0 && i < int(sizeof names / sizeof names[0])) return names[i];
    return "miRAY_" + std::to_string(i);
}

std::string shader_type_name(miShader_type type) {
    static const char* names[] = {"lens",    "material", "light",   "shadow",  "environment", "volume",
                                  "texture", "photon",   "geometry", "displace", "emitter",   "output",
                                  "other",   "lightmap", "photonvol", "state",  "contour"};
    const int i = int(type);
    if (i >= 0 && i < int(sizeof names / sizeof names[0])) return names[i];
    return "type" + std::to_string(i);
}

namespace {

// %.6g: short, and exact enough to tell values apart.
std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v == 0 ? 0.0 : v);  // no "-0"
    return buf;
}

}  // namespace

std::string format_shader_trace(const ShaderTrace& trace, const ShaderRuntime& runtime) {
    std::string out;
    for (const ShaderTraceEntry& e : trace.entries) {
        if (e.kind == ShaderTraceEntry::Kind::sample) {
            if (e.sample >= 0) {
                out += "sample " + std::to_string(e.sample) + " at " + number(e.raster_x) + " " + number(e.raster_y) + "\n";
            } else {
                out += "  = " + number(e.result[0]) + " " + number(e.result[1]) + " " + number(e.result[2]) + " " +
                       number(e.result[3]) + "\n";
            }
            continue;
        }
        std::string line(size_t(2 * (e.nesting + 1)), ' ');
        line += shader_type_name(e.call_type) + " " + (e.function->decl ? e.function->decl->name : std::string("?"));
        line += " \"" + e.function->instance_name + "\"";
        line += " " + ray_type_name(e.ray) + " depth " + std::to_string(e.depth);
        if (e.instance) {
            const Element* el = runtime.element(e.instance);
            line += " hit \"" + (el ? el->name : std::to_string(e.instance)) + "\" dist " + number(e.dist);
        }
        if (!e.done) {
            line += " -> (did not return)";
        } else {
            line += " ->";
            for (int i = 0; i < e.values; ++i) line += " " + number(e.result[i]);
            if (!e.ok) line += " (miFALSE)";
        }
        out += line + "\n";
    }
    return out;
}

}  // namespace mirage

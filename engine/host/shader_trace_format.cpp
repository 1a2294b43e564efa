// Printing a ShaderTrace (the --debug-pixel format, docs/shader-sdk.md). Apart from the recorder
// (shader_trace.cpp) because it needs the runtime's names: the shading path links only the
// recorder.
#include <cstdio>

#include "engine/host/shader_function.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/shader_trace.h"

namespace mirage {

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

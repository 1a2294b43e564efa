// ShaderTrace: every shader call on one pixel's ray tree, for `mirage --debug-pixel X Y`.
//
// ShaderRuntime::call() appends an entry before it calls a shader and fills in the result after,
// but only while ThreadContext::trace is set: the normal path pays one pointer test per call.
// The renderer sets it for the samples of the traced pixel (pixel_sampler.cpp) and adds one
// `sample` entry per eye sample. format_shader_trace() prints the tree (docs/shader-sdk.md,
// "mirage --debug-pixel", describes the format, which is stable and tested).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "shader.h"

struct miFunction;

namespace mirage {

class ShaderRuntime;

struct ShaderTraceEntry {
    enum class Kind : uint8_t { sample, call };
    Kind kind = Kind::call;
    int nesting = 0;                   // calls between this one and its eye sample
    const miFunction* function = nullptr;
    miShader_type call_type = miSHADER_OTHER;
    miRay_type ray = miRAY_NONE;       // state->type of the call
    int depth = 0;                     // state->reflection_level + refraction_level
    miTag instance = 0;                // the hit's object instance (state->instance), 0: none
    double dist = 0;                   // state->dist of a hit
    bool done = false;                 // the call returned (false: it crashed or threw)
    miBoolean ok = miFALSE;            // what the shader returned
    int values = 0;                    // how many of `result` are meaningful (0: not shown)
    bool integer = false;              // the result is an integer/boolean
    float result[4] = {0, 0, 0, 0};
    int sample = 0;                    // sample entries: the sample's number and raster position
    float raster_x = 0, raster_y = 0;
};

struct ShaderTrace {
    std::vector<ShaderTraceEntry> entries;
    int nesting = 0;

    // An eye sample starts (its calls follow) / ends with `color`.
    void begin_sample(int k, float raster_x, float raster_y);
    void end_sample(const miColor& color);
    // Around one shader call; enter() returns the entry's index for leave().
    size_t enter(const miFunction* f, const miState* state, miShader_type type);
    void leave(size_t index, const void* result, miBoolean ok);
};

// The trace as text, one line per entry, indented by nesting. Names come from `runtime`.
std::string format_shader_trace(const ShaderTrace& trace, const ShaderRuntime& runtime);

// miRAY_EYE ... as written in shader.h; "miRAY_<n>" for an unknown value.
std::string ray_type_name(miRay_type type);
// "material", "light", ... (miSHADER_* without the prefix, lower case).
std::string shader_type_name(miShader_type type);

}  // namespace mirage

// Rendering one render job from the command line: shaders, Embree scene, camera, renderer,
// outputs. Kept apart from main.cpp, which only parses options and drives the reader.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/colour/colour_config.h"
#include "engine/core/diagnostics.h"
#include "engine/host/shader_library.h"
#include "engine/scene/database.h"
#include "engine/scene/flatten.h"
#include "engine/texture/texture_store.h"

namespace mirage {

struct RenderJobOptions {
    std::string scene_path;
    std::vector<std::string> library_dirs;
    bool fallback_shaders = false;
    int threads = 0;            // 0: all cores
    int samples_min = -1000;    // --samples MIN MAX; -1000: the scene's
    int samples_max = -1000;
    std::string output;         // -o FILE
    int resolution[2] = {0, 0}; // --resolution W H (0: the camera's)
    int region[4] = {0, 0, 0, 0};  // --region x0 y0 x1 y1: raster pixels (origin lower left), half-open
    bool quiet = false;
    int verbosity = 4;          // -v N, mental ray's scale: 5 and up print progress lines
    TextureSettings textures;   // -T, --texture-cache, --texture-fallback, --make-tx, --texture-colorspace
    ColourSettings colour;      // --ocio-config, --working-space, --display, --view
    // --debug-pixel X Y (raster, origin lower left; -1: off): render only that pixel, on one
    // thread, print its shader calls to stdout and write no outputs.
    int debug_pixel[2] = {-1, -1};
};

// The job's colour config: `settings`, with the options' `colorprofile` as the working space when
// --working-space names none. Null after an error (reported).
std::unique_ptr<ColourConfig> load_job_colour(const Database& db, const FlatScene& flat, ColourSettings settings,
                                              Diagnostics& diags);

// Texture settings with messages routed to the host log (the colour decision at -v 5).
TextureSettings texture_settings_with_log(TextureSettings s);

// The -o path of a job of frame `frame`: the last run of '#' in `pattern` becomes the frame
// number zero-padded to the run's length (wider numbers keep all their digits; a negative frame
// keeps its '-' before the digits). Without '#', the pattern itself.
std::string frame_output_path(const std::string& pattern, int64_t frame);

// Renders `flat` (the job as placed) and writes its outputs. False on any error (reported).
bool render_job(const Database& db, const FlatScene& flat, ShaderLibraries& libraries, const RenderJobOptions& options,
                Diagnostics& diags);

}  // namespace mirage

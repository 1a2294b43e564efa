// Pixel sampling: where the eye samples of a pixel go, how many, and how they become the pixel.
//
// mental ray's classic `samples min max`: 4^level samples per pixel on a stratified grid
// jittered by a hash of pixel, level and sample index, refined adaptively from min to max while
// the samples differ by more than the options' `contrast`. A sample starts a fresh state; the
// lens shader (if any) or the tracer shoots the eye ray. The image depends only on the scene and
// the options, never on the thread count or the tiling.
#pragma once
#include "engine/host/shader_runtime.h"
#include "engine/render/camera_model.h"
#include "engine/render/image.h"
#include "engine/render/render_worker.h"
#include "engine/render/tracer.h"

namespace mirage {

struct SamplingSettings {
    int level_min = 0, level_max = 0;  // 4^level samples per pixel
    float contrast[4] = {0.1f, 0.1f, 0.1f, 0.1f};
};

// The options' `samples min max` (`samples n`: min n - 2, max n; mi1 views: `min samples` and
// `max samples`) and `contrast r g b [a]` (a: the mean of r, g, b when omitted). Overrides
// (-1000: none) replace min and max.
SamplingSettings sampling_settings(const Options* options, int min_override, int max_override);

class PixelSampler {
public:
    PixelSampler(const ShaderRuntime& runtime, Tracer& tracer, const CameraModel& camera, const SamplingSettings& s)
        : runtime_(runtime), tracer_(tracer), camera_(camera), settings_(s) {}

    // Renders pixels x0 <= x < x1, y0 <= y < y1 into `image`; returns early on a render abort.
    void render_tile(Worker& w, int x0, int y0, int x1, int y1, FrameImage& image);

    int max_samples_per_pixel() const { return 1 << (2 * settings_.level_max); }

private:
    struct PixelSamples;
    PixelSamples sample_grid(Worker& w, int x, int y, int level);
    void render_pixel(Worker& w, int x, int y, FrameImage& image);

    const ShaderRuntime& runtime_;
    Tracer& tracer_;
    const CameraModel& camera_;
    SamplingSettings settings_;
};

}  // namespace mirage

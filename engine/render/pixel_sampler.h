// Pixel sampling: where the eye samples of a pixel go, how many, and how they become the pixel.
//
// Positions: sample k of pixel (x, y) is point k of the first two Sobol dimensions, Owen-scrambled
// by a hash of the pixel (engine/core/sobol.h). Every power-of-four prefix is stratified, so a
// pixel refined from 4^l to 4^(l+1) samples keeps the ones it has. state->qmc_instance is k, so
// mi_sample in the shaders is seeded by pixel and sample index, never by thread.
//
// How many, two modes:
// - classic (mental ray's `samples min max`): 4^level samples, from level min up to max while the
//   pixel's samples differ by more than the options' `contrast` in any channel. Levels below 0
//   (fewer than one sample per pixel) count as 0, and refinement starts from 4 samples when
//   max > min = 0, so that there is a contrast to see [mental ray compares neighbouring pixels too].
// - unified (mental ray 3.10+: string options "unified sampling" on, or any "samples quality"):
//   sample counts "samples min" (default 1) to "samples max" (default 100, at most 4096). After a
//   first batch of max(min, 4) samples (capped at max) the count doubles while the standard error
//   of the pixel's mean exceeds 0.02 / quality in any of R, G, B, A (values clamped to [0, 1]);
//   "samples quality" (default 1) is one number or a colour (per channel) [mental ray does not
//   publish its error measure; this one is mirage's].
//
// Tracing: the first-pass eye rays of a group of neighbouring pixels of a row (16 rays: 4 pixels
// of 4 samples, 16 pixels of 1, one pixel of 16, ...) are traced together as one coherent Embree
// packet before their samples are shaded one by one; refinement samples and lens-shader
// cameras trace singly. Groups are fixed by pixel position, never by the tiling.
//
// Filtering (pixel_filter.h): each pixel is the weighted mean of the samples of the pixels
// around it within the filter's support. A tile renders the samples of a margin of pixels
// around itself (clamped to the camera window) and splats each sample into the tile's pixels in
// a fixed order, so a pixel's value does not depend on the tiling, the region or the threads.
// Depth, normal, label and motion come from the pixel's own sample nearest its centre that hit
// something; coverage is the fraction of the pixel's own samples that hit.
#pragma once
#include "engine/host/shader_runtime.h"
#include "engine/render/camera_model.h"
#include "engine/render/image.h"
#include "engine/render/pixel_filter.h"
#include "engine/render/render_worker.h"
#include "engine/render/tracer.h"

namespace mirage {

struct SamplingSettings {
    bool unified = false;
    int level_min = 0, level_max = 0;  // classic: 4^level samples per pixel
    float contrast[4] = {0.1f, 0.1f, 0.1f, 0.1f};
    int count_min = 1, count_max = 100;  // unified: sample counts
    float quality[4] = {1, 1, 1, 1};
    PixelFilter filter;
    int window[4] = {0, 0, 0, 0};  // xl yl xh yh: the pixels that may be sampled (margins stop here)

    int max_samples_per_pixel() const { return unified ? count_max : 1 << (2 * level_max); }
    // "classic 4..16 contrast 0.1 0.1 0.1 0.1" / "unified 1..100 quality 1 1 1 1" (samples per
    // pixel): for logs and metadata. The filter describes itself.
    std::string description() const;
};

// The sampling of `options`: `samples min max` (`samples n`: min n - 2, max n; mi1 views: `min
// samples`, `max samples`), `contrast r g b [a]` (a: the mean of r, g, b when omitted), the
// unified string options and `filter`. Overrides (-1000: none) replace min and max: levels in
// classic mode, counts in unified mode. `window` is taken from `camera`.
SamplingSettings sampling_settings(const Options* options, const miCamera& camera, int min_override, int max_override);

class PixelSampler {
public:
    PixelSampler(const ShaderRuntime& runtime, Tracer& tracer, const CameraModel& camera, const SamplingSettings& s)
        : runtime_(runtime), tracer_(tracer), camera_(camera), settings_(s) {}

    // Renders pixels x0 <= x < x1, y0 <= y < y1 into `image`; returns early on a render abort.
    void render_tile(Worker& w, int x0, int y0, int x1, int y1, FrameImage& image);

    const SamplingSettings& settings() const { return settings_; }

private:
    int first_level() const;  // classic: the level every pixel starts at
    int first_pass() const;  // the samples every pixel takes before refinement is decided
    void trace_ahead(Worker& w, int x, int y);
    void take_samples(Worker& w, int x, int y, int first, int count);
    int sample_pixel(Worker& w, int x, int y);  // fills w.samples; returns the count

    const ShaderRuntime& runtime_;
    Tracer& tracer_;
    const CameraModel& camera_;
    SamplingSettings settings_;
};

}  // namespace mirage

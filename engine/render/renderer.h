// The renderer: one render job's image, ray traced with Embree and shaded by the plugin shaders.
//
// render() splits the (region of the) image into tiles on a oneTBB arena of `threads` workers;
// each tile's pixels are sampled by the PixelSampler (pixel_sampler.h), whose rays the Tracer
// (tracer.h) follows. The image depends only on the scene and the options, never on the thread
// count. A crash in a shader stops the render with a report; the pixels done are kept.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/host/shader_runtime.h"
#include "engine/render/camera_model.h"
#include "engine/render/embree_scene.h"
#include "engine/render/image.h"
#include "engine/render/render_worker.h"

namespace mirage {

struct RenderSettings {
    int threads = 0;            // 0: all cores
    int samples_min = -1000;    // overrides of `samples min max`; -1000: the options'
    int samples_max = -1000;
    int region[4] = {0, 0, 0, 0};  // x0 y0 x1 y1 (half-open); all 0: the camera window
    int tile = 32;              // tile edge in pixels
    // When set, every Embree query the render makes is appended here (in no particular order),
    // for replaying through bare Embree (bench/).
    std::vector<RayRecord>* record_rays = nullptr;
    // The job's frame buffers; with user buffers, mi_fb_put values are gathered per pixel.
    const FramebufferLayout* framebuffers = nullptr;
    // --debug-pixel: the samples of pixel debug_pixel (raster, origin lower left) record their
    // shader calls in debug_trace. Render only that pixel (region) so that it is sampled once.
    ShaderTrace* debug_trace = nullptr;
    int debug_pixel[2] = {-1, -1};
};

class Renderer {
public:
    Renderer(const ShaderRuntime& runtime, const EmbreeScene& scene, const CameraModel& camera,
             RenderSettings settings);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Renders into `image` (resized to the camera resolution). False if stopped (render abort,
    // mi_fatal) or a shader crashed (the message is logged); the pixels done so far are in
    // `image` (the caller decides whether to write them).
    bool render(FrameImage& image);
    // True after a render that a crashing shader stopped (not a requested stop).
    bool shader_crashed() const;
    const RenderStats& stats() const { return stats_; }
    // The fraction of the pixels finished, 0..1; safe to read from another thread while rendering.
    double progress() const;
    // The trace hooks to install in the runtime (set_trace_hooks) before rendering.
    TraceHooks hooks();

    int max_samples_per_pixel() const { return max_samples_; }
    // The sampling mode, counts and filter of the last render (pixel_sampler.h), for logs and metadata.
    const std::string& sampling_description() const { return sampling_description_; }
    const std::string& filter_description() const { return filter_description_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    RenderStats stats_;
    int max_samples_ = 1;
    std::string sampling_description_, filter_description_;
};

}  // namespace mirage

#include "render_job.h"

#include <embree3/rtcore.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <iostream>
#include <thread>

#include "engine/host/host_log.h"
#include "engine/host/render_control.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/thread_context.h"
#include "engine/render/camera_model.h"
#include "engine/render/embree_scene.h"
#include "engine/render/framebuffers.h"
#include "engine/render/image.h"
#include "engine/render/renderer.h"

namespace mirage {

namespace {

// Reports the render's progress from its own thread: a bar redrawn in place on a terminal, or
// (with -v 5 and up, when stderr is not a terminal) a line at every 10 %.
class ProgressReporter {
public:
    ProgressReporter(const Renderer& r, int verbosity)
        : renderer_(r), tty_(isatty(STDERR_FILENO) != 0), lines_(verbosity >= 5) {
        if (tty_ || lines_) thread_ = std::thread([this] { run(); });
    }
    ~ProgressReporter() {
        done_ = true;
        if (thread_.joinable()) thread_.join();
        if (tty_) std::fprintf(stderr, "\r%*s\r", 72, "");
    }

private:
    void run() {
        const auto start = std::chrono::steady_clock::now();
        int last_decile = 0;
        while (!done_) {
            std::this_thread::sleep_for(std::chrono::milliseconds(tty_ ? 250 : 100));
            const double f = renderer_.progress();
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            const double left = f > 0.01 ? elapsed * (1 - f) / f : 0;
            if (tty_) {
                char bar[41];
                const int filled = int(f * 40);
                for (int i = 0; i < 40; ++i) bar[i] = i < filled ? '#' : '.';
                bar[40] = 0;
                std::fprintf(stderr, "\rmirage: [%s] %3d%%  %02d:%02d left ", bar, int(f * 100), int(left) / 60,
                             int(left) % 60);
            } else if (lines_) {
                const int decile = int(f * 10);
                if (decile > last_decile && decile < 10) {
                    last_decile = decile;
                    std::fprintf(stderr, "mirage: progress: %d%% rendered, %.1f s left\n", decile * 10, left);
                }
            }
        }
    }

    const Renderer& renderer_;
    const bool tty_, lines_;
    std::atomic<bool> done_{false};
    std::thread thread_;
};

struct Device {
    RTCDevice device = rtcNewDevice(nullptr);
    ~Device() {
        if (device) rtcReleaseDevice(device);
    }
};

}  // namespace

bool render_job(const Database& db, const FlatScene& flat, ShaderLibraries& libraries, const RenderJobOptions& options,
                Diagnostics& diags) {
    if (!flat.camera) {
        log_message(LogLevel::error, "the render job has no camera to render from; nothing rendered");
        return false;
    }
    const int threads = options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    RuntimeOptions ro;
    ro.search.scene_dir = std::filesystem::absolute(options.scene_path).parent_path().string();
    ro.search.dirs = options.library_dirs;
    ro.fallback_shaders = options.fallback_shaders;
    ro.threads = threads;
    ShaderRuntime runtime(db, flat, libraries, ro, diags);
    if (!runtime.build()) return false;
    FramebufferLayout fb_layout;
    if (!framebuffer_layout(*flat.camera, flat.options, fb_layout, diags)) return false;

    Device device;
    if (!device.device) {
        log_message(LogLevel::error, "Embree could not create a device");
        return false;
    }
    EmbreeScene scene(device.device, db, flat, diags);
    if (!scene.build()) return false;

    if (options.resolution[0] > 0 && options.resolution[1] > 0) {
        // The shaders' miCamera follows the override too; the window becomes the whole image.
        miCamera& c = runtime.camera();
        c.x_resolution = options.resolution[0];
        c.y_resolution = options.resolution[1];
        c.window = {0, 0, c.x_resolution, c.y_resolution};
    }
    CameraModel camera;
    camera.camera = runtime.camera();
    std::copy(runtime.camera_to_world(), runtime.camera_to_world() + 16, camera.camera_to_world);
    std::copy(runtime.world_to_camera(), runtime.world_to_camera() + 16, camera.world_to_camera);

    RenderSettings settings;
    settings.threads = threads;
    settings.samples_min = settings.samples_max = options.samples_max;
    std::copy(options.region, options.region + 4, settings.region);
    Renderer renderer(runtime, scene, camera, settings);
    runtime.set_trace_hooks(renderer.hooks());

    ThreadContext main_ctx;
    if (!runtime.init_shaders(main_ctx)) {
        runtime.exit_shaders(main_ctx);
        return false;
    }
    FrameImage image;
    fb_layout.add_user_buffers(image);
    bool rendered;
    {
        ProgressReporter progress(renderer, options.quiet ? 0 : options.verbosity);
        rendered = renderer.render(image);
    }
    if (render_abort_requested())
        log_message(LogLevel::warning, "the render was stopped; writing the pixels done so far");

    const RenderStats& st = renderer.stats();
    const double rays = double(st.rays());
    if (!options.quiet && options.verbosity >= 5)
        std::cerr << "mirage: progress: 100% rendered, " << rays / std::max(st.seconds, 1e-9) / 1e6
                  << " million rays per second\n";
    if (!options.quiet && options.verbosity >= 2)
        std::cerr << "mirage: rendered " << image.width << "x" << image.height << ", "
                  << double(st.samples) / std::max(1.0, double(image.width) * image.height)
                  << " samples/pixel (at most " << renderer.max_samples_per_pixel()
                  << ") in "
                  << st.seconds << " s on " << threads << " thread(s): " << st.eye_rays << " eye, " << st.shadow_rays
                  << " shadow, " << st.reflection_rays << " reflection, " << st.refraction_rays << " refraction, "
                  << st.transparent_rays << " transparent, " << st.probe_rays << " probe rays; "
                  << scene.triangle_count() << " triangles in " << scene.instance_count() << " instance(s)\n";
    for (const std::string& f : runtime.fallbacks()) std::cerr << "mirage: fallback: " << f << "\n";

    OutputOptions oo;
    oo.override_path = options.output;
    oo.scene_path = options.scene_path;
    oo.camera_name = flat.camera->name;
    oo.render_seconds = st.seconds;
    oo.samples = "at most " + std::to_string(renderer.max_samples_per_pixel()) + " per pixel";
    oo.run_output_shader = [&](size_t i) {
        return run_output_shader(runtime, runtime.output_shaders().at(i), image, main_ctx);
    };
    // A stopped render still writes what it has (the outputs are replaced atomically). Output
    // shaders run before the shaders' _exit.
    const bool written = write_outputs(*flat.camera, image, oo, diags);
    runtime.exit_shaders(main_ctx);
    return rendered && written;
}

}  // namespace mirage

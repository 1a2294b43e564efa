#include "render_job.h"

#include <embree3/rtcore.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <iostream>
#include <sstream>
#include <sys/resource.h>
#include <thread>

#include "engine/colour/colour_profile.h"
#include "engine/host/host_log.h"
#include "engine/host/render_control.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/shader_trace.h"
#include "engine/host/thread_context.h"
#include "engine/render/camera_model.h"
#include "engine/refine/refine_scene.h"
#include "engine/render/displacement_shading.h"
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

// The Embree device, with a memory monitor counting the bytes it holds (BVH nodes, its copies
// of geometry) and their peak. Embree calls the monitor from its build threads: atomics only.
struct Device {
    RTCDevice device = rtcNewDevice(nullptr);
    std::atomic<int64_t> bytes{0}, peak_bytes{0};

    Device() {
        if (device) rtcSetDeviceMemoryMonitorFunction(device, monitor, this);
    }
    ~Device() {
        if (device) rtcReleaseDevice(device);
    }

    static bool monitor(void* self, ssize_t delta, bool /*post*/) {
        auto& d = *static_cast<Device*>(self);
        const int64_t now = d.bytes.fetch_add(int64_t(delta), std::memory_order_relaxed) + int64_t(delta);
        int64_t peak = d.peak_bytes.load(std::memory_order_relaxed);
        while (now > peak && !d.peak_bytes.compare_exchange_weak(peak, now, std::memory_order_relaxed)) {
        }
        return true;  // never refuse: mirage sets no memory limit
    }
};

size_t frame_buffer_bytes(const FrameImage& im) {
    return im.color.capacity() * sizeof(miColor) + im.depth.capacity() * sizeof(float) +
           im.normal.capacity() * sizeof(miVector) + im.label.capacity() * sizeof(uint32_t) +
           im.coverage.capacity() * sizeof(float);
}

// "12.3 MB" (binary megabytes: 1 MB = 1048576 bytes), or "160.0 KB" below a megabyte.
std::string format_bytes(double bytes) {
    char buf[32];
    if (bytes >= 1048576.0)
        std::snprintf(buf, sizeof buf, "%.1f MB", bytes / 1048576.0);
    else
        std::snprintf(buf, sizeof buf, "%.1f KB", bytes / 1024.0);
    return buf;
}

double cpu_seconds(const rusage& u) {
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + double(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

// The end-of-render summary (-v 4 and up), one block in mental ray's manner: what was rendered,
// time, rays by kind, geometry, memory.
void print_summary(const FrameImage& image, const Renderer& renderer, const EmbreeScene& scene, const Device& device,
                   const TextureStore& textures, const std::string& colour, int threads, double cpu_before) {
    const RenderStats& st = renderer.stats();
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    const double cpu = cpu_seconds(u) - cpu_before;
    const double pixels = std::max(1.0, double(image.width) * image.height);
    const double rays = double(st.rays());
    char line[512];
    std::string out;
    std::snprintf(line, sizeof line, "mirage: rendered %dx%d, %g samples/pixel (at most %d)\n", image.width,
                  image.height, double(st.samples) / pixels, renderer.max_samples_per_pixel());
    out += line;
    std::snprintf(line, sizeof line, "mirage:   time      %.3f s wall, %.3f s cpu on %d thread(s)\n", st.seconds, cpu,
                  threads);
    out += line;
    std::snprintf(line, sizeof line,
                  "mirage:   rays      %llu eye, %llu shadow, %llu reflection, %llu refraction, %llu transparent, "
                  "%llu probe (%.3g million per second)\n",
                  (unsigned long long)st.eye_rays, (unsigned long long)st.shadow_rays,
                  (unsigned long long)st.reflection_rays, (unsigned long long)st.refraction_rays,
                  (unsigned long long)st.transparent_rays, (unsigned long long)st.probe_rays,
                  rays / std::max(st.seconds, 1e-9) / 1e6);
    out += line;
    if (st.shadow_prefetched > 0) {
        std::snprintf(line, sizeof line, "mirage:   shadows   %llu traced ahead in packets, %llu of them used\n",
                      (unsigned long long)st.shadow_prefetched, (unsigned long long)st.shadow_prefetch_used);
        out += line;
    }
    std::snprintf(line, sizeof line, "mirage:   geometry  %zu triangles in %zu instance(s)\n",
                  size_t(scene.triangle_count()), size_t(scene.instance_count()));
    out += line;
    // ru_maxrss is in kilobytes on Linux: the process's peak so far, reading the scene included.
    std::snprintf(line, sizeof line,
                  "mirage:   memory    %s peak resident, %s Embree BVH (peak %s), %s frame buffers\n",
                  format_bytes(double(u.ru_maxrss) * 1024.0).c_str(), format_bytes(double(device.bytes.load())).c_str(),
                  format_bytes(double(device.peak_bytes.load())).c_str(),
                  format_bytes(double(frame_buffer_bytes(image))).c_str());
    out += line;
    out += "mirage:   colour    " + colour + "\n";
    if (textures.stats().textures > 0) out += "mirage:   textures  " + textures.summary() + "\n";
    if (textures.settings().print_stats && textures.stats().files > 0) {
        std::istringstream lines(textures.detailed_stats());
        for (std::string l; std::getline(lines, l);) out += "mirage:   texture stats: " + l + "\n";
    }
    std::cerr << out;
}

}  // namespace

TextureSettings texture_settings_with_log(TextureSettings s) {
    s.log = [](TextureMessage level, const std::string& text) {
        log_message(level == TextureMessage::progress ? LogLevel::progress
                    : level == TextureMessage::info   ? LogLevel::info
                                                      : LogLevel::warning,
                    text);
    };
    return s;
}

std::string frame_output_path(const std::string& pattern, int64_t frame) {
    const size_t last = pattern.find_last_of('#');
    if (last == std::string::npos) return pattern;
    size_t first = last;
    while (first > 0 && pattern[first - 1] == '#') --first;
    const size_t width = last - first + 1;
    std::string digits = std::to_string(frame < 0 ? -frame : frame);
    if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
    if (frame < 0) digits.insert(0, 1, '-');
    return pattern.substr(0, first) + digits + pattern.substr(last + 1);
}

namespace {

// The options' last setting `key` (null: none).
const Setting* option_setting(const FlatScene& flat, const char* key) {
    const Setting* r = nullptr;
    if (flat.options)
        for (const Setting& s : flat.options->settings)
            if (s.key == key && !s.args.empty()) r = &s;
    return r;
}

}  // namespace

std::unique_ptr<ColourConfig> load_job_colour(const Database& db, const FlatScene& flat, ColourSettings settings,
                                              Diagnostics& diags) {
    if (settings.working_space.empty())
        if (const Setting* cp = option_setting(flat, "colorprofile"); cp && !cp->args[0].text.empty()) {
            settings.working_space = profile_colour_space(db, cp->args[0].text);
            settings.working_origin = "the options' colorprofile \"" + cp->args[0].text + "\"";
        }
    return ColourConfig::load(settings, diags);
}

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
    const std::unique_ptr<ColourConfig> colour = load_job_colour(db, flat, options.colour, diags);
    if (!colour) return false;
    // Integer outputs: the display and view, or the options' `gamma` (a power 1 / gamma on the
    // working-space values, as mental ray applied it) when it is not 1 and neither --display
    // nor --view is given.
    const ColourTransform* integer_encoding = nullptr;
    std::string integer_space = colour->display_space();
    const Setting* gamma = option_setting(flat, "gamma");
    const double g = gamma && !gamma->args[0].numbers.empty() ? gamma->args[0].numbers[0] : 1.0;
    std::string encoding_text = colour->display_space() + " (display " + colour->display() + ", view " + colour->view() + ")";
    if (g > 0 && g != 1 && options.colour.display.empty() && options.colour.view.empty()) {
        std::string error;
        integer_encoding = colour->gamma(g, &error);
        if (!integer_encoding) {
            diags.error(gamma->loc, "colour-config", "gamma " + std::to_string(g) + ": " + error);
            return false;
        }
        integer_space = integer_encoding->target();
        std::ostringstream t;
        t << "gamma " << g << " (the options' gamma)";
        encoding_text = t.str();
    }
    TextureSettings texture_settings = texture_settings_with_log(options.textures);
    texture_settings.colour = colour.get();
    TextureStore textures(texture_settings, diags);
    ro.textures = &textures;
    ShaderRuntime runtime(db, flat, libraries, ro, diags);
    if (!runtime.build()) return false;
    FramebufferLayout fb_layout;
    if (!framebuffer_layout(*flat.camera, flat.options, fb_layout, diags)) return false;

    Device device;
    if (!device.device) {
        log_message(LogLevel::error, "Embree could not create a device");
        return false;
    }
    // Shader _init runs before displacement, which calls shaders; rays traced before the
    // Embree scene exists leave an empty world (the runtime's default trace hooks).
    ThreadContext main_ctx;
    if (!runtime.init_shaders(main_ctx)) {
        runtime.exit_shaders(main_ctx);
        return false;
    }
    struct ExitShaders {
        ShaderRuntime& runtime;
        ThreadContext& ctx;
        ~ExitShaders() { runtime.exit_shaders(ctx); }
    } exit_shaders{runtime, main_ctx};

    // Free-form and subdivision surfaces to triangles and displaced geometry moved, once per
    // object (engine/refine), before the Embree scene is built from them.
    const uint32_t errors_before = diags.error_count();
    const RefinedScene refined = refine_scene(flat, diags, [&](const Object& o, const Placement& p) {
        return make_shader_displacer(runtime, main_ctx, o, p);
    });
    if (diags.error_count() != errors_before) return false;
    EmbreeScene scene(device.device, db, flat, diags, {}, &refined);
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
    camera.prepare();

    RenderSettings settings;
    settings.threads = threads;
    settings.samples_min = options.samples_min;
    settings.samples_max = options.samples_max;
    std::copy(options.region, options.region + 4, settings.region);
    settings.framebuffers = &fb_layout;
    ShaderTrace trace;
    const bool debug = options.debug_pixel[0] >= 0;
    if (debug) {
        const int dx = options.debug_pixel[0], dy = options.debug_pixel[1];
        const int region[4] = {dx, dy, dx + 1, dy + 1};
        std::copy(region, region + 4, settings.region);
        settings.threads = 1;
        settings.debug_trace = &trace;
        settings.debug_pixel[0] = dx;
        settings.debug_pixel[1] = dy;
    }
    Renderer renderer(runtime, scene, camera, settings);
    runtime.set_trace_hooks(renderer.hooks());

    rusage usage_before{};
    getrusage(RUSAGE_SELF, &usage_before);
    FrameImage image;
    fb_layout.add_user_buffers(image);
    bool rendered;
    {
        ProgressReporter progress(renderer, options.quiet ? 0 : options.verbosity);
        rendered = renderer.render(image);
    }
    // A stopped render (SIGINT, SIGTERM, mi_abort) writes the pixels done; one a crashing shader
    // stopped writes nothing, so a good earlier image is never replaced by an unfinished one
    // that a farm could take for the frame.
    const bool crashed = renderer.shader_crashed();
    if (crashed)
        log_message(LogLevel::error, "the render failed; no output written (earlier files are kept)");
    else if (render_abort_requested())
        log_message(LogLevel::warning, "the render was stopped; writing the pixels done so far");

    const RenderStats& st = renderer.stats();
    if (!options.quiet && options.verbosity >= 5)
        std::cerr << "mirage: progress: 100% rendered, " << double(st.rays()) / std::max(st.seconds, 1e-9) / 1e6
                  << " million rays per second\n";
    if (!options.quiet && options.verbosity >= 4)
        print_summary(image, renderer, scene, device, textures,
                      "config " + colour->name() + " (" + colour->origin() + "), working space " +
                          colour->working_space() + ", 8/16-bit outputs " + encoding_text,
                      threads, cpu_seconds(usage_before));
    for (const std::string& f : runtime.fallbacks()) std::cerr << "mirage: fallback: " << f << "\n";

    if (debug) {
        // The trace instead of outputs: nothing is written (docs/shader-sdk.md, "Tools").
        const int dx = options.debug_pixel[0], dy = options.debug_pixel[1];
        size_t samples = 0;
        for (const ShaderTraceEntry& e : trace.entries)
            if (e.kind == ShaderTraceEntry::Kind::sample && e.sample >= 0) ++samples;
        std::cout << "pixel " << dx << " " << dy << ": " << samples << " sample(s), " << renderer.sampling_description()
                  << ", filter " << renderer.filter_description() << "\n"
                  << format_shader_trace(trace, runtime);
        if (image.width > dx && image.height > dy) {
            const miColor& c = image.color[image.index(dx, dy)];
            char buf[128];
            std::snprintf(buf, sizeof buf, "pixel %d %d = %.6g %.6g %.6g %.6g\n", dx, dy, c.r + 0.0f, c.g + 0.0f,
                          c.b + 0.0f, c.a + 0.0f);
            std::cout << buf;
        }
        std::cout.flush();
        runtime.exit_shaders(main_ctx);
        return rendered && !crashed;
    }
    OutputOptions oo;
    oo.override_path = options.output;
    oo.scene_path = options.scene_path;
    oo.camera_name = flat.camera->name;
    oo.render_seconds = st.seconds;
    oo.samples = renderer.sampling_description();
    oo.filter = renderer.filter_description();
    oo.colour = colour.get();
    oo.integer_encoding = integer_encoding;
    oo.integer_space = integer_space;
    oo.profile_space = [&](const std::string& p) { return profile_colour_space(db, p); };
    oo.run_output_shader = [&](size_t i) {
        return run_output_shader(runtime, runtime.output_shaders().at(i), image, main_ctx);
    };
    // A stopped render still writes what it has (the outputs are replaced atomically). Output
    // shaders run before the shaders' _exit.
    const bool written = !crashed && write_outputs(*flat.camera, image, oo, diags);
    return rendered && written;  // exit_shaders runs the shaders' _exit now
}

}  // namespace mirage

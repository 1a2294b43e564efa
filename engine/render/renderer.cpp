#include "engine/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <string>

#include <xmmintrin.h>

#include <oneapi/tbb/blocked_range2d.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "engine/host/fault_guard.h"
#include "engine/host/host_log.h"
#include "engine/host/render_control.h"
#include "engine/host/thread_context.h"
#include "engine/render/pixel_sampler.h"
#include "engine/render/tracer.h"

namespace mirage {

struct Renderer::Impl {
    const ShaderRuntime& runtime;
    const CameraModel& camera;
    RenderSettings settings;
    Tracer tracer;
    std::atomic<bool> faulted{false};
    std::atomic<uint64_t> pixels_done{0};
    uint64_t pixels_total = 0;
    std::string fault_message;

    Impl(const ShaderRuntime& r, const EmbreeScene& s, const CameraModel& c, RenderSettings st)
        : runtime(r), camera(c), settings(st), tracer(r, s, c) {}
};

namespace {

struct TileJob {
    PixelSampler* sampler;
    Worker* worker;
    int x0, y0, x1, y1;
    FrameImage* image;
};

}  // namespace

Renderer::Renderer(const ShaderRuntime& runtime, const EmbreeScene& scene, const CameraModel& camera,
                   RenderSettings settings)
    : impl_(std::make_unique<Impl>(runtime, scene, camera, settings)) {}

Renderer::~Renderer() = default;

double Renderer::progress() const {
    const uint64_t total = impl_->pixels_total;
    return total ? double(impl_->pixels_done.load(std::memory_order_relaxed)) / double(total) : 0.0;
}

TraceHooks Renderer::hooks() {
    TraceHooks h = impl_->tracer.hooks();
    // Texture footprints need the hit triangle's texture coordinates (api_textures.cpp).
    h.triangle_texture = [](void*, const miState* state, int space, miVector pos[3], miVector tex[3]) -> miBoolean {
        return state && EmbreeScene::triangle_texture(state->pri, state->pri_idx, space, pos, tex) ? miTRUE : miFALSE;
    };
    h.triangle_vectors = [](void*, const miState* state, int which, int space, miVector out[3]) -> miBoolean {
        return state && EmbreeScene::triangle_vectors(state->pri, state->pri_idx, which, space, out) ? miTRUE : miFALSE;
    };
    return h;
}

bool Renderer::shader_crashed() const { return impl_->faulted.load(); }

bool Renderer::render(FrameImage& image) {
    Impl& r = *impl_;
    const auto start = std::chrono::steady_clock::now();
    const miCamera& cam = r.camera.camera;
    image.resize(cam.x_resolution, cam.y_resolution);

    PixelSampler sampler(r.runtime, r.tracer, r.camera,
                         sampling_settings(r.runtime.scene().options, cam, r.settings.samples_min, r.settings.samples_max));
    max_samples_ = sampler.settings().max_samples_per_pixel();
    sampling_description_ = sampler.settings().description();
    filter_description_ = sampler.settings().filter.description();

    int x0 = std::max(0, cam.window.xl), y0 = std::max(0, cam.window.yl);
    int x1 = std::min(cam.x_resolution, cam.window.xh), y1 = std::min(cam.y_resolution, cam.window.yh);
    const int* reg = r.settings.region;
    if (reg[0] || reg[1] || reg[2] || reg[3]) {
        x0 = std::max(x0, reg[0]);
        y0 = std::max(y0, reg[1]);
        x1 = std::min(x1, reg[2]);
        y1 = std::min(y1, reg[3]);
    }
    if (x1 <= x0 || y1 <= y0) return true;

    const int threads = r.settings.threads > 0 ? r.settings.threads : int(tbb::this_task_arena::max_concurrency());
    tbb::task_arena arena(std::min(threads, r.runtime.threads()));
    std::vector<std::unique_ptr<Worker>> workers;
    std::vector<std::vector<RayRecord>> recorded(size_t(arena.max_concurrency()));
    for (int t = 0; t < arena.max_concurrency(); ++t) {
        workers.push_back(std::make_unique<Worker>());
        workers.back()->ctx.thread = t;
        workers.back()->ctx.runtime = &r.runtime;
        workers.back()->ctx.renderer_data = workers.back().get();
        workers.back()->debug_trace = r.settings.debug_trace;
        workers.back()->debug_x = r.settings.debug_pixel[0];
        workers.back()->debug_y = r.settings.debug_pixel[1];
        if (r.settings.record_rays) {
            // Grown geometrically from a large start: recording must not dominate the render.
            recorded[size_t(t)].reserve(size_t(1) << 20);
            workers.back()->rays = &recorded[size_t(t)];
        }
        if (r.settings.framebuffers && !r.settings.framebuffers->user.empty())
            workers.back()->framebuffers = std::make_unique<FramebufferPixels>(*r.settings.framebuffers);
    }
    // Tiles render their filter margin too: wider filters get larger tiles to keep that small.
    const PixelFilter& filter = sampler.settings().filter;
    const int margin = std::max(filter.margin_x(), filter.margin_y());
    const int tile = std::max(4, r.settings.tile) * (margin > 0 ? 2 : 1);
    r.pixels_total = uint64_t(x1 - x0) * uint64_t(y1 - y0);
    r.pixels_done = 0;
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range2d<int>(y0, y1, tile, x0, x1, tile), [&](const tbb::blocked_range2d<int>& b) {
            if (r.faulted.load() || render_abort_requested()) return;
            const int t = tbb::this_task_arena::current_thread_index();
            Worker& w = *workers[size_t(std::clamp(t, 0, int(workers.size()) - 1))];
            ThreadScope scope(w.ctx);
            // Flush denormals to zero (FTZ | DAZ): a plugin's stray denormal costs a microcode
            // assist per operation, and mental ray shaders commonly hit one (bench/README.md).
            _mm_setcsr(_mm_getcsr() | 0x8040u);
            TileJob job{&sampler, &w, b.cols().begin(), b.rows().begin(), b.cols().end(), b.rows().end(), &image};
            FaultReport report;
            const bool ok = run_guarded(
                [](void* p) {
                    auto* j = static_cast<TileJob*>(p);
                    j->sampler->render_tile(*j->worker, j->x0, j->y0, j->x1, j->y1, *j->image);
                },
                &job, &report);
            if (!ok && !r.faulted.exchange(true)) {
                r.fault_message = report.message();
                request_render_abort();
            }
            r.pixels_done.fetch_add(uint64_t(b.rows().size()) * uint64_t(b.cols().size()), std::memory_order_relaxed);
        }, tbb::simple_partitioner());
    });

    stats_ = RenderStats{};
    for (const auto& w : workers) stats_.add(w->stats);
    if (r.settings.record_rays)
        for (auto& v : recorded) r.settings.record_rays->insert(r.settings.record_rays->end(), v.begin(), v.end());
    stats_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r.faulted) {
        log_message(LogLevel::error, r.fault_message + "; the render stopped");
        return false;
    }
    return !render_abort_requested();
}

}  // namespace mirage

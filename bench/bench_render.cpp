// bench_render: how much of a render is Embree. Renders a scene's first render job the way the
// mirage program does (reader, flatten, ShaderRuntime, EmbreeScene, Renderer), records every
// Embree query of one render (RenderSettings::record_rays), and replays that stream through bare
// Embree on the same Embree scene with the same thread count (ray_replay.h). Prints a table and
// a machine-readable RESULT line:
//
//   render wall     best of --runs renders without recording (the mirage render time)
//   replay wall     best of --runs replays of the recorded stream, interleaved with the renders
//                   so that the VM's drift hits both alike, twice: every query alone through
//                   rtcIntersect1 / rtcOccluded1 ("single", the definition), and as the
//                   renderer issued them, eye packets through rtcIntersect16 ("as issued")
//   Embree share    replay / render (issue target >= 50 %, single), of the best wall and best
//                   CPU times, and the median over the runs of each run's own replay / render
//                   (robust against drift between runs); the as-issued share is the stricter one
//   rays by kind    queries per kind, bare-Embree Mrays/s of each kind replayed alone (single
//                   and as issued), and the render's rays of that kind per second of render time
//
// Usage: bench_render [--threads N] [--samples L] [--resolution W H] [--runs N] [-o IMAGE]
//                     [--no-replay] [-L DIR] SCENE.mi
// --samples L renders 4^L eye samples per pixel (min = max, as mirage --samples). --no-replay
// only times the renders (bench/run_embree_comparison.sh). Exit status 1 on any scene error.
#include <embree3/rtcore.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "bench/ray_replay.h"
#include "engine/core/install_layout.h"
#include "engine/host/shader_library.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/thread_context.h"
#include "engine/render/camera_model.h"
#include "engine/render/embree_scene.h"
#include "engine/render/image.h"
#include "engine/render/renderer.h"
#include "engine/scene/flatten.h"
#include "parser/reader.h"

namespace {

using namespace mirage;

// Lets the previous phase's oneTBB workers go to sleep before the next timed phase: a worker
// spins for a while after its arena's work ends, and on two cores that spinning takes a
// core from whatever is timed next.
void settle() { std::this_thread::sleep_for(std::chrono::milliseconds(50)); }

struct BenchOptions {
    std::string scene;
    std::vector<std::string> library_dirs;
    std::string output;
    int threads = 0;
    int samples = -1000;
    std::vector<int> resolution;
    int runs = 5;
    bool replay = true;
};

struct Timing {
    double wall = 0, cpu = 0;
};

double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Device {
    RTCDevice device = rtcNewDevice(nullptr);
    ~Device() {
        if (device) rtcReleaseDevice(device);
    }
};

// Everything one render of the job needs, set up as apps/mirage/render_job.cpp does.
struct Job {
    const Database& db;
    const FlatScene& flat;
    ShaderRuntime& runtime;
    const EmbreeScene& scene;
    CameraModel camera;
    RenderSettings settings;
};

// One render; the image is kept for -o. False if the render failed (a shader fault, an abort).
bool render_once(Job& job, std::vector<RayRecord>* record, FrameImage& image, Timing& t, RenderStats& stats) {
    RenderSettings s = job.settings;
    s.record_rays = record;
    Renderer renderer(job.runtime, job.scene, job.camera, s);
    job.runtime.set_trace_hooks(renderer.hooks());
    const double cpu0 = process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = renderer.render(image);
    t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t.cpu = process_cpu_seconds() - cpu0;
    stats = renderer.stats();
    return ok;
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

uint64_t kind_count(const RenderStats& st, bench::RayKind k) {
    switch (k) {
        case bench::RayKind::eye: return st.eye_rays;
        case bench::RayKind::shadow: return st.shadow_rays;
        case bench::RayKind::reflection: return st.reflection_rays;
        case bench::RayKind::refraction: return st.refraction_rays;
        case bench::RayKind::transparent: return st.transparent_rays;
        case bench::RayKind::probe: return st.probe_rays;
        default: return 0;
    }
}

bool run_bench(const Database& db, const FlatScene& flat, ShaderLibraries& libraries, const BenchOptions& o,
               Diagnostics& diags) {
    if (!flat.camera) {
        std::cerr << "bench_render: the render job has no camera\n";
        return false;
    }
    const int threads = o.threads > 0 ? o.threads : int(std::max(1u, std::thread::hardware_concurrency()));
    RuntimeOptions ro;
    ro.search.scene_dir = std::filesystem::absolute(o.scene).parent_path().string();
    ro.search.dirs = o.library_dirs;
    ro.threads = threads;
    ShaderRuntime runtime(db, flat, libraries, ro, diags);
    if (!runtime.build()) return false;
    Device device;
    if (!device.device) {
        std::cerr << "bench_render: Embree could not create a device\n";
        return false;
    }
    EmbreeScene scene(device.device, db, flat, diags);
    if (!scene.build()) return false;
    if (o.resolution.size() == 2) {
        miCamera& c = runtime.camera();
        c.x_resolution = o.resolution[0];
        c.y_resolution = o.resolution[1];
        c.window = {0, 0, c.x_resolution, c.y_resolution};
    }
    Job job{db, flat, runtime, scene, {}, {}};
    job.camera.camera = runtime.camera();
    std::copy(runtime.camera_to_world(), runtime.camera_to_world() + 16, job.camera.camera_to_world);
    std::copy(runtime.world_to_camera(), runtime.world_to_camera() + 16, job.camera.world_to_camera);
    job.camera.prepare();
    job.settings.threads = threads;
    job.settings.samples_min = job.settings.samples_max = o.samples;

    ThreadContext main_ctx;
    if (!runtime.init_shaders(main_ctx)) {
        runtime.exit_shaders(main_ctx);
        return false;
    }
    FrameImage image;
    RenderStats stats;
    Timing t;
    bool ok = true;

    // One recorded render gives the stream (the image, hence the stream, is the same every run).
    std::vector<RayRecord> rays;
    Timing recorded_render;
    if (o.replay) ok = render_once(job, &rays, image, recorded_render, stats) && ok;
    // The stream split by kind, each replayed alone for its own rate.
    constexpr int kKinds = int(bench::RayKind::count);
    std::vector<RayRecord> by_kind[kKinds];
    for (const RayRecord& r : rays) by_kind[int(bench::kind_of_mask(r.mask))].push_back(r);
    // As many replay tasks as the render has tiles.
    const int w = job.camera.camera.x_resolution, h = job.camera.camera.y_resolution, tile = job.settings.tile;
    const size_t tasks = size_t((w + tile - 1) / tile) * size_t((h + tile - 1) / tile);

    // Two replays per run: every query alone (the definition of the share) and as issued.
    constexpr bench::ReplayMode kModes[2] = {bench::ReplayMode::single, bench::ReplayMode::as_issued};
    Timing best_render{1e30, 1e30}, best_replay[2] = {{1e30, 1e30}, {1e30, 1e30}};
    double best_kind[2][kKinds];
    std::fill(&best_kind[0][0], &best_kind[0][0] + 2 * kKinds, 1e30);
    std::vector<double> render_walls, pair_wall_shares[2], pair_cpu_shares[2];
    bench::ReplayResult last_replay;
    for (int run = 0; run < o.runs && ok; ++run) {
        settle();
        ok = render_once(job, nullptr, image, t, stats) && ok;
        render_walls.push_back(t.wall);
        best_render.wall = std::min(best_render.wall, t.wall);
        best_render.cpu = std::min(best_render.cpu, t.cpu);
        if (!o.replay) continue;
        for (int m = 0; m < 2; ++m) {
            settle();
            last_replay = bench::replay_rays(scene.scene(), rays, threads, tasks, kModes[m]);
            pair_wall_shares[m].push_back(last_replay.wall_seconds / t.wall);
            pair_cpu_shares[m].push_back(last_replay.cpu_seconds / t.cpu);
            best_replay[m].wall = std::min(best_replay[m].wall, last_replay.wall_seconds);
            best_replay[m].cpu = std::min(best_replay[m].cpu, last_replay.cpu_seconds);
            for (int k = 0; k < kKinds; ++k) {
                if (by_kind[k].empty()) continue;
                settle();
                const bench::ReplayResult kr = bench::replay_rays(scene.scene(), by_kind[k], threads, tasks, kModes[m]);
                best_kind[m][k] = std::min(best_kind[m][k], kr.wall_seconds);
            }
        }
    }
    runtime.exit_shaders(main_ctx);
    if (!ok) {
        std::cerr << "bench_render: a render failed (see above)\n";
        return false;
    }

    std::printf("scene       %s\n", o.scene.c_str());
    std::printf("image       %dx%d, %.0f eye samples/pixel, %d thread(s), %zu triangles in %zu instance(s)\n", w, h,
                double(stats.samples) / std::max(1.0, double(w) * h), threads, scene.triangle_count(),
                scene.instance_count());
    std::printf("runs        %d (best of; render walls:", o.runs);
    for (double x : render_walls) std::printf(" %.4f", x);
    std::printf(" s)\n");
    std::printf("render      wall %.4f s  cpu %.4f s  (%.2f Mrays/s)\n", best_render.wall, best_render.cpu,
                double(stats.rays()) / best_render.wall / 1e6);
    if (o.replay) {
        std::printf("recording   render wall %.4f s with recording on (not used for the share)\n",
                    recorded_render.wall);
        static const char* kModeNames[2] = {"single", "as issued"};
        for (int m = 0; m < 2; ++m)
            std::printf("replay      %-9s  wall %.4f s  cpu %.4f s  (%.2f Mrays/s; %llu queries, %llu hit or blocked)\n",
                        kModeNames[m], best_replay[m].wall, best_replay[m].cpu,
                        double(rays.size()) / best_replay[m].wall / 1e6, (unsigned long long)rays.size(),
                        (unsigned long long)last_replay.hits);
        std::printf("share       Embree share = replay / render (the target, >= 50 %%, is for single):\n");
        for (int m = 0; m < 2; ++m)
            std::printf("            %-9s  %.1f %% wall, %.1f %% cpu; median of the runs' own: %.1f %% wall, %.1f %% cpu\n",
                        kModeNames[m], 100 * best_replay[m].wall / best_render.wall,
                        100 * best_replay[m].cpu / best_render.cpu, 100 * median(pair_wall_shares[m]),
                        100 * median(pair_cpu_shares[m]));
        std::printf("\n%-12s %10s %10s %16s %16s %16s\n", "kind", "rays", "queries", "Embree Mrays/s",
                    "Embree Mrays/s", "render Mrays/s");
        std::printf("%-12s %10s %10s %16s %16s %16s\n", "", "", "", "single (wall)", "issued (wall)", "(wall)");
        for (int k = 0; k < kKinds; ++k) {
            const uint64_t n = kind_count(stats, bench::RayKind(k));
            if (!n && by_kind[k].empty()) continue;
            const double q = double(by_kind[k].size());
            std::printf("%-12s %10llu %10zu %16.2f %16.2f %16.2f\n",
                        std::string(bench::kind_name(bench::RayKind(k))).c_str(), (unsigned long long)n,
                        by_kind[k].size(), q ? q / best_kind[0][k] / 1e6 : 0.0, q ? q / best_kind[1][k] / 1e6 : 0.0,
                        double(n) / best_render.wall / 1e6);
        }
        std::printf("(rays: the renderer's count of traced rays; queries: Embree calls, which also count the\n"
                    " re-queries past culled faces and past shadow-shader occluders. Embree: each kind's queries\n"
                    " replayed alone, one by one (single) or as the renderer issued them (eye packets of 16);\n"
                    " render: the kind's rays over the whole render's time)\n");
    }
    std::printf("\nRESULT threads=%d width=%d height=%d samples=%llu rays=%llu render_wall=%.6f render_cpu=%.6f",
                threads, w, h, (unsigned long long)stats.samples, (unsigned long long)stats.rays(), best_render.wall,
                best_render.cpu);
    if (o.replay)
        std::printf(" replay_wall=%.6f replay_cpu=%.6f queries=%zu share=%.4f share_cpu=%.4f share_median=%.4f"
                    " share_cpu_median=%.4f issued_replay_wall=%.6f issued_share=%.4f issued_share_cpu=%.4f",
                    best_replay[0].wall, best_replay[0].cpu, rays.size(), best_replay[0].wall / best_render.wall,
                    best_replay[0].cpu / best_render.cpu, median(pair_wall_shares[0]), median(pair_cpu_shares[0]),
                    best_replay[1].wall, best_replay[1].wall / best_render.wall, best_replay[1].cpu / best_render.cpu);
    std::printf("\n");

    if (!o.output.empty()) {
        OutputOptions oo;
        oo.override_path = o.output;
        oo.scene_path = o.scene;
        if (!write_outputs(*flat.camera, image, oo, diags)) return false;
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"bench_render: mirage render time against the same rays through bare Embree"};
    BenchOptions o;
    app.add_option("--threads", o.threads, "Render and replay threads (0: all cores)");
    app.add_option("--samples", o.samples, "4^N eye samples per pixel (default: the scene's)");
    app.add_option("--resolution", o.resolution, "Image size")->expected(2)->check(CLI::Range(1, 65536));
    app.add_option("--runs", o.runs, "Timed renders (and replays); the best is reported")->check(CLI::Range(1, 1000));
    app.add_option("-o,--output", o.output, "Write the last render's image here");
    app.add_option("-L,--library-dir", o.library_dirs, "Add a shader library folder");
    app.add_flag("!--no-replay", o.replay, "Only time the renders (no recording, no replay)");
    app.add_option("scene", o.scene, "Scene file (.mi)")->required();
    CLI11_PARSE(app, argc, argv);

    SourceFiles sources;
    Diagnostics diags(sources);
    diags.set_stream(&std::cerr);
    ReaderOptions ro;
    ro.builtin_include_dir = builtin_include_dir();
    ShaderLibraries libraries;
    bool done = false, ok = false;
    ro.on_render = [&](const RenderJob& job, Database& db) {
        if (done) return;  // the first render job only
        done = true;
        FlatScene flat;
        if (!flatten(db, job, FlattenPolicy{}, diags, flat)) return;
        ok = run_bench(db, flat, libraries, o, diags);
    };
    Database db;
    Reader reader(db, sources, diags, ro);
    const bool read = reader.read_file(o.scene);
    if (!done && read && diags.error_count() == 0)
        std::cerr << "bench_render: " << o.scene << " has no render statement\n";
    return read && ok && diags.error_count() == 0 ? 0 : 1;
}

// mirage: the command-line program.
//
//   mirage [options] FILE         render every render job of the scene and write its outputs
//   mirage --parse-only FILE...   read scene files and report diagnostics
//   mirage --dump FILE            print the scene database (and each render job's placements)
//   mirage --check-shaders FILE   load every linked shader library, build each render job's
//                                 shader graphs and run the shaders' init and exit functions
//
// Render jobs (each mi1 `end frame`, each mi3 `render`) are rendered in turn as the reader
// reaches them; `--frame N` keeps only the jobs of frame N (the mi1 frame number, or the mi3
// camera's `frame`; 0 when the camera has none). `-o FILE` replaces each job's first colour
// output: a run of `#` in FILE becomes the job's frame number, zero-padded to the run's length
// (out.####.exr: out.0007.exr). Without `#`, a second job that would write the same file again is
// an error [output-override] and is not rendered (the earlier job's image stays).
//
// Exit codes: 0 success, 1 scene or render errors (a crashing shader included), 2 usage errors
// (unknown options, bad numbers, a region outside the image), 130 interrupted (SIGINT or SIGTERM:
// the render stops, what is done is written).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <unistd.h>

#include "engine/build_info.h"
#include "engine/core/install_layout.h"
#include "engine/host/host_log.h"
#include "engine/host/render_control.h"
#include "engine/host/shader_runtime.h"
#include "engine/host/thread_context.h"
#include "render_job.h"
#include "engine/scene/dump.h"
#include "engine/scene/flatten.h"
#include "parser/reader.h"

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

// SIGINT / SIGTERM: stop the render cleanly (the pixels done are written), exit 130. A second
// signal kills at once (SA_RESETHAND restores the default).
extern "C" void on_interrupt(int) {
    g_interrupted = 1;
    mirage::request_render_abort();  // a lock-free atomic store: safe in a signal handler
}

void install_interrupt_handlers() {
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

// `--samples N` (or `--samples=N`) alone means MIN = MAX = N, but CLI11 would take a scene
// file after it as MAX: spell that case out as `--samples N N`. Arguments in order, without the
// program name.
std::vector<std::string> spelled_out_samples(int argc, char** argv) {
    auto integer = [](const std::string& t) {
        size_t i = t[0] == '-' || t[0] == '+' ? 1 : 0;
        return i < t.size() && t.find_first_not_of("0123456789", i) == std::string::npos;
    };
    std::vector<std::string> args;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a.rfind("--samples=", 0) == 0) {
            args.push_back("--samples");
            args.push_back(a.substr(10));
        } else {
            args.push_back(a);
        }
    }
    for (size_t i = 0; i + 1 < args.size(); ++i)
        if (args[i] == "--samples" && integer(args[i + 1]) && (i + 2 == args.size() || !integer(args[i + 2])))
            args.insert(args.begin() + std::ptrdiff_t(i) + 2, args[i + 1]);
    return args;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"mirage: renders mental ray .mi scenes with plugin shaders"};
    app.set_version_flag("--version", [] {
        return std::string("mirage ") + mirage::version_string() + "\n" + mirage::library_versions();
    });
    app.footer(
        "Several render jobs (mi1 frames, mi3 render statements) are rendered in turn, each writing its own "
        "outputs. At -v 4 and up each render ends with a summary: time, rays by kind, geometry and memory "
        "(peak resident, Embree BVH, frame buffers).\n"
        "Exit codes: 0 success; 1 scene or render errors (a crashing shader included: then nothing is "
        "written); 2 usage errors; "
        "130 interrupted by SIGINT or SIGTERM (the pixels done are written). An earlier output file is "
        "never truncated: images are written to a temporary file and renamed.");
    bool parse_only = false;
    bool dump = false;
    bool check_shaders = false;
    bool fallback_shaders = false;
    std::vector<std::string> library_dirs;
    int threads = 0;
    std::vector<int> samples;
    std::vector<int64_t> frame;
    std::string output;
    std::vector<int> resolution, region, debug_pixel;
    int verbosity = 4;
    bool allow_undeclared = false;
    bool unset_flags_on = false;
    std::string object_transform = "world-to-object";
    uint32_t max_errors = 20;
    std::vector<std::string> include_dirs;
    std::vector<std::string> texture_dirs;
    double texture_cache_mb = 256;
    bool texture_fallback = false, make_tx = false, texture_stats = false;
    std::vector<std::string> texture_colorspaces;
    mirage::ColourSettings colour;
    std::vector<std::string> files;
    app.add_flag("--parse-only", parse_only, "Read the files and report diagnostics; exit 0 if there are no errors");
    app.add_flag("--dump", dump, "Print the scene database in a stable text form (and each render job's placements)");
    app.add_flag("--check-shaders", check_shaders,
                 "Load the linked shader libraries, build every render job's shader graphs and run their "
                 "init and exit functions; report problems");
    app.add_option("-L,--library-dir", library_dirs, "Add a folder to the `link` search path (repeatable)")
        ->type_name("DIR")
        ->allow_extra_args(false);
    app.add_flag("--fallback-shaders", fallback_shaders,
                 "Missing shader libraries or shaders are warnings: render them with a flagged fallback "
                 "(magenta surfaces, dark lights) instead of failing");
    app.add_option("-T,--texture-dir", texture_dirs,
                   "Add a folder to the texture search path (repeatable; after the scene's folder, before "
                   "MI_TEXTURE_PATH)")
        ->type_name("DIR")
        ->allow_extra_args(false);
    app.add_option("--texture-cache", texture_cache_mb, "Texture cache size in MB (OpenImageIO's TextureSystem)")
        ->type_name("MB")
        ->check(CLI::Range(1.0, 1048576.0))
        ->capture_default_str();
    app.add_flag("--texture-fallback", texture_fallback,
                 "Missing or unreadable texture files are warnings: they render as a flagged stand-in colour "
                 "(1 0 0.8) instead of failing");
    app.add_flag("--make-tx", make_tx,
                 "Before rendering, convert texture files that are untiled or have no MIP levels into tiled, "
                 "MIP-mapped <name>.tx files beside them (reused while newer than the source)");
    app.add_flag("--texture-stats", texture_stats,
                 "After the render summary (-v 4), print OpenImageIO's texture statistics (files, tiles, cache "
                 "hits, I/O)");
    app.add_option("--texture-colorspace", texture_colorspaces,
                   "The colour space of the textures PATTERN matches (a shell glob on the texture's name, its "
                   "file name or that name's last component), before the texture's colorprofile and the "
                   "file's metadata; the first match wins (repeatable)")
        ->type_name("PATTERN=SPACE")
        ->allow_extra_args(false);
    app.add_option("--ocio-config", colour.config_file,
                   "The OpenColorIO config (default: $OCIO, else mirage's own: linear Rec.709/sRGB, sRGB, "
                   "Rec.709, ACEScg, raw)")
        ->type_name("FILE");
    app.add_option("--working-space", colour.working_space,
                   "The colour space mirage renders in (default: the options' colorprofile, else the config's "
                   "scene_linear role, linear Rec.709/sRGB in mirage's config; ACEScg selectable)")
        ->type_name("NAME");
    app.add_option("--display", colour.display,
                   "The display 8- and 16-bit colour outputs are encoded for (default: the config's first, sRGB)")
        ->type_name("NAME");
    app.add_option("--view", colour.view, "The view of that display (default: the display's first, Standard)")
        ->type_name("NAME");
    app.add_option("-o,--output", output,
                   "Write the first colour output to FILE (format from its extension). A run of # becomes the "
                   "frame number, zero-padded (out.####.exr); without #, a scene with several render jobs "
                   "is an error from the second job on (use # or --frame)")
        ->type_name("FILE");
    app.add_option("--threads", threads, "Render threads (default: all cores)")->type_name("N")->check(CLI::Range(1, 1024));
    app.add_option("--samples", samples,
                   "Override the options' `samples MIN MAX` (one number: MIN = MAX = N). Classic sampling: "
                   "mental ray's levels, 4^N samples per pixel (0: 1, 1: 4, 2: 16; levels below 0 are taken "
                   "as 0, above 5 as 5), refined from MIN to MAX by `contrast`. Unified sampling (string "
                   "option \"samples quality\"): sample counts per pixel. Each in -5..1024, MIN <= MAX")
        ->type_name("MIN [MAX]")
        ->expected(1, 2)
        ->allow_extra_args(false)  // a scene file after the values is not one more value
        ->check(CLI::Range(-5, 1024));
    app.add_option("--frame", frame,
                   "Render only the render jobs of frame N (mi1 `frame N`, mi3 camera `frame N`; 0 when the "
                   "camera has none); the others are read but not rendered")
        ->type_name("N")
        ->expected(1);
    app.add_option("-v,--verbose", verbosity,
                   "Messages, mental ray's scale: 0 none, 1 fatal, 2 errors, 3 warnings, 4 info (default), "
                   "5 progress, 6 details, 7 debug")
        ->type_name("N")
        ->check(CLI::Range(0, 7));
    app.add_option("--resolution", resolution, "Image size in pixels (overrides the camera's)")
        ->type_name("W H")
        ->expected(2)
        ->allow_extra_args(false)  // a scene file after the values is not one more value
        ->check(CLI::Range(1, 65536));
    app.add_option("--region", region,
                   "Render only pixels x0 <= x < x1, y0 <= y < y1 (raster: origin at the lower left), e.g. "
                   "one tile of a farm render; the rest of the image stays empty. It must lie inside the image")
        ->type_name("X0 Y0 X1 Y1")
        ->expected(4)
        ->allow_extra_args(false)  // a scene file after the values is not one more value
        ->check(CLI::Range(0, 65536));
    app.add_option("--debug-pixel", debug_pixel,
                   "Render only pixel X Y (raster: origin at the lower left), all its samples, on one thread, "
                   "and print every shader call of its ray tree to stdout (shader, instance, ray type, depth, "
                   "result); no image is written")
        ->type_name("X Y")
        ->expected(2)
        ->allow_extra_args(false)  // a scene file after the values is not one more value
        ->check(CLI::Range(0, 65536));
    app.add_option("-I,--include-dir", include_dirs, "Add a folder to the $include search path (repeatable)")
        ->type_name("DIR")
        ->allow_extra_args(false);
    app.add_option("--max-errors", max_errors, "Stop after this many errors (0: no limit)")->capture_default_str();
    app.add_flag("--allow-undeclared", allow_undeclared,
                 "Report shaders without a declaration as warnings instead of errors");
    app.add_flag("--unset-flags-on", unset_flags_on,
                 "Treat object flags (visible, shadow, trace, ...) that nothing sets as on (default: off)");
    app.add_option("--object-transform", object_transform,
                   "How an object's own `transform` (mi1, camera-space scenes) is read: world-to-object "
                   "(like an instance transform), object-to-world, or ignore")
        ->type_name("MODE")
        ->check(CLI::IsMember({"world-to-object", "object-to-world", "ignore"}))
        ->capture_default_str();
    app.add_option("files", files, "Scene files (.mi)")->type_name("FILE");
    try {
        std::vector<std::string> args = spelled_out_samples(argc, argv);
        std::reverse(args.begin(), args.end());  // CLI11 takes them last first
        app.parse(args);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "mirage: " << e.what() << "\nRun 'mirage --help' for usage.\n";
        return 2;
    }
    if (int(parse_only) + int(dump) + int(check_shaders) > 1) {
        std::cerr << "mirage: choose at most one of --parse-only, --dump and --check-shaders\n"
                     "Run 'mirage --help' for usage.\n";
        return 2;
    }
    if (samples.size() == 2 && samples[0] > samples[1]) {
        std::cerr << "mirage: --samples " << samples[0] << " " << samples[1]
                  << ": MIN is greater than MAX\nRun 'mirage --help' for usage.\n";
        return 2;
    }
    if (region.size() == 4 && (region[0] >= region[2] || region[1] >= region[3])) {
        std::cerr << "mirage: --region " << region[0] << " " << region[1] << " " << region[2] << " " << region[3]
                  << ": needs X0 < X1 and Y0 < Y1\nRun 'mirage --help' for usage.\n";
        return 2;
    }
    if (debug_pixel.size() == 2 && (parse_only || dump || check_shaders || !output.empty() || region.size() == 4)) {
        std::cerr << "mirage: --debug-pixel renders one pixel and writes no image: it cannot be combined with "
                     "--parse-only, --dump, --check-shaders, -o or --region\nRun 'mirage --help' for usage.\n";
        return 2;
    }
    std::vector<mirage::TextureSpaceRule> texture_space_rules;
    for (const std::string& text : texture_colorspaces) {
        mirage::TextureSpaceRule rule;
        std::string error;
        if (!mirage::parse_texture_space_rule(text, rule, error)) {
            std::cerr << "mirage: " << error << "\nRun 'mirage --help' for usage.\n";
            return 2;
        }
        texture_space_rules.push_back(rule);
    }
    const bool render = !(parse_only || dump || check_shaders);
    // -v maps to the host log: shader messages below the level are not printed.
    static const mirage::LogLevel kLevels[] = {mirage::LogLevel::fatal, mirage::LogLevel::fatal, mirage::LogLevel::error,
                                               mirage::LogLevel::warning, mirage::LogLevel::info, mirage::LogLevel::progress,
                                               mirage::LogLevel::debug, mirage::LogLevel::debug};
    mirage::set_log_level(kLevels[verbosity]);
    if (render) install_interrupt_handlers();
    if (files.empty() || (dump && files.size() != 1)) {
        std::cerr << "mirage: " << (dump ? "--dump takes exactly one scene file" : "no scene file given")
                  << "\nRun 'mirage --help' for usage.\n";
        return 2;
    }

    mirage::SourceFiles sources;
    mirage::Diagnostics diags(sources);
    diags.set_stream(&std::cerr);
    diags.set_max_errors(max_errors);
    mirage::ReaderOptions options;
    options.include_dirs = include_dirs;
    options.builtin_include_dir = mirage::builtin_include_dir();
    options.undeclared_shader_is_error = !(allow_undeclared || fallback_shaders);
    mirage::FlattenPolicy policy;
    policy.unset_flags_on = unset_flags_on;
    policy.object_transform = object_transform == "ignore"            ? mirage::ObjectTransform::ignore
                              : object_transform == "object-to-world" ? mirage::ObjectTransform::object_to_world
                                                                      : mirage::ObjectTransform::world_to_object;
    std::string placements;
    std::string current_file;
    mirage::ShaderLibraries libraries;  // one set per run: a library is opened once
    size_t jobs_checked = 0;
    bool shader_failures = false;
    bool usage_error = false;         // found only once the scene is read (--region vs the image)
    std::vector<int64_t> frames_seen;  // of the jobs --frame skipped, to name them
    size_t frames_matched = 0;
    std::set<std::string> outputs_written;  // -o paths written by earlier jobs of this run
    // Each render job is placed when it is reached (both modes, so --parse-only also reports
    // instance cycles and cameras outside the scene); --dump prints the placements as they are
    // then: later incremental changes must not alter an earlier frame.
    options.on_render = [&](const mirage::RenderJob& job, mirage::Database& db) {
        if (!frame.empty() && job.frame != frame[0]) {
            frames_seen.push_back(job.frame);
            return;  // read, not rendered (nor placed)
        }
        ++frames_matched;
        if (usage_error) return;
        mirage::FlatScene flat;
        if (!mirage::flatten(db, job, policy, diags, flat)) return;
        if (check_shaders) {
            mirage::RuntimeOptions ro;
            ro.search.scene_dir = std::filesystem::absolute(current_file).parent_path().string();
            ro.search.dirs = library_dirs;
            ro.fallback_shaders = fallback_shaders;
            mirage::TextureSettings ts;
            ts.dirs = texture_dirs;
            ts.cache_mb = texture_cache_mb;
            ts.fallback = texture_fallback;
            ts.colour_rules = texture_space_rules;
            const std::unique_ptr<mirage::ColourConfig> colour_config = mirage::load_job_colour(db, flat, colour, diags);
            if (!colour_config) return;
            ts.colour = colour_config.get();
            mirage::TextureStore textures(mirage::texture_settings_with_log(ts), diags);
            ro.textures = &textures;  // texture files are found and opened, so missing ones are reported
            mirage::ShaderRuntime runtime(db, flat, libraries, ro, diags);
            if (!runtime.build()) return;
            mirage::ThreadContext ctx;
            if (!runtime.init_shaders(ctx)) shader_failures = true;  // already logged
            runtime.exit_shaders(ctx);
            ++jobs_checked;
            std::cerr << "mirage: render job " << jobs_checked << ": " << runtime.functions().size()
                      << " shader instance(s), " << runtime.global_lights().size() << " light(s), "
                      << libraries.libraries().size() << " librar" << (libraries.libraries().size() == 1 ? "y" : "ies")
                      << " loaded\n";
            for (const std::string& f : runtime.fallbacks()) std::cerr << "mirage: fallback: " << f << "\n";
            return;
        }
        if (render) {
            mirage::RenderJobOptions rj;
            rj.scene_path = current_file;
            rj.library_dirs = library_dirs;
            rj.fallback_shaders = fallback_shaders;
            rj.threads = threads;
            rj.textures.dirs = texture_dirs;
            rj.textures.cache_mb = texture_cache_mb;
            rj.textures.fallback = texture_fallback;
            rj.textures.make_tx = make_tx;
            rj.textures.print_stats = texture_stats;
            rj.textures.colour_rules = texture_space_rules;
            rj.colour = colour;
            if (!samples.empty()) {
                rj.samples_min = samples.front();
                rj.samples_max = samples.back();
            }
            if (!output.empty()) {
                rj.output = mirage::frame_output_path(output, job.frame);
                if (!outputs_written.insert(rj.output).second) {
                    diags.error(job.loc, "output-override",
                                "-o '" + output + "' would write '" + rj.output + "' again (an earlier render job " +
                                    "of this run wrote it); this job is not rendered. Put # in the name for the frame " +
                                    "number (out.####.exr) or choose a job with --frame");
                    return;
                }
            }
            rj.verbosity = verbosity;
            if (resolution.size() == 2) std::copy(resolution.begin(), resolution.end(), rj.resolution);
            if (region.size() == 4) {
                std::copy(region.begin(), region.end(), rj.region);
                const int64_t w = resolution.size() == 2 ? resolution[0] : (flat.camera ? flat.camera->xres : 0);
                const int64_t h = resolution.size() == 2 ? resolution[1] : (flat.camera ? flat.camera->yres : 0);
                if (flat.camera && (region[2] > w || region[3] > h)) {
                    std::cerr << "mirage: --region " << region[0] << " " << region[1] << " " << region[2] << " "
                              << region[3] << " lies outside the " << w << "x" << h
                              << " image\nRun 'mirage --help' for usage.\n";
                    usage_error = true;
                    return;
                }
            }
            if (debug_pixel.size() == 2) {
                const int64_t w = resolution.size() == 2 ? resolution[0] : (flat.camera ? flat.camera->xres : 0);
                const int64_t h = resolution.size() == 2 ? resolution[1] : (flat.camera ? flat.camera->yres : 0);
                if (flat.camera && (debug_pixel[0] >= w || debug_pixel[1] >= h)) {
                    std::cerr << "mirage: --debug-pixel " << debug_pixel[0] << " " << debug_pixel[1]
                              << " lies outside the " << w << "x" << h << " image\nRun 'mirage --help' for usage.\n";
                    usage_error = true;
                    return;
                }
                rj.debug_pixel[0] = debug_pixel[0];
                rj.debug_pixel[1] = debug_pixel[1];
            }
            if (g_interrupted) return;
            mirage::clear_render_abort();  // a shader's mi_abort in an earlier job ends that job only
            if (g_interrupted) mirage::request_render_abort();
            if (!mirage::render_job(db, flat, libraries, rj, diags)) shader_failures = true;
            return;
        }
        if (!dump) return;
        std::ostringstream os;
        mirage::dump_flat_scene(job, flat, os);
        placements += os.str();
    };
    bool ok = true;
    for (const auto& f : files) {
        mirage::Database db;
        mirage::Reader reader(db, sources, diags, options);
        current_file = f;
        ok = reader.read_file(f) && ok;
        if (dump) {
            mirage::dump_database(db, std::cout);
            std::cout << placements;
        }
    }
    if (diags.error_count() || diags.warning_count())
        std::cerr << "mirage: " << diags.error_count() << " error(s), " << diags.warning_count() << " warning(s)\n";
    if (g_interrupted) {
        std::cerr << "mirage: interrupted\n";
        return 130;
    }
    if (usage_error) return 2;
    if (!frame.empty() && frames_matched == 0) {
        std::ostringstream present;
        std::sort(frames_seen.begin(), frames_seen.end());
        frames_seen.erase(std::unique(frames_seen.begin(), frames_seen.end()), frames_seen.end());
        for (size_t i = 0; i < frames_seen.size(); ++i) present << (i ? ", " : "") << frames_seen[i];
        std::cerr << "mirage: --frame " << frame[0] << ": no render job has that frame; "
                  << (frames_seen.empty() ? std::string("the scene has no render jobs")
                                          : "the scene's frames: " + present.str())
                  << "\n";
        return 1;
    }
    return ok && diags.error_count() == 0 && !shader_failures ? 0 : 1;
}

// mirage-shadertest SHADER: renders a material, texture or light shader on mirage's standard
// scene (share/mirage/testkit: three spheres, a ground plane, a checker backdrop, a three-light
// rig) with one command. It writes the scene around the shader (test_scene.cpp) and renders it
// with the mirage program beside it, so the picture is exactly what mirage makes of that scene
// (--print-scene shows it). docs/shader-sdk.md, "Tools", describes it.
//
// Exit codes: 0 rendered; 1 the shader is unknown, or mirage reported errors; 2 usage errors.
#include <CLI/CLI.hpp>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "engine/build_info.h"
#include "engine/core/install_layout.h"
#include "test_scene.h"

extern char** environ;

namespace fs = std::filesystem;

namespace {

// Runs `args` (args[0] is the program path); returns its exit code, or 1 if it could not run.
int run(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
        std::cerr << "mirage-shadertest: cannot run " << args[0] << "\n";
        return 1;
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return 1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"mirage-shadertest: renders one shader on mirage's standard test scene"};
    app.set_version_flag("--version", [] { return std::string("mirage-shadertest ") + mirage::version_string(); });
    app.footer(
        "The shader is a material (on the three spheres), a texture (the diffuse and ambient colour of a Lambert "
        "material on the spheres) or a light (instead of the three-light rig, at the key light's position); "
        "--as chooses, else the declaration's `apply` list (material when it has none). A material's array "
        "light \"lights\" parameter gets the scene's lights unless --param sets it.\n"
        "Exit codes: 0 rendered; 1 unknown shader, bad declarations or render errors; 2 usage errors.");
    mirage::TestSceneOptions o;
    std::string output;
    std::vector<int> resolution, samples;
    int threads = 0, verbosity = 3;
    bool print_scene = false;
    app.add_option("shader", o.shader, "The shader to render (its declared name)")->required();
    app.add_option("-l,--library", o.library, "Shader library holding it (default: only base.so)")->type_name("LIB");
    app.add_option("-d,--declarations", o.declarations,
                   "Its declaration file (default: <library name>.mi beside the library)")
        ->type_name("DECL.mi");
    app.add_option("--as", o.kind, "How to use it: material, texture or light")
        ->check(CLI::IsMember({"material", "texture", "light"}));
    app.add_option("-p,--param", o.params,
                   "A parameter, as the scene language writes it: --param 'diffuse=0.8 0.2 0.1', "
                   "--param 'coord== \"testkit_uv\"' (a connection: the value is = \"shader\"; repeatable)")
        ->type_name("NAME=VALUE")
        ->allow_extra_args(false);
    app.add_option("-o,--output", output, "The image to write (format from the extension; default <shader>.png)")
        ->type_name("FILE");
    app.add_option("--resolution", resolution, "Image size (default 320 240)")->type_name("W H")->expected(2)->check(CLI::Range(1, 16384));
    app.add_option("--samples", samples, "mirage's --samples MIN [MAX] (default 0 2)")->type_name("MIN [MAX]")->expected(1, 2);
    app.add_option("--threads", threads, "Render threads (default: all cores)")->type_name("N")->check(CLI::Range(1, 1024));
    app.add_option("-v,--verbose", verbosity, "mirage's -v (default 3: warnings and errors)")->check(CLI::Range(0, 7));
    app.add_flag("--print-scene", print_scene, "Print the scene instead of rendering it");
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "mirage-shadertest: " << e.what() << "\nRun 'mirage-shadertest --help' for usage.\n";
        return 2;
    }
    const std::string exe_dir = mirage::executable_dir();
    o.testkit_dir = (fs::path(exe_dir) / ".." / "share" / "mirage" / "testkit").lexically_normal().string();
    std::string scene, error;
    const int status = mirage::make_test_scene(o, scene, error);
    if (status != 0) {
        std::cerr << "mirage-shadertest: " << error << "\n";
        return status;
    }
    if (print_scene) {
        std::cout << scene;
        return 0;
    }
    // The scene goes to a temporary file; relative names in it (textures) are looked up in the
    // current folder through -T.
    std::error_code ec;
    const fs::path tmp_dir = fs::temp_directory_path(ec);  // $TMPDIR, else /tmp
    std::string path = ((ec ? fs::path("/tmp") : tmp_dir) / "mirage-shadertest-XXXXXX.mi").string();
    std::vector<char> tmpl(path.begin(), path.end());
    tmpl.push_back('\0');
    const int fd = mkstemps(tmpl.data(), 3);
    if (fd < 0) {
        std::cerr << "mirage-shadertest: cannot create a temporary scene file like " << path << "\n";
        return 1;
    }
    path = tmpl.data();
    const bool written = write(fd, scene.data(), scene.size()) == ssize_t(scene.size());
    close(fd);
    if (!written) {
        std::cerr << "mirage-shadertest: cannot write " << path << "\n";
        std::remove(path.c_str());
        return 1;
    }
    std::vector<std::string> args = {(fs::path(exe_dir) / "mirage").string(), path, "-o",
                                     output.empty() ? o.shader + ".png" : output,
                                     "-T", fs::current_path().string(), "-v", std::to_string(verbosity)};
    if (resolution.size() == 2) args.insert(args.end(), {"--resolution", std::to_string(resolution[0]), std::to_string(resolution[1])});
    if (!samples.empty()) {
        args.push_back("--samples");
        for (int s : samples) args.push_back(std::to_string(s));
    }
    if (threads > 0) args.insert(args.end(), {"--threads", std::to_string(threads)});
    const int rc = run(args);
    std::remove(path.c_str());
    return rc == 0 ? 0 : rc == 2 ? 2 : 1;
}

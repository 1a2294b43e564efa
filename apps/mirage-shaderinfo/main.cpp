// mirage-shaderinfo LIB [DECL.mi ...]: what a shader library and its declarations provide, and
// the problems between them (docs/shader-sdk.md, "Tools"). Exit codes: 0 no problems (notes
// allowed), 1 errors or warnings found, 2 usage errors or an unreadable library or declaration.
#include <CLI/CLI.hpp>

#include <iostream>

#include "engine/build_info.h"
#include "shader_info.h"

int main(int argc, char** argv) {
    CLI::App app{"mirage-shaderinfo: lists the shaders a mirage shader library and its declarations provide"};
    app.set_version_flag("--version", [] { return std::string("mirage-shaderinfo ") + mirage::version_string(); });
    app.footer(
        "Without DECL.mi the declarations are <name>.mi beside the library, then in "
        "../../../share/mirage/include from it (the install layout), then in each -I folder, MI_RAY_INCPATH and "
        "mirage's own include folder.\n"
        "Exit codes: 0 no problems (notes allowed); 1 errors or warnings (missing symbols, version mismatches, "
        "...); 2 usage errors, or the library or a declaration file cannot be read.");
    mirage::ShaderInfoOptions options;
    bool json = false;
    std::vector<std::string> positional;
    app.add_flag("--json", json, "Print JSON (the schema is in docs/shader-sdk.md) instead of text");
    app.add_option("-I,--include-dir", options.include_dirs,
                   "Add a folder to the $include search path, and to the search for the declaration file")
        ->type_name("DIR")
        ->allow_extra_args(false);
    app.add_option("files", positional, "The library, then its declaration files")->type_name("LIB [DECL.mi ...]")->required();
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "mirage-shaderinfo: " << e.what() << "\nRun 'mirage-shaderinfo --help' for usage.\n";
        return 2;
    }
    options.library = positional.front();
    options.declarations.assign(positional.begin() + 1, positional.end());
    mirage::ShaderInfoReport report;
    std::string error;
    if (!mirage::inspect(options, report, error)) {
        std::cerr << "mirage-shaderinfo: " << error << "\n";
        return 2;
    }
    std::cout << (json ? mirage::format_json(report) : mirage::format_text(report));
    return report.errors || report.warnings ? 1 : 0;
}

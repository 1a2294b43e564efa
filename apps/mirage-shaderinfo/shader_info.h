// mirage-shaderinfo's model: what a shader library and its declarations provide, and the
// problems between them. inspect() gathers it; shader_info_format.cpp prints it as text or JSON.
//
// Checks (ids are stable, docs/diagnostics.md):
//   missing-shader            error    a declared shader's symbol is not exported by the library
//   shader-version            error    name_version() differs from the declaration's `version N`
//   no-version                warning  the library exports `name` but no `name_version`
//   init-without-exit         warning  `name_init` without `name_exit` (what init made is never freed)
//   exit-without-init         warning  `name_exit` without `name_init` (it has nothing to release)
//   undeclared-shader-export  note     the library exports `x_version` and `x` but no declaration names x
// Errors and warnings make the exit code 1; notes do not.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace mirage {

struct ShaderInfoOptions {
    std::string library;                    // as given on the command line
    std::vector<std::string> declarations;  // as given; empty: found by find_declaration_file()
    std::vector<std::string> include_dirs;  // -I, for the declarations' $include
};

struct ParamInfo {
    std::string name;  // struct members as "s.m", array elements as "a[]" / "a[].m"
    std::string type;  // "color", "array light", "struct", ...
    bool has_default = false;
    std::string default_text;  // as a scene would write it
    std::vector<std::string> ui;  // UI hints: `#:` comments, `gui` control attributes (as written)
};

struct ShaderInfo {
    std::string name;
    std::string kind;  // "shader", "phenomenon", "data"
    std::string file;  // declaration file and line
    uint32_t line = 0;
    std::string result;                // declared result type
    std::vector<std::string> apply;    // declared shader types (`apply material, ...`)
    bool declares_version = true;      // false: an mi1 declaration (no version)
    int64_t declared_version = 0;
    bool has_shader = false, has_version = false, has_init = false, has_exit = false;  // entry points
    int64_t library_version = 0;       // name_version(), when has_version
    std::vector<ParamInfo> params;
};

struct ShaderProblem {
    std::string severity;  // "error", "warning", "note"
    std::string id;
    std::string message;
    std::string file;  // empty: the library as a whole
    uint32_t line = 0, column = 0;
};

struct ShaderInfoReport {
    std::string library;
    std::vector<std::string> declarations;  // the files read
    std::vector<ShaderInfo> shaders;        // in declaration order
    std::vector<std::string> undeclared;    // exported x (with x_version) that nothing declares
    std::vector<ShaderProblem> problems;
    int errors = 0, warnings = 0, notes = 0;
};

// The declaration file of a library when none is given: <stem>.mi beside the library, then in
// ../../../share/mirage/include from it (the build and install layout, lib/mirage/shaders next
// to share/mirage/include), then in each -I folder, each MI_RAY_INCPATH folder and mirage's own
// include folder. Empty if none exists; `tried` lists every candidate.
std::string find_declaration_file(const std::string& library, const std::vector<std::string>& include_dirs,
                                  std::vector<std::string>& tried);

// Loads the library, reads the declarations, fills `report`. False when the library or a
// declaration cannot be read (the reason is in `error`, diagnostics of the files in it too):
// exit code 2.
bool inspect(const ShaderInfoOptions& options, ShaderInfoReport& report, std::string& error);

std::string format_text(const ShaderInfoReport& report);
std::string format_json(const ShaderInfoReport& report);

}  // namespace mirage

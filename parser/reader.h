// The .mi scene reader: both dialects (mental ray 1.x / SOFTIMAGE frames, and mental ray 2.x/3.x
// options/camera/instance/render scenes) into a scene Database, with located diagnostics.
//
//   mirage::SourceFiles files;
//   mirage::Diagnostics diags(files);
//   diags.set_stream(&std::cerr);
//   mirage::Database db;
//   mirage::Reader reader(db, files, diags, mirage::ReaderOptions{});
//   bool ok = reader.read_file("scene.mi");   // false if any error was reported
//
// The reader never throws to its caller, never crashes on bad input, and bounds every allocation
// by the data actually present and by the limits below.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/scene/database.h"

namespace mirage {

struct ReaderLimits {
    uint32_t max_include_depth = 64;
    uint32_t max_nesting = 64;          // nested arrays, structs, subdivision hierarchy
    uint64_t max_count = 1ull << 31;    // any count a file declares (vertices, triangles, bytes)
    uint64_t max_token_bytes = 1ull << 30;  // one string or byte string
};

struct ReaderOptions {
    // Searched, in order, for `$include "f"` (after the including file's folder) and `$include <f>`.
    std::vector<std::string> include_dirs;
    bool use_env_include_path = true;  // MI_RAY_INCPATH, colon-separated, after include_dirs
    std::string builtin_include_dir;   // mirage's own include folder, searched last
    // An undeclared shader is an error (as in mental ray); false makes it a warning.
    bool undeclared_shader_is_error = true;
    ReaderLimits limits;
    // Called at each `render` statement and each mi1 `end frame`, with the database as it is at
    // that point of the file; reading continues afterwards. Jobs are also kept in Database::jobs.
    std::function<void(const RenderJob&, Database&)> on_render;
};

class Reader {
public:
    Reader(Database& db, SourceFiles& files, Diagnostics& diags, ReaderOptions options);
    ~Reader();
    Reader(const Reader&) = delete;
    Reader& operator=(const Reader&) = delete;

    // Reads a scene file (and everything it includes). Returns true if no error was reported.
    bool read_file(const std::string& path);
    // Reads scene text held in memory; `name` is used in diagnostics and as the include base.
    bool read_string(const std::string& name, std::string text);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace mirage

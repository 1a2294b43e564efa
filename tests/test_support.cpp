#include "test_support.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "engine/scene/dump.h"
#include "engine/scene/flatten.h"
#include "parser/reader.h"

namespace mirage::test {

static std::string strip_all(std::string s, const std::string& prefix) {
    if (prefix.empty()) return s;
    size_t pos;
    while ((pos = s.find(prefix)) != std::string::npos) s.erase(pos, prefix.size());
    return s;
}

ReadResult read_scene(const std::string& path, const std::vector<std::string>& include_dirs,
                      const std::string& strip, bool undeclared_is_error) {
    SourceFiles files;
    Diagnostics diags(files);
    diags.set_max_errors(50);
    Database db;
    ReaderOptions options;
    options.include_dirs = include_dirs;
    options.use_env_include_path = false;
    options.undeclared_shader_is_error = undeclared_is_error;
    std::ostringstream placements;
    options.on_render = [&](const RenderJob& job, Database& d) {
        FlatScene flat;
        if (flatten(d, job, FlattenPolicy{}, diags, flat)) dump_flat_scene(job, flat, placements);
    };
    Reader reader(db, files, diags, options);
    ReadResult r;
    r.ok = reader.read_file(path);
    std::ostringstream os;
    dump_database(db, os);
    r.dump = os.str() + placements.str();
    for (const auto& d : diags.all()) {
        r.diagnostics += strip_all(diags.format_head(d), strip) + "\n";
        if (d.severity == Severity::error) r.ids.push_back(d.id);
    }
    return r;
}

RunResult run_mirage(const std::vector<std::string>& args, const std::string& working_dir) {
    std::string cmd = working_dir.empty() ? std::string() : "cd '" + working_dir + "' && ";
    // SIGTERM after 20 s (mirage stops cleanly), SIGKILL 5 s later if it is stuck inside a call.
    cmd += "timeout -k 5 20 '" MIRAGE_BINARY "'";
    for (const auto& a : args) cmd += " '" + a + "'";
    cmd += " 2>&1";
    RunResult r;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    int status = pclose(p);
    if (WIFEXITED(status)) {
        r.exit_code = WEXITSTATUS(status);
        if (r.exit_code == 124 || r.exit_code == 137) r.exit_code = -1;  // timeout(1): a hang
    }
    return r;
}

std::vector<std::string> files_in(const std::string& dir, const std::string& extension) {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
        if (e.is_regular_file() && e.path().extension() == extension) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::string> scene_names(const std::string& dir) {
    std::vector<std::string> names;
    for (const auto& f : files_in(dir, ".mi")) names.push_back(std::filesystem::path(f).stem().string());
    return names;
}

std::string test_name(std::string stem) {
    for (char& c : stem)
        if (!isalnum(static_cast<unsigned char>(c))) c = '_';
    return stem;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

}  // namespace mirage::test

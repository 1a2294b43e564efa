// Helpers shared by the data-driven suites: reading a scene in-process into text, and running the
// mirage program on a file.
#pragma once
#include <string>
#include <vector>

namespace mirage::test {

struct ReadResult {
    bool ok = false;
    std::string dump;         // database dump plus each render job's placements
    std::string diagnostics;  // one "path:line:col: severity: message [id]" line per diagnostic
    std::vector<std::string> ids;  // ids of errors, in order
};

// Reads `path` with the given include folders; paths in the output are relative to `strip`.
ReadResult read_scene(const std::string& path, const std::vector<std::string>& include_dirs,
                      const std::string& strip, bool undeclared_is_error = true);

struct RunResult {
    int exit_code = -1;  // -1: killed by a signal or timed out
    std::string output;  // stderr and stdout together
};

// Runs the mirage binary with arguments (each quoted), with a 20 s timeout, in `working_dir`
// when given (outputs with relative names land there, as mental ray's do).
RunResult run_mirage(const std::vector<std::string>& args, const std::string& working_dir = "");

std::vector<std::string> files_in(const std::string& dir, const std::string& extension);
// The stems of the .mi files in `dir`, sorted: the cases of a data-driven suite.
std::vector<std::string> scene_names(const std::string& dir);
// A case name as GoogleTest accepts it (letters, digits and '_').
std::string test_name(std::string stem);
std::string read_text(const std::string& path);
void write_text(const std::string& path, const std::string& text);

}  // namespace mirage::test

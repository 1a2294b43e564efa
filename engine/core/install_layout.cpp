#include "engine/core/install_layout.h"

#include <filesystem>
#include <system_error>

namespace mirage {

namespace fs = std::filesystem;

std::string executable_dir() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec || exe.empty() ? std::string() : exe.parent_path().string();
}

namespace {

std::string beside_bin(const char* relative) {
    const std::string bin = executable_dir();
    return bin.empty() ? std::string() : (fs::path(bin) / relative).lexically_normal().string();
}

}  // namespace

std::string builtin_shader_dir() { return beside_bin("../lib/mirage/shaders"); }
std::string builtin_include_dir() { return beside_bin("../share/mirage/include"); }

}  // namespace mirage

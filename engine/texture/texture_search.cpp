#include "engine/texture/texture_search.h"

#include <filesystem>
#include <system_error>

#include "engine/core/search_path.h"

namespace mirage {

namespace fs = std::filesystem;

std::vector<std::string> texture_search_folders(const std::string& scene_dir, const std::vector<std::string>& dirs,
                                                bool use_environment) {
    std::vector<std::string> out;
    if (!scene_dir.empty()) out.push_back(scene_dir);
    for (const std::string& d : dirs)
        if (!d.empty()) out.push_back(d);
    if (use_environment)
        for (const std::string& d : folders_from_environment("MI_TEXTURE_PATH")) out.push_back(d);
    return out;
}

namespace {
bool readable_file(const std::string& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}
}  // namespace

std::string find_texture_file(const std::string& name, const std::vector<std::string>& folders,
                              std::vector<std::string>& tried) {
    tried.clear();
    if (fs::path(name).is_absolute()) {
        tried.push_back(name);
        return readable_file(name) ? name : std::string();
    }
    for (const std::string& d : folders) {
        const std::string p = (fs::path(d) / name).lexically_normal().string();
        tried.push_back(p);
        if (readable_file(p)) return p;
    }
    return {};
}

std::string tx_path_for(const std::string& path) {
    fs::path p(path);
    if (p.extension() == ".tx") return path;
    return p.replace_extension(".tx").string();
}

std::string existing_tx_for(const std::string& path) {
    const std::string tx = tx_path_for(path);
    if (tx == path) return {};
    std::error_code a, b;
    if (!readable_file(tx)) return {};
    const auto t_tx = fs::last_write_time(tx, a), t_src = fs::last_write_time(path, b);
    if (a || b || t_tx < t_src) return {};
    return tx;
}

}  // namespace mirage

// Where texture files are found. A texture's file name, when relative, is looked for in:
//   1. the folder of the scene file;
//   2. each -T DIR folder, in order;
//   3. each folder of MI_TEXTURE_PATH (colon-separated), in order.
// An absolute name is used as it is. Next to a file found, a tiled MIP-mapped `<stem>.tx`
// that is at least as new is preferred (what `--make-tx` and `maketx` write).
#pragma once
#include <string>
#include <vector>

namespace mirage {

// The folders searched, in order (empty entries dropped).
std::vector<std::string> texture_search_folders(const std::string& scene_dir, const std::vector<std::string>& dirs,
                                                bool use_environment);

// The readable file for `name`, or "" when none; `tried` gets every path tried, in order.
std::string find_texture_file(const std::string& name, const std::vector<std::string>& folders,
                              std::vector<std::string>& tried);

// `<stem>.tx` beside `path` (path itself when it already ends in .tx).
std::string tx_path_for(const std::string& path);
// tx_path_for(path) if that file exists and is not older than `path`, else "".
std::string existing_tx_for(const std::string& path);

}  // namespace mirage

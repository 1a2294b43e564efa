// Folder lists from the environment: MI_RAY_INCPATH (includes), MI_LIBRARY_PATH (shader
// libraries), both colon-separated like PATH.
#pragma once
#include <cstdlib>
#include <string>
#include <vector>

namespace mirage {

// The non-empty folders of a colon-separated environment variable, in order; none if unset.
inline std::vector<std::string> folders_from_environment(const char* variable) {
    std::vector<std::string> out;
    const char* env = std::getenv(variable);
    if (!env) return out;
    std::string s = env;
    size_t start = 0;
    while (start <= s.size()) {
        size_t colon = s.find(':', start);
        if (colon == std::string::npos) colon = s.size();
        if (colon > start) out.push_back(s.substr(start, colon - start));
        start = colon + 1;
    }
    return out;
}

}  // namespace mirage

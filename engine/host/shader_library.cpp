#include "shader_library.h"

#include "engine/core/install_layout.h"
#include "engine/core/search_path.h"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace mirage {

namespace {

namespace fs = std::filesystem;

bool is_regular_file(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string join(const std::string& dir, const std::string& name) {
    if (dir.empty()) return name;
    if (dir.back() == '/') return dir + name;
    return dir + '/' + name;
}

std::string canonical_path(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::canonical(path, ec);
    return ec ? path : p.string();
}

std::string quoted_list(const std::vector<std::string>& items) {
    std::string out;
    for (size_t i = 0; i < items.size(); ++i) {
        if (i) out += ", ";
        out += items[i];
    }
    return out;
}

// A symbol the library (or a dependency private to it) defines; null if there is none.
// dlsym on a handle also searches the libraries it depends on, which include libc and libm: a
// declaration named "sin" must not resolve to libm's sin. A symbol that the process's global
// scope (the executable and the libraries loaded with it) resolves to the same address is
// therefore not the library's own and is ignored.
void* find_symbol(void* handle, const std::string& name) {
    dlerror();
    void* sym = dlsym(handle, name.c_str());
    if (dlerror() != nullptr || sym == nullptr) return nullptr;
    dlerror();
    void* global = dlsym(RTLD_DEFAULT, name.c_str());
    if (dlerror() == nullptr && global == sym) return nullptr;
    return sym;
}

template <class Fn>
Fn as_function(void* sym) {
    // POSIX guarantees object and function pointers convert; C++ leaves it conditionally
    // supported, so go through an integer of the same width.
    static_assert(sizeof(Fn) == sizeof(void*));
    return reinterpret_cast<Fn>(reinterpret_cast<uintptr_t>(sym));
}

}  // namespace

std::string SearchPath::default_shader_dir() { return builtin_shader_dir(); }

std::vector<std::string> ShaderLibraries::candidates(const std::string& name, const SearchPath& search) {
    std::vector<std::string> out;
    if (name.empty()) return out;
    auto add = [&](const std::string& p) {
        for (const std::string& q : out)
            if (q == p) return;
        out.push_back(p);
    };
    std::string rel = name;
    if (name.front() == '/') {
        add(name);
        rel = fs::path(name).filename().string();
        if (rel.empty()) return out;
    }
    if (!search.scene_dir.empty()) add(join(search.scene_dir, rel));
    for (const std::string& d : search.dirs)
        if (!d.empty()) add(join(d, rel));
    if (search.use_environment)
        for (const std::string& d : folders_from_environment("MI_LIBRARY_PATH")) add(join(d, rel));
    if (!search.shader_dir.empty()) add(join(search.shader_dir, rel));
    return out;
}

bool ShaderLibraries::load(const LinkRequest& link, const SearchPath& search, Diagnostics& diags) {
    for (const Library& lib : libs_)
        if (lib.request == link.library) return true;

    std::vector<std::string> tried;
    for (const std::string& path : candidates(link.library, search)) {
        tried.push_back(path);
        if (!is_regular_file(path)) continue;

        std::string canonical = canonical_path(path);
        for (const Library& lib : libs_)
            if (lib.canonical == canonical) return true;

        dlerror();
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (!handle) {
            const char* why = dlerror();
            diags.error(link.loc, "library-load-failed",
                        "cannot load shader library \"" + link.library + "\" from " + path + ": " +
                            (why ? why : "unknown dlopen error") + " (tried " + quoted_list(tried) + ")");
            return false;
        }
        libs_.push_back(Library{link.library, path, std::move(canonical), handle});
        cache_.clear();
        return true;
    }
    if (tried.empty()) {
        diags.error(link.loc, "missing-library",
                    "shader library \"" + link.library + "\" not found (no search folders)");
    } else {
        diags.error(link.loc, "missing-library",
                    "shader library \"" + link.library + "\" not found (tried " + quoted_list(tried) + ")");
    }
    return false;
}

ResolvedShader ShaderLibraries::resolve(const Declaration& decl, Diagnostics& diags, SourceLocation use) {
    auto key = std::make_pair(decl.name, decl.version);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;

    auto declared_here = [&] {
        if (decl.loc.valid()) diags.note(decl.loc, "shader \"" + decl.name + "\" declared here");
    };

    ResolvedShader r;
    r.name = decl.name;
    for (const BuiltinShader& b : builtins_) {
        if (b.name != decl.name) continue;
        r.library = "(built in)";
        r.has_version = true;
        r.version = b.version;
        r.init = b.init;
        r.exit = b.exit;
        if (b.version != decl.version && !decl.old_style) {
            diags.error(use, "shader-version",
                        "built-in shader \"" + decl.name + "\" has version " + std::to_string(b.version) +
                            ", but it is declared with version " + std::to_string(decl.version));
            declared_here();
        } else {
            r.shader = b.shader;
        }
        cache_.emplace(key, r);
        return r;
    }
    const Library* found = nullptr;
    void* sym = nullptr;
    for (const Library& lib : libs_) {
        sym = decl.name.empty() ? nullptr : find_symbol(lib.handle, decl.name);
        if (sym) {
            found = &lib;
            break;
        }
    }
    if (!found) {
        std::vector<std::string> paths;
        for (const Library& lib : libs_) paths.push_back(lib.path);
        diags.error(use, "missing-shader",
                    "shader \"" + decl.name + "\" not found in any linked library (" +
                        (paths.empty() ? std::string("no shader libraries are loaded")
                                       : "searched " + quoted_list(paths)) + ")");
        declared_here();
        cache_.emplace(key, r);
        return r;
    }

    r.library = found->path;
    r.version_fn = as_function<ShaderVersionFn>(find_symbol(found->handle, decl.name + "_version"));
    r.init = as_function<ShaderInitFn>(find_symbol(found->handle, decl.name + "_init"));
    r.exit = as_function<ShaderExitFn>(find_symbol(found->handle, decl.name + "_exit"));
    if (r.version_fn) {
        r.has_version = true;
        r.version = r.version_fn();
        // mi1 declarations (`declare "name" (...)`, no `end declare`) predate shader versions:
        // they cannot state one, so the library's version is accepted as it is.
        if (r.version != decl.version && !decl.old_style) {
            diags.error(use, "shader-version",
                        "shader \"" + decl.name + "\" in " + found->path + " has version " +
                            std::to_string(r.version) + ", but it is declared with version " +
                            std::to_string(decl.version));
            declared_here();
            cache_.emplace(key, r);  // shader stays null: not callable
            return r;
        }
    } else if (!decl.old_style) {
        diags.warning(use, "no-version",
                      "shader \"" + decl.name + "\" in " + found->path + " has no " + decl.name +
                          "_version function; cannot check it against declared version " +
                          std::to_string(decl.version));
    }
    r.shader = as_function<ShaderFn>(sym);
    cache_.emplace(key, r);
    return r;
}

void ShaderLibraries::add_builtin(BuiltinShader shader) {
    builtins_.push_back(std::move(shader));
    cache_.clear();
}

void ShaderLibraries::unload_all() {
    cache_.clear();
    for (auto it = libs_.rbegin(); it != libs_.rend(); ++it)
        if (it->handle) dlclose(it->handle);
    libs_.clear();
}

ShaderLibraries::~ShaderLibraries() { unload_all(); }

ShaderLibraries::ShaderLibraries(ShaderLibraries&& other) noexcept
    : libs_(std::move(other.libs_)), builtins_(std::move(other.builtins_)), cache_(std::move(other.cache_)) {
    other.libs_.clear();
    other.cache_.clear();
}

ShaderLibraries& ShaderLibraries::operator=(ShaderLibraries&& other) noexcept {
    if (this != &other) {
        unload_all();
        libs_ = std::move(other.libs_);
        builtins_ = std::move(other.builtins_);
        cache_ = std::move(other.cache_);
        other.libs_.clear();
        other.cache_.clear();
    }
    return *this;
}

}  // namespace mirage

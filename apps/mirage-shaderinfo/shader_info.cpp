#include "shader_info.h"

#include <charconv>
#include <filesystem>
#include <iostream>
#include <set>

#include <dlfcn.h>

#include "elf_exports.h"
#include "engine/core/diagnostics.h"
#include "engine/core/install_layout.h"
#include "engine/core/search_path.h"
#include "engine/host/shader_library.h"
#include "engine/scene/database.h"
#include "parser/reader.h"

namespace mirage {

namespace fs = std::filesystem;

namespace {

std::string number(double v) {
    if (v == 0) return "0";
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string mi_quoted(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        o += c;
    }
    return o + "\"";
}

// A default as a scene file would write it.
std::string value_text(const Value& v) {
    switch (v.kind) {
        case ValueKind::null: return "null";
        case ValueKind::boolean: return v.boolean ? "on" : "off";
        case ValueKind::number: {
            std::string s;
            for (size_t i = 0; i < v.numbers.size(); ++i) s += (i ? " " : "") + number(v.numbers[i]);
            return s;
        }
        case ValueKind::string: return v.bare ? v.text : mi_quoted(v.text);
        case ValueKind::connection: return "= " + mi_quoted(v.text);
        case ValueKind::interface: return "= interface " + mi_quoted(v.text);
        case ValueKind::array: {
            std::string s = "[";
            for (size_t i = 0; i < v.elements.size(); ++i) s += (i ? ", " : "") + value_text(v.elements[i]);
            return s + "]";
        }
        case ValueKind::structure: {
            std::string s = "{";
            for (size_t i = 0; i < v.fields.size(); ++i)
                s += (i ? ", " : "") + mi_quoted(v.fields[i].name) + " " + value_text(v.fields[i].value);
            return s + "}";
        }
    }
    return "?";
}

void add_params(const std::vector<ParamDecl>& params, const std::string& prefix, std::vector<ParamInfo>& out) {
    for (const ParamDecl& p : params) {
        ParamInfo info;
        info.name = prefix + p.name;
        info.has_default = p.has_default;
        info.ui = p.hints;
        if (p.has_default) info.default_text = value_text(p.default_value);
        if (p.type == ParamType::array && !p.members.empty()) {
            const ParamDecl& element = p.members.front();
            info.type = std::string("array ") + param_type_name(element.type);
            out.push_back(info);
            if (element.type == ParamType::structure) add_params(element.members, info.name + "[].", out);
            continue;
        }
        info.type = param_type_name(p.type);
        out.push_back(info);
        if (p.type == ParamType::structure) add_params(p.members, info.name + ".", out);
    }
}

std::string result_text(const ParamDecl& r) {
    if (r.type == ParamType::structure) {
        std::string s = "struct {";
        for (size_t i = 0; i < r.members.size(); ++i)
            s += (i ? ", " : "") + std::string(param_type_name(r.members[i].type)) + " " + mi_quoted(r.members[i].name);
        return s + "}";
    }
    return param_type_name(r.type);
}

}  // namespace

std::string find_declaration_file(const std::string& library, const std::vector<std::string>& include_dirs,
                                  std::vector<std::string>& tried) {
    const fs::path lib(library);
    const std::string file = lib.stem().string() + ".mi";
    std::vector<fs::path> candidates;
    const fs::path dir = lib.parent_path();
    candidates.push_back(dir / file);
    candidates.push_back(dir / ".." / ".." / ".." / "share" / "mirage" / "include" / file);
    for (const std::string& d : include_dirs) candidates.push_back(fs::path(d) / file);
    for (const std::string& d : folders_from_environment("MI_RAY_INCPATH")) candidates.push_back(fs::path(d) / file);
    if (const std::string own = builtin_include_dir(); !own.empty()) candidates.push_back(fs::path(own) / file);
    for (const fs::path& c : candidates) {
        const std::string p = c.lexically_normal().string();
        tried.push_back(p);
        std::error_code ec;
        if (fs::is_regular_file(p, ec)) return p;
    }
    return {};
}

bool inspect(const ShaderInfoOptions& options, ShaderInfoReport& report, std::string& error) {
    report.library = options.library;
    std::vector<std::string> exported;
    if (!elf_exported_functions(options.library, exported, error)) return false;

    report.declarations = options.declarations;
    if (report.declarations.empty()) {
        std::vector<std::string> tried;
        const std::string found = find_declaration_file(options.library, options.include_dirs, tried);
        if (found.empty()) {
            error = "no declaration file for '" + options.library + "' (give one after the library); tried:";
            for (const std::string& t : tried) error += "\n  " + t;
            return false;
        }
        report.declarations.push_back(found);
    }

    SourceFiles files;
    Diagnostics diags(files);
    diags.set_stream(&std::cerr);
    Database db;
    ReaderOptions ro;
    ro.include_dirs = options.include_dirs;
    ro.builtin_include_dir = builtin_include_dir();
    for (const std::string& d : report.declarations) {
        Reader reader(db, files, diags, ro);
        if (!reader.read_file(d)) {
            error = "cannot read the declarations in '" + d + "'";
            return false;
        }
    }

    // dlopen as mirage does (RTLD_NOW: every mi_* the library calls must resolve against this
    // program, which exports them like mirage).
    ShaderLibraries libraries;
    LinkRequest link;
    link.library = fs::absolute(options.library).string();
    SearchPath search;
    search.use_environment = false;
    search.shader_dir.clear();
    if (!libraries.load(link, search, diags) || libraries.libraries().empty()) {
        error = "cannot load '" + options.library + "'";
        return false;
    }
    void* handle = libraries.libraries().front().handle;
    const std::set<std::string> exports(exported.begin(), exported.end());
    auto exports_symbol = [&](const std::string& s) { return exports.count(s) != 0 && dlsym(handle, s.c_str()); };

    auto problem = [&](const char* severity, const char* id, std::string message, const SourceLocation& loc) {
        ShaderProblem p;
        p.severity = severity;
        p.id = id;
        p.message = std::move(message);
        if (loc.valid()) {
            p.file = files.path(loc.file);
            p.line = loc.line;
            p.column = loc.column;
        }
        if (p.severity == "error") ++report.errors;
        else if (p.severity == "warning") ++report.warnings;
        else ++report.notes;
        report.problems.push_back(std::move(p));
    };

    std::set<std::string> declared;
    for (const Declaration* d : db.declarations()) {
        declared.insert(d->name);
        ShaderInfo s;
        s.name = d->name;
        s.kind = d->kind == Declaration::Kind::phenomenon ? "phenomenon" : d->kind == Declaration::Kind::data ? "data" : "shader";
        s.file = files.path(d->loc.file);
        s.line = d->loc.line;
        s.result = result_text(d->result);
        s.apply = d->apply;
        s.declares_version = !d->old_style;
        s.declared_version = d->version;
        add_params(d->params, "", s.params);
        if (d->kind == Declaration::Kind::shader) {
            s.has_shader = exports_symbol(d->name);
            s.has_version = exports_symbol(d->name + "_version");
            s.has_init = exports_symbol(d->name + "_init");
            s.has_exit = exports_symbol(d->name + "_exit");
            if (!s.has_shader) {
                problem("error", "missing-shader",
                        "shader \"" + d->name + "\" is declared but " + options.library + " does not export it", d->loc);
            } else {
                if (s.has_version) {
                    const auto fn = reinterpret_cast<int (*)()>(dlsym(handle, (d->name + "_version").c_str()));
                    s.library_version = fn();
                    if (s.declares_version && s.library_version != s.declared_version)
                        problem("error", "shader-version",
                                "shader \"" + d->name + "\" is declared with version " +
                                    std::to_string(s.declared_version) + ", but " + d->name + "_version() returns " +
                                    std::to_string(s.library_version),
                                d->loc);
                } else {
                    problem("warning", "no-version",
                            "shader \"" + d->name + "\" has no " + d->name +
                                "_version function; its version cannot be checked",
                            d->loc);
                }
                if (s.has_init && !s.has_exit)
                    problem("warning", "init-without-exit",
                            "shader \"" + d->name + "\" has " + d->name + "_init but no " + d->name +
                                "_exit: what the init allocates is never released",
                            d->loc);
                if (s.has_exit && !s.has_init)
                    problem("warning", "exit-without-init",
                            "shader \"" + d->name + "\" has " + d->name + "_exit but no " + d->name +
                                "_init: the exit has nothing to release",
                            d->loc);
            }
        }
        report.shaders.push_back(std::move(s));
    }
    // Exported shaders nothing declares: `x` and `x_version` both exported.
    const std::string suffix = "_version";
    for (const std::string& e : exported) {
        if (e.size() <= suffix.size() || e.compare(e.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
        const std::string base = e.substr(0, e.size() - suffix.size());
        if (!exports.count(base) || declared.count(base)) continue;
        report.undeclared.push_back(base);
        problem("note", "undeclared-shader-export",
                options.library + " exports shader \"" + base + "\" (with " + e + ") but no declaration names it",
                SourceLocation{});
    }
    return true;
}

}  // namespace mirage

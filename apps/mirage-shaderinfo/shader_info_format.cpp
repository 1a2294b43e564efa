// mirage-shaderinfo's two outputs. The text is for people (one block per shader, its parameters
// as an aligned table, problems last as GCC-style lines); the JSON is for tools, with a fixed key
// order (docs/shader-sdk.md, "mirage-shaderinfo", gives the schema).
#include <algorithm>
#include <cstdio>

#include "shader_info.h"

namespace mirage {

namespace {

std::string pad(const std::string& s, size_t width) {
    return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

std::string join(const std::vector<std::string>& v, const char* sep) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
    return s;
}

std::string location(const ShaderProblem& p) {
    if (p.file.empty()) return "";
    return p.file + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) + ": ";
}

std::string json_string(const std::string& s) {
    std::string o = "\"";
    for (unsigned char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += char(c);
        } else if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            o += buf;
        } else {
            o += char(c);
        }
    }
    return o + "\"";
}

std::string json_bool(bool b) { return b ? "true" : "false"; }

std::string json_strings(const std::vector<std::string>& v) {
    std::string s = "[";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_string(v[i]);
    return s + "]";
}

}  // namespace

std::string format_text(const ShaderInfoReport& r) {
    std::string out;
    out += "library       " + r.library + "\n";
    out += "declarations  " + join(r.declarations, ", ") + "\n";
    for (const ShaderInfo& s : r.shaders) {
        out += "\n" + s.kind + " " + s.name + "  (" + s.file + ":" + std::to_string(s.line) + ")\n";
        out += "  result      " + s.result + "\n";
        if (!s.apply.empty()) out += "  apply       " + join(s.apply, ", ") + "\n";
        if (s.kind == "shader") {
            std::string v = s.declares_version ? "declared " + std::to_string(s.declared_version) : "not declared (mi1)";
            if (s.has_version) v += ", " + s.name + "_version() returns " + std::to_string(s.library_version);
            else if (s.has_shader) v += ", no " + s.name + "_version";
            out += "  version     " + v + "\n";
            std::vector<std::string> have, missing;
            (s.has_shader ? have : missing).push_back(s.name);
            (s.has_version ? have : missing).push_back("_version");
            (s.has_init ? have : missing).push_back("_init");
            (s.has_exit ? have : missing).push_back("_exit");
            out += "  exports     " + (have.empty() ? std::string("nothing") : join(have, " "));
            if (!missing.empty()) out += "  (missing: " + join(missing, " ") + ")";
            out += "\n";
        }
        if (s.params.empty()) {
            out += "  parameters  none\n";
            continue;
        }
        size_t wn = 9, wt = 4, wd = 7;  // "parameter", "type", "default"
        bool ui = false;
        for (const ParamInfo& p : s.params) {
            wn = std::max(wn, p.name.size());
            wt = std::max(wt, p.type.size());
            wd = std::max(wd, p.has_default ? p.default_text.size() : 1);
            ui = ui || !p.ui.empty();
        }
        std::string head = "  " + pad("parameter", wn) + "  " + pad("type", wt) + "  " + (ui ? pad("default", wd) + "  ui" : "default");
        out += head + "\n";
        for (const ParamInfo& p : s.params) {
            const std::string def = p.has_default ? p.default_text : "-";
            std::string line = "  " + pad(p.name, wn) + "  " + pad(p.type, wt) + "  " + (ui ? pad(def, wd) : def);
            if (!p.ui.empty()) line += "  " + join(p.ui, "; ");
            while (!line.empty() && line.back() == ' ') line.pop_back();
            out += line + "\n";
        }
    }
    if (!r.undeclared.empty()) out += "\nexported without a declaration: " + join(r.undeclared, ", ") + "\n";
    out += "\n";
    for (const ShaderProblem& p : r.problems)
        out += location(p) + p.severity + ": " + p.message + " [" + p.id + "]\n";
    size_t shaders = 0, phenomena = 0;
    for (const ShaderInfo& s : r.shaders) (s.kind == "phenomenon" ? phenomena : shaders) += 1;
    out += std::to_string(shaders) + " shader(s), " + std::to_string(phenomena) + " phenomen" +
           (phenomena == 1 ? "on" : "a") + ": " + std::to_string(r.errors) + " error(s), " +
           std::to_string(r.warnings) + " warning(s), " + std::to_string(r.notes) + " note(s)\n";
    return out;
}

std::string format_json(const ShaderInfoReport& r) {
    std::string o = "{\n";
    o += "  \"schema\": \"mirage-shaderinfo 1\",\n";
    o += "  \"library\": " + json_string(r.library) + ",\n";
    o += "  \"declarations\": " + json_strings(r.declarations) + ",\n";
    o += "  \"shaders\": [";
    for (size_t i = 0; i < r.shaders.size(); ++i) {
        const ShaderInfo& s = r.shaders[i];
        o += i ? ",\n" : "\n";
        o += "    {\n";
        o += "      \"name\": " + json_string(s.name) + ",\n";
        o += "      \"kind\": " + json_string(s.kind) + ",\n";
        o += "      \"file\": " + json_string(s.file) + ",\n";
        o += "      \"line\": " + std::to_string(s.line) + ",\n";
        o += "      \"result\": " + json_string(s.result) + ",\n";
        o += "      \"apply\": " + json_strings(s.apply) + ",\n";
        o += "      \"declared_version\": " + (s.declares_version ? std::to_string(s.declared_version) : "null") + ",\n";
        o += "      \"library_version\": " + (s.has_version ? std::to_string(s.library_version) : "null") + ",\n";
        o += "      \"entry_points\": {\"shader\": " + json_bool(s.has_shader) + ", \"version\": " +
             json_bool(s.has_version) + ", \"init\": " + json_bool(s.has_init) + ", \"exit\": " + json_bool(s.has_exit) +
             "},\n";
        o += "      \"parameters\": [";
        for (size_t k = 0; k < s.params.size(); ++k) {
            const ParamInfo& p = s.params[k];
            o += k ? ",\n" : "\n";
            o += "        {\"name\": " + json_string(p.name) + ", \"type\": " + json_string(p.type) +
                 ", \"default\": " + (p.has_default ? json_string(p.default_text) : "null") +
                 ", \"ui\": " + json_strings(p.ui) + "}";
        }
        o += s.params.empty() ? "]\n" : "\n      ]\n";
        o += "    }";
    }
    o += r.shaders.empty() ? "],\n" : "\n  ],\n";
    o += "  \"undeclared_exports\": " + json_strings(r.undeclared) + ",\n";
    o += "  \"problems\": [";
    for (size_t i = 0; i < r.problems.size(); ++i) {
        const ShaderProblem& p = r.problems[i];
        o += i ? ",\n" : "\n";
        o += "    {\"severity\": " + json_string(p.severity) + ", \"id\": " + json_string(p.id) +
             ", \"message\": " + json_string(p.message) + ", \"file\": " + (p.file.empty() ? "null" : json_string(p.file)) +
             ", \"line\": " + std::to_string(p.line) + ", \"column\": " + std::to_string(p.column) + "}";
    }
    o += r.problems.empty() ? "],\n" : "\n  ],\n";
    o += "  \"summary\": {\"errors\": " + std::to_string(r.errors) + ", \"warnings\": " + std::to_string(r.warnings) +
         ", \"notes\": " + std::to_string(r.notes) + "}\n";
    o += "}\n";
    return o;
}

}  // namespace mirage

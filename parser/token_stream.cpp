#include "token_stream.h"

#include "engine/core/search_path.h"

#include <cstdlib>
#include <filesystem>
#include <unistd.h>

namespace mirage {

namespace fs = std::filesystem;

TokenStream::TokenStream(SourceFiles& files, Diagnostics& diags, const ReaderOptions& options)
    : files_(files), diags_(diags), options_(options) {}
TokenStream::~TokenStream() = default;

static std::string parent_dir(const std::string& path) {
    fs::path p(path);
    std::string d = p.parent_path().string();
    return d.empty() ? "." : d;
}

bool TokenStream::push_file(const std::string& path, SourceLocation from) {
    std::string error;
    std::shared_ptr<SourceBuffer> buf = SourceBuffer::map_file(path, error);
    if (!buf) {
        if (from.valid()) return false;  // the caller reports with the search list
        diags_.error(from, "missing-file", "cannot read '" + path + "': " + error);
        return false;
    }
    Frame f;
    f.buffer = buf;
    f.file = files_.add(path, from, buf);
    f.lexer = std::make_unique<Lexer>(*buf, f.file, diags_, options_.limits.max_token_bytes);
    f.lexer->set_hint_sink(&hints_);
    f.dir = parent_dir(path);
    stack_.push_back(std::move(f));
    return true;
}

bool TokenStream::open_file(const std::string& path, SourceLocation included_from) {
    if (!push_file(path, included_from)) return false;
    current_ = lex();
    has_next_ = false;
    return true;
}

void TokenStream::open_string(const std::string& name, std::string text) {
    std::shared_ptr<SourceBuffer> buf = SourceBuffer::from_string(std::move(text));
    Frame f;
    f.buffer = buf;
    f.file = files_.add(name, SourceLocation{}, buf);
    f.lexer = std::make_unique<Lexer>(*buf, f.file, diags_, options_.limits.max_token_bytes);
    f.lexer->set_hint_sink(&hints_);
    f.dir = parent_dir(name);
    stack_.push_back(std::move(f));
    current_ = lex();
    has_next_ = false;
}

void TokenStream::resolve() {
    while (current_.kind == Tok::directive) {
        Token d = current_;
        directive(d);
        current_ = lex();
    }
}

const Token& TokenStream::peek2() {
    resolve();
    if (!has_next_) {
        next_ = lex();
        // Looking two tokens ahead carries out a directive early; only `end` checks do this.
        while (next_.kind == Tok::directive) {
            directive(next_);
            next_ = lex();
        }
        has_next_ = true;
    }
    return next_;
}

Token TokenStream::take() {
    resolve();
    Token t = current_;
    if (has_next_) {
        current_ = next_;
        has_next_ = false;
    } else {
        current_ = lex();
    }
    return t;
}

Token TokenStream::lex() {
    for (;;) {
        if (stack_.empty()) {
            Token t;
            t.kind = Tok::eof;
            t.loc = current_.loc;
            return t;
        }
        Frame& f = stack_.back();
        Token t = f.lexer->next();
        if (t.kind == Tok::directive) return t;
        if (t.kind == Tok::eof) {
            for (const auto& c : f.conditionals)
                diags_.error(c.loc, "unterminated-conditional", "this conditional has no matching '$endif'");
            f.conditionals.clear();
            if (stack_.size() == 1) return t;  // keep the last file open so locations stay valid
            stack_.pop_back();
            continue;
        }
        if ((++tokens_since_release_ & 0x3ffff) == 0) f.buffer->release_before(t.begin);
        return t;
    }
}

bool split_directive_args(std::string_view a, std::vector<std::string>& out, bool& angle) {
    angle = false;
    size_t i = 0;
    while (i < a.size()) {
        char c = a[i];
        if (c == ' ' || c == '\t') { ++i; continue; }
        if (c == '#') break;  // trailing comment
        if (c == '"' || c == '<') {
            char close = c == '"' ? '"' : '>';
            size_t j = a.find(close, i + 1);
            if (j == std::string_view::npos) return false;
            out.emplace_back(a.substr(i + 1, j - i - 1));
            if (c == '<') angle = true;
            i = j + 1;
            continue;
        }
        // A bare word (mental ray accepts unquoted names here too).
        size_t j = i;
        while (j < a.size() && a[j] != ' ' && a[j] != '\t') ++j;
        out.emplace_back(a.substr(i, j - i));
        i = j;
    }
    return true;
}

std::string TokenStream::expand(const std::string& s) const {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '$' && i + 1 < s.size() && s[i + 1] == '{') {
            size_t j = s.find('}', i);
            if (j != std::string::npos) {
                std::string name = s.substr(i + 2, j - i - 2);
                if (const char* v = std::getenv(name.c_str())) out += v;
                i = j;
                continue;
            }
        }
        if (s[i] == '{') {
            size_t j = s.find('}', i);
            if (j != std::string::npos) {
                std::string name = s.substr(i + 1, j - i - 1);
                auto r = registries_.find(name);
                if (r != registries_.end()) {
                    for (const auto& [k, v] : r->second.items)
                        if (k == "value") { out += v; break; }
                    i = j;
                    continue;
                }
                auto v = variables_.find(name);
                if (v != variables_.end()) {
                    out += v->second;
                    i = j;
                    continue;
                }
            }
        }
        out += s[i];
    }
    return out;
}

std::string TokenStream::key_value(const std::string& key, bool& defined) const {
    // "${?ENV}": defined-ness of an environment variable; "${ENV}": its value;
    // "{var}" or "var": a `set` variable (or registry value).
    if (key.size() > 4 && key.compare(0, 3, "${?") == 0 && key.back() == '}') {
        defined = std::getenv(key.substr(3, key.size() - 4).c_str()) != nullptr;
        return defined ? "true" : "";
    }
    if (key.size() > 3 && key.compare(0, 2, "${") == 0 && key.back() == '}') {
        const char* v = std::getenv(key.substr(2, key.size() - 3).c_str());
        defined = v != nullptr;
        return v ? v : "";
    }
    std::string name = key;
    if (name.size() > 2 && name.front() == '{' && name.back() == '}') name = name.substr(1, name.size() - 2);
    auto v = variables_.find(name);
    if (v != variables_.end()) {
        defined = true;
        return v->second;
    }
    auto r = registries_.find(name);
    if (r != registries_.end()) {
        defined = true;
        for (const auto& [k, val] : r->second.items)
            if (k == "value") return val;
        return "";
    }
    defined = false;
    return "";
}

bool TokenStream::evaluate(const Token& t, std::string_view word, std::string_view args) {
    std::vector<std::string> a;
    bool angle = false;
    bool two = word == "ifeq" || word == "ifneq" || word == "elseifeq" || word == "elseifneq";
    if (!split_directive_args(args, a, angle) || a.size() != (two ? 2u : 1u)) {
        diags_.error(t.loc, "syntax",
                     "'$" + std::string(word) + "' expects " + (two ? "a key and a value" : "one quoted key"));
        return false;
    }
    bool defined = false;
    std::string v = key_value(a[0], defined);
    if (word == "ifdef" || word == "elseifdef") return defined;
    if (word == "ifndef" || word == "elseifndef") return !defined;
    if (word == "ifeq" || word == "elseifeq") return defined && v == a[1];
    return !(defined && v == a[1]);  // ifneq
}

void TokenStream::skip_inactive() {
    // Inside an inactive branch: read only directive lines until the branch becomes active. A
    // loop, not recursion, however many branches and nested conditionals are skipped.
    Frame& f = stack_.back();
    while (!f.conditionals.empty() && !f.conditionals.back().active) {
        if (!f.lexer->skip_to_directive_line()) return;  // eof: lex() reports the open conditional
        Token t = f.lexer->next();
        std::string_view args = f.lexer->rest_of_line();
        if (t.kind != Tok::directive) continue;
        std::string_view w = t.text();
        if (w == "ifdef" || w == "ifndef" || w == "ifeq" || w == "ifneq") {
            if (f.conditionals.size() > options_.limits.max_nesting) {
                diags_.error(t.loc, "limit", "conditionals nested deeper than " + std::to_string(options_.limits.max_nesting));
                continue;
            }
            f.conditionals.push_back(Conditional{t.loc, false, true, false, false});
        } else if (w == "else" || w == "elseifdef" || w == "elseifndef" || w == "elseifeq" || w == "elseifneq" ||
                   w == "endif") {
            conditional(t, w, args);
        }
        // $include and the other directives are ignored in inactive branches.
    }
}

bool TokenStream::conditional(const Token& t, std::string_view w, std::string_view args) {
    Frame& f = stack_.back();
    if (w == "ifdef" || w == "ifndef" || w == "ifeq" || w == "ifneq") {
        bool parent = f.conditionals.empty() || f.conditionals.back().active;
        bool v = parent && evaluate(t, w, args);
        if (f.conditionals.size() > options_.limits.max_nesting) {
            diags_.error(t.loc, "limit", "conditionals nested deeper than " + std::to_string(options_.limits.max_nesting));
            return true;
        }
        f.conditionals.push_back(Conditional{t.loc, v, v, parent, false});
        return true;
    }
    if (w == "else" || w == "elseifdef" || w == "elseifndef" || w == "elseifeq" || w == "elseifneq") {
        if (f.conditionals.empty()) {
            diags_.error(t.loc, "unmatched-conditional", "'$" + std::string(w) + "' without a matching '$if'");
            return true;
        }
        Conditional& c = f.conditionals.back();
        if (c.seen_else) {
            diags_.error(t.loc, "unmatched-conditional", "'$" + std::string(w) + "' after '$else'");
            return true;
        }
        bool v = false;
        if (w == "else") {
            c.seen_else = true;
            v = c.parent_active && !c.taken;
        } else {
            v = c.parent_active && !c.taken && evaluate(t, w.substr(4), args);
        }
        c.active = v;
        c.taken = c.taken || v;
        return true;
    }
    if (w == "endif") {
        if (f.conditionals.empty()) {
            diags_.error(t.loc, "unmatched-conditional", "'$endif' without a matching '$if'");
            return true;
        }
        f.conditionals.pop_back();
        return true;
    }
    return false;
}

void TokenStream::directive(const Token& t) {
    Frame& f = stack_.back();
    std::string_view w = t.text();
    std::string_view args = f.lexer->rest_of_line();
    if (w == "include") {
        include(t, args);
        return;
    }
    if (conditional(t, w, args)) {
        if (!f.conditionals.empty() && !f.conditionals.back().active) skip_inactive();
        return;
    }
    if (w == "lookup") {
        std::vector<std::string> a;
        bool angle = false;
        if (!split_directive_args(args, a, angle) || a.size() != 1) {
            diags_.error(t.loc, "syntax", "'$lookup' expects one quoted registry name");
            return;
        }
        std::string name = a[0];
        if (name.size() > 2 && name.front() == '{' && name.back() == '}') name = name.substr(1, name.size() - 2);
        auto r = registries_.find(name);
        if (r == registries_.end()) {
            diags_.error(t.loc, "unknown-registry", "'$lookup' names registry \"" + name + "\", which is not defined");
            return;
        }
        // A registry entry links its libraries and reads its .mi files, in order.
        std::vector<std::string> mi;
        for (const auto& [k, v] : r->second.items) {
            if (k == "link" && on_link) on_link(expand(v), t.loc);
            if (k == "mi") mi.push_back(expand(v));
        }
        for (auto it = mi.rbegin(); it != mi.rend(); ++it) {
            std::string line = "\"" + *it + "\"";
            include(t, line);
        }
        return;
    }
    if (w == "code") {
        diags_.error(t.loc, "code-unsupported",
                     "'$code' blocks (C source compiled at render time) are not supported; build the shader as a "
                     "library and load it with 'link'");
        // Skip to `$end code`.
        for (;;) {
            if (!f.lexer->skip_to_directive_line()) return;
            Token e = f.lexer->next();
            std::string_view rest = f.lexer->rest_of_line();
            if (e.kind == Tok::directive && e.text() == "end" && rest.find("code") != std::string_view::npos) return;
        }
    }
    diags_.error(t.loc, "unknown-directive",
                 "unknown directive '$" + std::string(w) +
                     "'; expected $include, $ifdef, $ifndef, $ifeq, $ifneq, $else, $elseifdef, $endif, $lookup");
}

void TokenStream::include(const Token& t, std::string_view args) {
    std::vector<std::string> a;
    bool angle = false;
    if (!split_directive_args(args, a, angle) || a.size() != 1 || a[0].empty()) {
        diags_.error(t.loc, "syntax", "'$include' expects a file name in quotes or angle brackets");
        return;
    }
    std::string name = expand(a[0]);
    if (stack_.size() >= options_.limits.max_include_depth) {
        diags_.error(t.loc, "include-depth",
                     "includes nested deeper than " + std::to_string(options_.limits.max_include_depth) + " files");
        return;
    }
    std::vector<std::string> tried;
    std::vector<std::string> dirs;
    if (fs::path(name).is_absolute()) {
        tried.push_back(name);
    } else {
        if (!angle) dirs.push_back(stack_.back().dir);
        for (const auto& d : options_.include_dirs) dirs.push_back(d);
        if (options_.use_env_include_path) {
            for (auto& d : folders_from_environment("MI_RAY_INCPATH")) dirs.push_back(std::move(d));
        }
        if (!options_.builtin_include_dir.empty()) dirs.push_back(options_.builtin_include_dir);
        for (const auto& d : dirs) tried.push_back((fs::path(d) / name).string());
    }
    for (const auto& path : tried) {
        std::error_code ec;
        if (!fs::exists(path, ec)) continue;
        // An include cycle: the same file already open further up the stack.
        fs::path canon = fs::weakly_canonical(path, ec);
        for (const auto& fr : stack_) {
            std::error_code ec2;
            if (fs::weakly_canonical(files_.path(fr.file), ec2) == canon) {
                diags_.error(t.loc, "include-cycle",
                             "'" + name + "' includes itself (through " + files_.path(fr.file) + ")");
                return;
            }
        }
        std::string error;
        if (!push_file(path, t.loc)) {
            std::shared_ptr<SourceBuffer> probe = SourceBuffer::map_file(path, error);
            diags_.error(t.loc, "missing-include", "cannot read include file '" + path + "': " + error);
        }
        return;
    }
    std::string msg = "include file '" + name + "' not found; tried:";
    for (const auto& p : tried) msg += " " + p;
    if (tried.empty()) msg += " (no include folders)";
    diags_.error(t.loc, "missing-include", msg);
}

}  // namespace mirage

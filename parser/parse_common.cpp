// Token helpers, parameter values, shader references, commands and the statement loop.
#include <algorithm>
#include <cmath>

#include "parser/parser.h"

namespace mirage {

Parser::Parser(Database& db, SourceFiles& files, Diagnostics& diags, const ReaderOptions& options, TokenStream& ts,
               BindState& bind)
    : db_(db), files_(files), diags_(diags), options_(options), ts_(ts), bind_(bind) {
    ts_.on_link = [this](const std::string& lib, SourceLocation loc) { db_.links.push_back({lib, loc}); };
}

// ---------------------------------------------------------------- token helpers

bool Parser::accept_symbol(std::string_view s) {
    if (!at_symbol(s)) return false;
    take();
    return true;
}

bool Parser::accept(Tok k) {
    if (!at(k)) return false;
    take();
    return true;
}

void Parser::fail(const Token& t, const std::string& expected) {
    if (t.kind != Tok::invalid)  // the lexer already reported an invalid token
        diags_.error(t.loc, "syntax", "expected " + expected + ", found " + describe(t));
    throw ParseError{};
}

void Parser::expect(Tok k, const char* what) {
    if (!at(k)) fail_here(what);
    take();
}

void Parser::expect_symbol(std::string_view s) {
    if (!at_symbol(s)) fail_here("'" + std::string(s) + "'");
    take();
}

void Parser::expect_end(std::string_view block, std::string_view block2) {
    std::string what = "'end " + std::string(block) + (block2.empty() ? "" : " " + std::string(block2)) + "'";
    if (!at_symbol("end")) fail_here(what);
    if (!ts_.peek2().is_symbol(block)) fail(ts_.peek2(), what);
    take();
    take();
    if (!block2.empty()) {
        if (!at_symbol(block2)) fail_here(what);
        take();
    }
}

std::string Parser::name(const char* what) {
    const Token& t = peek();
    if (t.kind == Tok::string) return unescape(take());
    // Unquoted names are legal, but keywords are not names (the reference recommends quoting).
    if (t.kind == Tok::symbol && !is_reserved(t.text())) return std::string(take().text());
    fail_here(what);
}

bool Parser::is_reserved(std::string_view w) {
    static const char* words[] = {"end", "options", "camera", "light", "material", "object", "instance", "instgroup",
                                  "render", "declare", "shader", "texture", "incremental", "delete", "frame", "view",
                                  "group", "on", "off", "true", "false", "null"};
    for (const char* k : words)
        if (w == k) return true;
    return false;
}

std::string Parser::scoped(const std::string& n) const {
    if (n.size() >= 2 && n[0] == ':' && n[1] == ':') return n.substr(2);
    if (namespaces_.empty()) return n;
    std::string s;
    for (const auto& ns : namespaces_) s += ns + "::";
    return s + n;
}

int64_t Parser::integer(const char* what) {
    const Token& t = peek();
    if (t.kind != Tok::integer) fail_here(what);
    int64_t v = 0;
    if (!token_to_int(t, v)) {
        diags_.error(t.loc, "bad-number", "integer " + describe(t) + " does not fit in 64 bits");
        throw ParseError{};
    }
    take();
    return v;
}

double Parser::number(const char* what) {
    const Token& t = peek();
    if (!t.is_number()) fail_here(what);
    double v = token_to_double(t);
    if (!std::isfinite(v)) {
        diags_.error(t.loc, "bad-number", "number " + describe(t) + " is out of range");
        throw ParseError{};
    }
    take();
    return v;
}

double Parser::floating(const char* what) {
    if (at(Tok::integer)) fail_here(std::string(what) + " (written with a decimal point, such as 1.)");
    return number(what);
}

bool Parser::at_boolean() {
    const Token& t = peek();
    return t.is_symbol("on") || t.is_symbol("off") || t.is_symbol("true") || t.is_symbol("false");
}

bool Parser::boolean(const char* what) {
    if (!at_boolean()) fail_here(what);
    Token t = take();
    return t.is_symbol("on") || t.is_symbol("true");
}

bool Parser::optional_boolean(bool def) { return at_boolean() ? boolean("on or off") : def; }

Value Parser::number_arg(const char* what) {
    SourceLocation loc = peek().loc;
    bool integral = at(Tok::integer);
    return number_value(number(what), loc, integral);
}

Value Parser::integer_arg(const char* what) {
    SourceLocation loc = peek().loc;
    return number_value(static_cast<double>(integer(what)), loc, true);
}

void Parser::append_hex(std::vector<uint8_t>& out, const Token& b) {
    if (out.size() + b.length / 2 > options_.limits.max_count) fail(b, "data within the size limit");
    auto hex = [](char c) { return c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10; };
    for (uint32_t i = 0; i + 1 < b.length; i += 2)
        out.push_back(static_cast<uint8_t>(hex(b.begin[i]) * 16 + hex(b.begin[i + 1])));
}

Vec3 Parser::vec3(const char* what) {
    Vec3 v;
    v.x = number(what);
    v.y = number(what);
    v.z = number(what);
    return v;
}

Matrix4 Parser::matrix(const char* what) {
    Matrix4 m;
    for (int i = 0; i < 16; ++i) m.m[static_cast<size_t>(i)] = number(what);
    return m;
}

uint64_t Parser::count(const char* what) {
    const Token& t = peek();
    Token copy = t;
    int64_t v = integer(what);
    if (v < 0) {
        diags_.error(copy.loc, "bad-count", std::string(what) + " must not be negative, found " + describe(copy));
        throw ParseError{};
    }
    if (static_cast<uint64_t>(v) > options_.limits.max_count) {
        diags_.error(copy.loc, "limit",
                     std::string(what) + " " + describe(copy) + " exceeds the limit of " +
                         std::to_string(options_.limits.max_count));
        throw ParseError{};
    }
    return static_cast<uint64_t>(v);
}

void Parser::check_nesting(const Token& t) {
    diags_.error(t.loc, "limit", "nested deeper than " + std::to_string(options_.limits.max_nesting) + " levels");
    throw ParseError{};
}

// ---------------------------------------------------------------- values

void Parser::value_into(Value& v) {
    Nest nest(*this);
    const Token& t = peek();
    v.loc = t.loc;
    switch (t.kind) {
        case Tok::integer:
        case Tok::floating: {
            v.kind = ValueKind::number;
            while (at_number()) {
                v.all_integers = v.all_integers && at(Tok::integer);
                v.numbers.push_back(number("a number"));
                if (v.numbers.size() > 64) fail_here("at most 64 numbers in one value");
            }
            return;
        }
        case Tok::string:
            v.kind = ValueKind::string;
            v.text = unescape(take());
            return;
        case Tok::symbol:
            if (t.is_symbol("null")) {
                take();
                v.kind = ValueKind::null;
                return;
            }
            if (at_boolean()) {
                v.kind = ValueKind::boolean;
                v.boolean = boolean("a boolean");
                return;
            }
            fail_here("a value (number, string, on/off, null, '=', '[' or '{')");
        case Tok::equals: {
            take();
            if (accept_symbol("interface")) {
                v.kind = ValueKind::interface;
                v.text = name("an interface parameter name");
                return;
            }
            if (at_symbol("shader") || at_symbol("incremental")) {
                // = shader "name" "decl" (...): an inline named shader, connected here.
                bool inc = accept_symbol("incremental");
                take();
                named_shader(inc);
                v.kind = ValueKind::connection;
                v.text = last_named_shader_;
                return;
            }
            v.kind = ValueKind::connection;
            v.text = ref(name("a shader name after '='"));
            return;
        }
        case Tok::lbracket: {
            take();
            v.kind = ValueKind::array;
            if (accept(Tok::rbracket)) return;
            for (;;) {
                v.elements.emplace_back();
                value_into(v.elements.back());
                if (accept(Tok::comma)) {
                    if (accept(Tok::rbracket)) return;  // trailing comma
                    continue;
                }
                if (accept(Tok::rbracket)) return;
                // Arrays of strings are sometimes written without commas.
                if (at(Tok::string) || at(Tok::lbrace)) continue;
                fail_here("',' or ']' in an array");
            }
        }
        case Tok::lbrace: {
            take();
            v.kind = ValueKind::structure;
            if (accept(Tok::rbrace)) return;
            for (;;) {
                v.fields.push_back(parameter());
                if (accept(Tok::comma)) {
                    if (accept(Tok::rbrace)) return;
                    continue;
                }
                if (accept(Tok::rbrace)) return;
                fail_here("',' or '}' in a struct value");
            }
        }
        default: fail_here("a value (number, string, on/off, null, '=', '[' or '{')");
    }
}

Value Parser::value() {
    Value v;
    value_into(v);
    return v;
}

Parameter Parser::parameter() {
    Parameter p;
    p.loc = peek().loc;
    if (!at(Tok::string)) fail_here("a parameter name in quotes");
    p.name = unescape(take());
    if (accept_symbol("colorprofile")) p.colorprofile = name("a colour profile name");
    value_into(p.value);
    return p;
}

std::vector<Parameter> Parser::parameter_list() {
    std::vector<Parameter> out;
    expect(Tok::lparen, "'('");
    if (accept(Tok::rparen)) return out;
    for (;;) {
        out.push_back(parameter());
        if (accept(Tok::comma)) {
            if (accept(Tok::rparen)) return out;  // trailing comma
            continue;
        }
        if (accept(Tok::rparen)) return out;
        fail_here("',' or ')' after a parameter value");
    }
}

bool Parser::at_function() {
    if (at(Tok::equals)) return true;
    return at(Tok::string) && ts_.peek2().is(Tok::lparen);
}

ShaderCall Parser::function() {
    ShaderCall c;
    c.loc = peek().loc;
    if (at(Tok::equals) && (ts_.peek2().is_symbol("shader") || ts_.peek2().is_symbol("incremental"))) {
        Nest nest(*this);  // `= shader "n" "d" (...)` chains recurse through here
        take();
        bool inc = accept_symbol("incremental");
        take();  // `shader`
        named_shader(inc);
        c.reference = last_named_shader_;
        return c;
    }
    if (accept(Tok::equals)) {
        c.reference = ref(name("a shader name after '='"));
        return c;
    }
    if (!at(Tok::string)) fail_here("a shader: \"declaration\" (parameters) or = \"named shader\"");
    c.declaration = unescape(take());
    c.params = parameter_list();
    return c;
}

ShaderList Parser::function_list() {
    ShaderList l;
    if (!at_function()) fail_here("a shader: \"declaration\" (parameters) or = \"named shader\"");
    while (at_function()) l.push_back(function());
    return l;
}

void Parser::shader_list_statement(ShaderList& list, bool& seen) {
    // The first statement of a kind in a definition replaces the list; later ones append; a bare
    // keyword clears it.
    if (!seen || !at_function()) list.clear();
    seen = true;
    while (at_function()) list.push_back(function());
}

Attribute Parser::attribute() {
    Attribute a;
    a.loc = peek().loc;
    a.override_ = accept_symbol("override");
    while (at_symbol("const") || at_symbol("global")) take();
    if (!at(Tok::symbol)) fail_here("an attribute type (boolean, integer, scalar, vector, color, ...)");
    a.type = std::string(take().text());
    if (a.type == "color" || a.type == "scalar" || a.type == "vector") {
        if (accept_symbol("texture")) a.type += " texture";
    }
    a.name = name("an attribute name");
    a.value = value();
    return a;
}

std::vector<Setting>::iterator Parser::find_setting(std::vector<Setting>& v, std::string_view key) {
    for (auto it = v.begin(); it != v.end(); ++it)
        if (it->key == key) return it;
    return v.end();
}

Setting Parser::setting_of(std::string key, SourceLocation loc) {
    Setting s;
    s.key = std::move(key);
    s.loc = loc;
    return s;
}

void Parser::setting_args(Setting& s, std::initializer_list<std::string_view> words) {
    for (;;) {
        const Token& t = peek();
        if (t.is_number()) {
            s.args.push_back(number_arg("a number"));
        } else if (at_boolean()) {
            Value v;
            v.loc = t.loc;
            v.kind = ValueKind::boolean;
            v.boolean = boolean("a boolean");
            s.args.push_back(std::move(v));
        } else if (t.kind == Tok::string) {
            Value v;
            v.loc = t.loc;
            v.kind = ValueKind::string;
            v.text = unescape(take());
            s.args.push_back(std::move(v));
        } else if (t.kind == Tok::symbol) {
            bool word = false;
            for (auto w : words) word = word || t.text() == w;
            if (!word) return;
            Value v;
            v.loc = t.loc;
            v.kind = ValueKind::string;
            v.bare = true;
            v.text = std::string(take().text());
            s.args.push_back(std::move(v));
        } else {
            return;
        }
    }
}

std::string Parser::ref(const std::string& n) const {
    if (n.size() >= 2 && n[0] == ':' && n[1] == ':') return n.substr(2);
    if (namespaces_.empty()) return n;
    std::string s = scoped(n);
    return db_.find(s) ? s : n;
}

// ---------------------------------------------------------------- statements

void Parser::parse_all() {
    for (;;) {
        try {
            while (!at(Tok::eof)) statement();
            break;
        } catch (const ParseError&) {
            std::string block = current_block_;  // recover() resets current_block_
            recover(block);
        }
    }
    if (!namespaces_.empty())
        diags_.error(peek().loc, "syntax", "end of file inside namespace \"" + namespaces_.back() + "\"; expected 'end namespace'");
    if (frame_.active)
        diags_.error(peek().loc, "syntax", "end of file inside frame " + std::to_string(frame_.number) + "; expected 'end frame'");
}

// Skips to a point where reading can resume: after the `end X` of the statement that failed, or
// at a keyword that can only start a top-level statement, or at a statement keyword in column 1.
void Parser::recover(std::string_view block) {
    static const char* top_only[] = {"options", "camera", "instgroup", "render", "declare", "link", "frame",
                                     "incremental", "delete", "verbose", "registry", "namespace", "set"};
    static const char* top_col1[] = {"object", "light", "material", "instance", "shader", "texture", "data",
                                     "color", "scalar", "vector", "local", "filter", "writable", "end", "view"};
    current_block_.clear();
    current_object_ = nullptr;
    for (;;) {
        const Token& t = peek();
        if (t.kind == Tok::eof) return;
        if (t.is_symbol("end")) {
            const Token& n = ts_.peek2();
            if (!block.empty() && n.is_symbol(block)) {
                take();
                take();
                if (block == "subdivision" || block == "space") accept_symbol("surface");
                return;
            }
        }
        if (t.kind == Tok::symbol) {
            for (const char* k : top_only)
                if (t.text() == k) return;
            if (t.loc.column == 1) {
                for (const char* k : top_col1)
                    if (t.text() == k) {
                        if (t.text() == "end") {
                            // `end frame` / `end namespace` close blocks the loop still tracks.
                            const Token& n = ts_.peek2();
                            if (n.is_symbol("frame") || n.is_symbol("namespace")) return;
                            break;
                        }
                        return;
                    }
            }
        }
        take();
    }
}

bool Parser::command() {
    const Token t = peek();
    if (t.kind != Tok::symbol) return false;
    std::string_view w = t.text();
    if (w == "verbose") {
        take();
        if (at(Tok::integer)) db_.verbosity = integer("a verbosity level");
        else db_.verbosity = boolean("on, off or a verbosity level") ? 5 : 0;
        return true;
    }
    if (w == "echo") {
        take();
        Token s = peek();
        std::string text = name("a string to print");
        diags_.note(s.loc, "echo: " + text);
        return true;
    }
    if (w == "system") {
        take();
        Token s = peek();
        name("a command string");
        diags_.warning(s.loc, "system-ignored", "'system' commands in scene files are never run by mirage");
        return true;
    }
    if (w == "memory") {
        take();
        integer("a memory size");
        return true;
    }
    if (w == "link") {
        take();
        Token s = peek();
        db_.links.push_back({ts_.expand(name("a shader library file name")), s.loc});
        return true;
    }
    if (w == "code") {
        take();
        diags_.error(t.loc, "code-unsupported",
                     "'code' statements (C source compiled at render time) are not supported; build the shader "
                     "as a library and load it with 'link'");
        if (at(Tok::string)) take();
        while (at(Tok::bytes)) take();
        return true;
    }
    if (w == "version" || w == "min" || w == "max") {
        take();
        if (w != "version") expect_symbol("version");
        Token s = peek();
        std::string v = name("a version string");
        // mirage reads the language of mental ray 3.14 and everything before it.
        auto parse = [](const std::string& str, int out[3]) {
            out[0] = out[1] = out[2] = 0;
            int k = 0;
            for (char c : str) {
                if (c >= '0' && c <= '9') {
                    if (out[k] < 100000) out[k] = out[k] * 10 + (c - '0');
                } else if (c == '.' && k < 2) {
                    ++k;
                } else {
                    break;
                }
            }
        };
        int req[3], ours[3] = {3, 14, 0};
        parse(v, req);
        auto cmp = [](const int a[3], const int b[3]) {
            for (int i = 0; i < 3; ++i)
                if (a[i] != b[i]) return a[i] < b[i] ? -1 : 1;
            return 0;
        };
        if (w == "min" && cmp(req, ours) > 0)
            diags_.warning(s.loc, "version", "scene requires mental ray " + v + " or later; mirage implements 3.14");
        if (w == "max" && cmp(req, ours) < 0)
            diags_.warning(s.loc, "version", "scene requires mental ray " + v + " or earlier; mirage implements 3.14");
        return true;
    }
    if (w == "set") {
        take();
        std::string k = name("a variable name");
        // The optional value is looked for without running a directive that may follow.
        std::string v = ts_.peek_kind_unresolved() == Tok::string ? unescape(take()) : std::string();
        ts_.set_variable(k, v);
        return true;
    }
    if (w == "debug") {
        take();
        name("a debug keyword");
        if (at(Tok::string)) take();
        return true;
    }
    if (w == "touch") {
        take();
        name("an element name");
        return true;
    }
    if (w == "call") {
        take();
        function_list();
        if (accept(Tok::comma)) {
            name("a name");
            name("a name");
        }
        diags_.warning(t.loc, "call-ignored", "'call' (running a shader while reading) is not supported; ignored");
        return true;
    }
    if (w == "declare") {
        take();
        declare();
        return true;
    }
    if (w == "registry") {
        take();
        registry();
        return true;
    }
    if (w == "namespace") {
        take();
        namespace_block();
        return true;
    }
    if (w == "root") {
        take();
        name("an instgroup name");
        return true;
    }
    if (w == "gui") {
        gui_block(nullptr);
        return true;
    }
    return false;
}

void Parser::statement() {
    if (command()) return;
    const Token t = peek();
    if (t.kind != Tok::symbol) fail_here("a statement (options, camera, object, instance, render, ...)");
    bool inc = false;
    if (accept_symbol("incremental")) inc = true;
    else if (accept_symbol("private")) {
    } else if (at_symbol("session")) {
        take();
        expect_symbol("depth");
        integer("a session depth");
    }
    const Token k = peek();
    std::string_view w = k.text();
    if (k.kind != Tok::symbol) fail_here("an element after 'incremental'");
    if (w == "options") options(inc);
    else if (w == "camera") camera(inc);
    else if (w == "light") light(inc);
    else if (w == "material") material(inc);
    else if (w == "object") object(inc);
    else if (w == "instance") instance(inc);
    else if (w == "instgroup") instgroup(inc);
    else if (w == "shader") { take(); named_shader(inc); }
    else if (w == "data") data_element(inc);
    else if (w == "lightprofile") profile(ElementKind::lightprofile, inc);
    else if (w == "colorprofile") profile(ElementKind::colorprofile, inc);
    else if (w == "spectrum") profile(ElementKind::spectrum, inc);
    else if (w == "assembly") assembly(inc);
    else if (w == "color" || w == "scalar" || w == "vector" || w == "local" || w == "filter" || w == "writable")
        texture(inc);
    else if (inc) fail_here("an element to change (options, camera, light, material, object, instance, ...)");
    else if (w == "render") render_statement();
    else if (w == "delete") delete_statement();
    else if (w == "frame") frame_block();
    else if (w == "view") view_block();
    else if (w == "end" && ts_.peek2().is_symbol("frame")) end_frame();
    else if (w == "end" && ts_.peek2().is_symbol("namespace")) {
        if (namespaces_.empty()) {
            diags_.error(k.loc, "syntax", "'end namespace' without a matching 'namespace'");
            take();
            take();
            return;
        }
        take();
        take();
        namespaces_.pop_back();
    } else {
        diags_.error(k.loc, "unknown-statement",
                     "unknown statement " + describe(k) +
                         "; expected options, camera, light, material, texture, object, instance, instgroup, "
                         "shader, declare, render, frame, ...");
        throw ParseError{};
    }
}

void Parser::render_statement() {
    Token t = take();
    const uint32_t errors_before = diags_.error_count();
    RenderJob job;
    job.loc = t.loc;
    job.dialect = RenderJob::Dialect::mi3;
    SourceLocation root_loc = peek().loc;
    job.root = ref(name("the root instgroup name"));
    SourceLocation camera_loc = peek().loc;
    job.camera_instance = ref(name("the camera instance name"));
    SourceLocation options_loc = peek().loc;
    job.options = ref(name("the options name"));
    auto check = [&](const std::string& n, ElementKind k, const char* what, const SourceLocation& at) {
        Element* e = db_.find(n);
        if (!e) diags_.error(at, "undefined-element", std::string("render names ") + what + " \"" + n + "\", which is not defined");
        else if (e->kind != k)
            diags_.error(at, "wrong-element", std::string("render names \"") + n + "\" as " + what + ", but it is a " +
                                                  element_kind_name(e->kind));
        return e;
    };
    check(job.root, ElementKind::instgroup, "the root instgroup", root_loc);
    if (Element* ci = check(job.camera_instance, ElementKind::instance, "the camera instance", camera_loc)) {
        if (ci->kind == ElementKind::instance) {
            auto* inst = static_cast<Instance*>(ci);
            Element* item = db_.find(inst->item);
            if (item && item->kind == ElementKind::camera) {
                const auto* cam = static_cast<const Camera*>(item);
                if (cam->frame) job.frame = *cam->frame;
                job.time = cam->frame_time;
            } else {
                diags_.error(camera_loc, "wrong-element", "render names instance \"" + job.camera_instance +
                                                              "\" as the camera instance, but it does not instance a camera");
            }
        }
    }
    check(job.options, ElementKind::options, "the options", options_loc);
    if (diags_.error_count() != errors_before) return;  // reported; nothing to render
    finish_render(job);
}

void Parser::registry() {
    RegistryEntry e;
    e.loc = peek().loc;
    e.name = name("a registry name");
    // "{name}" and "name" are the same registry; "{name}" is how strings refer to it.
    if (e.name.size() > 2 && e.name.front() == '{' && e.name.back() == '}') e.name = e.name.substr(1, e.name.size() - 2);
    for (;;) {
        if (at_symbol("end")) {
            expect_end("registry");
            break;
        }
        const Token& t = peek();
        if (t.kind != Tok::symbol && t.kind != Tok::string) fail_here("a registry item or 'end registry'");
        std::string key = t.kind == Tok::symbol ? std::string(take().text()) : unescape(take());
        std::string val = name("a registry value");
        e.items.emplace_back(std::move(key), std::move(val));
    }
    ts_.add_registry(e);
    db_.registries.push_back(std::move(e));
}

void Parser::namespace_block() {
    if (namespaces_.size() > options_.limits.max_nesting) check_nesting(peek());
    namespaces_.push_back(name("a namespace name"));
}

void Parser::delete_statement() {
    take();
    Token t = peek();
    std::string n = ref(name("the name of the element to delete"));
    if (!db_.remove(n)) diags_.warning(t.loc, "undefined-element", "delete: no element named \"" + n + "\"");
}

void Parser::named_shader(bool incremental) {
    Token t = peek();
    auto s = std::make_unique<NamedShader>();
    s->name = scoped(name("a shader name"));
    s->loc = t.loc;
    if (incremental) {
        if (auto* old = db_.find_as<NamedShader>(s->name, ElementKind::shader)) s->attributes = old->attributes;
    }
    s->calls = function_list();
    last_named_shader_ = s->name;
    insert(std::move(s));
}

void Parser::data_element(bool incremental) {
    take();
    Token t = peek();
    auto d = std::make_unique<UserData>();
    d->name = scoped(name("a data name"));
    d->loc = t.loc;
    (void)incremental;
    if (accept_symbol("tag")) d->label = integer("a label");
    if (at(Tok::integer)) {
        Token ct = peek();
        uint64_t n = count("a data size in bytes");
        expect(Tok::lbracket, "'[' before the data bytes");
        while (at(Tok::bytes)) append_hex(d->bytes, take());
        expect(Tok::rbracket, "']' after the data bytes");
        if (d->bytes.size() != n) {
            diags_.error(ct.loc, "count-mismatch",
                         "data \"" + d->name + "\" declares " + std::to_string(n) + " bytes but " +
                             std::to_string(d->bytes.size()) + " follow");
        }
        d->source = UserData::Source::bytes;
    } else {
        d->reference = name("a data size, a file name or a declared data type");
        if (at(Tok::lparen)) {
            d->source = UserData::Source::declared;
            d->params = parameter_list();
        } else {
            d->source = UserData::Source::file;
        }
    }
    insert(std::move(d));
}

void Parser::insert(std::unique_ptr<Element> e) {
    if (local_elements_) {
        local_elements_->push_back(std::move(e));
        return;
    }
    if (Element* old = db_.find(e->name); old && old->kind != e->kind)
        diags_.warning(e->loc, "redefinition",
                       std::string(element_kind_name(e->kind)) + " \"" + e->name + "\" replaces the " +
                           element_kind_name(old->kind) + " of that name");
    if (frame_.active && (e->kind == ElementKind::object || e->kind == ElementKind::light))
        if (frame_.member_set.insert(e->name).second) frame_.members.push_back(e->name);
    db_.insert(std::move(e));
}

}  // namespace mirage

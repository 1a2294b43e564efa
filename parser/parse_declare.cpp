// Declarations: `declare shader`, `declare phenomenon`, `declare data`, and the mi1 form
// `declare "name" (params)`. Maya `#:` hints and `gui` control attributes are kept as UI hints
// of the parameters (ParamDecl::hints), as text; nothing in them is an error.
#include "parser/parser.h"

namespace mirage {

bool Parser::at_param_type() {
    static const char* types[] = {"boolean", "integer", "scalar", "vector", "color", "transform", "string",
                                  "shader", "light", "material", "geometry", "data", "lightprofile",
                                  "spectrum", "struct", "array", "texture", "colour"};
    const Token& t = peek();
    if (t.kind != Tok::symbol) return false;
    for (const char* k : types)
        if (t.text() == k) return true;
    return false;
}

ParamType Parser::simple_type() {
    const Token t = peek();
    if (t.kind != Tok::symbol) fail_here("a parameter type (boolean, integer, scalar, color, ...)");
    std::string_view w = t.text();
    auto texture_of = [&](ParamType plain, ParamType tex) {
        take();
        return accept_symbol("texture") ? tex : plain;
    };
    if (w == "boolean") { take(); return ParamType::boolean; }
    if (w == "integer") { take(); return ParamType::integer; }
    if (w == "scalar") return texture_of(ParamType::scalar, ParamType::scalar_texture);
    if (w == "vector") return texture_of(ParamType::vector, ParamType::vector_texture);
    if (w == "color" || w == "colour") return texture_of(ParamType::color, ParamType::color_texture);
    if (w == "texture") { take(); return ParamType::color_texture; }
    if (w == "transform") { take(); return ParamType::transform; }
    if (w == "string") { take(); return ParamType::string; }
    if (w == "shader") { take(); return ParamType::shader; }
    if (w == "light") { take(); return ParamType::light; }
    if (w == "material") { take(); return ParamType::material; }
    if (w == "geometry") { take(); return ParamType::geometry; }
    if (w == "data") { take(); return ParamType::data; }
    if (w == "lightprofile") { take(); return ParamType::lightprofile; }
    if (w == "spectrum") { take(); return ParamType::spectrum; }
    fail_here("a parameter type (boolean, integer, scalar, vector, color, transform, string, shader, "
              "color texture, light, material, geometry, data, lightprofile, struct, array)");
}

ParamDecl Parser::param_decl() {
    Nest nest(*this);
    ParamDecl p;
    p.loc = peek().loc;
    if (accept_symbol("array")) {
        p.type = ParamType::array;
        p.members.push_back(param_decl());
        p.name = p.members.back().name;
        p.loc = p.members.back().loc;
        return p;
    }
    if (accept_symbol("struct")) {
        p.type = ParamType::structure;
        p.loc = peek().loc;
        p.name = name("a struct parameter name");
        expect(Tok::lbrace, "'{' to open the struct members");
        while (!accept(Tok::rbrace)) {
            p.members.push_back(param_decl());
            if (!accept(Tok::comma) && !at(Tok::rbrace)) fail_here("',' or '}' after a struct member");
        }
        return p;
    }
    p.type = simple_type();
    p.loc = peek().loc;
    if (!at(Tok::string)) fail_here("a parameter name in quotes");
    p.name = unescape(take());
    if (accept_symbol("default")) {
        p.has_default = true;
        value_into(p.default_value);
    }
    return p;
}


bool Parser::declare_requirement(Declaration& d) {
    const Token t = peek();
    if (t.kind != Tok::symbol) return false;
    std::string_view w = t.text();
    if (w == "gui") {
        gui_block(&d);
        return true;
    }
    if (w == "version") {
        take();
        d.version = integer("a version number");
        return true;
    }
    if (w == "apply") {
        take();
        do {
            if (!at(Tok::symbol)) fail_here("a shader type to apply to (material, light, lens, texture, ...)");
            d.apply.emplace_back(take().text());
        } while (accept(Tok::comma));
        return true;
    }
    if (w == "scanline" || w == "trace" || w == "shadow" || w == "face" || w == "texture" || w == "bump" ||
        w == "derivative" || w == "parallel" || w == "volume" || w == "object" || w == "camera" || w == "mixed" ||
        w == "world" || w == "hardware") {
        take();
        Setting s = setting_of(std::string(w), t.loc);
        if (w == "object" || w == "camera" || w == "mixed" || w == "world") {
            expect_symbol("space");
            s.key += " space";
        } else if (w == "volume") {
            expect_symbol("level");
            s.key = "volume level";
            setting_args(s);
        } else if (w == "hardware") {
            skip_balanced(Tok::lparen, Tok::rparen);
        } else {
            setting_args(s, {"sort", "segments", "front", "back", "both"});
        }
        d.requirements.push_back(std::move(s));
        return true;
    }
    return false;
}

void Parser::skip_balanced(Tok open, Tok close, std::vector<std::pair<Tok, std::string>>* kept) {
    Token first = peek();
    expect(open, open == Tok::lbrace ? "'{'" : "'('");
    uint32_t depth = 1;
    while (depth) {
        if (at(Tok::eof)) {
            diags_.error(first.loc, "syntax", "unterminated block: the end of file came before its closing bracket");
            throw ParseError{};
        }
        Token t = take();
        // Copied now: the buffer behind the cursor may be released.
        if (kept && kept->size() < Lexer::kMaxHints)
            kept->emplace_back(t.kind, t.kind == Tok::string ? unescape(t) : std::string(t.text()));
        if (t.kind == open) {
            if (++depth > options_.limits.max_nesting + 1) check_nesting(t);
        }
        if (t.kind == close) --depth;
    }
}

namespace {

ParamDecl* find_param(std::vector<ParamDecl>& params, const std::string& name) {
    for (ParamDecl& p : params)
        if (p.name == name) return &p;
    for (ParamDecl& p : params)
        if (ParamDecl* m = find_param(p.members, name)) return m;
    return nullptr;
}

std::string hint_word(const std::pair<Tok, std::string>& t) {
    if (t.first != Tok::string) return t.second;
    std::string o = "\"";
    for (char c : t.second) {
        if (c == '"' || c == '\\') o += '\\';
        o += c;
    }
    return o + "\"";
}

}  // namespace

void Parser::gui_block(Declaration* d) {
    // gui ["name"] ["(" attrs ")"] "{" { control "name" ["type"] ["(" attrs ")"] ["{" ... "}"] } "}":
    // user-interface hints. The block is only bracket-matched; its tokens are read afterwards,
    // so no content of it is an error.
    take();
    if (at(Tok::string)) take();
    if (at(Tok::lparen)) skip_balanced(Tok::lparen, Tok::rparen);
    std::vector<std::pair<Tok, std::string>> toks;
    skip_balanced(Tok::lbrace, Tok::rbrace, d ? &toks : nullptr);
    if (!d) return;
    for (size_t i = 0; i + 1 < toks.size(); ++i) {
        if (toks[i].first != Tok::symbol || toks[i].second != "control" || toks[i + 1].first != Tok::string) continue;
        ParamDecl* p = find_param(d->params, toks[i + 1].second);
        size_t j = i + 2;
        if (j < toks.size() && toks[j].first == Tok::string) ++j;  // the control's type
        if (!p || j >= toks.size() || toks[j].first != Tok::lparen) continue;
        // "(" attr {"," attr} ")": each attribute is its words joined by spaces.
        int depth = 0;
        std::string attr;
        for (++j; j < toks.size(); ++j) {
            const Tok k = toks[j].first;
            if (depth == 0 && (k == Tok::comma || k == Tok::rparen)) {
                if (!attr.empty()) p->hints.push_back(attr);
                attr.clear();
                if (k == Tok::rparen) break;
                continue;
            }
            if (k == Tok::lparen || k == Tok::lbrace || k == Tok::lbracket) ++depth;
            if (k == Tok::rparen || k == Tok::rbrace || k == Tok::rbracket) --depth;
            // The key bare ("uiName"), the values as written.
            attr += attr.empty() ? (toks[j].first == Tok::string ? toks[j].second : hint_word(toks[j])) : " " + hint_word(toks[j]);
        }
        i = j < toks.size() ? j : toks.size();
    }
}

void Parser::attach_hints(Declaration& d, const SourceLocation& close) {
    for (const LexedHint& h : ts_.hints()) {
        if (h.loc.file != d.loc.file || h.loc.offset < d.loc.offset || h.loc.offset > close.offset) continue;
        ParamDecl* owner = nullptr;  // the last parameter that starts before the hint
        for (ParamDecl& p : d.params)
            if (p.loc.file == h.loc.file && p.loc.offset <= h.loc.offset) owner = &p;
        if (owner) owner->hints.push_back(h.text);
    }
    ts_.hints().clear();
}

void Parser::phenomenon_body(Declaration& d) {
    // Elements defined inside a phenomenon are local to it: they go into its body, not the
    // database.
    std::vector<std::unique_ptr<Element>>* saved = local_elements_;
    local_elements_ = &d.body.elements;
    struct Restore {
        Parser* p;
        std::vector<std::unique_ptr<Element>>* s;
        ~Restore() { p->local_elements_ = s; }
    } restore{this, saved};
    for (;;) {
        if (at_symbol("end") && ts_.peek2().is_symbol("declare")) return;
        const Token t = peek();
        std::string_view w = t.text();
        if (t.kind != Tok::symbol) fail_here("a phenomenon item (shader, material, light, root, ...) or 'end declare'");
        if (w == "shader") {
            take();
            named_shader(false);
        } else if (w == "material") {
            material(false);
            current_block_ = "declare";
        } else if (w == "light") {
            light(false);
            current_block_ = "declare";
        } else if (w == "instance") {
            instance(false);
            current_block_ = "declare";
        } else if (w == "root") {
            take();
            if (accept_symbol("material")) {
                d.body.root_kind = "material";
                d.body.root_name = name("the root material name");
            } else if (accept_symbol("light")) {
                d.body.root_kind = "light";
                d.body.root_name = name("the root light name");
            } else {
                d.body.root_kind = "shader";
                d.body.root = function_list();
            }
        } else if (w == "output" || w == "lens" || w == "volume" || w == "environment" || w == "geometry" ||
                   w == "contour") {
            take();
            std::string key(w);
            if (accept_symbol("priority")) {
                Setting s = setting_of(key + " priority", t.loc);
                setting_args(s);
                d.requirements.push_back(std::move(s));
                continue;
            }
            if (w == "contour") {
                if (!at_symbol("store") && !at_symbol("contrast")) fail_here("'store' or 'contrast' after 'contour'");
                key += " " + std::string(take().text());
            }
            if (w == "output" && at(Tok::string) && !ts_.peek2().is(Tok::lparen)) key += " " + unescape(take());
            d.body.lists.emplace_back(key, function_list());
        } else if (!declare_requirement(d)) {
            fail_here("a phenomenon item (shader, material, light, instance, root, output, lens, ...) or 'end declare'");
        }
    }
}

void Parser::declare_old_style(Declaration& d) {
    // mi1: declare [type] "name" ( params ) with no `end declare`.
    d.old_style = true;
    d.kind = Declaration::Kind::shader;
}

void Parser::declare() {
    current_block_ = "declare";
    ts_.hints().clear();  // `#:` comments before the declaration belong to nothing
    auto d = std::make_unique<Declaration>();
    d->loc = peek().loc;
    d->result.type = ParamType::color;
    bool old_style = false;
    if (accept_symbol("phenomenon")) {
        d->kind = Declaration::Kind::phenomenon;
    } else if (accept_symbol("data")) {
        d->kind = Declaration::Kind::data;
    } else if (at_symbol("shader")) {
        take();
        // `declare shader shader "x"`: a shader returning a shader.
    } else {
        old_style = true;
    }
    // The result type (absent: color).
    if (at_symbol("struct")) {
        take();
        d->result.type = ParamType::structure;
        expect(Tok::lbrace, "'{' to open the result struct");
        while (!accept(Tok::rbrace)) {
            d->result.members.push_back(param_decl());
            if (!accept(Tok::comma) && !at(Tok::rbrace)) fail_here("',' or '}' after a result member");
        }
    } else if (at_param_type()) {
        d->result.type = simple_type();
    }
    d->loc = peek().loc;
    if (!at(Tok::string)) fail_here("the declared name in quotes");
    d->name = unescape(take());
    expect(Tok::lparen, "'(' to open the parameter list");
    SourceLocation close;
    for (;;) {
        if (at(Tok::rparen)) {
            close = take().loc;
            break;
        }
        d->params.push_back(param_decl());
        if (!accept(Tok::comma) && !at(Tok::rparen)) fail_here("',' or ')' after a parameter declaration");
    }
    attach_hints(*d, close);
    if (old_style) {
        declare_old_style(*d);
        db_.declare(std::move(d));
        current_block_.clear();
        return;
    }
    if (d->kind == Declaration::Kind::phenomenon) {
        phenomenon_body(*d);
    } else {
        while (!(at_symbol("end") && ts_.peek2().is_symbol("declare"))) {
            if (!declare_requirement(*d)) fail_here("'version', 'apply', a requirement or 'end declare'");
        }
    }
    expect_end("declare");
    current_block_.clear();
    db_.declare(std::move(d));
}

}  // namespace mirage

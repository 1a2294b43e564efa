#include "bind.h"

#include <functional>

namespace mirage {

namespace {

struct Binder {
    const Database& db;
    Diagnostics& diags;
    bool undeclared_is_error;
    BindState& state;
    uint32_t errors = 0;
    const Declaration* phenomenon = nullptr;  // while checking a phenomenon body

    bool once(const SourceLocation& loc, const std::string& id) {
        uint64_t key = (uint64_t(loc.file) << 40) ^ loc.offset;
        return state.reported.insert({key, id}).second;
    }
    void error(const SourceLocation& loc, const std::string& id, const std::string& msg) {
        if (!once(loc, id)) return;
        ++errors;
        diags.error(loc, id, msg);
    }

    static const ParamDecl* find_param(const std::vector<ParamDecl>& params, const std::string& n) {
        for (const auto& p : params)
            if (p.name == n) return &p;
        return nullptr;
    }

    static std::string value_kind(const Value& v) {
        switch (v.kind) {
            case ValueKind::null: return "null";
            case ValueKind::boolean: return "a boolean";
            case ValueKind::number:
                return v.numbers.size() == 1 ? (v.all_integers ? "an integer" : "a number")
                                             : std::to_string(v.numbers.size()) + " numbers";
            case ValueKind::string: return "a string";
            case ValueKind::connection: return "a shader connection";
            case ValueKind::interface: return "an interface reference";
            case ValueKind::array: return "an array";
            case ValueKind::structure: return "a struct";
        }
        return "a value";
    }

    void check_interface(const Value& v) {
        if (!phenomenon) {
            error(v.loc, "interface-outside-phenomenon",
                  "'= interface \"" + v.text + "\"' is only meaningful inside a phenomenon declaration");
            return;
        }
        // "a.b" names a member of struct parameter a.
        const std::vector<ParamDecl>* scope = &phenomenon->params;
        size_t start = 0;
        for (;;) {
            size_t dot = v.text.find('.', start);
            std::string part = v.text.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
            const ParamDecl* p = find_param(*scope, part);
            if (!p) {
                error(v.loc, "unknown-parameter",
                      "phenomenon \"" + phenomenon->name + "\" has no interface parameter \"" + v.text + "\"");
                return;
            }
            if (dot == std::string::npos) return;
            scope = &p->members;
            start = dot + 1;
        }
    }

    void check_connection(const Value& v) {
        if (phenomenon) return;  // inner shaders are local to the phenomenon
        if (db.find(v.text)) return;
        // "shader.member": the output member of a struct-returning shader.
        size_t dot = v.text.rfind('.');
        if (dot != std::string::npos) {
            std::string shader = v.text.substr(0, dot), member = v.text.substr(dot + 1);
            if (const Element* e = db.find(shader)) {
                if (e->kind == ElementKind::shader) {
                    const auto& ns = static_cast<const NamedShader&>(*e);
                    if (!ns.calls.empty() && !ns.calls.back().is_reference()) {
                        if (const Declaration* d = db.declaration(ns.calls.back().declaration)) {
                            if (d->result.type != ParamType::structure || !find_param(d->result.members, member))
                                error(v.loc, "unknown-member",
                                      "shader \"" + shader + "\" (" + d->name + ") has no output member \"" + member + "\"");
                        }
                    }
                }
                return;
            }
        }
        error(v.loc, "undefined-shader", "connection to \"" + v.text + "\", which is not a defined shader");
    }

    void check_value(const Value& v, const ParamDecl& p, const std::string& where) {
        switch (v.kind) {
            case ValueKind::null: return;
            case ValueKind::connection: check_connection(v); return;
            case ValueKind::interface: check_interface(v); return;
            default: break;
        }
        auto mismatch = [&](const std::string& expected) {
            error(v.loc, "type-mismatch",
                  "parameter \"" + where + "\" is declared " + param_type_name(p.type) + " and expects " + expected +
                      ", found " + value_kind(v));
        };
        size_t n = v.numbers.size();
        switch (p.type) {
            case ParamType::boolean:
                if (v.kind == ValueKind::boolean) return;
                if (v.kind == ValueKind::number && n == 1 && v.all_integers) return;  // 0/1 is accepted
                return mismatch("on/off");
            case ParamType::integer:
                if (v.kind == ValueKind::number && n == 1 && v.all_integers) {
                    if (v.numbers[0] < -2147483648.0 || v.numbers[0] > 2147483647.0)
                        error(v.loc, "bad-number", "parameter \"" + where + "\" is a 32-bit integer; " + std::to_string(v.numbers[0]).substr(0, 24) + " does not fit");
                    return;
                }
                if (v.kind == ValueKind::boolean) return;
                return mismatch("one integer");
            case ParamType::scalar:
                if (v.kind == ValueKind::number && n == 1) return;
                return mismatch("one number");
            case ParamType::vector:
                if (v.kind == ValueKind::number && n == 3) return;
                return mismatch("3 numbers (x y z)");
            case ParamType::color:
                if (v.kind == ValueKind::number && (n == 3 || n == 4)) return;
                return mismatch("3 or 4 numbers (r g b [a])");
            case ParamType::transform:
                if (v.kind == ValueKind::number && n == 16) return;
                return mismatch("16 numbers");
            case ParamType::array: {
                if (v.kind != ValueKind::array) return mismatch("an array [ ... ]");
                for (const auto& e : v.elements) check_value(e, p.members.at(0), where + "[]");
                return;
            }
            case ParamType::structure: {
                if (v.kind != ValueKind::structure) return mismatch("a struct { ... }");
                for (const auto& f : v.fields) {
                    const ParamDecl* m = find_param(p.members, f.name);
                    if (!m) {
                        error(f.loc, "unknown-parameter", "struct \"" + where + "\" has no member \"" + f.name + "\"");
                        continue;
                    }
                    check_value(f.value, *m, where + "." + f.name);
                }
                return;
            }
            default:  // names of elements: strings, textures, lights, materials, shaders, data
                if (v.kind == ValueKind::string) return;
                return mismatch("a name in quotes");
        }
    }

    void check_call(const ShaderCall& c) {
        if (c.is_reference()) {
            if (!phenomenon && !db.find_as<NamedShader>(c.reference, ElementKind::shader))
                error(c.loc, "undefined-shader", "reference to shader \"" + c.reference + "\", which is not defined");
            return;
        }
        const Declaration* d = db.declaration(c.declaration);
        if (!d) {
            if (state.undeclared.insert(c.declaration).second) {
                std::string msg = "shader \"" + c.declaration +
                                  "\" is not declared; its parameters cannot be checked (is a 'declare' or "
                                  "'$include' of its .mi file missing?)";
                if (undeclared_is_error) {
                    ++errors;
                    diags.error(c.loc, "undeclared-shader", msg);
                } else {
                    diags.warning(c.loc, "undeclared-shader", msg);
                }
            }
            return;
        }
        check_params(c.params, *d, "shader");
    }

    // Each parameter must be declared, and its value must fit its declared type.
    void check_params(const std::vector<Parameter>& params, const Declaration& d, const char* what) {
        for (const auto& p : params) {
            const ParamDecl* pd = find_param(d.params, p.name);
            if (!pd) {
                error(p.loc, "unknown-parameter", std::string(what) + " \"" + d.name + "\" has no parameter \"" + p.name + "\"");
                continue;
            }
            check_value(p.value, *pd, p.name);
        }
    }

    void check_list(const ShaderList& l) {
        for (const auto& c : l) check_call(c);
    }

    void check_element(const Element& e) {
        switch (e.kind) {
            case ElementKind::shader: check_list(static_cast<const NamedShader&>(e).calls); break;
            case ElementKind::options:
                for (const auto& [k, l] : static_cast<const Options&>(e).shaders) check_list(l);
                break;
            case ElementKind::camera: {
                const auto& c = static_cast<const Camera&>(e);
                check_list(c.lens);
                check_list(c.volume);
                check_list(c.environment);
                for (const auto& o : c.outputs)
                    if (o.is_shader) check_call(o.shader);
                break;
            }
            case ElementKind::light: {
                const auto& l = static_cast<const Light&>(e);
                check_list(l.shaders);
                check_list(l.emitter);
                break;
            }
            case ElementKind::material:
                for (const auto& l : static_cast<const Material&>(e).slots) check_list(l);
                break;
            case ElementKind::texture: check_list(static_cast<const Texture&>(e).shaders); break;
            case ElementKind::object: check_list(static_cast<const Object&>(e).intersection); break;
            case ElementKind::instance: {
                const auto& i = static_cast<const Instance&>(e);
                check_list(i.geometry);
                check_list(i.transform_shader);
                break;
            }
            case ElementKind::userdata: {
                const auto& d = static_cast<const UserData&>(e);
                if (d.source != UserData::Source::declared) break;
                const Declaration* decl = db.declaration(d.reference);
                if (!decl || decl->kind != Declaration::Kind::data) {
                    error(d.loc, "undeclared-data",
                          "data \"" + d.name + "\" uses data type \"" + d.reference + "\", which no 'declare data' defines");
                    break;
                }
                check_params(d.params, *decl, "data type");
                break;
            }
            default: break;
        }
    }

    void run() {
        for (const Declaration* d : db.declarations()) {
            for (const auto& p : d->params)
                if (p.has_default) {
                    phenomenon = nullptr;
                    check_value(p.default_value, p, p.name);
                }
            if (d->kind == Declaration::Kind::phenomenon) {
                phenomenon = d;
                for (const auto& e : d->body.elements) check_element(*e);
                check_list(d->body.root);
                for (const auto& [k, l] : d->body.lists) check_list(l);
                phenomenon = nullptr;
            }
        }
        for (const Element* e : db.elements()) check_element(*e);
    }
};

}  // namespace

uint32_t bind_scene(const Database& db, Diagnostics& diags, bool undeclared_is_error, BindState& state) {
    Binder b{db, diags, undeclared_is_error, state};
    b.run();
    return b.errors;
}

}  // namespace mirage

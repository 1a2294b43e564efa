// Building the shader runtime: functions, parameter blocks, connections, phenomena, lights,
// the camera and options views. Shading itself (call, eval) is in shader_eval.cpp; the
// lifecycle (init/exit) in shader_lifecycle.cpp.
#include "engine/host/shader_runtime.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "engine/colour/colour_profile.h"
#include "engine/host/thread_context.h"
#include "engine/scene/triangulate.h"

namespace mirage {

// Names visible inside one phenomenon instance: its inner shaders, and its interface layout.
struct ShaderRuntime::Scope {
    miFunction* phenomenon = nullptr;
    const ParamLayout* layout = nullptr;                 // of the phenomenon's interface parameters
    std::unordered_map<std::string, miTag> inner_tags;   // inner shader name -> tag (given first)
    std::unordered_map<std::string, const miFunction*> inner;  // inner shader name -> first function
};

namespace {

constexpr int kMaxPhenomenonDepth = 16;

void copy_matrix(const Matrix4& m, miMatrix out) {
    for (int i = 0; i < 16; ++i) out[i] = static_cast<miScalar>(m.m[static_cast<size_t>(i)]);
}

miVector to_mi(const Vec3& v) {
    return {static_cast<miScalar>(v.x), static_cast<miScalar>(v.y), static_cast<miScalar>(v.z)};
}

miVector normalized(miVector v) {
    double l = std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
    if (l > 0) {
        v.x = static_cast<miScalar>(v.x / l);
        v.y = static_cast<miScalar>(v.y / l);
        v.z = static_cast<miScalar>(v.z / l);
    }
    return v;
}

// Two parameter types are the same C type (what a connection must respect).
bool same_type(const ParamDecl& a, const ParamDecl& b) {
    auto is_tag = [](ParamType t) {
        return t != ParamType::boolean && t != ParamType::integer && t != ParamType::scalar &&
               t != ParamType::vector && t != ParamType::color && t != ParamType::transform &&
               t != ParamType::structure && t != ParamType::array;
    };
    if (a.type != b.type) return is_tag(a.type) && is_tag(b.type);  // every tag is a miTag
    if (a.type == ParamType::structure || a.type == ParamType::array) {
        if (a.members.size() != b.members.size()) return false;
        for (size_t i = 0; i < a.members.size(); ++i)
            if (!same_type(a.members[i], b.members[i])) return false;
    }
    return true;
}

std::string type_text(const ParamDecl& p) {
    if (p.type == ParamType::array && !p.members.empty()) return "array " + type_text(p.members.front());
    return param_type_name(p.type);
}

const Setting* find_setting(const Options* o, std::string_view key) {
    if (!o) return nullptr;
    const Setting* found = nullptr;
    for (const Setting& s : o->settings)
        if (s.key == key) found = &s;  // the last one wins
    return found;
}

double setting_number(const Setting* s, size_t i, double fallback) {
    if (!s || i >= s->args.size() || s->args[i].kind != ValueKind::number || s->args[i].numbers.empty())
        return fallback;
    return s->args[i].numbers[0];
}

}  // namespace

ShaderRuntime::ShaderRuntime(const Database& db, const FlatScene& scene, ShaderLibraries& libraries,
                             RuntimeOptions options, Diagnostics& diags)
    : db_(db), scene_(scene), libs_(libraries), options_in_(std::move(options)), diags_(diags) {
    hooks_ = no_geometry_hooks();
    mi_init_lock(&global_lock_);
}

ShaderRuntime::~ShaderRuntime() {
    if (inited_ && !exited_) {
        ThreadContext ctx;
        ctx.runtime = this;
        exit_shaders(ctx);
    }
    mi_delete_lock(&global_lock_);
}

void ShaderRuntime::report(bool as_error, const SourceLocation& loc, const std::string& id, const std::string& msg) {
    if (as_error) diags_.error(loc, id, msg);
    else diags_.warning(loc, id, msg);
}

// ------------------------------------------------------------------------------------ tags

miTag ShaderRuntime::new_tag(TagKind kind, uint32_t index) {
    tags_.push_back({kind, index});
    return static_cast<miTag>(tags_.size() - 1);
}

const TextureEntry* ShaderRuntime::texture(miTag tag) const {
    return tag_kind(tag) == TagKind::texture ? &textures_[tags_[tag].index] : nullptr;
}
const char* ShaderRuntime::string(miTag tag) const {
    return tag_kind(tag) == TagKind::string ? strings_[tags_[tag].index]->c_str() : nullptr;
}
const Element* ShaderRuntime::element(miTag tag) const { return tag < db_.tag_limit() ? db_.by_tag(tag) : nullptr; }

miTag ShaderRuntime::tag_of(std::string_view name) const {
    const Element* e = db_.find(name);
    return e ? e->tag : 0;
}

const Placement* ShaderRuntime::placement_of_instance(miTag instance) const {
    auto it = instance_placements_.find(instance);
    return it == instance_placements_.end() ? nullptr : it->second;
}

const miScalar* ShaderRuntime::instance_world_to_local(miTag instance) const {
    auto it = instance_matrices_.find(instance);
    return it == instance_matrices_.end() ? nullptr : it->second.world_to_local;
}

const miScalar* ShaderRuntime::instance_local_to_world(miTag instance) const {
    auto it = instance_matrices_.find(instance);
    return it == instance_matrices_.end() ? nullptr : it->second.local_to_world;
}

const std::vector<miTag>* ShaderRuntime::instance_lights(miTag instance) const {
    auto it = instance_lights_.find(instance);
    return it == instance_lights_.end() ? nullptr : &it->second;
}

miTag ShaderRuntime::intern_string(const std::string& text) {
    auto it = string_tags_.find(text);
    if (it != string_tags_.end()) return it->second;
    strings_.push_back(std::make_unique<std::string>(text));
    miTag t = new_tag(TagKind::string, static_cast<uint32_t>(strings_.size() - 1));
    string_tags_.emplace(text, t);
    return t;
}

const miFunction* ShaderRuntime::named_function(const std::string& name, Scope* scope) const {
    if (scope) {
        auto it = scope->inner.find(name);
        if (it != scope->inner.end()) return it->second;
    }
    const Element* e = db_.find(name);
    if (!e || e->kind != ElementKind::shader) return nullptr;
    auto it = named_shaders_.find(e);
    return it == named_shaders_.end() ? nullptr : it->second;
}

miTag ShaderRuntime::resolve_name(const std::string& name, ParamType type, Scope* scope) {
    if (type == ParamType::string) return intern_string(name);
    if (scope) {
        auto it = scope->inner_tags.find(name);
        if (it != scope->inner_tags.end()) return it->second;
    }
    const Element* e = db_.find(name);
    if (!e) return 0;
    // A `light` parameter names a light instance; a light element names its first placement.
    if (type == ParamType::light && e->kind == ElementKind::light)
        for (const Placement& p : scene_.lights)
            if (p.item == e && p.instance) return p.instance->tag;
    return e->tag;
}

// ------------------------------------------------------------------------------------ build

const ParamLayout& ShaderRuntime::layout_of(const std::vector<ParamDecl>& params) {
    auto& slot = layouts_[&params];
    if (!slot) slot = std::make_unique<ParamLayout>(compute_layout(params));
    return *slot;
}

miFunction& ShaderRuntime::new_function(miTag tag, const Declaration* decl, const std::string& owner,
                                        SourceLocation loc) {
    auto f = std::make_unique<miFunction>();
    f->index = static_cast<uint32_t>(functions_.size());
    if (tag) {
        if (tag >= tags_.size()) tags_.resize(tag + 1);
        tags_[tag] = {TagKind::function, f->index};
        f->tag = tag;
    } else {
        f->tag = new_tag(TagKind::function, f->index);
    }
    f->decl = decl;
    f->block.resize(16);  // replaced by fill_block; never empty (see there)
    f->instance_name = owner;
    f->loc = loc;
    if (options_in_.threads > 0) {
        f->thread_slot_count = options_in_.threads;
        f->thread_slots = std::make_unique<void*[]>(static_cast<size_t>(options_in_.threads));
    }
    functions_.push_back(std::move(f));
    return *functions_.back();
}

void ShaderRuntime::make_fallback(miFunction& f, const std::string& why) {
    f.fallback = true;
    f.shader = nullptr;
    f.init = nullptr;
    f.exit = nullptr;
    const std::string name = f.decl ? f.decl->name : std::string("?");
    fallback_report_.push_back(name + " (" + f.instance_name + "): " + why);
    diags_.warning(f.loc, "fallback-shader",
                   "rendering \"" + f.instance_name + "\" with a fallback for shader \"" + name + "\" (" + why +
                       "): magenta for colours, zero for other results, no light from lights");
}

void ShaderRuntime::fill_block(miFunction& f, const ShaderCall& call, const Declaration& decl, Scope* scope) {
    const ParamLayout& layout = layout_of(decl.params);
    TagResolver resolve = [this, scope](const std::string& name, ParamType type) { return resolve_name(name, type, scope); };
    ParamBlock b = build_block(layout, call, decl, resolve);
    if (!b.ok) {
        diags_.error(call.loc, "unsupported-layout", "shader \"" + decl.name + "\": " + b.error);
        return;
    }
    for (const std::string& w : b.warnings) diags_.warning(call.loc, "parameter-value", w);
    f.block = std::move(b.bytes);
    // Shaders get a valid pointer even without parameters (init tells global from instance
    // calls by paras == NULL).
    if (f.block.empty()) f.block.resize(16);
    f.ghost.assign((f.block.size() + 3) / 4, 0);
    for (const ParamLink& l : b.links) pending_.push_back({&f, l, scope});
    // The result: at least a miColor, so that callers may always pass one.
    if (decl.result.type == ParamType::structure) {
        f.result_size = std::max<size_t>(16, layout_of(decl.result.members).size);
    } else if (decl.result.type == ParamType::transform) {
        f.result_size = 64;
    } else {
        f.result_size = 16;
    }
}

miFunction* ShaderRuntime::build_call(const ShaderCall& call, const std::string& owner, Scope* scope, int depth,
                                      miTag tag) {
    const Declaration* decl = db_.declaration(call.declaration);
    if (!decl || decl->kind == Declaration::Kind::data) {
        miFunction& f = new_function(tag, nullptr, owner, call.loc);
        if (options_in_.fallback_shaders) {
            f.decl = nullptr;
            make_fallback(f, "no declaration of \"" + call.declaration + "\"");
        } else {
            diags_.error(call.loc, "missing-declaration",
                         "shader call of \"" + call.declaration + "\", which is not a declared shader");
        }
        return &f;
    }
    if (decl->kind == Declaration::Kind::phenomenon) return build_phenomenon(call, *decl, owner, scope, depth, tag);

    miFunction& f = new_function(tag, decl, owner, call.loc);
    fill_block(f, call, *decl, scope);

    Diagnostics local(diags_.files());
    ResolvedShader r = libs_.resolve(*decl, local, call.loc);
    for (const Diagnostic& d : local.all()) {
        if (d.severity == Severity::note) diags_.note(d.location, d.message);
        else report(d.severity == Severity::error && !options_in_.fallback_shaders, d.location, d.id, d.message);
    }
    if (r.ok()) {
        f.shader = r.shader;
        f.init = r.init;
        f.exit = r.exit;
    } else if (options_in_.fallback_shaders) {
        make_fallback(f, "shader not found in the linked libraries");
    }
    return &f;
}

miFunction* ShaderRuntime::build_phenomenon(const ShaderCall& call, const Declaration& decl, const std::string& owner,
                                            Scope* scope, int depth, miTag tag) {
    miFunction& p = new_function(tag, &decl, owner, call.loc);
    fill_block(p, call, decl, scope);
    if (depth >= kMaxPhenomenonDepth) {
        diags_.error(call.loc, "unsupported-phenomenon",
                     "phenomenon \"" + decl.name + "\" nested more than " + std::to_string(kMaxPhenomenonDepth) +
                         " levels deep");
        return &p;
    }
    if (decl.body.root_kind != "shader" && !decl.body.root_kind.empty()) {
        if (options_in_.fallback_shaders) {
            make_fallback(p, "phenomena with a " + decl.body.root_kind + " root are not supported");
        } else {
            diags_.error(decl.loc, "unsupported-phenomenon",
                         "phenomenon \"" + decl.name + "\" has a root " + decl.body.root_kind +
                             "; mirage supports shader roots only (root = \"shader\")");
        }
        return &p;
    }
    auto owned = std::make_unique<Scope>();
    Scope* inner = owned.get();
    scopes_.push_back(std::move(owned));
    inner->phenomenon = &p;
    inner->layout = &layout_of(decl.params);
    // Tags first, so inner shaders may name each other in any order.
    for (const auto& e : decl.body.elements)
        if (e->kind == ElementKind::shader) inner->inner_tags[e->name] = new_tag(TagKind::none, 0);
    const std::string prefix = owner + "::";
    for (const auto& e : decl.body.elements) {
        if (e->kind != ElementKind::shader) {
            diags_.warning(e->loc, "unsupported-phenomenon",
                           std::string("a ") + element_kind_name(e->kind) + " inside phenomenon \"" + decl.name +
                               "\" is ignored; mirage supports inner shaders");
            continue;
        }
        const auto& ns = static_cast<const NamedShader&>(*e);
        const miFunction* first = build_list(ns.calls, prefix + ns.name, inner, depth + 1, inner->inner_tags[ns.name]);
        if (first) inner->inner[ns.name] = first;
    }
    p.root = build_list(decl.body.root, prefix + "root", inner, depth + 1);
    if (!p.root && !p.fallback)
        diags_.error(decl.loc, "unsupported-phenomenon", "phenomenon \"" + decl.name + "\" has no root shader");
    // The functions made while building this instance are its inner ones (nested instances
    // claimed theirs first): only those after p, not the whole table (linear, not quadratic,
    // in the number of phenomenon instances).
    for (size_t i = size_t(p.index) + 1; i < functions_.size(); ++i)
        if (!functions_[i]->phenomenon) functions_[i]->phenomenon = &p;
    return &p;
}

const miFunction* ShaderRuntime::build_list(const ShaderList& list, const std::string& owner, Scope* scope, int depth,
                                            miTag first_tag) {
    miFunction* first = nullptr;
    miFunction* last = nullptr;
    for (size_t i = 0; i < list.size(); ++i) {
        const ShaderCall& call = list[i];
        miFunction* f = nullptr;
        if (call.is_reference()) {
            const miFunction* target = named_function(call.reference, scope);
            if (!target) {
                diags_.error(call.loc, "connection-target",
                             "\"" + call.reference + "\" is not a defined shader");
                continue;
            }
            if (list.size() == 1 && !first_tag) return target;  // a plain reference: the shader itself
            // In a chain the target keeps its own `next`: call it through a proxy.
            f = &new_function(i == 0 ? first_tag : 0, target->decl, owner, call.loc);
            f->root = target;
        } else {
            f = build_call(call, owner, scope, depth, i == 0 ? first_tag : 0);
        }
        if (!first) first = f;
        if (last) last->next = f;
        last = f;
    }
    return first;
}

// ------------------------------------------------------------------------------------ links

void ShaderRuntime::wire_links() {
    for (PendingLink& p : pending_) wire_one(p);
    pending_.clear();
}

void ShaderRuntime::wire_one(PendingLink& p) {
    miFunction& f = *p.function;
    const ParamLink& l = p.link;
    const Value& v = *l.value;
    const ParamDecl& pd = *l.decl;
    const FieldLayout& field = *l.field;
    const std::string dname = f.decl ? f.decl->name : std::string("?");

    auto add = [&](FunctionLink::Kind kind, const miFunction* source, size_t source_offset, size_t at, size_t size) {
        if (f.links.size() >= 0xffff) {
            diags_.error(v.loc, "unsupported-layout", "shader \"" + dname + "\" has more than 65535 connections");
            return;
        }
        f.links.push_back({kind, source, static_cast<uint32_t>(source_offset), static_cast<uint32_t>(at), v.loc});
        const auto k = static_cast<uint16_t>(f.links.size());
        for (size_t w = at / 4; w < (at + size + 3) / 4 && w < f.ghost.size(); ++w) f.ghost[w] = k;
    };

    if (v.kind == ValueKind::interface) {
        Scope* s = p.scope;
        if (!s || !s->phenomenon) {
            diags_.error(v.loc, "connection-target",
                         "= interface \"" + v.text + "\" outside a phenomenon (parameter \"" + pd.name + "\")");
            return;
        }
        const FieldLayout* target = s->layout->find(v.text);
        const size_t target_off = s->layout->offset_of(v.text);
        if (!target || target_off == SIZE_MAX) {
            diags_.error(v.loc, "connection-target",
                         "phenomenon \"" + s->phenomenon->decl->name + "\" has no interface parameter \"" + v.text + "\"");
            return;
        }
        if (!same_type(*target->decl, pd)) {
            diags_.error(v.loc, "connection-type",
                         "parameter \"" + pd.name + "\" of \"" + dname + "\" is " + type_text(pd) +
                             " but interface parameter \"" + v.text + "\" is " + type_text(*target->decl));
            return;
        }
        if (field.is_array()) {
            // i_x, n_x and x[0] each map to the phenomenon's; elements are indexed from its x[0].
            const size_t target_base = target_off - target->value_offset;
            add(FunctionLink::Kind::interface, s->phenomenon, target_base + target->index_offset,
                l.base + field.index_offset, 4);
            add(FunctionLink::Kind::interface, s->phenomenon, target_base + target->count_offset,
                l.base + field.count_offset, 4);
            add(FunctionLink::Kind::interface, s->phenomenon, target_off, l.offset, field.element().size);
        } else {
            add(FunctionLink::Kind::interface, s->phenomenon, target_off, l.offset, field.size);
        }
        return;
    }

    // A connection: "shader" or "shader.member" (a member of a struct result).
    std::string name = v.text, member;
    const miFunction* source = named_function(name, p.scope);
    if (!source) {
        const size_t dot = name.rfind('.');
        if (dot != std::string::npos) {
            source = named_function(name.substr(0, dot), p.scope);
            if (source) {
                member = name.substr(dot + 1);
                name = name.substr(0, dot);
            }
        }
    }
    if (!source) {
        diags_.error(v.loc, "connection-target",
                     "parameter \"" + pd.name + "\" is connected to \"" + v.text + "\", which is not a defined shader");
        return;
    }
    if (field.is_array()) {
        diags_.error(v.loc, "connection-type",
                     "array parameter \"" + pd.name + "\" cannot be connected to a shader; connect its elements");
        return;
    }
    if (!source->decl) return;  // a fallback without declaration: the parameter stays zero
    const ParamDecl& result = source->decl->result;
    const ParamDecl* out = &result;
    size_t out_offset = 0;
    if (!member.empty()) {
        if (result.type != ParamType::structure) {
            diags_.error(v.loc, "connection-target",
                         "\"" + name + "\" (" + source->decl->name + ") returns " + type_text(result) +
                             ", not a struct with member \"" + member + "\"");
            return;
        }
        const ParamLayout& rl = layout_of(result.members);
        const FieldLayout* m = rl.find(member);
        if (!m) {
            diags_.error(v.loc, "connection-target",
                         "\"" + name + "\" (" + source->decl->name + ") has no result member \"" + member + "\"");
            return;
        }
        out = m->decl;
        out_offset = rl.offset_of(member);
    }
    if (!same_type(*out, pd) && !(out == &result && result.type == ParamType::structure &&
                                  pd.type == ParamType::structure && same_type(result, pd))) {
        diags_.error(v.loc, "connection-type",
                     "parameter \"" + pd.name + "\" of \"" + dname + "\" is " + type_text(pd) + " but \"" + v.text +
                         "\" returns " + type_text(*out));
        return;
    }
    add(FunctionLink::Kind::connection, source, out_offset, l.offset, field.size);
}

// Connections must not loop. Edges: a consumer depends on the shaders its connections name
// (following interface links to what the phenomenon parameter is connected to), and a
// phenomenon instance (or proxy) on its root.
void ShaderRuntime::check_cycles() {
    const size_t n = functions_.size();
    std::vector<std::vector<std::pair<const miFunction*, const FunctionLink*>>> edges(n);
    for (const auto& fp : functions_) {
        const miFunction& f = *fp;
        if (f.root) edges[f.index].push_back({f.root, nullptr});
        for (const FunctionLink& l : f.links) {
            const miFunction* src = l.source;
            const FunctionLink* via = &l;
            // An interface link leads to the phenomenon's own link for that word, if any.
            for (int hops = 0; via->kind == FunctionLink::Kind::interface && hops < 64; ++hops) {
                const size_t w = via->offset / 4;
                if (w >= src->ghost.size() || !src->ghost[w]) {
                    src = nullptr;
                    break;
                }
                via = &src->links[src->ghost[w] - 1u];
                src = via->source;
            }
            if (src && via->kind == FunctionLink::Kind::connection) edges[f.index].push_back({src, &l});
        }
    }
    std::vector<uint8_t> color(n, 0);  // 0 new, 1 on the path, 2 done
    std::vector<std::pair<size_t, size_t>> stack;  // (function, next edge)
    std::vector<size_t> path;
    for (size_t start = 0; start < n; ++start) {
        if (color[start]) continue;
        stack.push_back({start, 0});
        path.push_back(start);
        color[start] = 1;
        while (!stack.empty()) {
            auto& [node, next] = stack.back();
            if (next == edges[node].size()) {
                color[node] = 2;
                stack.pop_back();
                path.pop_back();
                continue;
            }
            const auto& [to, link] = edges[node][next++];
            if (color[to->index] == 1) {
                std::string loop;
                auto it = std::find(path.begin(), path.end(), size_t(to->index));
                for (; it != path.end(); ++it) loop += "\"" + functions_[*it]->instance_name + "\" -> ";
                loop += "\"" + to->instance_name + "\"";
                const miFunction& from = *functions_[node];
                diags_.error(link ? link->loc : from.loc, "connection-cycle", "shader connections form a loop: " + loop);
                return;
            }
            if (color[to->index] == 0) {
                color[to->index] = 1;
                path.push_back(to->index);
                stack.push_back({to->index, 0});
            }
        }
    }
}

// ------------------------------------------------------------------------------------ scene

void ShaderRuntime::load_libraries() {
    Diagnostics local(diags_.files());
    for (const LinkRequest& link : db_.links) libs_.load(link, options_in_.search, local);
    for (const Diagnostic& d : local.all()) {
        if (d.severity == Severity::note) diags_.note(d.location, d.message);
        else report(d.severity == Severity::error && !options_in_.fallback_shaders, d.location, d.id,
                    d.message + (options_in_.fallback_shaders && d.severity == Severity::error
                                     ? " (continuing: its shaders render with fallbacks)"
                                     : ""));
    }
}

void ShaderRuntime::build_lights() {
    for (const Placement& p : scene_.lights) {
        if (!p.instance || !p.item || p.item->kind != ElementKind::light) continue;
        const auto& light = static_cast<const Light&>(*p.item);
        LightInstance li;
        li.tag = p.instance->tag;
        li.light = &light;
        li.placement = &p;
        copy_matrix(p.world_to_local, li.world_to_local);
        copy_matrix(p.local_to_world, li.local_to_world);
        li.origin = to_mi(transform_point(light.origin, p.local_to_world));
        li.direction = normalized(to_mi(transform_vector(light.direction, p.local_to_world)));
        li.area_u = to_mi(transform_vector(light.area_u, p.local_to_world));
        li.area_v = to_mi(transform_vector(light.area_v, p.local_to_world));
        // A radius scales with the placement's mean axis scale.
        const Vec3 sx = transform_vector({1, 0, 0}, p.local_to_world), sy = transform_vector({0, 1, 0}, p.local_to_world),
                   sz = transform_vector({0, 0, 1}, p.local_to_world);
        auto len = [](const Vec3& v) { return std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z); };
        li.area_radius = static_cast<float>(light.area_radius * (len(sx) + len(sy) + len(sz)) / 3);
        if (light.area != AreaShape::none) {
            // `samples nu [nv]`; mental ray's default when omitted is taken as 3 x 3 [assumed].
            li.samples_u = light.area_samples.size() > 0 ? int(std::clamp<int64_t>(light.area_samples[0], 1, 1024)) : 3;
            li.samples_v = light.area_samples.size() > 1 ? int(std::clamp<int64_t>(light.area_samples[1], 1, 1024))
                                                         : (light.area_samples.empty() ? 3 : 1);
        }
        if (light.area == AreaShape::object && !build_object_light(light, li)) continue;
        auto it = light_shaders_.find(&light);
        if (it == light_shaders_.end())
            it = light_shaders_.emplace(&light, build_list(light.shaders, light.name, nullptr, 0)).first;
        li.shader = it->second;
        lights_.push_back(li);
        if (li.tag >= tags_.size()) tags_.resize(li.tag + 1);
        tags_[li.tag] = {TagKind::light, static_cast<uint32_t>(lights_.size() - 1)};
        global_lights_.push_back(li.tag);
    }
    // A light element's own tag answers as its first placement (mi1 scenes name lights directly).
    for (size_t i = 0; i < lights_.size(); ++i) {
        const miTag t = lights_[i].light->tag;
        if (t < tags_.size() && tags_[t].kind == TagKind::element) tags_[t] = {TagKind::light, static_cast<uint32_t>(i)};
    }
}

// An object light emits from the surface of an object instance of the job (named by the light;
// an object's own name is accepted when it is placed once), placed where that instance puts it:
// its polygon groups and trilists become world-space triangles, sampled in proportion to area.
bool ShaderRuntime::build_object_light(const Light& light, LightInstance& li) {
    const Placement* found = nullptr;
    int by_object_name = 0;
    for (const Placement& p : scene_.objects) {
        if (!p.item || p.item->kind != ElementKind::object) continue;
        if (!p.path.empty() && p.path.back() == light.area_object) {
            found = &p;
            break;
        }
        if (p.item->name == light.area_object && by_object_name++ == 0) found = &p;
    }
    if (!found || by_object_name > 1) {
        report(true, light.loc, "object-light",
               "light \"" + light.name + "\": the object light's shape \"" + light.area_object + "\" is " +
                   (found ? "an object placed more than once; name one of its instances"
                          : "not an object instance of this render job"));
        return false;
    }
    const auto& object = static_cast<const Object&>(*found->item);
    auto world = [&](const Vec3f& v) { return to_mi(transform_point({v.x, v.y, v.z}, found->local_to_world)); };
    GroupTriangulator triangulator;
    std::vector<GroupTriangle> triangles;
    for (const Group& g : object.groups) {
        triangles.clear();
        triangulator.triangulate(g, triangles);
        const uint32_t s = g.layout.stride();
        for (const GroupTriangle& t : triangles)
            for (uint32_t v : t.vertex) li.object_triangles.push_back(world(g.vectors[g.vertices[size_t(v) * s]]));
    }
    for (const TriList& t : object.trilists) {
        const uint32_t per_triangle = object.tagged ? 4 : 3, skip = per_triangle - 3, fpv = t.floats_per_vertex;
        if (fpv < 3) continue;
        const size_t nv = std::min<size_t>(t.vertex_count, t.vertex_data.size() / fpv);
        const size_t nt = std::min<size_t>(t.triangle_count, t.triangles.size() / per_triangle);
        for (size_t i = 0; i < nt; ++i) {
            Vec3f c[3];
            bool ok = true;
            for (uint32_t k = 0; k < 3 && ok; ++k) {
                const uint32_t v = t.triangles[i * per_triangle + skip + k];
                ok = v < nv;
                if (ok) c[k] = {t.vertex_data[size_t(v) * fpv], t.vertex_data[size_t(v) * fpv + 1], t.vertex_data[size_t(v) * fpv + 2]};
            }
            if (!ok || !has_area(c[0], c[1], c[2])) continue;
            for (const Vec3f& v : c) li.object_triangles.push_back(world(v));
        }
    }
    double sum = 0;
    for (size_t i = 0; i + 2 < li.object_triangles.size(); i += 3) {
        const miVector& a = li.object_triangles[i];
        const miVector& b = li.object_triangles[i + 1];
        const miVector& c = li.object_triangles[i + 2];
        const double ux = double(b.x) - a.x, uy = double(b.y) - a.y, uz = double(b.z) - a.z;
        const double vx = double(c.x) - a.x, vy = double(c.y) - a.y, vz = double(c.z) - a.z;
        const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
        sum += 0.5 * std::sqrt(nx * nx + ny * ny + nz * nz);
        li.object_area_sum.push_back(float(sum));
    }
    if (!(sum > 0)) {
        report(true, light.loc, "object-light",
               "light \"" + light.name + "\": the object light's shape \"" + light.area_object +
                   "\" has no polygon geometry with area to emit from");
        return false;
    }
    return true;
}

void ShaderRuntime::build_camera_and_options() {
    if (const Camera* c = scene_.camera) {
        camera_.orthographic = c->orthographic ? miTRUE : miFALSE;
        camera_.focal = static_cast<miScalar>(c->focal);
        camera_.aperture = static_cast<miScalar>(c->aperture);
        camera_.aspect = static_cast<miScalar>(c->effective_aspect());
        camera_.clip = {static_cast<miScalar>(c->clip_near), static_cast<miScalar>(c->clip_far)};
        camera_.x_resolution = static_cast<int>(c->xres);
        camera_.y_resolution = static_cast<int>(c->yres);
        if (c->window) {
            const auto& w = *c->window;
            camera_.window = {int(w[0]), int(w[1]), int(w[2]), int(w[3])};
        } else {
            camera_.window = {0, 0, camera_.x_resolution, camera_.y_resolution};
        }
        camera_.frame = static_cast<int>(c->frame.value_or(0));
        camera_.frame_time = static_cast<miScalar>(c->frame_time);
        camera_.frame_field = static_cast<int>(c->field);
        camera_.x_offset = static_cast<miScalar>(c->offset_x);
        camera_.y_offset = static_cast<miScalar>(c->offset_y);
        if (c->dof) {
            camera_.focus = static_cast<miScalar>((*c->dof)[0]);
            camera_.radius = static_cast<miScalar>((*c->dof)[1]);
        }
        lens_ = build_list(c->lens, c->name + " lens", nullptr, 0);
        camera_slots_.slots[size_t(MaterialSlot::volume)] = build_list(c->volume, c->name + " volume", nullptr, 0);
        camera_slots_.slots[size_t(MaterialSlot::environment)] =
            build_list(c->environment, c->name + " environment", nullptr, 0);
        camera_.lens = lens_ ? lens_->tag : 0;
        for (const Output& o : c->outputs)
            if (o.is_shader) output_shaders_.push_back(build_list(ShaderList{o.shader}, c->name + " output", nullptr, 0));
        for (const miFunction* f : output_shaders_)
            if (f && !camera_.output) camera_.output = f->tag;
        camera_.volume = camera_slots_.slot(MaterialSlot::volume) ? camera_slots_.slot(MaterialSlot::volume)->tag : 0;
        camera_.environment =
            camera_slots_.slot(MaterialSlot::environment) ? camera_slots_.slot(MaterialSlot::environment)->tag : 0;
    }
    copy_matrix(scene_.camera_placement.world_to_local, world_to_camera_);
    copy_matrix(scene_.camera_placement.local_to_world, camera_to_world_);
    camera_instance_ = scene_.camera_placement.instance ? scene_.camera_placement.instance->tag : 0;

    const Options* o = scene_.options;
    // trace depth r [t [sum]]: one value gives sum 2r, two give r + t; the struct default is 1 1 1.
    if (const Setting* td = find_setting(o, "trace depth")) {
        const double r = setting_number(td, 0, 1), t = setting_number(td, 1, r);
        const double sum = td->args.size() >= 3 ? setting_number(td, 2, r + t) : (td->args.size() == 1 ? 2 * r : r + t);
        options_.reflection_depth = int(r);
        options_.refraction_depth = int(t);
        options_.trace_depth = int(sum);
    } else {
        options_.reflection_depth = options_.refraction_depth = options_.trace_depth = 1;
    }
    options_.shadow = 1;
    if (const Setting* sh = find_setting(o, "shadow"); sh && !sh->args.empty()) {
        const Value& a = sh->args[0];
        const std::string w = a.kind == ValueKind::string ? a.text : (a.kind == ValueKind::boolean ? (a.boolean ? "on" : "off") : "");
        // mi1 views: `shadow sort on|off`, `shadow segments on|off` (off: plain shadows).
        const bool second_off = sh->args.size() >= 2 &&
                                ((sh->args[1].kind == ValueKind::boolean && !sh->args[1].boolean) ||
                                 (sh->args[1].kind == ValueKind::string && sh->args[1].text == "off"));
        if (w == "off" || w == "false") options_.shadow = 0;
        else if (w == "sort" && !second_off) options_.shadow = 'l';
        else if (w == "segments" && !second_off) options_.shadow = 's';
    }
    options_.render_space = 'w';  // mirage shades in world space (mi1: the frame's camera space)
    options_.luminance_weight = {0.299f, 0.587f, 0.114f, 0};
    options_.gamma = 1;
}

bool ShaderRuntime::build() {
    const uint32_t errors_before = diags_.error_count();
    tags_.assign(db_.tag_limit(), TagEntry{});
    for (Tag t = 1; t < db_.tag_limit(); ++t)
        if (db_.by_tag(t)) tags_[t] = {TagKind::element, t};
    load_libraries();
    for (const Placement& p : scene_.objects)
        if (p.instance) instance_placements_[p.instance->tag] = &p;
    for (const Placement& p : scene_.lights)
        if (p.instance) instance_placements_[p.instance->tag] = &p;
    if (scene_.camera_placement.instance) instance_placements_[scene_.camera_placement.instance->tag] = &scene_.camera_placement;
    for (const auto& [tag, p] : instance_placements_) {
        InstanceMatrices& m = instance_matrices_[tag];
        copy_matrix(p->world_to_local, m.world_to_local);
        copy_matrix(p->local_to_world, m.local_to_world);
    }

    const std::vector<const Element*> elements = db_.elements();
    // Named shaders first: everything else may refer to them.
    for (const Element* e : elements)
        if (e->kind == ElementKind::shader) {
            const auto& ns = static_cast<const NamedShader&>(*e);
            // A named shader that only references another is that shader.
            if (ns.calls.size() == 1 && ns.calls[0].is_reference()) continue;
            named_shaders_[e] = build_list(ns.calls, ns.name, nullptr, 0, e->tag);
        }
    for (const Element* e : elements)
        if (e->kind == ElementKind::shader && !named_shaders_.count(e)) {
            const auto& ns = static_cast<const NamedShader&>(*e);
            if (const miFunction* target = named_function(ns.calls[0].reference, nullptr)) {
                named_shaders_[e] = target;
                tags_[e->tag] = {TagKind::function, target->index};
            }
        }
    for (const Element* e : elements) {
        if (e->kind == ElementKind::material) {
            const auto& m = static_cast<const Material&>(*e);
            MaterialShaders ms;
            ms.tag = m.tag;
            ms.material = &m;
            for (size_t s = 0; s < ms.slots.size(); ++s)
                ms.slots[s] = build_list(m.slots[s], m.name, nullptr, 0);
            materials_.push_back(ms);
            tags_[m.tag] = {TagKind::material, static_cast<uint32_t>(materials_.size() - 1)};
        } else if (e->kind == ElementKind::texture) {
            const auto& t = static_cast<const Texture&>(*e);
            TextureEntry te;
            te.tag = t.tag;
            te.texture = &t;
            if (t.source == Texture::Source::shader) te.shader = build_list(t.shaders, t.name, nullptr, 0);
            else if (options_in_.textures)
                te.image = options_in_.textures->prepare(t, options_in_.search.scene_dir,
                                                         profile_colour_space(db_, t.colorprofile));
            textures_.push_back(te);
            tags_[t.tag] = {TagKind::texture, static_cast<uint32_t>(textures_.size() - 1)};
        }
    }
    build_lights();
    // Object instances' light lists (light linking) as tags of light instances.
    for (const Placement& p : scene_.objects) {
        if (!p.instance || !p.lights) continue;
        std::vector<miTag> named;
        for (const std::string& n : p.lights->lights)
            if (miTag t = resolve_name(n, ParamType::light, nullptr); light(t)) named.push_back(light(t)->tag);
        std::vector<miTag>& out = instance_lights_[p.instance->tag];
        if (p.lights->exclusive) {
            for (miTag t : global_lights_)
                if (std::find(named.begin(), named.end(), t) == named.end()) out.push_back(t);
        } else {
            out = std::move(named);
        }
    }
    build_camera_and_options();
    wire_links();
    if (diags_.error_count() == errors_before) check_cycles();
    return diags_.error_count() == errors_before;
}

}  // namespace mirage

// Lights, materials, textures, instances, instgroups, profiles and assemblies.
#include <algorithm>
#include <cmath>

#include "parser/parser.h"

namespace mirage {


std::array<double, 6> Parser::box6() {
    std::array<double, 6> b{};
    for (auto& v : b) v = number("six numbers: the box's minimum and maximum corners");
    return b;
}

void Parser::light(bool incremental) {
    auto l = start<Light>(ElementKind::light, incremental, "a light name");
    bool seen_shader = false;
    auto samples = [&] {
        std::vector<int64_t> s;
        while (s.size() < 5 && at(Tok::integer)) s.push_back(integer("a sample count"));
        if (s.size() == 4) fail_here("a fifth sample count (area light samples take 1, 2, 3 or 5 integers)");
        return s;
    };
    while (!at_symbol("end")) {
        if (at_function()) {
            if (!seen_shader) l->shaders.clear();
            seen_shader = true;
            l->shaders.push_back(function());
            continue;
        }
        const Token t = peek();
        if (t.kind != Tok::symbol) fail_here("a light shader, a light statement or 'end light'");
        std::string_view w = t.text();
        take();
        if (w == "emitter") {
            l->emitter = function_list();
        } else if (w == "hardware") {
            l->hardware = function_list();
        } else if (w == "origin") {
            l->origin = vec3("the light origin (x y z)");
            l->has_origin = true;
        } else if (w == "direction") {
            Token d = peek();
            Vec3 v = vec3("the light direction (x y z)");
            double len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
            if (len == 0) {
                diags_.error(d.loc, "bad-value", "light direction is the zero vector");
            } else {
                v = {v.x / len, v.y / len, v.z / len};
            }
            l->direction = v;
            l->has_direction = true;
        } else if (w == "spread") {
            Token s = peek();
            l->spread = number("the spread (cosine of the cone half-angle)");
            if (l->spread < -1 || l->spread > 1)
                diags_.error(s.loc, "bad-value", "spread is the cosine of the cone angle and must be in -1..1, found " + describe(s));
            l->has_spread = true;
        } else if (w == "rectangle" || w == "disc" || w == "sphere" || w == "cylinder" || w == "object" || w == "user") {
            // A bare shape keyword (no data) switches the area light off.
            if (w != "user" && w != "object" && !at_number()) {
                l->area = AreaShape::none;
                continue;
            }
            if (w == "rectangle") {
                l->area = AreaShape::rectangle;
                l->area_u = vec3("the rectangle's first edge (x y z)");
                l->area_v = vec3("the rectangle's second edge (x y z)");
            } else if (w == "disc") {
                l->area = AreaShape::disc;
                l->area_u = vec3("the disc normal (x y z)");
                l->area_radius = number("the disc radius");
            } else if (w == "sphere") {
                l->area = AreaShape::sphere;
                l->area_radius = number("the sphere radius");
            } else if (w == "cylinder") {
                l->area = AreaShape::cylinder;
                l->area_u = vec3("the cylinder axis (x y z)");
                l->area_radius = number("the cylinder radius");
            } else if (w == "object") {
                if (!at(Tok::string)) {
                    l->area = AreaShape::none;
                    continue;
                }
                l->area = AreaShape::object;
                l->area_object = ref(name("an object instance name"));
            } else {
                l->area = AreaShape::user;
            }
            l->area_samples = samples();
        } else if (w == "energy") {
            if (accept_symbol("spectrum")) {
                l->energy_spectrum = name("a spectrum name");
            } else {
                if (accept_symbol("colorprofile")) name("a colour profile name");
                std::array<double, 3> e{};
                for (auto& v : e) v = number("the energy (r g b)");
                l->energy = e;
            }
        } else if (w == "exponent") {
            l->exponent = number("the energy exponent");
        } else if (w == "caustic" || w == "globillum") {
            expect_symbol("photons");
            auto& v = w == "caustic" ? l->caustic_photons : l->globillum_photons;
            v.clear();
            v.push_back(integer("the number of photons to store"));
            if (at(Tok::integer)) v.push_back(integer("the number of photons to emit"));
        } else if (w == "photons") {
            expect_symbol("only");
            l->photons_only = boolean("on or off");
        } else if (w == "shadowmap") {
            std::string key = "shadowmap";
            const Token n = peek();
            static const char* subs[] = {"detail", "merge", "trace", "resolution", "softness", "samples", "filter",
                                         "accuracy", "bias", "window", "camera", "file", "color", "alpha"};
            for (const char* s : subs)
                if (n.is_symbol(s)) {
                    key += " " + std::string(s);
                    take();
                    break;
                }
            if (key == "shadowmap detail" && accept_symbol("samples")) key += " samples";
            Setting s = setting_of(key, t.loc);
            setting_args(s, {"box", "triangle", "gauss", "mitchell", "lanczos"});
            auto it = find_setting(l->shadowmap, key);
            if (it != l->shadowmap.end()) *it = std::move(s);
            else l->shadowmap.push_back(std::move(s));
        } else if (w == "lightprofile") {
            l->lightprofile = ref(name("a light profile name"));
        } else if (w == "visible") {
            l->visible = optional_boolean(true);
        } else if (w == "tag") {
            l->label = integer("a label number");
        } else if (w == "data") {
            if (accept_symbol("null")) l->data.clear();
            else l->data = ref(name("a data name"));
        } else if (w == "attribute") {
            l->attributes.push_back(attribute());
        } else {
            fail(t, "a light statement (a shader, origin, direction, spread, rectangle, disc, sphere, energy, "
                    "shadowmap, ...) or 'end light'");
        }
    }
    expect_end("light");
    current_block_.clear();
    insert(std::move(l));
}

void Parser::material(bool incremental) {
    auto m = start<Material>(ElementKind::material, incremental, "a material name");
    std::array<bool, static_cast<size_t>(MaterialSlot::count)> seen{};
    while (!at_symbol("end")) {
        if (at_function()) {
            shader_list_statement(m->slot(MaterialSlot::material), seen[0]);
            continue;
        }
        const Token t = peek();
        if (t.kind != Tok::symbol) fail_here("a material shader, a material slot or 'end material'");
        if (accept_symbol("opaque")) {
            m->opaque = true;
            continue;
        }
        if (accept_symbol("nocontour")) {
            m->nocontour = true;
            continue;
        }
        if (accept_symbol("attribute")) {
            m->attributes.push_back(attribute());
            continue;
        }
        bool found = false;
        for (size_t i = 1; i < static_cast<size_t>(MaterialSlot::count); ++i) {
            if (t.text() == material_slot_name(static_cast<MaterialSlot>(i))) {
                take();
                shader_list_statement(m->slots[i], seen[i]);
                found = true;
                break;
            }
        }
        if (!found)
            fail(t, "a material slot (displace, shadow, volume, environment, contour, photon, photonvol, "
                    "lightmap, hardware, bsdf) or 'end material'");
    }
    expect_end("material");
    current_block_.clear();
    insert(std::move(m));
}

void Parser::texture(bool incremental) {
    auto tex = std::make_unique<Texture>();
    current_block_.clear();
    tex->loc = peek().loc;
    for (;;) {
        if (accept_symbol("local")) tex->local = true;
        else if (accept_symbol("writable")) tex->writable = true;
        else if (accept_symbol("filter")) {
            tex->filter = true;
            if (at_number()) tex->filter_scale = number("a filter scale");
        } else break;
    }
    if (accept_symbol("color") || accept_symbol("colour")) tex->type = Texture::Type::color;
    else if (accept_symbol("scalar")) tex->type = Texture::Type::scalar;
    else if (accept_symbol("vector")) tex->type = Texture::Type::vector;
    else fail_here("'color', 'scalar' or 'vector' before 'texture'");
    expect_symbol("texture");
    Token nt = peek();
    tex->name = scoped(name("a texture name"));
    tex->loc = nt.loc;
    if (incremental && !db_.find_as<Texture>(tex->name, ElementKind::texture))
        diags_.error(nt.loc, "undefined-element", "incremental change of texture \"" + tex->name + "\", which is not defined");
    if (accept_symbol("colorprofile")) tex->colorprofile = name("a colour profile name");
    auto size = [&] {
        expect(Tok::lbracket, "'['");
        while (at(Tok::integer) && tex->size.size() < 3) {
            Token s = peek();
            int64_t v = integer("a texture size");
            if (v <= 0 || v > (1 << 20)) diags_.error(s.loc, "bad-value", "texture size must be 1..1048576, found " + describe(s));
            tex->size.push_back(v);
        }
        if (tex->size.size() < 2) fail_here("the texture width and height");
        expect(Tok::rbracket, "']' after the texture size");
    };
    if (at(Tok::lbracket)) {
        // Verbatim pixel bytes.
        size();
        tex->source = Texture::Source::bytes;
        if (!at(Tok::bytes)) fail_here("the texture's pixel bytes ('0a1b...')");
        while (at(Tok::bytes)) append_hex(tex->bytes, take());
    } else if (at_function()) {
        tex->source = Texture::Source::shader;
        tex->shaders = function_list();
    } else if (at(Tok::string)) {
        tex->source = Texture::Source::file;
        tex->file = unescape(take());
        if (at(Tok::string)) {
            tex->file_type = unescape(take());
            if (at(Tok::string)) tex->file_extension = unescape(take());
            size();
        } else if (at(Tok::lbracket)) {
            size();
        }
    } else {
        fail_here("the texture data: a file name, a shader, or '[' width height ']' and bytes");
    }
    if (tex->filter && tex->source == Texture::Source::shader)
        diags_.warning(tex->loc, "filter-ignored", "'filter' has no effect on procedural texture \"" + tex->name + "\"");
    insert(std::move(tex));
}

LightList Parser::light_list() {
    LightList l;
    if (at_symbol("exclusive") || (at(Tok::string) && peek().text() == "exclusive")) {
        take();
        l.exclusive = true;
    }
    expect(Tok::lbracket, "'[' and a list of light instance names");
    while (!accept(Tok::rbracket)) {
        l.lights.push_back(ref(name("a light instance name")));
        accept(Tok::comma);
    }
    return l;
}

void Parser::instance(bool incremental) {
    auto in = start<Instance>(ElementKind::instance, incremental, "an instance name");
    static const char* keywords[] = {"geometry", "visible", "shadow", "shadowmap", "trace", "select", "hardware",
                                     "reflection", "refraction", "transparency", "caustic", "globillum",
                                     "finalgather", "face", "shading", "hide", "transform", "motion", "light",
                                     "material", "override", "approximate", "tag", "data", "attribute"};
    auto is_keyword = [&](const Token& t) {
        for (const char* k : keywords)
            if (t.is_symbol(k)) return true;
        return is_reserved(t.text());
    };
    if (at(Tok::string)) in->item = ref(unescape(take()));
    else if (at(Tok::symbol) && !is_keyword(peek())) in->item = ref(std::string(take().text()));
    bool override_next = false;
    // Boolean tri-state: on = 2, off = 1. Mode tri-state (4 bits): bits 0-1 force cast/receive
    // on, bits 2-3 force them off; an integer is that 4-bit value as written (0 = inherit).
    // `shadow off` means "casts no shadow, still receives", as on objects: force cast off (4) and
    // receive on (2). `caustic|globillum|finalgather off` switches both off (12).
    auto tri_bool = [&](uint8_t& f) { f = boolean("on or off") ? 2 : 1; };
    auto tri_mode = [&](uint8_t& f, bool optional, uint8_t off) {
        if (at(Tok::integer)) {
            Token m = peek();
            int64_t v = integer("a mode (0..15)");
            if (v < 0 || v > 15)
                diags_.error(m.loc, "bad-value", "instance mode must be 0..15 (bits 0-1 force on, 2-3 force off), found " + describe(m));
            f = static_cast<uint8_t>(v & 15);
        } else if (at_boolean() || !optional) {
            f = boolean("on, off or a mode (0..15)") ? 3 : off;
        } else {
            f = 3;
        }
    };
    while (!at_symbol("end")) {
        if (at(Tok::lparen)) {
            in->params = parameter_list();
            continue;
        }
        const Token t = peek();
        if (t.kind != Tok::symbol) fail_here("an instance statement (transform, material, visible, ...) or 'end instance'");
        std::string_view w = t.text();
        take();
        if (w == "geometry") in->geometry = function_list();
        else if (w == "visible") tri_bool(in->flags.visible);
        else if (w == "shadowmap") tri_bool(in->flags.shadowmap);
        else if (w == "trace") tri_bool(in->flags.trace);
        else if (w == "select") tri_bool(in->flags.select);
        else if (w == "hardware") {
            if (at_boolean()) tri_bool(in->flags.hardware);
            else in->flags.hardware = 2;
        } else if (w == "shadow") tri_mode(in->flags.shadow, false, 6);
        else if (w == "reflection") tri_mode(in->flags.reflection, false, 6);
        else if (w == "refraction") tri_mode(in->flags.refraction, false, 6);
        else if (w == "transparency") tri_mode(in->flags.transparency, false, 6);
        else if (w == "caustic") tri_mode(in->flags.caustic, true, 12);
        else if (w == "globillum") tri_mode(in->flags.globillum, true, 12);
        else if (w == "finalgather") tri_mode(in->flags.finalgather, true, 12);
        else if (w == "face") {
            if (accept_symbol("front")) in->flags.face = 'f';
            else if (accept_symbol("back")) in->flags.face = 'b';
            else if (accept_symbol("both")) in->flags.face = 'a';
            else fail_here("front, back or both");
        } else if (w == "shading") {
            expect_symbol("samples");
            in->shading_samples = number("a shading sample count");
        } else if (w == "hide") {
            in->hide = optional_boolean(true);
        } else if (w == "transform") {
            if (at_function()) {
                in->transform_shader = function_list();
            } else if (at_number()) {
                in->transform = matrix("16 numbers of the world-to-object matrix");
                in->transform_given = true;
            } else {
                in->transform = Matrix4::identity();
                in->transform_given = false;
            }
        } else if (w == "motion") {
            if (accept_symbol("off")) {
                in->motion_off = true;
                in->motion_transform.reset();
            } else {
                expect_symbol("transform");
                in->motion_off = false;
                if (at_number()) in->motion_transform = matrix("16 numbers of the motion matrix");
                else in->motion_transform.reset();
            }
        } else if (w == "light") {
            if (accept_symbol("shadow")) in->shadow_lights = light_list();
            else in->lights = light_list();
        } else if (w == "material") {
            in->materials.clear();
            in->material_array = false;
            in->material_override = override_next;
            override_next = false;
            if (accept(Tok::lbracket)) {
                in->material_array = true;
                while (!accept(Tok::rbracket)) {
                    in->materials.push_back(ref(name("a material name")));
                    if (!accept(Tok::comma) && !at(Tok::rbracket) && !at(Tok::string))
                        fail_here("',' or ']' in the material list");
                }
            } else if (at(Tok::string)) {
                in->materials.push_back(ref(unescape(take())));
            } else if (at(Tok::symbol) && !is_keyword(peek())) {
                in->materials.push_back(ref(std::string(take().text())));
            }
        } else if (w == "override") {
            override_next = true;
        } else if (w == "approximate") {
            in->approx_override = override_next;
            override_next = false;
            in->approximations.clear();
            if (accept(Tok::lbracket)) {
                while (!accept(Tok::rbracket)) {
                    in->approximations.push_back(approximation(true));
                    accept(Tok::comma);
                }
            }
        } else if (w == "tag") {
            in->label = integer("a label number");
        } else if (w == "data") {
            if (accept_symbol("null")) in->data.clear();
            else in->data = ref(name("a data name"));
        } else if (w == "attribute") {
            in->attributes.push_back(attribute());
        } else {
            fail(t, "an instance statement (transform, material, visible, shadow, light, hide, ...) or 'end instance'");
        }
    }
    if (in->item.empty() && in->geometry.empty())
        diags_.error(in->loc, "syntax", "instance \"" + in->name + "\" names no element and has no geometry shader");
    expect_end("instance");
    current_block_.clear();
    insert(std::move(in));
}

void Parser::instgroup(bool incremental) {
    auto g = start<InstGroup>(ElementKind::instgroup, incremental, "an instgroup name");
    g->members.clear();  // an incremental instgroup replaces its member list
    while (!at_symbol("end")) {
        if (at(Tok::string) || (at(Tok::symbol) && !is_reserved(peek().text()) && !at_symbol("merge") &&
                                 !at_symbol("tag") && !at_symbol("data") && !at_symbol("attribute"))) {
            g->members.push_back(ref(name("an instance name")));
            continue;
        }
        if (accept_symbol("merge")) g->merge = number("a merge distance");
        else if (accept_symbol("tag")) g->label = integer("a label number");
        else if (accept_symbol("data")) {
            if (accept_symbol("null")) g->data.clear();
            else g->data = ref(name("a data name"));
        } else if (accept_symbol("attribute")) g->attributes.push_back(attribute());
        else fail_here("an instance name in quotes or 'end instgroup'");
    }
    expect_end("instgroup");
    current_block_.clear();
    insert(std::move(g));
}

void Parser::profile(ElementKind kind, bool incremental) {
    const char* kw = element_kind_name(kind);
    auto p = std::make_unique<Profile>(kind);
    take();
    current_block_ = kw;
    Token nt = peek();
    p->name = scoped(name("a name"));
    p->loc = nt.loc;
    if (incremental) {
        if (auto* old = db_.find_as<Profile>(p->name, kind)) *p = *old;
    }
    while (!at_symbol("end")) {
        const Token t = peek();
        if (t.is_number() && kind == ElementKind::spectrum) {
            // wavelength value pairs
            Setting s = setting_of("sample", t.loc);
            s.args.push_back(number_arg("a wavelength"));
            s.args.push_back(number_arg("the value at this wavelength"));
            p->settings.push_back(std::move(s));
            continue;
        }
        if (t.kind != Tok::symbol) fail_here(std::string("a ") + kw + " statement or 'end " + kw + "'");
        take();
        std::string key(t.text());
        if (key == "color" && accept_symbol("space")) key = "color space";
        Setting s = setting_of(key, t.loc);
        setting_args(s, {"ies", "eulumdat", "on", "off"});
        p->settings.push_back(std::move(s));
    }
    expect_end(kw);
    current_block_.clear();
    insert(std::move(p));
}

void Parser::assembly(bool incremental) {
    auto a = start<Assembly>(ElementKind::assembly, incremental, "an assembly name");
    while (!at_symbol("end")) {
        if (accept_symbol("box")) {
            if (at_number()) a->box = box6();
        } else if (accept_symbol("motion")) {
            expect_symbol("box");
            if (at_number()) a->motion_box = box6();
        } else if (accept_symbol("file")) {
            a->file = name("the assembly file name");
        } else {
            fail_here("box, motion box, file or 'end assembly'");
        }
    }
    expect_end("assembly");
    current_block_.clear();
    insert(std::move(a));
}

}  // namespace mirage

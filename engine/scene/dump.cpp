#include "dump.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>

namespace mirage {

namespace {

std::string num(double v) {
    if (v == 0) return "0";  // also folds -0
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}
std::string numf(float v) {
    if (v == 0) return "0";
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}
std::string quote(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') o += '\\';
        o += c;
    }
    return o + "\"";
}

struct Dumper {
    std::ostream& os;

    std::string value(const Value& v) const {
        switch (v.kind) {
            case ValueKind::null: return "null";
            case ValueKind::boolean: return v.boolean ? "on" : "off";
            case ValueKind::number: {
                std::string s;
                for (size_t i = 0; i < v.numbers.size(); ++i) s += (i ? " " : "") + num(v.numbers[i]);
                return s;
            }
            case ValueKind::string: return v.bare ? v.text : quote(v.text);
            case ValueKind::connection: return "= " + quote(v.text);
            case ValueKind::interface: return "= interface " + quote(v.text);
            case ValueKind::array: {
                std::string s = "[";
                for (size_t i = 0; i < v.elements.size(); ++i) s += (i ? ", " : "") + value(v.elements[i]);
                return s + "]";
            }
            case ValueKind::structure: {
                std::string s = "{";
                for (size_t i = 0; i < v.fields.size(); ++i) s += (i ? ", " : "") + param(v.fields[i]);
                return s + "}";
            }
        }
        return "?";
    }
    std::string param(const Parameter& p) const {
        std::string s = quote(p.name);
        if (!p.colorprofile.empty()) s += " colorprofile " + quote(p.colorprofile);
        return s + " " + value(p.value);
    }
    std::string call(const ShaderCall& c) const {
        if (c.is_reference()) return "= " + quote(c.reference);
        std::string s = quote(c.declaration) + " (";
        for (size_t i = 0; i < c.params.size(); ++i) s += (i ? ", " : "") + param(c.params[i]);
        return s + ")";
    }
    std::string list(const ShaderList& l) const {
        std::string s;
        for (size_t i = 0; i < l.size(); ++i) s += (i ? " " : "") + call(l[i]);
        return s;
    }
    std::string setting(const Setting& s) const {
        std::string o = s.key;
        for (const auto& a : s.args) o += " " + value(a);
        return o;
    }
    std::string matrix(const Matrix4& m) const {
        std::string s;
        for (int r = 0; r < 4; ++r) {
            s += r ? "  " : "";
            for (int c = 0; c < 4; ++c) s += (c ? " " : "") + num(m(r, c));
        }
        return s;
    }
    // Computed matrices (products, inverses) print with 12 significant digits, so the text does
    // not depend on the last bits of the arithmetic.
    static std::string derived(const Matrix4& m) {
        std::string s;
        char buf[32];
        for (int r = 0; r < 4; ++r) {
            s += r ? "  " : "";
            for (int c = 0; c < 4; ++c) {
                double v = m(r, c);
                if (std::fabs(v) < 1e-12) v = 0;
                std::snprintf(buf, sizeof buf, "%.12g", v);
                s += (c ? " " : "") + std::string(buf);
            }
        }
        return s;
    }
    std::string vec(const Vec3& v) const { return num(v.x) + " " + num(v.y) + " " + num(v.z); }
    template <class V> std::string ints(const V& v) const {
        std::string s;
        for (size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + std::to_string(v[i]);
        return s;
    }
    std::string nums(const std::vector<double>& v) const {
        std::string s;
        for (size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + num(v[i]);
        return s;
    }
    void attributes(const Element& e) const {
        for (const auto& a : e.attributes)
            os << "  attribute " << (a.override_ ? "override " : "") << a.type << " " << quote(a.name) << " "
               << value(a.value) << "\n";
    }

    void param_decl(const ParamDecl& p, int indent) const {
        std::string pad(static_cast<size_t>(indent), ' ');
        if (p.type == ParamType::array) {
            os << pad << "array\n";
            param_decl(p.members.at(0), indent + 2);
            return;
        }
        os << pad << param_type_name(p.type) << " " << quote(p.name);
        if (p.has_default) os << " default " << value(p.default_value);
        os << "\n";
        for (const auto& m : p.members) param_decl(m, indent + 2);
    }

    void declaration(const Declaration& d) const {
        static const char* kinds[] = {"shader", "phenomenon", "data"};
        os << "declare " << kinds[static_cast<int>(d.kind)] << " " << quote(d.name);
        if (d.old_style) os << " (old style)";
        os << "\n  result " << param_type_name(d.result.type) << "\n";
        for (const auto& m : d.result.members) param_decl(m, 4);
        for (const auto& p : d.params) param_decl(p, 2);
        if (d.version) os << "  version " << d.version << "\n";
        if (!d.apply.empty()) {
            os << "  apply";
            for (const auto& a : d.apply) os << " " << a;
            os << "\n";
        }
        for (const auto& r : d.requirements) os << "  " << setting(r) << "\n";
        if (d.kind == Declaration::Kind::phenomenon) {
            for (const auto& e : d.body.elements) {
                // Inner elements print like top-level ones, indented under the declaration.
                std::ostringstream inner;
                Dumper{inner}.element(*e);
                std::string text = inner.str();
                size_t start = 0;
                bool first = true;
                while (start < text.size()) {
                    size_t nl = text.find('\n', start);
                    os << (first ? "  inner " : "    ") << text.substr(start, nl - start) << "\n";
                    first = false;
                    start = nl + 1;
                }
            }
            if (!d.body.root_kind.empty())
                os << "  root " << d.body.root_kind << " "
                   << (d.body.root_kind == "shader" ? list(d.body.root) : quote(d.body.root_name)) << "\n";
            for (const auto& [k, l] : d.body.lists) os << "  " << k << " " << list(l) << "\n";
        }
        os << "end declare\n";
    }

    void group(const Group& g) const {
        os << "  group" << (g.name.empty() ? "" : " " + quote(g.name));
        if (g.has_merge) os << " merge " << num(g.merge);
        os << "\n";
        os << "    vectors " << g.vectors.size() << "\n";
        for (size_t i = 0; i < g.vectors.size(); ++i)
            os << "      " << i << ": " << numf(g.vectors[i].x) << " " << numf(g.vectors[i].y) << " "
               << numf(g.vectors[i].z) << "\n";
        const VertexLayout& L = g.layout;
        os << "    vertices " << g.vertex_count() << " layout v";
        if (L.normal) os << " n";
        if (L.deriv) os << " d" << int(L.deriv);
        if (L.tex) os << " t" << int(L.tex) << (L.tex_bump ? "+bump" : "");
        if (L.motion) os << " m" << int(L.motion);
        if (L.user) os << " u" << int(L.user);
        os << "\n";
        const uint32_t stride = L.stride();
        for (uint32_t v = 0; v < g.vertex_count(); ++v) {
            const uint32_t* s = &g.vertices[size_t(v) * stride];
            uint32_t k = 0;
            os << "      " << v << ": v " << s[k++];
            if (L.normal) os << " n " << s[k++];
            if (L.deriv) {
                os << " d";
                for (int i = 0; i < L.deriv; ++i) os << " " << s[k++];
            }
            for (int t = 0; t < L.tex; ++t) {
                os << " t " << s[k++];
                if (L.tex_bump) {
                    os << " " << s[k] << " " << s[k + 1];
                    k += 2;
                }
            }
            for (int m = 0; m < L.motion; ++m) os << " m " << s[k++];
            for (int u = 0; u < L.user; ++u) os << " u " << s[k++];
            for (const auto& f : g.vertex_flags)
                if (f.vertex == v) {
                    static const char* names[] = {"cusp", "conic", "corner", "dart"};
                    os << " " << names[static_cast<int>(f.flag)];
                    if (f.level >= 0) os << " level " << f.level;
                }
            os << "\n";
        }
        if (!g.polygons.empty()) os << "    polygons " << g.polygons.size() << "\n";
        for (const auto& p : g.polygons) {
            static const char* kinds[] = {"c", "p", "strip", "fan"};
            os << "      " << kinds[static_cast<int>(p.kind)];
            if (p.material != kNoMaterial) os << " material " << p.material;
            for (uint32_t l = 0; l < p.loop_count; ++l) {
                uint32_t li = p.first_loop + l;
                uint32_t b = li ? g.loop_ends[li - 1] : 0, e = g.loop_ends[li];
                os << (l ? " hole" : "") << " :";
                for (uint32_t i = b; i < e; ++i) os << " " << g.indices[i];
            }
            os << "\n";
        }
        auto points = [&](const std::vector<ControlPoint>& pts) {
            std::string s;
            for (const auto& c : pts) s += " " + std::to_string(c.vertex) + (c.has_weight ? " w " + numf(c.weight) : "");
            return s;
        };
        for (const auto& c : g.curves) {
            os << "    curve " << quote(c.name) << (c.rational ? " rational" : "") << " basis " << quote(c.basis)
               << " params " << nums(c.params) << " points" << points(c.points);
            for (const auto& s : c.specials) os << " special " << s.vertex << (s.mapsto >= 0 ? " mapsto " + std::to_string(s.mapsto) : "");
            os << "\n";
        }
        for (const auto& s : g.space_curves) {
            os << "    space curve " << quote(s.name);
            for (const auto& seg : s.segments) os << " " << quote(seg.curve) << " " << num(seg.tmin) << " " << num(seg.tmax);
            os << "\n";
        }
        auto dir = [&](const SurfaceDirection& d, bool range) {
            std::string s = (d.rational ? "rational " : "") + quote(d.basis);
            if (range) s += " range " + num(d.min) + " " + num(d.max);
            return s + " params " + nums(d.params);
        };
        for (const auto& s : g.surfaces) {
            os << "    surface " << quote(s.name)
               << (s.label >= 0 ? " label " + std::to_string(s.label) : " material " + quote(s.material)) << "\n";
            os << "      u " << dir(s.u, true) << "\n      v " << dir(s.v, true) << "\n";
            os << "      points" << points(s.points) << "\n";
            for (const auto& t : s.textures)
                os << "      texture" << (t.volume ? " volume" : "") << (t.vector ? " vector" : "") << " u " << dir(t.u, false)
                   << " v " << dir(t.v, false) << " points" << points(t.points) << "\n";
            for (const auto& d : s.derivatives) os << "      derivative " << ints(d) << "\n";
            for (const auto& l : s.loops) {
                static const char* kinds[] = {"trim", "hole", "special"};
                os << "      " << kinds[static_cast<int>(l.kind)];
                for (const auto& c : l.curves) os << " " << quote(c.curve) << " " << num(c.tmin) << " " << num(c.tmax);
                for (const auto& sp : l.specials)
                    os << " " << sp.vertex << (sp.mapsto >= 0 ? " mapsto " + std::to_string(sp.mapsto) : "");
                os << "\n";
            }
        }
        for (const auto& c : g.connections)
            os << "    connect " << quote(c.surface1) << " " << quote(c.curve1) << " " << num(c.min1) << " " << num(c.max1)
               << " " << quote(c.surface2) << " " << quote(c.curve2) << " " << num(c.min2) << " " << num(c.max2) << "\n";
        for (const auto& s : g.subdivision_surfaces) {
            os << "    subdivision surface " << quote(s.name);
            if (!s.polygon_counts.empty()) os << " polygon " << ints(s.polygon_counts);
            for (const auto& t : s.texture_spaces) os << " texture space " << t;
            os << "\n";
            for (const auto& p : s.polygons) {
                os << "      p" << (p.label >= 0 ? " label " + std::to_string(p.label) : p.material.empty() ? "" : " " + quote(p.material))
                   << " : " << ints(p.vertices) << "\n";
                subdiv_details(p.details, 8);
            }
            for (const auto& d : s.derivatives) os << "      derivative " << ints(d) << "\n";
        }
        for (const auto& m : g.ccmeshes) {
            os << "    ccmesh " << quote(m.name) << " polygon " << m.declared_polygons << " vertex " << m.declared_vertices << "\n";
            for (const auto& p : m.polygons) {
                os << "      p" << (p.label >= 0 ? " label " + std::to_string(p.label) : p.material.empty() ? "" : " " + quote(p.material))
                   << " : " << ints(p.vertices);
                if (!p.creases.empty()) os << " crease " << nums(p.creases);
                os << "\n";
            }
            for (const auto& d : m.derivatives) os << "      derivative " << ints(d) << "\n";
        }
        for (const auto& a : g.approximations) approximation(a, "    ");
    }
    void subdiv_details(const std::vector<SubdivDetail>& ds, int indent) const {
        std::string pad(static_cast<size_t>(indent), ' ');
        for (const auto& d : ds) {
            os << pad << d.keyword;
            for (const auto& a : d.args) os << " " << value(a);
            os << "\n";
            subdiv_details(d.children, indent + 2);
        }
    }
    void approximation(const Approximation& a, const char* pad) const {
        os << pad;
        for (const auto& f : a.flags) os << f << " ";
        os << "approximate " << a.target;
        for (const auto& t : a.technique) os << " " << setting(t);
        for (const auto& n : a.names) os << " " << quote(n);
        os << "\n";
    }

    void element(const Element& e) const {
        os << element_kind_name(e.kind) << " " << quote(e.name) << " tag " << e.tag << "\n";
        switch (e.kind) {
            case ElementKind::shader:
                os << "  calls " << list(static_cast<const NamedShader&>(e).calls) << "\n";
                break;
            case ElementKind::options: {
                const auto& o = static_cast<const Options&>(e);
                for (const auto& s : o.settings) os << "  " << setting(s) << "\n";
                for (const auto& p : o.string_options) os << "  string option " << param(p) << "\n";
                for (const auto& [k, l] : o.shaders) os << "  " << k << " " << list(l) << "\n";
                break;
            }
            case ElementKind::camera: {
                const auto& c = static_cast<const Camera&>(e);
                for (const auto& o : c.outputs) {
                    os << "  output";
                    if (!o.colorprofile.empty()) os << " colorprofile " << quote(o.colorprofile);
                    if (!o.type.empty()) os << " type " << quote(o.type);
                    if (o.filter) os << " filter " << o.filter;
                    if (o.is_shader) os << " shader " << call(o.shader);
                    else os << " format " << quote(o.format) << " file " << quote(o.file);
                    for (const auto& p : o.params) os << " " << setting(p);
                    os << "\n";
                }
                for (const auto& f : c.framebuffers) {
                    os << "  framebuffer " << quote(f.name);
                    for (const auto& a : f.attributes) os << " " << setting(a);
                    os << "\n";
                }
                if (!c.lens.empty()) os << "  lens " << list(c.lens) << "\n";
                if (!c.volume.empty()) os << "  volume " << list(c.volume) << "\n";
                if (!c.environment.empty()) os << "  environment " << list(c.environment) << "\n";
                os << "  focal " << (c.orthographic ? std::string("infinity") : num(c.focal)) << " aperture "
                   << num(c.aperture) << " aspect " << num(c.effective_aspect()) << (c.aspect ? "" : " (from resolution)")
                   << "\n";
                os << "  resolution " << c.xres << " " << c.yres << " offset " << num(c.offset_x) << " "
                   << num(c.offset_y) << " clip " << num(c.clip_near) << " " << num(c.clip_far) << "\n";
                if (c.window) os << "  window " << (*c.window)[0] << " " << (*c.window)[1] << " " << (*c.window)[2] << " " << (*c.window)[3] << "\n";
                if (c.dof) os << "  dof " << num((*c.dof)[0]) << " " << num((*c.dof)[1]) << "\n";
                if (c.frame) os << "  frame " << *c.frame << " time " << num(c.frame_time) << "\n";
                if (c.field) os << "  field " << c.field << "\n";
                if (!c.data.empty()) os << "  data " << quote(c.data) << "\n";
                for (const auto& p : c.passes) os << "  " << setting(p) << "\n";
                break;
            }
            case ElementKind::light: {
                const auto& l = static_cast<const Light&>(e);
                static const char* types[] = {"point", "directional", "spot"};
                os << "  type " << types[static_cast<int>(l.type())] << "\n";
                if (!l.shaders.empty()) os << "  shader " << list(l.shaders) << "\n";
                if (!l.emitter.empty()) os << "  emitter " << list(l.emitter) << "\n";
                if (!l.hardware.empty()) os << "  hardware " << list(l.hardware) << "\n";
                if (l.has_origin) os << "  origin " << vec(l.origin) << "\n";
                if (l.has_direction) os << "  direction " << vec(l.direction) << "\n";
                if (l.has_spread) os << "  spread " << num(l.spread) << "\n";
                static const char* shapes[] = {"none", "rectangle", "disc", "sphere", "cylinder", "object", "user"};
                if (l.area != AreaShape::none) {
                    os << "  area " << shapes[static_cast<int>(l.area)];
                    if (l.area == AreaShape::rectangle) os << " u " << vec(l.area_u) << " v " << vec(l.area_v);
                    if (l.area == AreaShape::disc || l.area == AreaShape::cylinder) os << " axis " << vec(l.area_u);
                    if (l.area == AreaShape::disc || l.area == AreaShape::sphere || l.area == AreaShape::cylinder)
                        os << " radius " << num(l.area_radius);
                    if (l.area == AreaShape::object) os << " object " << quote(l.area_object);
                    if (!l.area_samples.empty()) os << " samples " << ints(l.area_samples);
                    os << "\n";
                }
                if (l.energy) os << "  energy " << num((*l.energy)[0]) << " " << num((*l.energy)[1]) << " " << num((*l.energy)[2]) << "\n";
                if (!l.energy_spectrum.empty()) os << "  energy spectrum " << quote(l.energy_spectrum) << "\n";
                if (l.exponent != 2) os << "  exponent " << num(l.exponent) << "\n";
                if (!l.caustic_photons.empty()) os << "  caustic photons " << ints(l.caustic_photons) << "\n";
                if (!l.globillum_photons.empty()) os << "  globillum photons " << ints(l.globillum_photons) << "\n";
                if (l.photons_only) os << "  photons only on\n";
                for (const auto& s : l.shadowmap) os << "  " << setting(s) << "\n";
                if (!l.lightprofile.empty()) os << "  lightprofile " << quote(l.lightprofile) << "\n";
                if (l.visible) os << "  visible " << (*l.visible ? "on" : "off") << "\n";
                if (l.label) os << "  label " << *l.label << "\n";
                if (!l.data.empty()) os << "  data " << quote(l.data) << "\n";
                break;
            }
            case ElementKind::material: {
                const auto& m = static_cast<const Material&>(e);
                if (m.opaque) os << "  opaque\n";
                if (m.nocontour) os << "  nocontour\n";
                for (size_t i = 0; i < m.slots.size(); ++i)
                    if (!m.slots[i].empty())
                        os << "  " << material_slot_name(static_cast<MaterialSlot>(i)) << " " << list(m.slots[i]) << "\n";
                break;
            }
            case ElementKind::texture: {
                const auto& t = static_cast<const Texture&>(e);
                static const char* types[] = {"color", "scalar", "vector"};
                os << "  type " << types[static_cast<int>(t.type)];
                if (t.local) os << " local";
                if (t.filter) os << " filter" << (t.filter_scale ? " " + num(*t.filter_scale) : "");
                if (t.writable) os << " writable";
                if (!t.colorprofile.empty()) os << " colorprofile " << quote(t.colorprofile);
                os << "\n";
                if (!t.size.empty()) os << "  size " << ints(t.size) << "\n";
                if (t.source == Texture::Source::bytes) {
                    os << "  bytes " << t.bytes.size() << ":";
                    static const char* hex = "0123456789abcdef";
                    for (size_t i = 0; i < t.bytes.size() && i < 64; ++i)
                        os << (i % 4 ? "" : " ") << hex[t.bytes[i] >> 4] << hex[t.bytes[i] & 15];
                    os << (t.bytes.size() > 64 ? " ..." : "") << "\n";
                } else if (t.source == Texture::Source::file) {
                    os << "  file " << quote(t.file);
                    if (!t.file_type.empty()) os << " type " << quote(t.file_type);
                    if (!t.file_extension.empty()) os << " extension " << quote(t.file_extension);
                    os << "\n";
                } else {
                    os << "  shader " << list(t.shaders) << "\n";
                }
                break;
            }
            case ElementKind::object: object(static_cast<const Object&>(e)); break;
            case ElementKind::instance: {
                const auto& i = static_cast<const Instance&>(e);
                if (!i.item.empty()) os << "  item " << quote(i.item) << "\n";
                if (!i.geometry.empty()) os << "  geometry " << list(i.geometry) << "\n";
                const InstanceFlags& f = i.flags;
                std::string flags;
                auto fl = [&](const char* n, uint8_t v) {
                    if (v) flags += std::string(" ") + n + "=" + std::to_string(v);
                };
                fl("visible", f.visible); fl("shadow", f.shadow); fl("shadowmap", f.shadowmap); fl("trace", f.trace);
                fl("reflection", f.reflection); fl("refraction", f.refraction); fl("transparency", f.transparency);
                fl("caustic", f.caustic); fl("globillum", f.globillum); fl("finalgather", f.finalgather);
                fl("select", f.select); fl("hardware", f.hardware);
                if (f.face) flags += std::string(" face=") + f.face;
                if (!flags.empty()) os << "  flags" << flags << "\n";
                if (i.hide) os << "  hide on\n";
                if (i.transform_given) os << "  transform " << matrix(i.transform) << "\n";
                if (!i.transform_shader.empty()) os << "  transform shader " << list(i.transform_shader) << "\n";
                if (i.motion_off) os << "  motion off\n";
                if (i.motion_transform) os << "  motion transform " << matrix(*i.motion_transform) << "\n";
                auto ll = [&](const char* k, const std::optional<LightList>& l) {
                    if (!l) return;
                    os << "  " << k << (l->exclusive ? " exclusive" : "") << " [";
                    for (size_t n = 0; n < l->lights.size(); ++n) os << (n ? ", " : "") << quote(l->lights[n]);
                    os << "]\n";
                };
                ll("light", i.lights);
                ll("light shadow", i.shadow_lights);
                if (!i.materials.empty() || i.material_array) {
                    os << "  material" << (i.material_override ? " override" : "") << (i.material_array ? " [" : "");
                    for (size_t n = 0; n < i.materials.size(); ++n) os << (n ? ", " : " ") << quote(i.materials[n]);
                    os << (i.material_array ? " ]" : "") << "\n";
                }
                for (const auto& a : i.approximations) approximation(a, i.approx_override ? "  override " : "  ");
                if (i.label) os << "  label " << *i.label << "\n";
                if (!i.data.empty()) os << "  data " << quote(i.data) << "\n";
                if (i.shading_samples) os << "  shading samples " << num(*i.shading_samples) << "\n";
                if (!i.params.empty()) {
                    os << "  params (";
                    for (size_t n = 0; n < i.params.size(); ++n) os << (n ? ", " : "") << param(i.params[n]);
                    os << ")\n";
                }
                break;
            }
            case ElementKind::instgroup: {
                const auto& g = static_cast<const InstGroup&>(e);
                os << "  members";
                for (const auto& m : g.members) os << " " << quote(m);
                os << "\n";
                if (g.merge) os << "  merge " << num(*g.merge) << "\n";
                if (g.label) os << "  label " << *g.label << "\n";
                if (!g.data.empty()) os << "  data " << quote(g.data) << "\n";
                break;
            }
            case ElementKind::userdata: {
                const auto& d = static_cast<const UserData&>(e);
                if (d.label) os << "  label " << *d.label << "\n";
                if (d.source == UserData::Source::bytes) {
                    os << "  bytes " << d.bytes.size() << ":";
                    static const char* hex = "0123456789abcdef";
                    for (size_t i = 0; i < d.bytes.size() && i < 64; ++i)
                        os << (i % 4 ? "" : " ") << hex[d.bytes[i] >> 4] << hex[d.bytes[i] & 15];
                    os << "\n";
                } else if (d.source == UserData::Source::file) {
                    os << "  file " << quote(d.reference) << "\n";
                } else {
                    os << "  declared " << quote(d.reference) << " (";
                    for (size_t n = 0; n < d.params.size(); ++n) os << (n ? ", " : "") << param(d.params[n]);
                    os << ")\n";
                }
                break;
            }
            case ElementKind::lightprofile:
            case ElementKind::colorprofile:
            case ElementKind::spectrum:
                for (const auto& s : static_cast<const Profile&>(e).settings) os << "  " << setting(s) << "\n";
                break;
            case ElementKind::assembly: {
                const auto& a = static_cast<const Assembly&>(e);
                if (a.box) os << "  box " << nums({a.box->begin(), a.box->end()}) << "\n";
                if (a.motion_box) os << "  motion box " << nums({a.motion_box->begin(), a.motion_box->end()}) << "\n";
                os << "  file " << quote(a.file) << "\n";
                break;
            }
        }
        attributes(e);
    }

    void object(const Object& o) const {
        const ObjectFlags& f = o.flags;
        std::string flags;
        if (f.visible) flags += std::string(" visible=") + (*f.visible ? "on" : "off");
        auto m = [&](const char* n, const std::optional<uint8_t>& v) {
            if (v) flags += std::string(" ") + n + "=" + std::to_string(*v);
        };
        m("shadow", f.shadow); m("reflection", f.reflection); m("refraction", f.refraction);
        m("transparency", f.transparency); m("caustic", f.caustic); m("globillum", f.globillum);
        m("finalgather", f.finalgather);
        if (f.shadowmap) flags += std::string(" shadowmap=") + (*f.shadowmap ? "on" : "off");
        if (f.select) flags += std::string(" select=") + (*f.select ? "on" : "off");
        if (f.hardware) flags += std::string(" hardware=") + (*f.hardware ? "on" : "off");
        if (f.face) flags += std::string(" face=") + f.face;
        if (o.tagged) flags += " tagged";
        if (!flags.empty()) os << "  flags" << flags << "\n";
        if (o.label) os << "  label " << *o.label << "\n";
        if (!o.data.empty()) os << "  data " << quote(o.data) << "\n";
        if (o.transform) os << "  transform " << matrix(*o.transform) << "\n";
        if (o.max_displace) os << "  max displace " << num(*o.max_displace) << "\n";
        if (o.ray_offset) os << "  ray offset " << num(*o.ray_offset) << "\n";
        if (o.shading_samples) os << "  shading samples " << num(*o.shading_samples) << "\n";
        if (o.box) os << "  box " << nums({o.box->begin(), o.box->end()}) << "\n";
        if (o.motion_box) os << "  motion box " << nums({o.motion_box->begin(), o.motion_box->end()}) << "\n";
        if (!o.samples.empty()) os << "  samples " << ints(o.samples) << "\n";
        if (o.volume_group) os << "  volume group " << *o.volume_group << "\n";
        if (!o.file.empty()) os << "  file " << quote(o.file) << "\n";
        if (!o.intersection.empty()) os << "  intersection " << list(o.intersection) << "\n";
        for (const auto& s : o.extra_flags) os << "  " << setting(s) << "\n";
        for (size_t i = 0; i < o.material_names.size(); ++i) os << "  material " << i << " " << quote(o.material_names[i]) << "\n";
        for (const auto& b : o.bases) {
            static const char* types[] = {"bezier", "taylor", "bspline", "cardinal", "matrix"};
            os << "  basis " << quote(b.name) << (b.rational ? " rational" : "") << " " << types[static_cast<int>(b.type)]
               << " degree " << b.degree;
            if (b.type == Basis::Type::matrix) os << " step " << b.step << " values " << nums(b.matrix);
            os << "\n";
        }
        for (const auto& g : o.groups) group(g);
        for (const auto& t : o.trilists) {
            os << "  trilist vertex " << t.vertex_count << " p";
            for (const auto& l : t.layout) os << " " << setting(l);
            os << " triangle " << t.triangle_count;
            if (t.border_count) os << " border " << t.border_count;
            if (!t.data.empty()) os << " data " << ints(t.data);
            os << "\n    values";
            for (float v : t.vertex_data) os << " " << numf(v);
            os << "\n    triangles " << ints(t.triangles) << "\n";
            if (!t.border.empty()) os << "    border " << ints(t.border) << "\n";
            for (const auto& a : t.approximations) approximation(a, "    ");
        }
        for (const auto& h : o.hair) {
            os << "  hair";
            if (!h.material.empty()) os << " material " << quote(h.material);
            os << " radius " << num(h.radius) << " degree " << h.degree;
            if (h.approximate >= 0) os << " approximate " << h.approximate;
            if (h.max_size >= 0) os << " max size " << h.max_size;
            if (h.max_depth >= 0) os << " max depth " << h.max_depth;
            for (const auto& s : h.hair_data) os << " hair " << setting(s);
            for (const auto& s : h.vertex_data) os << " vertex " << setting(s);
            os << "\n    scalars " << h.scalars.size() << ":";
            for (float v : h.scalars) os << " " << numf(v);
            os << "\n    offsets " << ints(h.offsets) << "\n";
        }
    }
};

}  // namespace

void dump_database(const Database& db, std::ostream& os) {
    Dumper d{os};
    if (db.verbosity >= 0) os << "verbose " << db.verbosity << "\n";
    for (const auto& l : db.links) os << "link " << quote(l.library) << "\n";
    for (const auto& r : db.registries) {
        os << "registry " << quote(r.name);
        for (const auto& [k, v] : r.items) os << " " << k << " " << quote(v);
        os << "\n";
    }
    for (const Declaration* decl : db.declarations()) d.declaration(*decl);
    for (const Element* e : db.elements()) d.element(*e);
    for (size_t i = 0; i < db.jobs.size(); ++i) {
        const RenderJob& j = db.jobs[i];
        os << "render " << (i + 1) << " " << (j.dialect == RenderJob::Dialect::mi1 ? "mi1" : "mi3") << " root "
           << quote(j.root) << " camera " << quote(j.camera_instance) << " options " << quote(j.options) << " frame "
           << j.frame << " time " << num(j.time) << "\n";
    }
}

void dump_flat_scene(const RenderJob& job, const FlatScene& s, std::ostream& os) {
    os << "placement of render job at line " << job.loc.line << ": root " << quote(job.root) << "\n";
    auto path = [&](const Placement& p) {
        std::string str;
        for (size_t i = 0; i < p.path.size(); ++i) str += (i ? " / " : "") + quote(p.path[i]);
        return str;
    };
    if (s.camera) {
        os << "  camera " << quote(s.camera->name) << " via " << path(s.camera_placement) << "\n";
        os << "    world_to_camera " << Dumper::derived(s.camera_placement.world_to_local) << "\n";
        os << "    camera_to_world " << Dumper::derived(s.camera_placement.local_to_world) << "\n";
    }
    for (const auto& p : s.lights) {
        os << "  light " << quote(p.item->name) << " via " << path(p) << "\n";
        os << "    local_to_world " << Dumper::derived(p.local_to_world) << "\n";
    }
    for (const auto& p : s.objects) {
        const ResolvedFlags& f = p.flags;
        os << "  object " << quote(p.item->name) << " via " << path(p) << "\n";
        os << "    local_to_world " << Dumper::derived(p.local_to_world) << "\n";
        os << "    flags visible=" << (f.visible ? "on" : "off") << " shadow=" << int(f.shadow)
           << " reflection=" << int(f.reflection) << " refraction=" << int(f.refraction)
           << " transparency=" << int(f.transparency) << " finalgather=" << int(f.finalgather)
           << " caustic=" << int(f.caustic) << " globillum=" << int(f.globillum) << " face=" << f.face << "\n";
        if (!p.materials.empty()) {
            os << "    materials" << (p.material_array ? " [" : "");
            for (const auto& m : p.materials) os << " " << quote(m);
            os << (p.material_array ? " ]" : "") << "\n";
        }
        if (p.motion_world_to_local) os << "    motion world_to_local " << Dumper::derived(*p.motion_world_to_local) << "\n";
        if (p.lights) {
            os << "    lights" << (p.lights->exclusive ? " exclusive" : "");
            for (const auto& l : p.lights->lights) os << " " << quote(l);
            os << "\n";
        }
    }
}

}  // namespace mirage

#include "database.h"

namespace mirage {

const char* element_kind_name(ElementKind k) {
    switch (k) {
        case ElementKind::shader: return "shader";
        case ElementKind::options: return "options";
        case ElementKind::camera: return "camera";
        case ElementKind::light: return "light";
        case ElementKind::material: return "material";
        case ElementKind::texture: return "texture";
        case ElementKind::object: return "object";
        case ElementKind::instance: return "instance";
        case ElementKind::instgroup: return "instgroup";
        case ElementKind::userdata: return "data";
        case ElementKind::lightprofile: return "lightprofile";
        case ElementKind::colorprofile: return "colorprofile";
        case ElementKind::spectrum: return "spectrum";
        case ElementKind::assembly: return "assembly";
    }
    return "element";
}

const char* param_type_name(ParamType t) {
    switch (t) {
        case ParamType::boolean: return "boolean";
        case ParamType::integer: return "integer";
        case ParamType::scalar: return "scalar";
        case ParamType::vector: return "vector";
        case ParamType::color: return "color";
        case ParamType::transform: return "transform";
        case ParamType::string: return "string";
        case ParamType::shader: return "shader";
        case ParamType::color_texture: return "color texture";
        case ParamType::scalar_texture: return "scalar texture";
        case ParamType::vector_texture: return "vector texture";
        case ParamType::light: return "light";
        case ParamType::material: return "material";
        case ParamType::geometry: return "geometry";
        case ParamType::data: return "data";
        case ParamType::lightprofile: return "lightprofile";
        case ParamType::spectrum: return "spectrum";
        case ParamType::structure: return "struct";
        case ParamType::array: return "array";
    }
    return "?";
}

const char* material_slot_name(MaterialSlot s) {
    static const char* names[] = {"material", "displace", "shadow", "volume", "environment", "contour",
                                  "photon", "photonvol", "lightmap", "hardware", "bsdf"};
    return names[static_cast<size_t>(s)];
}

Database::Database() { elements_.emplace_back(); }
Database::~Database() = default;

Tag Database::insert(std::unique_ptr<Element> e) {
    auto it = by_name_.find(e->name);
    if (it != by_name_.end()) {
        e->tag = it->second;
        elements_[it->second] = std::move(e);
        return it->second;
    }
    Tag t = static_cast<Tag>(elements_.size());
    e->tag = t;
    by_name_.emplace(e->name, t);
    elements_.push_back(std::move(e));
    return t;
}

bool Database::remove(std::string_view name) {
    auto it = by_name_.find(name);
    if (it == by_name_.end()) return false;
    elements_[it->second].reset();
    by_name_.erase(it);
    return true;
}

Element* Database::find(std::string_view name) const {
    auto it = by_name_.find(name);
    return it == by_name_.end() ? nullptr : elements_[it->second].get();
}

std::vector<const Element*> Database::elements() const {
    std::vector<const Element*> out;
    out.reserve(by_name_.size());
    for (const auto& e : elements_)
        if (e) out.push_back(e.get());
    return out;
}

Declaration& Database::declare(std::unique_ptr<Declaration> d) {
    auto it = declaration_index_.find(d->name);
    if (it != declaration_index_.end()) {
        declarations_[it->second] = std::move(d);
        return *declarations_[it->second];
    }
    declaration_index_.emplace(d->name, declarations_.size());
    declarations_.push_back(std::move(d));
    return *declarations_.back();
}

const Declaration* Database::declaration(std::string_view name) const {
    auto it = declaration_index_.find(name);
    return it == declaration_index_.end() ? nullptr : declarations_[it->second].get();
}

std::vector<const Declaration*> Database::declarations() const {
    std::vector<const Declaration*> out;
    for (const auto& d : declarations_) out.push_back(d.get());
    return out;
}

template <class V> static size_t bytes_of(const V& v) { return v.size() * sizeof(typename V::value_type); }

size_t Group::bytes() const {
    size_t b = bytes_of(vectors) + bytes_of(vertices) + bytes_of(vertex_flags) + bytes_of(indices) +
               bytes_of(loop_ends) + bytes_of(polygons);
    for (const auto& c : curves) b += bytes_of(c.params) + bytes_of(c.points);
    for (const auto& s : surfaces) {
        b += bytes_of(s.u.params) + bytes_of(s.v.params) + bytes_of(s.points);
        for (const auto& t : s.textures) b += bytes_of(t.u.params) + bytes_of(t.v.params) + bytes_of(t.points);
    }
    for (const auto& s : subdivision_surfaces)
        for (const auto& p : s.polygons) b += bytes_of(p.vertices);
    for (const auto& m : ccmeshes)
        for (const auto& p : m.polygons) b += bytes_of(p.vertices) + bytes_of(p.creases);
    return b;
}

size_t Object::geometry_bytes() const {
    size_t b = 0;
    for (const auto& g : groups) b += g.bytes();
    for (const auto& t : trilists) b += bytes_of(t.vertex_data) + bytes_of(t.triangles) + bytes_of(t.border);
    for (const auto& h : hair) b += bytes_of(h.scalars) + bytes_of(h.offsets);
    return b;
}

size_t Database::geometry_bytes() const {
    size_t b = 0;
    for (const auto& e : elements_)
        if (e && e->kind == ElementKind::object) b += static_cast<const Object&>(*e).geometry_bytes();
    return b;
}

}  // namespace mirage

// The elements of the scene database, one struct per kind, as the scene language defines them.
// Fields keep what the file said; derived facts (light type, resolved options, world placements)
// are computed by functions beside them, never stored twice.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/matrix.h"
#include "engine/scene/geometry.h"
#include "engine/scene/value.h"

namespace mirage {

using Tag = uint32_t;  // 0 is the null tag

enum class ElementKind : uint8_t {
    shader,       // a named shader (`shader "name" "decl" (...)`)
    options,
    camera,
    light,
    material,
    texture,
    object,
    instance,
    instgroup,
    userdata,
    lightprofile,
    colorprofile,
    spectrum,
    assembly,
};

const char* element_kind_name(ElementKind k);

struct Element {
    explicit Element(ElementKind k) : kind(k) {}
    virtual ~Element() = default;
    ElementKind kind;
    Tag tag = 0;
    std::string name;
    SourceLocation loc;
    std::vector<Attribute> attributes;
};

// ---------------------------------------------------------------- declarations

enum class ParamType : uint8_t {
    boolean, integer, scalar, vector, color, transform, string, shader,
    color_texture, scalar_texture, vector_texture, light, material, geometry,
    data, lightprofile, spectrum, structure, array,
};

const char* param_type_name(ParamType t);

struct ParamDecl {
    std::string name;
    ParamType type = ParamType::color;
    SourceLocation loc;
    std::vector<ParamDecl> members;  // structure: the members; array: exactly one element type
    bool has_default = false;
    Value default_value;
    // User-interface hints, as written: Maya `#:` comments after it in the parameter list
    // ("shortname \"oc\""), and the attributes of its `gui` control ("uiName \"Colour\"",
    // "range 0 1"). mirage does not use them; mirage-shaderinfo lists them.
    std::vector<std::string> hints;
};

// A named shader, material, light or instance defined inside a phenomenon body.
struct PhenomenonBody {
    std::vector<std::unique_ptr<Element>> elements;
    std::string root_kind;   // "shader", "material" or "light"
    ShaderList root;         // root = a shader list
    std::string root_name;   // root material "m" / root light "l"
    std::vector<std::pair<std::string, ShaderList>> lists;  // output, lens, volume, environment, geometry, contour ...
};

struct Declaration {
    enum class Kind : uint8_t { shader, phenomenon, data };
    Kind kind = Kind::shader;
    std::string name;
    SourceLocation loc;
    ParamDecl result;  // type color unless declared; structure results list their members
    std::vector<ParamDecl> params;
    int64_t version = 0;
    std::vector<std::string> apply;
    std::vector<Setting> requirements;  // scanline, trace, shadow, face, derivative, ...
    PhenomenonBody body;                // phenomenon only
    bool old_style = false;             // mi1 `declare "name" (...)` with no `end declare`
};

// ---------------------------------------------------------------- elements

struct NamedShader : Element {
    NamedShader() : Element(ElementKind::shader) {}
    ShaderList calls;  // usually one call; a list makes a chain
};

struct Options : Element {
    Options() : Element(ElementKind::options) {}
    std::vector<Setting> settings;        // keyword statements in order
    std::vector<Parameter> string_options;  // "name" value
    std::vector<std::pair<std::string, ShaderList>> shaders;  // contour store, contour contrast, state
};

struct Output {
    SourceLocation loc;
    std::string colorprofile;
    std::string type;       // rgb, rgba, z, n, m, tag, coverage, fb0 ... (without +/-)
    char filter = 0;        // '+', '-' or 0 as written before the type
    std::string format;     // exr, tif, png ...
    std::string file;
    std::vector<Setting> params;  // quality, even, odd, dod, dpi, compress
    bool is_shader = false;
    ShaderCall shader;      // output shader
};

struct Framebuffer {
    std::string name;
    SourceLocation loc;
    std::vector<Setting> attributes;  // datatype, filename, filetype, filtering, ...
};

struct Camera : Element {
    Camera() : Element(ElementKind::camera) {}
    std::vector<Output> outputs;
    std::vector<Framebuffer> framebuffers;
    ShaderList lens, volume, environment;
    double focal = 1;
    bool orthographic = false;
    double aperture = 1;
    std::optional<double> aspect;   // default: xres / yres
    int64_t xres = 768, yres = 576;
    double offset_x = 0, offset_y = 0;
    std::optional<std::array<int64_t, 4>> window;  // xl yl xh yh, raster pixels
    double clip_near = 0.001, clip_far = 1e6;
    std::optional<std::array<double, 2>> dof;      // focus distance, radius
    std::optional<int64_t> frame;
    double frame_time = 0;
    int64_t field = 0;
    std::string data;
    std::vector<Setting> passes;  // multipass statements, kept as read

    double effective_aspect() const { return aspect ? *aspect : double(xres) / double(yres ? yres : 1); }
};

enum class AreaShape : uint8_t { none, rectangle, disc, sphere, cylinder, object, user };
enum class LightType : uint8_t { point, directional, spot };

struct Light : Element {
    Light() : Element(ElementKind::light) {}
    ShaderList shaders;
    ShaderList emitter, hardware;
    bool has_origin = false, has_direction = false, has_spread = false;
    Vec3 origin, direction;  // direction normalised on input
    double spread = 0;       // cosine of the cone half-angle
    AreaShape area = AreaShape::none;
    Vec3 area_u, area_v;     // rectangle: the edges; disc: normal in u; cylinder: axis in u
    double area_radius = 0;
    std::string area_object;
    std::vector<int64_t> area_samples;  // nu [nv [low_level [low_u low_v]]]
    std::optional<std::array<double, 3>> energy;
    std::string energy_spectrum;
    double exponent = 2;
    std::vector<int64_t> caustic_photons, globillum_photons;  // store [emit]
    bool photons_only = false;
    std::vector<Setting> shadowmap;
    std::string lightprofile;
    std::optional<bool> visible;
    std::optional<int64_t> label;
    std::string data;

    // Decided from which statements are present (see the language reference §0).
    LightType type() const {
        if (has_origin && has_direction && has_spread) return LightType::spot;
        if (has_direction) return LightType::directional;
        return LightType::point;
    }
};

enum class MaterialSlot : uint8_t {
    material, displace, shadow, volume, environment, contour, photon, photonvol, lightmap, hardware, bsdf, count
};
const char* material_slot_name(MaterialSlot s);

struct Material : Element {
    Material() : Element(ElementKind::material) {}
    bool opaque = false;
    bool nocontour = false;
    std::array<ShaderList, static_cast<size_t>(MaterialSlot::count)> slots;
    ShaderList& slot(MaterialSlot s) { return slots[static_cast<size_t>(s)]; }
    const ShaderList& slot(MaterialSlot s) const { return slots[static_cast<size_t>(s)]; }
};

struct Texture : Element {
    Texture() : Element(ElementKind::texture) {}
    enum class Type : uint8_t { color, scalar, vector };
    enum class Source : uint8_t { bytes, file, shader };
    Type type = Type::color;
    bool local = false, filter = false, writable = false;
    std::optional<double> filter_scale;
    std::string colorprofile;
    Source source = Source::file;
    std::vector<int64_t> size;  // [w h [depth]] as written (bytes: required; file: expected)
    std::vector<uint8_t> bytes;
    std::string file, file_type, file_extension;
    ShaderList shaders;
};

// mi3 object flags: 2-bit modes (bit 0 = cast / is seen, bit 1 = receive), unset = nullopt.
struct ObjectFlags {
    std::optional<bool> visible;
    std::optional<uint8_t> shadow, reflection, refraction, transparency, caustic, globillum, finalgather;
    std::optional<bool> shadowmap, select, hardware;
    char face = 0;  // 'f', 'b', 'a' or 0 when unset
};

struct Object : Element {
    Object() : Element(ElementKind::object) {}
    ObjectFlags flags;
    bool tagged = false;
    std::optional<int64_t> label;   // `tag n`
    std::string data;
    std::optional<Matrix4> transform;  // legacy object matrix (mi1 / camera space)
    std::optional<double> max_displace, ray_offset, shading_samples;
    std::optional<std::array<double, 6>> box, motion_box;
    std::vector<int64_t> samples;
    std::optional<int64_t> volume_group;
    std::string file;  // demand-loaded geometry
    ShaderList intersection;
    std::vector<std::string> material_names;  // polygon materials by index (untagged objects)
    std::vector<Basis> bases;
    std::vector<Group> groups;
    std::vector<TriList> trilists;
    std::vector<Hair> hair;
    std::vector<Setting> extra_flags;  // finalgather file, photonmap file, ...

    size_t geometry_bytes() const;
};

// Instance flags are 4-bit tri-states: 0 = inherit, bits 0-1 force on, bits 2-3 force off.
struct InstanceFlags {
    uint8_t visible = 0, shadow = 0, shadowmap = 0, trace = 0, reflection = 0, refraction = 0,
            transparency = 0, caustic = 0, globillum = 0, finalgather = 0, select = 0, hardware = 0;
    char face = 0;
};

struct LightList {
    bool exclusive = false;
    std::vector<std::string> lights;
};

struct Instance : Element {
    Instance() : Element(ElementKind::instance) {}
    std::string item;       // object, light, camera or instgroup; empty with a geometry shader
    ShaderList geometry;
    InstanceFlags flags;
    bool hide = false;
    Matrix4 transform;      // world (parent) -> local, as written
    bool transform_given = false;
    ShaderList transform_shader;
    bool motion_off = false;
    std::optional<Matrix4> motion_transform;
    std::optional<LightList> lights, shadow_lights;
    std::vector<std::string> materials;  // one name, or the array of a tagged object
    bool material_array = false;
    bool material_override = false;
    bool approx_override = false;
    std::vector<Approximation> approximations;
    std::optional<int64_t> label;
    std::string data;
    std::vector<Parameter> params;  // inheritance parameters
    std::optional<double> shading_samples;
};

struct InstGroup : Element {
    InstGroup() : Element(ElementKind::instgroup) {}
    std::vector<std::string> members;
    std::optional<double> merge;
    std::optional<int64_t> label;
    std::string data;
};

struct UserData : Element {
    UserData() : Element(ElementKind::userdata) {}
    enum class Source : uint8_t { bytes, file, declared };
    Source source = Source::bytes;
    std::optional<int64_t> label;
    std::vector<uint8_t> bytes;
    std::string reference;    // file name, or the declaration name for `declared`
    std::vector<Parameter> params;
};

// lightprofile, colorprofile and spectrum: small records kept as settings.
struct Profile : Element {
    explicit Profile(ElementKind k) : Element(k) {}
    std::vector<Setting> settings;
};

struct Assembly : Element {
    Assembly() : Element(ElementKind::assembly) {}
    std::optional<std::array<double, 6>> box, motion_box;
    std::string file;
};

}  // namespace mirage

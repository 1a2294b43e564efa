// Object geometry as read from the scene: polygon groups with their vector and vertex tables,
// free-form curves and surfaces, subdivision surfaces, ccmeshes, triangle lists and hair.
// Stored compactly (flat arrays, 32-bit indices) because geometry is most of a scene's memory;
// nothing is tessellated or converted here.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/core/bulk_vector.h"
#include "engine/scene/value.h"

namespace mirage {

struct Vec3f {
    float x = 0, y = 0, z = 0;
};

inline constexpr uint32_t kNoMaterial = UINT32_MAX;

// Which references each vertex of a group carries, fixed by the group's first vertex (mental ray
// requires all vertices of a group to share one layout). Slots per vertex, in order:
// v, [n], [d x deriv], t x tex (x3 with bump vectors), m x motion, u x user.
struct VertexLayout {
    uint8_t normal = 0;    // 0 or 1
    uint8_t deriv = 0;     // 0, 2 (dPdu dPdv), 3 (second derivatives) or 5 (both)
    uint8_t tex = 0;       // number of texture references
    uint8_t tex_bump = 0;  // 1 if each texture reference carries two bump-basis vectors
    uint8_t motion = 0;
    uint8_t user = 0;

    uint32_t stride() const { return 1u + normal + deriv + tex * (tex_bump ? 3u : 1u) + motion + user; }
    bool operator==(const VertexLayout&) const = default;
};

enum class VertexFlag : uint8_t { cusp, conic, corner, dart };

struct VertexFlagEntry {
    uint32_t vertex = 0;
    VertexFlag flag = VertexFlag::cusp;
    int32_t level = -1;  // `level n`, -1 if absent
};

enum class PolygonKind : uint8_t { convex, concave, strip, fan };

struct Polygon {
    uint32_t first_loop = 0;   // into Group::loop_ends
    uint32_t loop_count = 1;   // 1 + number of holes
    uint32_t material = kNoMaterial;  // index into Object::material_names, or the label if tagged
    PolygonKind kind = PolygonKind::convex;
};

// A control point reference of a curve or surface: a vertex index plus an optional weight.
struct ControlPoint {
    uint32_t vertex = 0;
    float weight = 1;
    bool has_weight = false;
};

struct Special {
    bool is_curve = false;
    uint32_t vertex = 0;   // point: the vertex; curve: unused
    int64_t mapsto = -1;   // point: `mapsto n`, -1 if absent
    std::string curve;     // curve: its name
    double tmin = 0, tmax = 0;
};

struct Curve {
    std::string name;
    SourceLocation loc;
    bool rational = false;
    std::string basis;
    std::vector<double> params;
    std::vector<ControlPoint> points;
    std::vector<Special> specials;
};

struct CurveSegment {
    std::string curve;
    double tmin = 0, tmax = 0;
};

struct SpaceCurve {
    std::string name;
    SourceLocation loc;
    std::vector<CurveSegment> segments;
};

struct SurfaceDirection {
    bool rational = false;
    std::string basis;
    double min = 0, max = 0;  // the rendered parameter range (texture surfaces have none)
    std::vector<double> params;
};

struct TextureSurface {
    bool volume = false;
    bool vector = false;
    SurfaceDirection u, v;
    std::vector<ControlPoint> points;
};

enum class TrimKind : uint8_t { trim, hole, special };

struct TrimLoop {
    TrimKind kind = TrimKind::trim;
    std::vector<CurveSegment> curves;   // trim and hole; special curves too
    std::vector<Special> specials;      // special only
};

struct Surface {
    std::string name;
    SourceLocation loc;
    std::string material;  // a material name, or empty when labelled
    int64_t label = -1;
    SurfaceDirection u, v;
    std::vector<ControlPoint> points;
    std::vector<TextureSurface> textures;
    std::vector<std::vector<int64_t>> derivatives;  // each `derivative [a [b]]`
    std::vector<TrimLoop> loops;
};

struct Connection {
    std::string surface1, curve1, surface2, curve2;
    double min1 = 0, max1 = 0, min2 = 0, max2 = 0;
    SourceLocation loc;
};

// `approximate ...`: which element kind, the technique as settings, and the named targets.
struct Approximation {
    SourceLocation loc;
    std::vector<std::string> flags;  // visible, trace, shadow, caustic, globillum
    std::string target;  // "polygon", "surface", "displace", "trim", "curve", "space curve",
                         // "subdivision surface", "ccmesh", "trilist"
    std::vector<Setting> technique;  // e.g. {"parametric", [4, 4]}, {"view"}, {"subdivisions", [0, 5]}
    std::vector<std::string> names;
};

// Hierarchical data of a subdivision-surface base polygon, kept as read.
struct SubdivDetail {
    std::string keyword;            // material, detail, crease, trim, child
    std::vector<Value> args;
    std::vector<SubdivDetail> children;  // child n { ... }
    SourceLocation loc;
};

struct SubdivPolygon {
    std::string material;  // empty: previous; or label
    int64_t label = -1;
    std::vector<uint32_t> vertices;
    std::vector<SubdivDetail> details;   // { ... } hierarchy, creases, trims
};

struct SubdivSurface {
    std::string name;
    SourceLocation loc;
    std::vector<int64_t> polygon_counts;  // `polygon nbasetri nhiratri nbasequad nhiraquad`
    std::vector<std::string> texture_spaces;  // face | subdivision, per space
    std::vector<SubdivPolygon> polygons;
    std::vector<std::vector<int64_t>> derivatives;
};

struct CcPolygon {
    std::string material;
    int64_t label = -1;
    std::vector<uint32_t> vertices;
    std::vector<double> creases;  // per-edge sharpness, may be empty
};

struct CcMesh {
    std::string name;
    SourceLocation loc;
    uint32_t declared_polygons = 0;
    uint32_t declared_vertices = 0;
    std::vector<CcPolygon> polygons;
    std::vector<std::vector<int64_t>> derivatives;
};

struct Group {
    std::string name;
    SourceLocation loc;
    bool has_merge = false;
    double merge = 0;
    BulkVector<Vec3f> vectors;
    VertexLayout layout;
    BulkVector<uint32_t> vertices;  // layout.stride() slots per vertex
    std::vector<VertexFlagEntry> vertex_flags;
    BulkVector<uint32_t> indices;    // polygon loops' vertex indices, concatenated
    BulkVector<uint32_t> loop_ends;  // end of each loop in `indices`
    BulkVector<Polygon> polygons;
    std::vector<Curve> curves;
    std::vector<SpaceCurve> space_curves;
    std::vector<Surface> surfaces;
    std::vector<SubdivSurface> subdivision_surfaces;
    std::vector<CcMesh> ccmeshes;
    std::vector<Connection> connections;
    std::vector<Approximation> approximations;

    uint32_t vertex_count() const { return layout.stride() ? static_cast<uint32_t>(vertices.size() / layout.stride()) : 0; }
    size_t bytes() const;
};

struct Basis {
    enum class Type : uint8_t { bezier, taylor, bspline, cardinal, matrix };
    std::string name;
    SourceLocation loc;
    bool rational = false;
    Type type = Type::bezier;
    int64_t degree = 3;
    int64_t step = 0;             // matrix only
    std::vector<double> matrix;   // matrix only: (degree+1)^2 values
};

// `trilist`: a fast-path triangle list. Each vertex line holds the position, then the declared
// attributes in declaration order (`layout`), all as floats.
struct TriList {
    SourceLocation loc;
    std::vector<Setting> layout;   // e.g. {"n"}, {"t", [2]}, {"m", [1]}
    uint32_t vertex_count = 0;
    uint32_t triangle_count = 0;
    uint32_t border_count = 0;
    std::vector<int64_t> data;     // `data i j`
    uint32_t floats_per_vertex = 3;
    BulkVector<float> vertex_data;
    BulkVector<uint32_t> triangles;  // 3 (or 4 with labels) per triangle
    std::vector<uint32_t> border;
    std::vector<Approximation> approximations;
};

// `hair`: per-hair and per-vertex scalars plus the offset of each hair into them.
struct Hair {
    SourceLocation loc;
    std::string material;
    double radius = 0;
    int64_t approximate = -1;
    int64_t degree = 1;
    int64_t max_size = -1, max_depth = -1;
    std::vector<Setting> hair_data;    // per hair: n, m k, t k, radius, u k
    std::vector<Setting> vertex_data;  // per vertex: likewise
    BulkVector<float> scalars;
    BulkVector<uint32_t> offsets;
};

}  // namespace mirage

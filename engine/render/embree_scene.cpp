#include "engine/render/embree_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include "engine/refine/refined_mesh.h"
#include "engine/scene/triangulate.h"

namespace mirage {

namespace {

constexpr uint32_t kAbsent = UINT32_MAX;

// One Embree triangle geometry: a polygon group (triangulated), a trilist (as it is) or a
// refined mesh (engine/refine: free-form, subdivision or displaced surfaces; read like a trilist).
struct Geometry {
    const Group* group = nullptr;
    const TriList* trilist = nullptr;
    const RefinedMesh* refined = nullptr;
    std::vector<miTag> refined_materials;  // refined: its material_names as tags
    uint32_t triangles = 0;
    // Group: per triangle, three vector indices (Embree's index buffer), three vertex indices
    // (for the other references) and the polygon's material (index or label).
    std::vector<uint32_t> positions, vertices, materials;
    // Trilist and refined mesh: floats per vertex, ints per triangle (4 with a label first) and
    // attribute offsets.
    uint32_t per_vertex = 3, per_triangle = 3;
    uint32_t normal = kAbsent, deriv = kAbsent, deriv2 = kAbsent, motion = kAbsent;
    uint32_t tex_count = 0;
    uint32_t tex_offset[MAX_TEX] = {}, tex_dim[MAX_TEX] = {};
    // What Embree reads: the index buffer (three uint32 per triangle at `index_stride`) and the
    // object-space positions (three floats per vertex at `vertex_stride`, `vertex_count` of them).
    const uint32_t* index = nullptr;
    size_t index_stride = 0;
    const float* vertex = nullptr;
    size_t vertex_stride = 0;
    uint32_t vertex_count = 0;
    bool vertex_padded = false;  // safe to share: readable 4 bytes past the last position
};

struct ObjectScene {
    const Object* object = nullptr;
    RTCScene scene = nullptr;
    std::vector<Geometry> geoms;        // by geomID
    std::vector<miTag> material_tags;   // Object::material_names as tags (untagged objects)
    size_t triangles = 0;
};

struct InstanceRecord {
    const Placement* placement = nullptr;
    // Instanced: the object's Embree scene is referenced by an Embree instance. Flattened (an
    // object with one placement): its triangles sit in the top-level scene in world space.
    const ObjectScene* object = nullptr;
    float l2w[9] = {};     // local_to_world 3x3, row-vector convention (directions)
    float normal_m[9] = {};  // transpose of world_to_local's 3x3 (normals: n' = n * W2L^T)
    miTag material = 0;    // the placement's material
    std::vector<miTag> label_materials;  // material array of a tagged object, by label
    char face = 'a';
    unsigned mask = 0;
};

struct V3 {
    float x, y, z;
};
float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 to_v3(const Vec3f& v) { return {v.x, v.y, v.z}; }
V3 lerp3(V3 a, V3 b, V3 c, float w, float u, float v) {
    return {w * a.x + u * b.x + v * c.x, w * a.y + u * b.y + v * c.y, w * a.z + u * b.z + v * c.z};
}
// Row vector times a 3x3 row-major matrix.
V3 mul(V3 a, const float* m) {
    return {a.x * m[0] + a.y * m[3] + a.z * m[6], a.x * m[1] + a.y * m[4] + a.z * m[7], a.x * m[2] + a.y * m[5] + a.z * m[8]};
}
bool normalize(V3& a) {
    const float l = std::sqrt(dot(a, a));
    if (!(l > 0) || !std::isfinite(l)) return false;
    const float inv = 1 / l;
    a = {a.x * inv, a.y * inv, a.z * inv};
    return true;
}
miVector to_mi(V3 a) { return {a.x, a.y, a.z}; }

double setting_number(const Setting& s, size_t i) {
    return i < s.args.size() && !s.args[i].numbers.empty() ? s.args[i].numbers.front() : 0;
}

}  // namespace

struct EmbreeScene::Impl {
    RTCDevice device;
    const Database& db;
    const FlatScene& flat;
    Diagnostics& diags;
    RTCScene top = nullptr;
    std::vector<std::unique_ptr<ObjectScene>> objects;
    std::unordered_map<const Object*, ObjectScene*> by_object;
    std::vector<InstanceRecord> instances;  // one per placement
    // The top-level scene's geometries by geomID: an Embree instance of instances[instance]
    // (geometry null), or one flattened geometry of it.
    struct TopEntry {
        uint32_t instance;
        const Geometry* geometry;  // flattened: the geometry; instanced: null
        // Flattened: Embree's world-space Ng is cross(world edges) = det(L) L^-T cross(object
        // edges); -1 when det(L) < 0, so a mirrored placement keeps its object's front side.
        float ng_sign = 1;
    };
    std::vector<TopEntry> top_entries;
    EmbreeBuildPolicy policy;
    const RefinedScene* refined = nullptr;
    size_t triangles = 0;
    // Reused while triangulating.
    GroupTriangulator triangulator;
    std::vector<GroupTriangle> group_triangles;

    Impl(RTCDevice d, const Database& b, const FlatScene& s, Diagnostics& g, EmbreeBuildPolicy p, const RefinedScene* r)
        : device(d), db(b), flat(s), diags(g), policy(p), refined(r) {}

    miTag material_tag(const std::string& name) const {
        const Element* e = db.find(name);
        return e && e->kind == ElementKind::material ? e->tag : 0;
    }

    void warn_unsupported(const Object& o) {
        std::vector<const char*> kinds;
        bool surfaces = false, subdiv = false, cc = false;
        // Refined objects had their free-form and subdivision surfaces made into meshes (the
        // refinement reports its own problems).
        const bool refined_object = refined && refined->meshes_of(o);
        for (const Group& g : o.groups) {
            if (refined_object) break;
            surfaces |= !g.surfaces.empty();
            subdiv |= !g.subdivision_surfaces.empty();
            cc |= !g.ccmeshes.empty();
        }
        if (surfaces) kinds.push_back("free-form surfaces");
        if (subdiv) kinds.push_back("subdivision surfaces");
        if (cc) kinds.push_back("ccmeshes");
        if (!o.hair.empty()) kinds.push_back("hair");
        if (kinds.empty()) return;
        std::string list;
        for (size_t i = 0; i < kinds.size(); ++i) list += (i ? (i + 1 == kinds.size() ? " and " : ", ") : "") + std::string(kinds[i]);
        diags.warning(o.loc, "unsupported-geometry", "object \"" + o.name + "\": " + list + " are not rendered yet; skipped");
    }

    // Every reference of every vertex names an existing vector (the reader guarantees it for
    // what it reads; a database built otherwise might not).
    static bool group_valid(const Group& g) {
        const size_t n = size_t(g.vertex_count()) * g.layout.stride();
        const size_t vectors = g.vectors.size();
        for (size_t i = 0; i < n; ++i)
            if (g.vertices[i] >= vectors) return false;
        return true;
    }

    // The group's triangles (engine/scene/triangulate.h), as vector indices for Embree and
    // vertex indices for the shading state.
    void triangulate_group(Geometry& geo, const Group& g) {
        group_triangles.clear();
        triangulator.triangulate(g, group_triangles);
        const uint32_t s = g.layout.stride();
        geo.positions.reserve(group_triangles.size() * 3);
        geo.vertices.reserve(group_triangles.size() * 3);
        geo.materials.reserve(group_triangles.size());
        for (const GroupTriangle& t : group_triangles) {
            for (uint32_t v : t.vertex) {
                geo.positions.push_back(g.vertices[size_t(v) * s]);
                geo.vertices.push_back(v);
            }
            geo.materials.push_back(t.material);
        }
        geo.triangles = static_cast<uint32_t>(geo.materials.size());
    }

    // The group's Embree buffers: its triangles' vector indices and the vector table.
    bool group_buffers(Geometry& geo, const Group& g) {
        if (geo.triangles == 0) return false;
        geo.index = geo.positions.data();
        geo.index_stride = 3 * sizeof(uint32_t);
        geo.vertex = &g.vectors.front().x;
        geo.vertex_stride = sizeof(Vec3f);
        geo.vertex_count = *std::max_element(geo.positions.begin(), geo.positions.end()) + 1;
        // Embree reads each vertex with a 16-byte load: a vector after the last one used pads it,
        // so the table can be shared as it is.
        geo.vertex_padded = geo.vertex_count < g.vectors.size();
        return true;
    }

    // An Embree triangle geometry of `geo`: in object space (vertices shared where they can be),
    // or, for a flattened placement, in world space (`to_world`: its local_to_world).
    RTCGeometry embree_geometry(const Geometry& geo, const Matrix4* to_world) {
        RTCGeometry eg = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(eg, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, geo.index, 0, geo.index_stride,
                                   geo.triangles);
        if (!to_world && geo.vertex_padded) {
            rtcSetSharedGeometryBuffer(eg, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, geo.vertex, 0, geo.vertex_stride,
                                       geo.vertex_count);
            return eg;
        }
        auto* out = static_cast<float*>(rtcSetNewGeometryBuffer(eg, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                3 * sizeof(float), geo.vertex_count));
        const auto* bytes = reinterpret_cast<const unsigned char*>(geo.vertex);
        for (uint32_t i = 0; i < geo.vertex_count; ++i) {
            float p[3];
            std::memcpy(p, bytes + size_t(i) * geo.vertex_stride, sizeof p);
            if (to_world) {
                // Row vector times the 4x4 (translation in m[12..14]), in double like the instance path.
                const auto& m = to_world->m;
                for (int c = 0; c < 3; ++c)
                    out[3 * i + size_t(c)] = static_cast<float>(double(p[0]) * m[size_t(c)] + double(p[1]) * m[size_t(4 + c)] +
                                                                double(p[2]) * m[size_t(8 + c)] + m[size_t(12 + c)]);
            } else {
                std::memcpy(out + 3 * size_t(i), p, sizeof p);
            }
        }
        return eg;
    }

    // The trilist's attribute layout and Embree buffers; false if it has no usable triangles.
    bool trilist_buffers(Geometry& geo, const TriList& t, const Object& o) {
        geo.per_vertex = t.floats_per_vertex;
        geo.per_triangle = o.tagged ? 4 : 3;
        if (geo.per_vertex < 3) return false;
        const uint32_t nv = static_cast<uint32_t>(std::min<size_t>(t.vertex_count, t.vertex_data.size() / geo.per_vertex));
        const uint32_t nt = static_cast<uint32_t>(std::min<size_t>(t.triangle_count, t.triangles.size() / geo.per_triangle));
        const uint32_t skip = geo.per_triangle - 3;
        for (size_t i = 0; i < size_t(nt) * geo.per_triangle; ++i)
            if (i % geo.per_triangle >= skip && t.triangles[i] >= nv) return false;  // reported by the reader
        if (nt == 0 || nv == 0) return false;
        uint32_t off = 3;
        for (const Setting& s : t.layout) {
            if (s.key == "n") geo.normal = off, off += 3;
            else if (s.key == "d") geo.deriv = off, off += 6;
            else if (s.key == "d2") geo.deriv2 = off, off += 9;
            else if (s.key == "b" || s.key == "m") {
                if (s.key == "m" && geo.motion == kAbsent) geo.motion = off;
                off += 3 * static_cast<uint32_t>(s.args.empty() ? 1 : setting_number(s, 0));
            }
            else if (s.key == "t" || s.key == "u") {
                for (size_t i = 0; i < s.args.size(); ++i) {
                    const uint32_t dim = static_cast<uint32_t>(setting_number(s, i));
                    if (s.key == "t" && geo.tex_count < MAX_TEX) {
                        geo.tex_offset[geo.tex_count] = off;
                        geo.tex_dim[geo.tex_count++] = std::min(dim, 3u);
                    }
                    off += dim;
                }
            }
        }
        if (off != geo.per_vertex) return false;
        geo.triangles = nt;
        geo.index = t.triangles.data() + skip;
        geo.index_stride = geo.per_triangle * sizeof(uint32_t);
        geo.vertex = t.vertex_data.data();
        geo.vertex_stride = geo.per_vertex * sizeof(float);
        geo.vertex_count = nv;
        geo.vertex_padded = geo.per_vertex >= 4;  // the next attribute float pads the 16-byte load
        return true;
    }

    // A refined mesh's layout and Embree buffers (engine/refine/refined_mesh.h); false if it has
    // no usable triangles.
    bool refined_buffers(Geometry& geo, const RefinedMesh& r) {
        geo.per_vertex = r.floats_per_vertex();
        geo.per_triangle = 3;
        const uint32_t nv = r.vertex_count(), nt = r.triangle_count();
        if (nv == 0 || nt == 0) return false;
        for (size_t i = 0; i < size_t(nt) * 3; ++i)
            if (r.triangles[i] >= nv) return false;
        if (!r.materials.empty() && r.materials.size() != nt) return false;
        if (r.has_normal) geo.normal = r.normal_offset();
        if (r.has_derivs) geo.deriv = r.derivs_offset();
        if (r.has_derivs2) geo.deriv2 = r.derivs2_offset();
        for (size_t i = 0; i < r.tex_dims.size() && geo.tex_count < MAX_TEX; ++i) {
            geo.tex_offset[geo.tex_count] = r.tex_offset(i);
            geo.tex_dim[geo.tex_count++] = std::min<uint32_t>(r.tex_dims[i], 3u);
        }
        for (const std::string& m : r.material_names) geo.refined_materials.push_back(material_tag(m));
        geo.triangles = nt;
        geo.index = r.triangles.data();
        geo.index_stride = 3 * sizeof(uint32_t);
        geo.vertex = r.vertex_data.data();
        geo.vertex_stride = geo.per_vertex * sizeof(float);
        geo.vertex_count = nv;
        geo.vertex_padded = geo.per_vertex >= 4;
        return true;
    }

    // The object's triangles, built on first use; null if it has none. Its Embree scene is made
    // only when a placement instances it (instance_scene).
    ObjectScene* object_scene(const Object& o) {
        auto it = by_object.find(&o);
        if (it != by_object.end()) return it->second;
        warn_unsupported(o);
        auto os = std::make_unique<ObjectScene>();
        os->object = &o;
        const std::vector<RefinedMesh>* meshes = refined ? refined->meshes_of(o) : nullptr;
        auto replaced = [&](const Group& g) {
            if (meshes)
                for (const RefinedMesh& r : *meshes)
                    if (r.replaces == &g) return true;
            return false;
        };
        for (const Group& g : o.groups) {
            if (g.polygons.empty() || replaced(g)) continue;
            if (!group_valid(g)) {
                diags.warning(g.loc, "bad-geometry", "object \"" + o.name + "\": a group references missing vectors; skipped");
                continue;
            }
            Geometry geo;
            geo.group = &g;
            triangulate_group(geo, g);
            if (group_buffers(geo, g)) os->geoms.push_back(std::move(geo));
        }
        for (const TriList& t : o.trilists) {
            Geometry geo;
            geo.trilist = &t;
            if (trilist_buffers(geo, t, o)) os->geoms.push_back(std::move(geo));
        }
        if (meshes)
            for (const RefinedMesh& r : *meshes) {
                Geometry geo;
                geo.refined = &r;
                if (refined_buffers(geo, r)) os->geoms.push_back(std::move(geo));
                else if (r.triangle_count())
                    diags.warning(r.loc, "bad-geometry", "object \"" + o.name + "\": a refined surface is inconsistent; skipped");
            }
        ObjectScene* result = nullptr;
        if (!os->geoms.empty()) {
            for (const Geometry& geo : os->geoms) os->triangles += geo.triangles;
            for (const std::string& m : o.material_names) os->material_tags.push_back(material_tag(m));
            triangles += os->triangles;
            result = os.get();
            objects.push_back(std::move(os));
        }
        by_object.emplace(&o, result);
        return result;
    }

    // The object's own Embree scene (object space), built on first use.
    RTCScene instance_scene(ObjectScene& os) {
        if (os.scene) return os.scene;
        os.scene = rtcNewScene(device);
        rtcSetSceneFlags(os.scene, RTC_SCENE_FLAG_ROBUST);  // no accuracy-reducing shortcuts
        for (size_t i = 0; i < os.geoms.size(); ++i) {
            RTCGeometry eg = embree_geometry(os.geoms[i], nullptr);
            rtcCommitGeometry(eg);
            rtcAttachGeometryByID(os.scene, eg, static_cast<unsigned>(i));
            rtcReleaseGeometry(eg);
        }
        rtcCommitScene(os.scene);
        return os.scene;
    }

    InstanceRecord record_of(const Placement& p, const ObjectScene& os) {
        InstanceRecord r;
        r.placement = &p;
        r.object = &os;
        const auto& l = p.local_to_world.m;
        const auto& w = p.world_to_local.m;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
                r.l2w[i * 3 + j] = static_cast<float>(l[static_cast<size_t>(i * 4 + j)]);
                r.normal_m[i * 3 + j] = static_cast<float>(w[static_cast<size_t>(j * 4 + i)]);
            }
        if (!p.materials.empty()) r.material = material_tag(p.materials.front());
        if (p.material_array && os.object->tagged)
            for (const std::string& m : p.materials) r.label_materials.push_back(material_tag(m));
        r.face = p.flags.face;
        const ResolvedFlags& f = p.flags;
        unsigned mask = (f.visible ? kMaskEye : 0u) | (f.shadow & 1 ? kMaskShadow : 0u) |
                        (f.reflection & 1 ? kMaskReflection : 0u) | (f.refraction & 1 ? kMaskRefraction : 0u) |
                        (f.transparency & 1 ? kMaskTransparency : 0u);
        if (mask) mask |= kMaskProbe;
        r.mask = mask;
        return r;
    }

    void attach_top(RTCGeometry eg, unsigned mask, uint32_t instance, const Geometry* geometry, float ng_sign = 1) {
        rtcSetGeometryMask(eg, mask);
        rtcCommitGeometry(eg);
        rtcAttachGeometryByID(top, eg, static_cast<unsigned>(top_entries.size()));
        rtcReleaseGeometry(eg);
        top_entries.push_back({instance, geometry, ng_sign});
    }

    // An Embree instance of the object's scene.
    void add_instance(const Placement& p, ObjectScene& os) {
        const auto& l = p.local_to_world.m;
        // Embree's 3x4 column-major matrix maps column vectors: its columns are the rows of our
        // row-vector matrix (x, y, z axes, then the translation in m[12..14]).
        float xfm[12];
        for (int row = 0; row < 4; ++row)
            for (int c = 0; c < 3; ++c) xfm[row * 3 + c] = static_cast<float>(l[static_cast<size_t>(row * 4 + c)]);
        RTCGeometry eg = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
        rtcSetGeometryInstancedScene(eg, instance_scene(os));
        rtcSetGeometryTransform(eg, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
        instances.push_back(record_of(p, os));
        attach_top(eg, instances.back().mask, uint32_t(instances.size() - 1), nullptr);
    }

    // The object's triangles in world space in the top-level scene (its only placement).
    void add_flattened(const Placement& p, const ObjectScene& os) {
        instances.push_back(record_of(p, os));
        const auto index = uint32_t(instances.size() - 1);
        const auto& l = p.local_to_world.m;
        const double det = l[0] * (l[5] * l[10] - l[6] * l[9]) - l[1] * (l[4] * l[10] - l[6] * l[8]) +
                           l[2] * (l[4] * l[9] - l[5] * l[8]);
        for (const Geometry& geo : os.geoms)
            attach_top(embree_geometry(geo, &p.local_to_world), instances.back().mask, index, &geo, det < 0 ? -1.0f : 1.0f);
    }
};

EmbreeScene::EmbreeScene(RTCDevice device, const Database& db, const FlatScene& scene, Diagnostics& diags,
                         EmbreeBuildPolicy policy, const RefinedScene* refined)
    : impl_(std::make_unique<Impl>(device, db, scene, diags, policy, refined)) {}

EmbreeScene::~EmbreeScene() {
    if (impl_->top) rtcReleaseScene(impl_->top);
    for (auto& os : impl_->objects)
        if (os->scene) rtcReleaseScene(os->scene);
}

bool EmbreeScene::build() {
    Impl& m = *impl_;
    if (m.top) return true;
    rtcGetDeviceError(m.device);  // clear an earlier, unrelated error
    m.top = rtcNewScene(m.device);
    rtcSetSceneFlags(m.top, RTC_SCENE_FLAG_ROBUST);
    auto placed = [](const Placement& p) { return p.item && p.item->kind == ElementKind::object && p.instance; };
    std::unordered_map<const Element*, size_t> placements;
    for (const Placement& p : m.flat.objects)
        if (placed(p)) ++placements[p.item];
    for (const Placement& p : m.flat.objects) {
        if (!placed(p)) continue;
        ObjectScene* os = m.object_scene(static_cast<const Object&>(*p.item));
        if (!os) continue;
        if (m.policy.flatten_single_placements && placements[p.item] == 1) m.add_flattened(p, *os);
        else m.add_instance(p, *os);
    }
    rtcCommitScene(m.top);
    if (rtcGetDeviceError(m.device) != RTC_ERROR_NONE) {
        m.diags.error(SourceLocation{}, "embree", "Embree failed to build the scene's acceleration structures");
        return false;
    }
    return true;
}

RTCScene EmbreeScene::scene() const { return impl_->top; }
size_t EmbreeScene::triangle_count() const { return impl_->triangles; }
size_t EmbreeScene::instance_count() const { return impl_->instances.size(); }

char EmbreeScene::face_of(const RTCRayHit& rh) const {
    const unsigned id = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID ? rh.hit.instID[0] : rh.hit.geomID;
    return id < impl_->top_entries.size() ? impl_->instances[impl_->top_entries[id].instance].face : 'a';
}

bool EmbreeScene::any_face_restriction() const {
    for (const InstanceRecord& r : impl_->instances)
        if (r.face != 'a') return true;
    return false;
}

bool EmbreeScene::any_embree_instance() const {
    for (const Impl::TopEntry& e : impl_->top_entries)
        if (!e.geometry) return true;
    return false;
}

std::vector<miTag> EmbreeScene::materials() const {
    std::vector<miTag> tags;
    auto add = [&](miTag t) {
        if (t && std::find(tags.begin(), tags.end(), t) == tags.end()) tags.push_back(t);
    };
    for (const InstanceRecord& r : impl_->instances) {
        add(r.material);
        for (miTag t : r.label_materials) add(t);
        for (miTag t : r.object->material_tags) add(t);
    }
    return tags;
}

// The geometric normal from Embree's Ng, cross(p1 - p0, p2 - p0): in object space for an
// instanced hit (then taken to world space like a normal), in world space for a flattened one
// (negated where the placement mirrors).
static V3 world_ng(V3 ng, bool instanced, float ng_sign, const float* normal_m) {
    if (instanced) ng = mul(ng, normal_m);
    else if (ng_sign < 0) ng = {-ng.x, -ng.y, -ng.z};
    return ng;
}

miVector EmbreeScene::geometric_normal(const RTCRayHit& rh) const {
    const bool instanced = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID;
    const Impl::TopEntry& top = impl_->top_entries[instanced ? rh.hit.instID[0] : rh.hit.geomID];
    return to_mi(world_ng({rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}, instanced, top.ng_sign, impl_->instances[top.instance].normal_m));
}

miVector EmbreeScene::geometric_normal(const RTCRayHit16& p, int i) const {
    const bool instanced = p.hit.instID[0][i] != RTC_INVALID_GEOMETRY_ID;
    const Impl::TopEntry& top = impl_->top_entries[instanced ? p.hit.instID[0][i] : p.hit.geomID[i]];
    return to_mi(world_ng({p.hit.Ng_x[i], p.hit.Ng_y[i], p.hit.Ng_z[i]}, instanced, top.ng_sign,
                          impl_->instances[top.instance].normal_m));
}

void EmbreeScene::fill_state(const RTCRayHit& rh, miState& state, HitStorage& storage, HitFacts* facts) const {
    // An instance hit names the Embree instance (instID) and the object's geometry; a flattened
    // hit names the top-level geometry.
    const bool instanced = rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID;
    const Impl::TopEntry& top = impl_->top_entries[instanced ? rh.hit.instID[0] : rh.hit.geomID];
    const InstanceRecord& inst = impl_->instances[top.instance];
    const ObjectScene& os = *inst.object;
    const Geometry& geo = instanced ? os.geoms[rh.hit.geomID] : *top.geometry;
    const uint32_t prim = rh.hit.primID;
    const float u = rh.hit.u, v = rh.hit.v, w = 1 - u - v;

    V3 dir{rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z};
    const float t = rh.ray.tfar;
    state.point = hit_point(rh);
    const float dir_len = std::sqrt(dot(dir, dir));
    state.dist = double(t) * dir_len;
    if (dir_len > 0) {
        const float inv = 1 / dir_len;
        dir = {dir.x * inv, dir.y * inv, dir.z * inv};
    }

    // Attribute access per source: a vector by slot of a group vertex, or floats of a trilist vertex.
    uint32_t vert[3];
    const float* tv[3] = {};
    if (geo.group) {
        for (int k = 0; k < 3; ++k) vert[k] = geo.vertices[size_t(prim) * 3 + size_t(k)];
    } else {
        // Trilist or refined mesh: float vertices behind geo.vertex, indices behind geo.index.
        const uint32_t* tri = geo.index + size_t(prim) * geo.per_triangle;
        for (int k = 0; k < 3; ++k) {
            vert[k] = tri[k];
            tv[k] = geo.vertex + size_t(tri[k]) * geo.per_vertex;
        }
    }
    auto group_slot = [&](uint32_t slot) {
        const Group& g = *geo.group;
        const uint32_t s = g.layout.stride();
        return lerp3(to_v3(g.vectors[g.vertices[size_t(vert[0]) * s + slot]]), to_v3(g.vectors[g.vertices[size_t(vert[1]) * s + slot]]),
                     to_v3(g.vectors[g.vertices[size_t(vert[2]) * s + slot]]), w, u, v);
    };
    auto tri_floats = [&](uint32_t off, uint32_t dim) {
        float r[3] = {0, 0, 0};
        for (uint32_t d = 0; d < dim; ++d) r[d] = w * tv[0][off + d] + u * tv[1][off + d] + v * tv[2][off + d];
        return V3{r[0], r[1], r[2]};
    };

    V3 ng = world_ng({rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z}, instanced, top.ng_sign, inst.normal_m);
    if (!normalize(ng)) ng = {0, 0, 1};
    V3 n = ng;
    bool have_n = false;
    if (geo.group && geo.group->layout.normal) {
        n = mul(group_slot(1), inst.normal_m);
        have_n = true;
    } else if (!geo.group && geo.normal != kAbsent) {
        n = mul(tri_floats(geo.normal, 3), inst.normal_m);
        have_n = true;
    }
    if (have_n && !normalize(n)) n = ng;
    state.inv_normal = miFALSE;
    if (dot(ng, dir) > 0) {
        ng = {-ng.x, -ng.y, -ng.z};
        n = {-n.x, -n.y, -n.z};
        state.inv_normal = miTRUE;
    }
    state.normal_geom = to_mi(ng);
    state.normal = to_mi(n);
    state.dot_nd = dot(n, dir);
    state.bary[0] = w;
    state.bary[1] = u;
    state.bary[2] = v;
    state.bary[3] = 0;
    state.pri = const_cast<Geometry*>(&geo);
    state.pri_idx = static_cast<int>(prim);
    state.instance = inst.placement->instance->tag;
    state.label = os.object->label ? static_cast<miUint>(*os.object->label) : 0u;

    // Material: the polygon's (by name, or by label into the instance's array), else the instance's.
    uint32_t pm = kNoMaterial;
    if (geo.group) pm = geo.materials[prim];
    else if (geo.per_triangle == 4) pm = geo.trilist->triangles[size_t(prim) * 4];
    miTag material = inst.material;
    if (geo.refined) {
        // A refined mesh names its materials itself (labels in a tagged object).
        if (!geo.refined->materials.empty()) pm = geo.refined->materials[prim];
        if (pm != kNoMaterial && os.object->tagged) {
            if (pm < inst.label_materials.size() && inst.label_materials[pm]) material = inst.label_materials[pm];
        } else if (pm < geo.refined_materials.size() && geo.refined_materials[pm]) {
            material = geo.refined_materials[pm];
        }
    } else if (pm != kNoMaterial) {
        if (os.object->tagged) {
            if (pm < inst.label_materials.size() && inst.label_materials[pm]) material = inst.label_materials[pm];
        } else if (pm < os.material_tags.size() && os.material_tags[pm]) {
            material = os.material_tags[pm];
        }
    }
    state.material = material;

    // Texture spaces, bump bases and derivatives, in the object's spaces (derivatives to world).
    state.tex_list = storage.tex;
    state.bump_x_list = storage.bump_x;
    state.bump_y_list = storage.bump_y;
    state.derivs = storage.derivs;
    for (miVector& d : storage.derivs) d = {0, 0, 0};
    int textures = 0;
    bool derivs = false, derivs2 = false;
    if (geo.group) {
        const VertexLayout& L = geo.group->layout;
        derivs = L.deriv == 2 || L.deriv == 5;
        derivs2 = L.deriv == 3 || L.deriv == 5;
        const uint32_t first_deriv = 1u + L.normal;
        if (L.deriv == 2 || L.deriv == 5)
            for (uint32_t k = 0; k < 2; ++k) storage.derivs[k] = to_mi(mul(group_slot(first_deriv + k), inst.l2w));
        if (L.deriv == 3 || L.deriv == 5) {
            const uint32_t base = first_deriv + (L.deriv == 5 ? 2u : 0u);
            for (uint32_t k = 0; k < 3; ++k) storage.derivs[2 + k] = to_mi(mul(group_slot(base + k), inst.l2w));
        }
        const uint32_t per_tex = L.tex_bump ? 3u : 1u;
        textures = std::min<int>(L.tex, MAX_TEX);
        for (int i = 0; i < textures; ++i) {
            const uint32_t slot = first_deriv + L.deriv + static_cast<uint32_t>(i) * per_tex;
            storage.tex[i] = to_mi(group_slot(slot));
            if (L.tex_bump) {
                storage.bump_x[i] = to_mi(group_slot(slot + 1));
                storage.bump_y[i] = to_mi(group_slot(slot + 2));
            }
        }
    } else {
        derivs = geo.deriv != kAbsent;
        derivs2 = geo.deriv2 != kAbsent;
        if (geo.deriv != kAbsent)
            for (uint32_t k = 0; k < 2; ++k) storage.derivs[k] = to_mi(mul(tri_floats(geo.deriv + 3 * k, 3), inst.l2w));
        if (geo.deriv2 != kAbsent)
            for (uint32_t k = 0; k < 3; ++k) storage.derivs[2 + k] = to_mi(mul(tri_floats(geo.deriv2 + 3 * k, 3), inst.l2w));
        textures = static_cast<int>(geo.tex_count);
        for (uint32_t i = 0; i < geo.tex_count; ++i) storage.tex[i] = to_mi(tri_floats(geo.tex_offset[i], geo.tex_dim[i]));
    }

    // Motion: the first motion vector of the vertices (object space, one shutter interval),
    // interpolated and taken to world space like a direction; zero without one.
    state.motion = {0, 0, 0};
    if (geo.group && geo.group->layout.motion) {
        const VertexLayout& L = geo.group->layout;
        const uint32_t slot = 1u + L.normal + L.deriv + L.tex * (L.tex_bump ? 3u : 1u);
        state.motion = to_mi(mul(group_slot(slot), inst.l2w));
    } else if (!geo.group && geo.motion != kAbsent) {
        state.motion = to_mi(mul(tri_floats(geo.motion, 3), inst.l2w));
    }
    if (facts) *facts = {textures, derivs, derivs2};
}

bool EmbreeScene::triangle_vectors(const void* pri, int pri_idx, int which, int space, miVector out[3]) {
    if (!pri || pri_idx < 0) return false;
    const Geometry& geo = *static_cast<const Geometry*>(pri);
    const size_t prim = size_t(pri_idx);
    if (prim >= geo.triangles) return false;
    const bool per_space = which == 't' || which == 'u' || which == 'v';
    if (per_space && (space < 0 || space >= MAX_TEX)) return false;
    if (geo.group) {
        const Group& g = *geo.group;
        const VertexLayout& L = g.layout;
        const uint32_t stride = L.stride(), per_tex = L.tex_bump ? 3u : 1u;
        uint32_t slot = 0;
        switch (which) {
            case 'p': slot = 0; break;
            case 'n':
                if (!L.normal) return false;
                slot = 1;
                break;
            case 't': case 'u': case 'v':
                if (space >= int(L.tex) || (which != 't' && !L.tex_bump)) return false;
                slot = 1u + L.normal + L.deriv + uint32_t(space) * per_tex + (which == 'u' ? 1u : which == 'v' ? 2u : 0u);
                break;
            case 'm':
                if (!L.motion) return false;
                slot = 1u + L.normal + L.deriv + L.tex * per_tex;
                break;
            default: return false;
        }
        for (size_t k = 0; k < 3; ++k)
            out[k] = to_mi(to_v3(g.vectors[g.vertices[size_t(geo.vertices[prim * 3 + k]) * stride + slot]]));
        return true;
    }
    // Trilists and refined meshes: float attributes at known offsets.
    uint32_t offset = 0, dims = 3;
    switch (which) {
        case 'p': offset = 0; break;
        case 'n':
            if (geo.normal == kAbsent) return false;
            offset = geo.normal;
            break;
        case 't':
            if (uint32_t(space) >= geo.tex_count) return false;
            offset = geo.tex_offset[space], dims = geo.tex_dim[space];
            break;
        case 'm':
            if (geo.motion == kAbsent) return false;
            offset = geo.motion;
            break;
        default: return false;  // no bump bases in these
    }
    const uint32_t* tri = geo.index + prim * geo.per_triangle;
    for (int k = 0; k < 3; ++k) {
        const float* tv = geo.vertex + size_t(tri[k]) * geo.per_vertex + offset;
        float t[3] = {0, 0, 0};
        for (uint32_t d = 0; d < dims && d < 3; ++d) t[d] = tv[d];
        out[k] = {t[0], t[1], t[2]};
    }
    return true;
}

bool EmbreeScene::triangle_texture(const void* pri, int pri_idx, int space, miVector pos[3], miVector tex[3]) {
    return triangle_vectors(pri, pri_idx, 't', space, tex) && triangle_vectors(pri, pri_idx, 'p', 0, pos);
}

}  // namespace mirage

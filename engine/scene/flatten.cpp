#include "flatten.h"

#include <algorithm>
#include <unordered_set>

namespace mirage {

namespace {

struct Inherited {
    InstanceFlags flags;
    std::vector<std::string> materials;
    bool material_array = false;
    bool material_locked = false;  // an upper instance forced its material
    std::optional<LightList> lights, shadow_lights;
    // Motion: the world-to-local matrix at shutter close, composed like the static one from each
    // instance's `motion transform` (or its static transform where it has none).
    Matrix4 motion_w2l;
    bool has_motion = false;
    bool motion_off = false;
};

struct Walker {
    const Database& db;
    const RenderJob& job;
    const FlattenPolicy& policy;
    Diagnostics& diags;
    FlatScene& out;
    std::vector<const Element*> stack;  // instances and groups being visited (cycle check)
    std::vector<std::string> path;
    bool ok = true;
    bool camera_found = false;
    uint64_t placements = 0;
    std::unordered_set<const Object*> warned_singular;

    static void inherit_flag(uint8_t& cur, uint8_t v) {
        if (v) cur = v;
    }

    void visit_group(const InstGroup& g, const Matrix4& w2l, const Inherited& inh, uint32_t depth) {
        if (std::find(stack.begin(), stack.end(), &g) != stack.end()) {
            diags.error(g.loc, "instance-cycle", "instgroup \"" + g.name + "\" contains itself");
            ok = false;
            return;
        }
        stack.push_back(&g);
        for (const auto& m : g.members) {
            const Element* e = db.find(m);
            if (!e) {
                diags.error(g.loc, "undefined-element", "instgroup \"" + g.name + "\" lists \"" + m + "\", which is not defined");
                ok = false;
                continue;
            }
            if (e->kind != ElementKind::instance) {
                diags.error(g.loc, "wrong-element", "instgroup \"" + g.name + "\" lists \"" + m + "\", a " +
                                                        element_kind_name(e->kind) + "; members must be instances");
                ok = false;
                continue;
            }
            visit_instance(static_cast<const Instance&>(*e), w2l, inh, depth + 1);
            if (!ok && placements > policy.max_placements) break;
        }
        stack.pop_back();
    }

    void visit_instance(const Instance& in, const Matrix4& parent_w2l, const Inherited& parent, uint32_t depth) {
        if (in.hide) return;  // a hidden instance removes its whole subtree
        if (depth > policy.max_depth) {
            diags.error(in.loc, "limit", "instance tree deeper than " + std::to_string(policy.max_depth) + " levels");
            ok = false;
            return;
        }
        if (std::find(stack.begin(), stack.end(), &in) != stack.end()) {
            diags.error(in.loc, "instance-cycle", "instance \"" + in.name + "\" contains itself");
            ok = false;
            return;
        }
        Inherited inh = parent;
        inherit_flag(inh.flags.visible, in.flags.visible);
        inherit_flag(inh.flags.shadow, in.flags.shadow);
        inherit_flag(inh.flags.shadowmap, in.flags.shadowmap);
        inherit_flag(inh.flags.trace, in.flags.trace);
        inherit_flag(inh.flags.reflection, in.flags.reflection);
        inherit_flag(inh.flags.refraction, in.flags.refraction);
        inherit_flag(inh.flags.transparency, in.flags.transparency);
        inherit_flag(inh.flags.caustic, in.flags.caustic);
        inherit_flag(inh.flags.globillum, in.flags.globillum);
        inherit_flag(inh.flags.finalgather, in.flags.finalgather);
        inherit_flag(inh.flags.select, in.flags.select);
        inherit_flag(inh.flags.hardware, in.flags.hardware);
        if (in.flags.face) inh.flags.face = in.flags.face;
        if (!in.materials.empty() && !inh.material_locked) {
            inh.materials = in.materials;
            inh.material_array = in.material_array;
            inh.material_locked = in.material_override;
        }
        if (in.lights) inh.lights = in.lights;
        if (in.shadow_lights) inh.shadow_lights = in.shadow_lights;
        // A singular matrix is replaced by the identity for this instance only.
        Matrix4 own = in.transform, unused;
        if (!invert(own, unused)) {
            diags.warning(in.loc, "singular-matrix", "instance \"" + in.name + "\" has a singular transform; using the identity");
            own = Matrix4::identity();
        }
        Matrix4 own_motion = in.motion_transform ? *in.motion_transform : own;
        if (in.motion_transform && !invert(own_motion, unused)) {
            diags.warning(in.loc, "singular-matrix", "instance \"" + in.name + "\" has a singular motion transform; using its static transform");
            own_motion = own;
        }
        inh.motion_w2l = multiply(parent.motion_w2l, own_motion);
        inh.has_motion = parent.has_motion || in.motion_transform.has_value();
        inh.motion_off = parent.motion_off || in.motion_off;

        Matrix4 w2l = multiply(parent_w2l, own);
        path.push_back(in.name);
        stack.push_back(&in);
        const Element* item = db.find(in.item);
        if (!item) {
            if (!in.item.empty()) {
                diags.error(in.loc, "undefined-element", "instance \"" + in.name + "\" instances \"" + in.item +
                                                             "\", which is not defined");
                ok = false;
            }
        } else if (item->kind == ElementKind::instgroup) {
            visit_group(static_cast<const InstGroup&>(*item), w2l, inh, depth);
        } else if (item->kind == ElementKind::object || item->kind == ElementKind::light ||
                   item->kind == ElementKind::camera) {
            place(in, *item, w2l, inh);
        } else {
            diags.error(in.loc, "wrong-element", "instance \"" + in.name + "\" instances a " +
                                                     element_kind_name(item->kind) +
                                                     "; expected an object, light, camera or instgroup");
            ok = false;
        }
        stack.pop_back();
        path.pop_back();
    }

    uint8_t mode(uint8_t inherited, const std::optional<uint8_t>& own) const {
        uint8_t base = own ? *own : (policy.unset_flags_on ? 3 : 0);
        return static_cast<uint8_t>((base | (inherited & 3)) & ~((inherited >> 2) & 3));
    }
    bool boolean(uint8_t inherited, const std::optional<bool>& own) const {
        if (inherited == 2) return true;
        if (inherited == 1) return false;
        return own ? *own : policy.unset_flags_on;
    }

    // The object's `transform` as a world -> object factor, by the policy; false if there is none
    // to apply (absent, ignored, or singular: warned once per object).
    bool object_matrix(const Object& o, Matrix4& factor) {
        if (!o.transform || policy.object_transform == ObjectTransform::ignore) return false;
        Matrix4 inverse;
        if (!invert(*o.transform, inverse)) {
            if (warned_singular.insert(&o).second)
                diags.warning(o.loc, "singular-matrix", "object \"" + o.name + "\" has a singular transform; not applied");
            return false;
        }
        factor = policy.object_transform == ObjectTransform::world_to_object ? *o.transform : inverse;
        return true;
    }

    void place(const Instance& in, const Element& item, const Matrix4& w2l, const Inherited& inh) {
        if (++placements > policy.max_placements) {
            if (placements == policy.max_placements + 1)
                diags.error(in.loc, "limit", "more than " + std::to_string(policy.max_placements) + " placements");
            ok = false;
            return;
        }
        Placement p;
        p.path = path;
        p.instance = &in;
        p.item = &item;
        p.world_to_local = w2l;
        Matrix4 motion_w2l = inh.motion_w2l;
        if (item.kind == ElementKind::object) {
            // The object's own matrix, if any, is the innermost factor (world -> object by default).
            const auto& o = static_cast<const Object&>(item);
            Matrix4 own;
            if (object_matrix(o, own)) {
                p.world_to_local = multiply(w2l, own);
                motion_w2l = multiply(inh.motion_w2l, own);
            }
        }
        if (!invert(p.world_to_local, p.local_to_world)) {  // each factor is regular; only rounding can do this
            diags.warning(in.loc, "singular-matrix", "the placement of instance \"" + in.name +
                                                         "\" is singular; using the identity");
            p.world_to_local = Matrix4::identity();
            p.local_to_world = Matrix4::identity();
        }
        if (inh.has_motion && !inh.motion_off) p.motion_world_to_local = motion_w2l;
        p.materials = inh.materials;
        p.material_array = inh.material_array;
        p.lights = inh.lights;
        p.shadow_lights = inh.shadow_lights;
        if (item.kind == ElementKind::object) {
            const auto& o = static_cast<const Object&>(item);
            ResolvedFlags& f = p.flags;
            const InstanceFlags& i = inh.flags;
            f.visible = boolean(i.visible, o.flags.visible);
            f.shadowmap = boolean(i.shadowmap, o.flags.shadowmap);
            f.select = boolean(i.select, o.flags.select);
            f.hardware = boolean(i.hardware, o.flags.hardware);
            // instance `trace on|off` forces reflection, refraction and finalgather; off keeps
            // receiving, as `trace off` on an object does.
            uint8_t trace = i.trace == 2 ? 3 : i.trace == 1 ? 6 : 0;
            f.shadow = mode(i.shadow, o.flags.shadow);
            f.reflection = mode(i.reflection ? i.reflection : trace, o.flags.reflection);
            f.refraction = mode(i.refraction ? i.refraction : trace, o.flags.refraction);
            f.finalgather = mode(i.finalgather ? i.finalgather : trace, o.flags.finalgather);
            f.transparency = mode(i.transparency, o.flags.transparency);
            f.caustic = mode(i.caustic, o.flags.caustic);
            f.globillum = mode(i.globillum, o.flags.globillum);
            f.face = i.face ? i.face : o.flags.face ? o.flags.face : 'a';
            out.objects.push_back(std::move(p));
        } else if (item.kind == ElementKind::light) {
            out.lights.push_back(std::move(p));
        } else {
            if (in.name == job.camera_instance) {
                if (camera_found) {
                    diags.warning(in.loc, "camera-instanced-twice",
                                  "camera instance \"" + in.name + "\" appears twice under the root; using the first");
                    return;
                }
                camera_found = true;
                out.camera = static_cast<const Camera*>(&item);
                out.camera_placement = std::move(p);
            }
        }
    }
};

}  // namespace

bool flatten(const Database& db, const RenderJob& job, const FlattenPolicy& policy, Diagnostics& diags,
             FlatScene& out) {
    out = FlatScene{};
    const auto* root = db.find_as<InstGroup>(job.root, ElementKind::instgroup);
    if (!root) {
        diags.error(job.loc, "undefined-element", "render root \"" + job.root + "\" is not a defined instgroup");
        return false;
    }
    out.options = db.find_as<Options>(job.options, ElementKind::options);
    if (!out.options) {
        diags.error(job.loc, "undefined-element", "render options \"" + job.options + "\" are not defined");
        return false;
    }
    Walker w{db, job, policy, diags, out, {}, {}, true, false, 0, {}};
    w.visit_group(*root, Matrix4::identity(), Inherited{}, 0);
    if (!w.camera_found) {
        diags.error(job.loc, "camera-not-in-scene",
                    "camera instance \"" + job.camera_instance + "\" is not in the root instgroup \"" + job.root + "\"");
        return false;
    }
    return w.ok;
}

}  // namespace mirage

#include "engine/render/tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/host/state_data.h"
#include "engine/host/thread_context.h"

namespace mirage {

namespace {

Tracer& self(void* p) { return *static_cast<Tracer*>(p); }

void record(Worker& w, const miState* s, unsigned mask, float tnear, float tfar, bool occluded) {
    w.rays->push_back(RayRecord{{s->org.x, s->org.y, s->org.z}, {s->dir.x, s->dir.y, s->dir.z}, tnear, tfar, mask,
                                uint8_t(occluded ? 1 : 0)});
}

// The [tnear, tfar) of an eye ray from the camera's `clip near far`, which bound camera-space
// depth (two planes, as mental ray's clip: the Z range), not distance along the ray: depth(t) =
// depth(org) + t * rate, where rate is dir's camera-space -z. A ray that does not go forward (a
// lens shader's wide fisheye) clips by distance instead.
void eye_clip_range(const CameraModel& cam, const miVector& org, const miVector& dir, float& tnear, float& tfar) {
    const miMatrix& w = cam.world_to_camera;
    const double depth0 = -(org.x * w[2] + org.y * w[6] + org.z * w[10] + w[14]);
    const double rate = -(dir.x * w[2] + dir.y * w[6] + dir.z * w[10]);
    const double near = cam.camera.clip.min, far = cam.camera.clip.max;
    if (rate > 1e-9) {
        tnear = float(std::max(0.0, (near - depth0) / rate));
        tfar = float(std::max(0.0, (far - depth0) / rate));
    } else {
        tnear = float(near);
        tfar = float(far);
    }
}

}  // namespace

// Intersects s->org/s->dir (from tnear) and, on a hit, fills the state's hit fields. Faces an
// instance's `face` flag excludes (front only: back-facing hits; back only: front-facing)
// are passed through: the ray continues beyond them.
bool Tracer::intersect(miState* s, unsigned mask, float tnear, float tfar) {
    RTCIntersectContext ictx;
    rtcInitIntersectContext(&ictx);
    for (int culled = 0; culled < 64; ++culled) {
        RTCRayHit rh{};
        rh.ray.org_x = s->org.x;
        rh.ray.org_y = s->org.y;
        rh.ray.org_z = s->org.z;
        rh.ray.dir_x = s->dir.x;
        rh.ray.dir_y = s->dir.y;
        rh.ray.dir_z = s->dir.z;
        rh.ray.tnear = tnear;
        rh.ray.tfar = tfar;
        rh.ray.mask = mask;
        rh.ray.flags = 0;
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        if (Worker& rw = worker_of(s); rw.rays) record(rw, s, mask, tnear, tfar, false);
        rtcIntersect1(scene_.scene(), &ictx, &rh);
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
            s->pri = nullptr;
            s->dist = 0;
            return false;
        }
        Worker& w = worker_of(s);
        int ntex = 0;
        const size_t storage_mark = w.next_storage;
        scene_.fill_state(rh, *s, *w.hit_storage(), &ntex);
        const char face = scene_.face_of(rh.hit.instID[0]);
        const bool back = s->inv_normal != 0;
        if ((face == 'f' && back) || (face == 'b' && !back)) {
            w.next_storage = storage_mark;
            tnear = rh.ray.tfar + ray_epsilon(s->point);
            s->inv_normal = 0;
            continue;
        }
        if (StateData* d = state_data(s)) {
            d->num_textures = ntex;
            d->num_bumps = ntex;
        }
        return true;
    }
    s->pri = nullptr;
    s->dist = 0;
    return false;
}

// The environment answers a ray that left the scene.
miBoolean Tracer::environment(miColor* result, miState* s) {
    *result = miColor{0, 0, 0, 0};
    ++worker_of(s).stats.environment_calls;
    const miFunction* env = runtime_.function(s->environment);
    if (!env) env = runtime_.camera_shaders()->slot(MaterialSlot::environment);
    if (!env) return miFALSE;
    return runtime_.call(env, result, s, miSHADER_ENVIRONMENT);
}

// Shades the hit in `s` with its material, or the environment.
miBoolean Tracer::shade(miColor* result, miState* s, bool hit) {
    if (!hit) return environment(result, s);
    const MaterialShaders* m = runtime_.material(s->material);
    const miFunction* f = m ? m->slot(MaterialSlot::material) : nullptr;
    if (m) {
        if (const miFunction* env = m->slot(MaterialSlot::environment)) s->environment = env->tag;
        if (const miFunction* vol = m->slot(MaterialSlot::volume)) s->volume = vol->tag;
    }
    if (!f) {
        *result = miColor{0, 0, 0, 1};  // a surface without a material is black and opaque
        return miTRUE;
    }
    *result = miColor{0, 0, 0, 0};
    return runtime_.call(f, result, s, miSHADER_MATERIAL);
}

// A secondary ray from the parent's hit point.
miBoolean Tracer::secondary(miColor* result, miState* parent, miRay_type type, const miVector& dir, unsigned mask) {
    miState* c = child_state(parent, type);
    if (!c) return miFALSE;
    c->org = parent->point;
    c->dir = dir;
    if (type == miRAY_REFLECT) ++c->reflection_level;
    if (type == miRAY_REFRACT || type == miRAY_TRANSPARENT) ++c->refraction_level;
    if (type == miRAY_REFRACT) c->ior_in = parent->ior;
    const bool hit = intersect(c, mask, ray_epsilon(parent->point));
    return shade(result, c, hit);
}

// ---------------------------------------------------------------- hooks


miBoolean Tracer::hook_eye(void* p, miColor* result, miState* s, const miVector* org, const miVector* dir) {
    Tracer& r = self(p);
    miState* c = child_state(s, miRAY_EYE);
    if (!c) return miFALSE;
    c->org = *org;
    c->dir = *dir;
    c->parent = nullptr;  // the eye ray's state has no parent
    ++worker_of(s).stats.eye_rays;
    float tnear = 0, tfar = 0;
    eye_clip_range(r.camera_, c->org, c->dir, tnear, tfar);
    const bool hit = r.intersect(c, kMaskEye, tnear, tfar);
    return r.shade(result, c, hit);
}
miBoolean Tracer::hook_reflection(void* p, miColor* result, miState* s, const miVector* dir) {
    ++worker_of(s).stats.reflection_rays;
    return self(p).secondary(result, s, miRAY_REFLECT, *dir, kMaskReflection);
}
miBoolean Tracer::hook_refraction(void* p, miColor* result, miState* s, const miVector* dir) {
    ++worker_of(s).stats.refraction_rays;
    return self(p).secondary(result, s, miRAY_REFRACT, *dir, kMaskRefraction);
}
miBoolean Tracer::hook_transparent(void* p, miColor* result, miState* s) {
    ++worker_of(s).stats.transparent_rays;
    return self(p).secondary(result, s, miRAY_TRANSPARENT, s->dir, kMaskTransparency);
}
miBoolean Tracer::hook_continue(void* p, miColor* result, miState* s) {
    ++worker_of(s).stats.transparent_rays;
    return self(p).secondary(result, s, miRAY_TRANSPARENT, s->dir, kMaskTransparency | kMaskEye);
}
miBoolean Tracer::hook_environment(void* p, miColor* result, miState* s, const miVector* dir) {
    miState* c = child_state(s, miRAY_ENVIRONMENT);
    if (!c) return miFALSE;
    c->org = s->point;
    c->dir = *dir;
    return self(p).environment(result, c);
}
miBoolean Tracer::hook_probe(void* p, miState* s, const miVector* dir, const miVector* org) {
    Tracer& r = self(p);
    ++worker_of(s).stats.probe_rays;
    miState* c = child_state(s, miRAY_PROBE);
    if (!c) return miFALSE;
    c->org = *org;
    c->dir = *dir;
    return r.intersect(c, kMaskProbe, ray_epsilon(*org)) ? miTRUE : miFALSE;
}
// `ls` is the light state: from the shaded point (ls->parent->point) toward ls->org.
miBoolean Tracer::hook_shadow(void* p, miColor* result, miState* ls) {
    Tracer& r = self(p);
    miState* shaded = ls->parent;
    if (!shaded) return miTRUE;
    ++worker_of(ls).stats.shadow_rays;
    miState* c = child_state(ls, miRAY_SHADOW);
    if (!c) return miTRUE;
    const miVector from = shaded->point;
    const miVector to_light{-ls->dir.x, -ls->dir.y, -ls->dir.z};
    const float eps = ray_epsilon(from);
    float remaining = ls->dist >= double(miHUGE_SCALAR) ? std::numeric_limits<float>::infinity()
                                                          : float(ls->dist) - eps;
    c->org = from;
    c->dir = to_light;
    float tnear = eps;
    // Occluders in order along the ray; each filters through its shadow shader or blocks.
    for (int guard = 0; guard < 256 && remaining > tnear; ++guard) {
        if (!r.intersect(c, kMaskShadow, tnear, remaining)) return miTRUE;
        const MaterialShaders* m = r.runtime_.material(c->material);
        const miFunction* sh = m ? m->slot(MaterialSlot::shadow) : nullptr;
        if (!sh) {
            *result = miColor{0, 0, 0, 0};
            return miFALSE;
        }
        c->light_instance = ls->light_instance;
        if (!r.runtime_.call(sh, result, c, miSHADER_SHADOW) ||
            (result->r <= 0 && result->g <= 0 && result->b <= 0))
            return miFALSE;
        tnear = float(c->dist) + ray_epsilon(c->point);
        c->org = from;  // the ray stays the same; only tnear moves past the occluder
        c->dir = to_light;
        reset_state_data(c);
    }
    return miTRUE;
}


miBoolean Tracer::trace_primary(miColor* result, miState* s) {
    ++worker_of(s).stats.eye_rays;
    float tnear = 0, tfar = 0;
    eye_clip_range(camera_, s->org, s->dir, tnear, tfar);
    return shade(result, s, intersect(s, kMaskEye, tnear, tfar));
}

TraceHooks Tracer::hooks() {
    TraceHooks h;
    h.self = this;
    h.trace_eye = hook_eye;
    h.trace_reflection = hook_reflection;
    h.trace_refraction = hook_refraction;
    h.trace_transparent = hook_transparent;
    h.trace_continue = hook_continue;
    h.trace_environment = hook_environment;
    h.trace_probe = hook_probe;
    h.trace_shadow = hook_shadow;
    return h;
}

}  // namespace mirage

#include "engine/render/tracer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/host/state_data.h"
#include "engine/host/thread_context.h"
#include "engine/render/ray_packet.h"

namespace mirage {

namespace {

Tracer& self(void* p) { return *static_cast<Tracer*>(p); }

constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr int kMaxOccluders = 64;  // shadow shaders met by one shadow ray, at most

void record(Worker& w, const miState* s, unsigned mask, float tnear, float tfar, bool occluded) {
    w.rays->push_back(RayRecord{{s->org.x, s->org.y, s->org.z}, {s->dir.x, s->dir.y, s->dir.z}, tnear, tfar, mask,
                                uint8_t(occluded ? 1 : 0)});
}

bool black(const miColor& c) { return c.r <= 0 && c.g <= 0 && c.b <= 0; }

float distance(const miVector& a, const miVector& b) {
    const float dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// The light state a shadow state descends from (its first ancestor that is not a shadow ray).
const miState* light_state_of(const miState* s) {
    for (int hops = 0; s && s->type == miRAY_SHADOW && hops < 4 * kMaxOccluders; ++hops) s = s->parent;
    return s;
}

bool finite_light(const miState* ls) { return ls && ls->dist < double(miHUGE_SCALAR); }

// The element of the camera's lens list running on this thread (null: the first, called by the
// pixel sampler). The list's elements may be proxies of shared named shaders (their `root`), so
// the position cannot be read back from state->shader.
thread_local const miFunction* t_lens_position = nullptr;

struct LensPosition {
    const miFunction* saved;
    explicit LensPosition(const miFunction* f) : saved(t_lens_position) { t_lens_position = f; }
    ~LensPosition() { t_lens_position = saved; }
};

// The [tnear, tfar) of an eye ray from the camera's `clip near far`, which bound camera-space
// depth (two planes, as mental ray's clip: the Z range), not distance along the ray: depth(t) =
// depth(org) + t * rate, where rate is dir's camera-space -z. A ray that does not go forward (a
// lens shader's wide fisheye) clips by distance instead.
[[gnu::always_inline]] inline void eye_clip_range(const CameraModel& cam, const miVector& org, const miVector& dir, float& tnear,
                                                  float& tfar) {
    const miMatrix& w = cam.world_to_camera;
    const double depth0 = -(org.x * w[2] + org.y * w[6] + org.z * w[10] + w[14]);
    const double rate = -(dir.x * w[2] + dir.y * w[6] + dir.z * w[10]);
    const double near = cam.camera.clip.min, far = cam.camera.clip.max;
    if (rate > 1e-9) {
        const double inv = 1 / rate;
        tnear = float(std::max(0.0, (near - depth0) * inv));
        tfar = float(std::max(0.0, (far - depth0) * inv));
    } else {
        tnear = float(near);
        tfar = float(far);
    }
}

}  // namespace

TraceSettings trace_settings(const Options* o) {
    TraceSettings st;
    if (!o) return st;
    auto word = [](const Value& v) -> std::string {
        if (v.kind == ValueKind::string) return v.text;
        if (v.kind == ValueKind::boolean) return v.boolean ? "on" : "off";
        return "";
    };
    for (const Setting& s : o->settings) {
        if (s.args.empty()) continue;
        if (s.key == "shadow") {
            const std::string w = word(s.args[0]);
            // mi1: `shadow sort on|off`, `shadow segments on|off`.
            const bool on = s.args.size() < 2 || word(s.args[1]) != "off";
            if (w == "off") st.shadow = ShadowMode::off;
            else if (w == "on") st.shadow = ShadowMode::on;
            else if (w == "sort") st.shadow = on ? ShadowMode::sort : ShadowMode::on;
            else if (w == "segments") st.shadow = on ? ShadowMode::segments : ShadowMode::on;
        } else if (s.key == "volume") {
            st.volumes = word(s.args[0]) != "off";
        }
    }
    for (const Parameter& p : o->string_options)
        if (p.name == "shadow prefetch") st.shadow_prefetch = word(p.value) != "off";
    return st;
}

Tracer::Tracer(const ShaderRuntime& runtime, const EmbreeScene& scene, const CameraModel& camera)
    : runtime_(runtime), scene_(scene), camera_(camera), settings_(trace_settings(runtime.scene().options)) {
    for (miTag t : scene_.materials())
        if (shadow_shader(t)) shadow_shaders_ = true;
    face_restricted_ = scene_.any_face_restriction();
    // Not through Embree instances: there Embree 3.13.5's rtcOccluded16 (AVX-512) did not
    // return for some packets (shadow_prefetch.h).
    prefetch_ = ShadowPrefetch(runtime_, settings_.shadow != ShadowMode::off && !shadow_shaders_ && !face_restricted_,
                               settings_.shadow_prefetch && !scene_.any_embree_instance());
}

const miFunction* Tracer::shadow_shader(miTag material) const {
    const MaterialShaders* m = runtime_.material(material);
    return m ? m->slot(MaterialSlot::shadow) : nullptr;
}

// Embree's answer for s: a miss, a hit (the state's hit fields filled), or a face the instance's
// `face` flag excludes (front only: back-facing hits; back only: front-facing), which the ray
// passes through.
Tracer::Hit Tracer::accept(miState* s, const RTCRayHit& rh) {
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
        s->pri = nullptr;
        s->dist = 0;
        return Hit::miss;
    }
    Worker& w = worker_of(s);
    EmbreeScene::HitFacts facts;
    const size_t storage_mark = w.next_storage;
    scene_.fill_state(rh, *s, *w.hit_storage(), &facts);
    if (face_restricted_) {
        const char face = scene_.face_of(rh);
        const bool back = s->inv_normal != 0;
        if ((face == 'f' && back) || (face == 'b' && !back)) {
            w.next_storage = storage_mark;
            s->inv_normal = 0;
            return Hit::culled;
        }
    }
    if (StateData* d = state_data(s)) {
        d->num_textures = facts.textures;
        d->num_bumps = facts.textures;
        d->has_derivs = facts.derivs;
        d->has_derivs2 = facts.derivs2;
    }
    return Hit::hit;
}

// Intersects s->org/s->dir (from tnear) and, on a hit, fills the state's hit fields; culled
// faces are passed through: the ray continues beyond them.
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
        switch (accept(s, rh)) {
            case Hit::miss: return false;
            case Hit::hit: return true;
            case Hit::culled: tnear = rh.ray.tfar + ray_epsilon(s->point); break;
        }
    }
    s->pri = nullptr;
    s->dist = 0;
    return false;
}

void Tracer::intersect_eye_packet(Worker& w, const PrimaryRay* rays, int n, RTCRayHit16& p) {
    alignas(64) int valid[16];
    for (int i = 0; i < 16; ++i) {
        valid[i] = i < n ? -1 : 0;
        const PrimaryRay& r = rays[i < n ? i : 0];  // unused lanes repeat a valid ray
        float tnear = 0, tfar = 0;
        eye_clip_range(camera_, r.org, r.dir, tnear, tfar);
        const float org[3] = {r.org.x, r.org.y, r.org.z}, dir[3] = {r.dir.x, r.dir.y, r.dir.z};
        set_packet_lane(p, i, org, dir, tnear, tfar, kMaskEye);
    }
    if (w.rays)
        for (int i = 0; i < n; ++i)
            w.rays->push_back(RayRecord{{p.ray.org_x[i], p.ray.org_y[i], p.ray.org_z[i]},
                                        {p.ray.dir_x[i], p.ray.dir_y[i], p.ray.dir_z[i]},
                                        p.ray.tnear[i], p.ray.tfar[i], kMaskEye, 0, i == 0 ? uint8_t(n) : RayRecord::kPacketLane});
    RTCIntersectContext ictx;
    rtcInitIntersectContext(&ictx);
    ictx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect16(valid, scene_.scene(), &ictx, &p);
}

const PrefetchedShadow* Tracer::prefetched(Worker& w, miTag light, const miVector& from, const miVector& to_light,
                                           float tnear, float tfar) const {
    if (const PrefetchedShadow* e = ShadowPrefetch::find(w.sample_shadows, light, from, to_light, tnear, tfar)) return e;
    const int k = prefetch_.light_index(light);
    uint8_t& traced = w.packet_lights[w.sample_packet];
    if (k < 0 || (traced & (1u << k))) return nullptr;
    // The first query of this packet toward the light: its hits from this sample on, as a packet.
    traced = uint8_t(traced | (1u << k));
    const size_t first = w.sample_packet * 16;
    const int n = int(std::min<size_t>(16, w.primaries.size() - first));
    prefetch_.trace(w, scene_, w.eye_packets[w.sample_packet], w.sample_lane, n, k, w.shadows.data() + first * ShadowPrefetch::kMaxLights);
    return ShadowPrefetch::find(w.sample_shadows, light, from, to_light, tnear, tfar);
}

miBoolean Tracer::trace_primary_hit(miColor* result, miState* s, const RTCRayHit& rh) {
    ++worker_of(s).stats.eye_rays;
    switch (accept(s, rh)) {
        case Hit::miss: return shade(result, s, false);
        case Hit::hit: return shade(result, s, true);
        case Hit::culled: break;
    }
    // A culled face: the ray goes on beyond it as a single ray.
    float tnear = 0, tfar = 0;
    eye_clip_range(camera_, s->org, s->dir, tnear, tfar);
    return shade(result, s, intersect(s, kMaskEye, rh.ray.tfar + ray_epsilon(s->point), tfar));
}

// Anything between tnear and tfar along org/dir that shadow rays see? One rtcOccluded1.
bool Tracer::occluded(Worker& w, const miVector& org, const miVector& dir, float tnear, float tfar) {
    RTCIntersectContext ictx;
    rtcInitIntersectContext(&ictx);
    RTCRay ray{};
    ray.org_x = org.x;
    ray.org_y = org.y;
    ray.org_z = org.z;
    ray.dir_x = dir.x;
    ray.dir_y = dir.y;
    ray.dir_z = dir.z;
    ray.tnear = tnear;
    ray.tfar = tfar;
    ray.mask = kMaskShadow;
    ray.flags = 0;
    if (w.rays) w.rays->push_back(RayRecord{{org.x, org.y, org.z}, {dir.x, dir.y, dir.z}, tnear, tfar, kMaskShadow, 1});
    rtcOccluded1(scene_.scene(), &ictx, &ray);
    return ray.tfar < 0;  // Embree sets tfar to -inf on a hit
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

// The medium beyond the hit for refraction and transparency rays (see the header).
void Tracer::set_refraction_volume(miState* s) const {
    const MaterialShaders* m = runtime_.material(s->material);
    const miFunction* vol = m ? m->slot(MaterialSlot::volume) : nullptr;
    if (!vol) s->refraction_volume = s->volume;
    else if (s->inv_normal) s->refraction_volume = s->camera ? s->camera->volume : miNULLTAG;
    else s->refraction_volume = vol->tag;
}

// The volume shader of the ray's segment modifies the colour arriving from its far end.
void Tracer::apply_volume(miColor* result, miState* s) const {
    if (!settings_.volumes || !s->volume) return;
    const miFunction* vol = runtime_.function(s->volume);
    if (!vol) return;
    runtime_.call(vol, result, s, miSHADER_VOLUME);
}

// Shades the hit in `s` with its material, or the environment; then the segment's volume.
miBoolean Tracer::shade(miColor* result, miState* s, bool hit) {
    miBoolean ok;
    if (!hit) {
        ok = environment(result, s);
        s->dist = 0;  // an infinite ray: dist 0 by definition
    } else {
        const MaterialShaders* m = runtime_.material(s->material);
        const miFunction* f = m ? m->slot(MaterialSlot::material) : nullptr;
        if (m)
            if (const miFunction* env = m->slot(MaterialSlot::environment)) s->environment = env->tag;
        set_refraction_volume(s);
        if (!f) {
            *result = miColor{0, 0, 0, 1};  // a surface without a material is black and opaque
            ok = miTRUE;
        } else {
            *result = miColor{0, 0, 0, 0};
            ok = runtime_.call(f, result, s, miSHADER_MATERIAL);
        }
    }
    apply_volume(result, s);
    return ok;
}

// A secondary ray from the parent's hit point.
miBoolean Tracer::secondary(miColor* result, miState* parent, miRay_type type, const miVector& dir, unsigned mask) {
    miState* c = child_state(parent, type);
    if (!c) return miFALSE;
    c->org = parent->point;
    c->dir = dir;
    if (type == miRAY_REFLECT) ++c->reflection_level;
    if (type == miRAY_REFRACT || type == miRAY_TRANSPARENT) {
        ++c->refraction_level;
        c->volume = parent->refraction_volume;
    }
    if (type == miRAY_REFRACT) c->ior_in = parent->ior;
    const bool hit = intersect(c, mask, ray_epsilon(parent->point));
    return shade(result, c, hit);
}

// ---------------------------------------------------------------- hooks

// mi_trace_eye: from a lens shader with a successor in the camera's lens list, the next lens
// runs on the same state with the ray it was given (org and dir restored afterwards); from the
// last lens (or any other caller) the eye ray is shot into the scene.
miBoolean Tracer::hook_eye(void* p, miColor* result, miState* s, const miVector* org, const miVector* dir) {
    Tracer& r = self(p);
    const ThreadContext* ctx = context_of(s);
    const miFunction* lens = t_lens_position ? t_lens_position : r.runtime_.lens();
    if (ctx && ctx->call_type == miSHADER_LENS && lens && lens->next) {
        const LensPosition position(lens->next);
        const miVector saved_org = s->org, saved_dir = s->dir;
        s->org = *org;
        s->dir = *dir;
        const miBoolean ok = r.runtime_.call(lens->next, result, s, miSHADER_LENS);
        s->org = saved_org;
        s->dir = saved_dir;
        return ok;
    }
    miState* c = child_state(s, miRAY_EYE);
    if (!c) return miFALSE;
    c->org = *org;
    c->dir = *dir;
    c->parent = nullptr;  // the eye ray's state has no parent
    c->volume = s->camera ? s->camera->volume : miNULLTAG;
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
// The ray goes on as if the surface were absent: the parent's type, levels and medium.
miBoolean Tracer::hook_continue(void* p, miColor* result, miState* s) {
    Tracer& r = self(p);
    ++worker_of(s).stats.transparent_rays;
    miState* c = child_state(s, s->type);
    if (!c) return miFALSE;
    c->org = s->point;
    c->dir = s->dir;
    const bool hit = r.intersect(c, kMaskTransparency | kMaskEye, ray_epsilon(s->point));
    return r.shade(result, c, hit);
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

// ---------------------------------------------------------------- shadows

// The shadow shader's view of an occluder hit by the ray from the point (on and sort modes):
// from the light toward the point (see the header).
static void light_view(miState* c, const miState* ls) {
    if (!finite_light(ls)) return;
    c->org = ls->org;
    c->dir = ls->dir;
    c->dist = distance(ls->org, c->point);
}

// on: each occluder's shadow shader as the ray from the point meets it.
miBoolean Tracer::shadow_unsorted(miColor* result, miState* c, const miState* ls, float tnear, float tfar) {
    const miVector from = c->org, to_light = c->dir;
    for (int n = 0; n < kMaxOccluders && tfar > tnear; ++n) {
        if (!intersect(c, kMaskShadow, tnear, tfar)) return miTRUE;
        const miFunction* sh = shadow_shader(c->material);
        if (!sh) {
            *result = miColor{0, 0, 0, 0};
            return miFALSE;
        }
        tnear = float(c->dist) + ray_epsilon(c->point);
        light_view(c, ls);
        if (!runtime_.call(sh, result, c, miSHADER_SHADOW) || black(*result)) return miFALSE;
        c->org = from;  // the ray stays the same; only tnear moves past the occluder
        c->dir = to_light;
        reset_state_data(c);  // a new shading point for the next occluder
    }
    return miTRUE;
}

// sort: every occluder first (an occluder without a shadow shader blocks at once), then their
// shadow shaders from the light toward the point. The hit states live in the thread's arena
// for the call.
miBoolean Tracer::shadow_sorted(miColor* result, miState* c, miState* ls, float tnear, float tfar) {
    ThreadContext* ctx = context_of(c);
    const Arena::Mark mark = ctx->arena.mark();
    auto* hits = static_cast<miState*>(ctx->arena.allocate(sizeof(miState) * kMaxOccluders, alignof(miState)));
    int n = 0;
    const miVector from = c->org, to_light = c->dir;
    for (; n < kMaxOccluders && tfar > tnear; ++n) {
        c->org = from;
        c->dir = to_light;
        c->cache = nullptr;
        if (!intersect(c, kMaskShadow, tnear, tfar)) break;
        if (!shadow_shader(c->material)) {
            ctx->arena.release(mark);
            *result = miColor{0, 0, 0, 0};
            return miFALSE;
        }
        tnear = float(c->dist) + ray_epsilon(c->point);
        hits[n] = *c;
    }
    miBoolean lit = miTRUE;
    for (int k = n - 1; k >= 0 && lit; --k) {
        miState* h = &hits[k];
        light_view(h, ls);
        ls->child = h;  // the light state's child is the shadow state being shaded
        if (!runtime_.call(shadow_shader(h->material), result, h, miSHADER_SHADOW) || black(*result)) lit = miFALSE;
    }
    ls->child = c;
    ctx->arena.release(mark);
    if (!lit) *result = miColor{0, 0, 0, 0};
    return lit;
}

// segments: the segment from seg->org toward the light; its occluder's shadow shader goes on
// with mi_trace_shadow_seg; then the segment's volume.
miBoolean Tracer::shadow_segment(miColor* result, miState* seg) {
    const miState* ls = light_state_of(seg);
    const float tnear = ray_epsilon(seg->org);
    const float tfar = finite_light(ls) ? distance(seg->org, ls->org) - tnear : kInfinity;
    miBoolean lit = miTRUE;
    if (tfar <= tnear || !intersect(seg, kMaskShadow, tnear, tfar)) {
        seg->pri = nullptr;
        seg->dist = finite_light(ls) ? double(distance(seg->org, ls->org)) : 0.0;  // 0: infinite
    } else if (const miFunction* sh = shadow_shader(seg->material)) {
        set_refraction_volume(seg);
        const double length = seg->dist;
        lit = runtime_.call(sh, result, seg, miSHADER_SHADOW);
        seg->dist = length;
        if (!lit || black(*result)) {
            *result = miColor{0, 0, 0, 0};
            return miFALSE;
        }
    } else {
        *result = miColor{0, 0, 0, 0};
        return miFALSE;
    }
    apply_volume(result, seg);
    return lit;
}

// `ls` is the light state: from the shaded point (ls->parent->point) toward ls->org.
miBoolean Tracer::hook_shadow(void* p, miColor* result, miState* ls) {
    Tracer& r = self(p);
    if (r.settings_.shadow == ShadowMode::off) return miTRUE;
    miState* shaded = ls->parent;
    if (!shaded) return miTRUE;
    Worker& w = worker_of(ls);
    ++w.stats.shadow_rays;
    const miVector from = shaded->point;
    const miVector to_light{-ls->dir.x, -ls->dir.y, -ls->dir.z};
    const float eps = ray_epsilon(from);
    const float tfar = finite_light(ls) ? float(ls->dist) - eps : kInfinity;
    if (!r.shadow_shaders_ && !r.face_restricted_) {
        // Nothing but blockers: one occlusion query (or its answer, traced ahead with the eye
        // packet), and no shadow state unless a segment's volume needs one.
        bool blocked = false;
        if (const PrefetchedShadow* ahead =
                w.sample_shadows ? r.prefetched(w, ls->light_instance, from, to_light, eps, tfar) : nullptr) {
            blocked = ahead->blocked;
            ++w.stats.shadow_prefetch_used;
        } else {
            blocked = tfar > eps && r.occluded(w, from, to_light, eps, tfar);
        }
        if (blocked) {
            *result = miColor{0, 0, 0, 0};
            return miFALSE;
        }
        if (r.settings_.shadow == ShadowMode::segments && r.settings_.volumes && shaded->volume) {
            miState* c = child_state(ls, miRAY_SHADOW);
            if (!c) return miTRUE;
            c->org = from;
            c->dir = to_light;
            c->volume = shaded->volume;
            c->dist = finite_light(ls) ? ls->dist : 0.0;
            r.apply_volume(result, c);
        }
        return miTRUE;
    }
    miState* c = child_state(ls, miRAY_SHADOW);
    if (!c) return miTRUE;
    c->org = from;
    c->dir = to_light;
    c->volume = shaded->volume;
    switch (r.settings_.shadow) {
        case ShadowMode::sort: return r.shadow_sorted(result, c, ls, eps, tfar);
        case ShadowMode::segments: return r.shadow_segment(result, c);
        default: return r.shadow_unsorted(result, c, ls, eps, tfar);
    }
}

// mi_trace_shadow_seg / mi_continue_shadow_seg from a shadow shader on the segment state `s`.
miBoolean Tracer::hook_shadow_segment(void* p, miColor* result, miState* s, miBoolean keep_volume) {
    Tracer& r = self(p);
    if (s->type != miRAY_SHADOW || r.settings_.shadow != ShadowMode::segments) return miTRUE;
    miState* c = child_state(s, miRAY_SHADOW);
    if (!c) return miTRUE;
    c->org = s->point;
    c->dir = s->dir;
    c->volume = keep_volume ? s->volume : s->refraction_volume;
    return r.shadow_segment(result, c);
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
    h.trace_shadow_segment = hook_shadow_segment;
    return h;
}

}  // namespace mirage

// The ray tracer: intersects rays with the Embree scene and shades what they meet.
//
// The Tracer is the shader runtime's TraceHooks: every mi_trace_* call from a shader lands here.
// Hits call the material's shader; rays that leave the scene get the environment (the
// material's, else the camera's). Faces an instance's `face` flag excludes are passed through.
//
// Ray types and child states (mental ray's): eye rays miRAY_EYE (no parent), mi_trace_reflection
// miRAY_REFLECT (reflection_level + 1), mi_trace_refraction miRAY_REFRACT and
// mi_trace_transparent miRAY_TRANSPARENT (refraction_level + 1), mi_trace_continue the parent's
// own type and levels (the surface is treated as absent), mi_trace_environment
// miRAY_ENVIRONMENT, mi_trace_probe miRAY_PROBE, shadow rays miRAY_SHADOW (parent: the light
// state, miRAY_LIGHT, made by mi_sample_light). Each child is a copy of its parent with a fresh
// hit (state_data.h).
//
// Volumes. The volume shader in state->volume is the medium the ray travelled through: eye rays
// start with the camera's, reflection rays keep the parent's, refraction and transparency rays
// take the parent's state->refraction_volume, continued rays the parent's volume. At a hit the
// tracer sets refraction_volume for the material shader to use or change: entering (front
// side) an object whose material has a volume shader: that shader; leaving it (back side): the
// camera's; a material without a volume shader does not change the medium: state->volume.
// (mental ray leaves inside/outside to the material shader; this default makes a plain fogged
// glass object work without one.) After the material (or the environment, for a ray that left
// the scene) has given the colour, state->volume is called (miSHADER_VOLUME) on the same state
// with state->dist the segment length; by mental ray's definition dist is 0 for a ray of
// infinite length (one that left the scene). `volume off` in the options disables all volume
// calls.
//
// Shadows, by the options' `shadow` mode (mi1: `shadow on|off`, `shadow sort on`,
// `shadow segments on`). A shadow ray runs from the shaded point toward the light sample; an
// occluder without a shadow shader blocks it, the shadow shaders of the others filter the light
// colour (miFALSE or black: blocked).
//   off       no shadow rays: lights are unoccluded and no shadow shader runs.
//   on        shadow shaders are called in no guaranteed order (mirage: from the point outward).
//   sort      called in order along the ray, the occluder closest to the light first (mental ray
//             manual, "Shadow Shaders"). In both modes a shadow shader sees state->org = the light
//             position, state->dir from the light toward the point and state->dist = the
//             distance from the light to the occluder (infinite lights: org = the shaded point,
//             dir = toward the light, dist from the point).
//   segments  the ray is cut into segments from the point toward the light. The first
//             occluder's shadow shader gets the segment's state (org = the segment's start, dir
//             toward the light, dist = the segment length, volume = the segment's medium) and a
//             result holding the light colour; it calls mi_trace_shadow_seg (the next segment,
//             through state->refraction_volume) or mi_continue_shadow_seg (through
//             state->volume: as if the surface were absent) to learn what arrives from beyond,
//             then filters that. Each segment's volume shader is applied (type miRAY_SHADOW) to
//             the light leaving it toward the point, the last one reaching the light.
// When no material of the scene has a shadow shader (and no `face` flag restricts a side),
// shadow rays are a single rtcOccluded1 query (the common case, and much cheaper), and the
// first hits' shadow rays are traced ahead in packets (shadow_prefetch.h).
#pragma once
#include <limits>

#include "engine/host/shader_runtime.h"
#include "engine/host/trace_hooks.h"
#include "engine/render/camera_model.h"
#include "engine/render/embree_scene.h"
#include "engine/render/render_worker.h"
#include "engine/render/shadow_prefetch.h"

namespace mirage {

enum class ShadowMode : uint8_t { off, on, sort, segments };

struct TraceSettings {
    ShadowMode shadow = ShadowMode::on;
    bool volumes = true;
    bool shadow_prefetch = true;
};

// The options' `shadow off|on|sort|segments` (mi1 view: `shadow on|off`, `shadow sort on|off`,
// `shadow segments on|off`; the last setting wins; default on), `volume on|off` (default on)
// and the string option "shadow prefetch" on|off (default on; shadow_prefetch.h).
TraceSettings trace_settings(const Options* options);

class Tracer {
public:
    Tracer(const ShaderRuntime& runtime, const EmbreeScene& scene, const CameraModel& camera);

    // The hooks to install in the runtime (set_trace_hooks) before rendering.
    TraceHooks hooks();

    const TraceSettings& settings() const { return settings_; }

    // The primary ray of an eye sample: s->org, s->dir set by the caller (camera), traced from
    // the near clip and shaded (or given the environment). Counts an eye ray.
    miBoolean trace_primary(miColor* result, miState* s);

    // Eye rays traced ahead: rays[0..n) (1 <= n <= 16; org and dir set) are intersected as one
    // coherent Embree packet over each ray's clip range; lane i of `packet` holds ray i's answer
    // (packet_lane). Embree traces coherent packets several times faster than single rays;
    // shading still happens sample by sample (trace_primary_hit). When the shadow prefetch is
    // active, the sampler points w.sample_shadows (and sample_packet, sample_lane) at a
    // sample's entries while it is shaded; its first hits' shadow rays are traced ahead from
    // there (shadow_prefetch.h).
    void intersect_eye_packet(Worker& w, const PrimaryRay* rays, int n, RTCRayHit16& packet);
    bool shadow_prefetch_active() const { return prefetch_.active(); }

    // trace_primary for a ray whose first Embree answer is known (intersect_eye_packet).
    miBoolean trace_primary_hit(miColor* result, miState* s, const RTCRayHit& hit);

    // Intersects s->org/s->dir over [tnear, tfar) with the objects `mask` selects and, on a hit,
    // fills the state's hit fields; false (pri = null) on a miss.
    bool intersect(miState* s, unsigned mask, float tnear, float tfar = std::numeric_limits<float>::infinity());

    // Shades the hit in `s` with its material, or gives the environment when `hit` is false;
    // then applies the volume shader of the ray's segment.
    miBoolean shade(miColor* result, miState* s, bool hit);

    // The environment (the state's, else the camera's) for a ray that left the scene.
    miBoolean environment(miColor* result, miState* s);

private:
    enum class Hit : uint8_t { miss, hit, culled };
    // Takes Embree's answer `rh` for s: fills the state on a hit, or tells that the face was culled.
    Hit accept(miState* s, const RTCRayHit& rh);
    miBoolean secondary(miColor* result, miState* parent, miRay_type type, const miVector& dir, unsigned mask);
    void apply_volume(miColor* result, miState* s) const;
    void set_refraction_volume(miState* s) const;
    bool occluded(Worker& w, const miVector& org, const miVector& dir, float tnear, float tfar);
    // The answer traced ahead for this shadow query of the sample being shaded (tracing its eye
    // packet's toward the light now if none was yet), or null.
    const PrefetchedShadow* prefetched(Worker& w, miTag light, const miVector& from, const miVector& to_light, float tnear,
                                       float tfar) const;
    miBoolean shadow_unsorted(miColor* result, miState* c, const miState* ls, float tnear, float tfar);
    miBoolean shadow_sorted(miColor* result, miState* c, miState* ls, float tnear, float tfar);
    miBoolean shadow_segment(miColor* result, miState* seg);
    const miFunction* shadow_shader(miTag material) const;

    static miBoolean hook_eye(void* p, miColor* result, miState* s, const miVector* org, const miVector* dir);
    static miBoolean hook_reflection(void* p, miColor* result, miState* s, const miVector* dir);
    static miBoolean hook_refraction(void* p, miColor* result, miState* s, const miVector* dir);
    static miBoolean hook_transparent(void* p, miColor* result, miState* s);
    static miBoolean hook_continue(void* p, miColor* result, miState* s);
    static miBoolean hook_environment(void* p, miColor* result, miState* s, const miVector* dir);
    static miBoolean hook_probe(void* p, miState* s, const miVector* dir, const miVector* org);
    static miBoolean hook_shadow(void* p, miColor* result, miState* ls);
    static miBoolean hook_shadow_segment(void* p, miColor* result, miState* s, miBoolean keep_volume);

    const ShaderRuntime& runtime_;
    const EmbreeScene& scene_;
    const CameraModel& camera_;
    TraceSettings settings_;
    bool shadow_shaders_ = false;  // some material has a shadow shader
    bool face_restricted_ = false; // some placement culls a side
    ShadowPrefetch prefetch_;
};

}  // namespace mirage

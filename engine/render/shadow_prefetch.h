// Shadow rays traced ahead, in coherent packets, for the first hits of an eye packet.
//
// Shaders ask for shadow rays one at a time (mi_sample_light calls the light shader, which calls
// mi_trace_shadow), and one rtcOccluded1 per ray is most of a direct-lighting render's Embree
// time. Sixteen neighbouring first hits seen from one light make a coherent packet, which
// Embree answers several times faster per ray. So when an eye packet has been traced, the shadow
// ray each hit would send to each prefetch light is computed with exactly the arithmetic
// mi_sample_light and the tracer use (hit_point, toward_light_point, ray_epsilon), traced with
// rtcOccluded16, and kept with the sample. When the sample's shading then asks for a shadow ray,
// an exact match of light, origin, direction and range (bit for bit) takes the prefetched
// answer; anything else (a shader that moved the point, a bump-mapped normal that turned the
// light away, a light that is not prefetched) is traced on its own as before. The picture is the
// same either way; only where the answer comes from changes.
//
// That needs Embree to answer a packet's lane exactly as the same ray alone, which it does in
// robust mode (EmbreeScene's scenes; shadow_prefetch_test.cpp checks it, edge-aimed rays
// included). Which rays are prefetched depends on the eye packet alone (its hits and the scene's lights),
// never on the tiling, the region or the thread, so the render stays deterministic.
//
// Active when the tracer's shadow rays are plain occlusion queries (shadow on, sort or segments,
// no material with a shadow shader, no `face` flag), the options do not turn it off (the string
// option "shadow prefetch" off), every placement is flattened into Embree's top level (no
// Embree instance: objects placed more than once turn it off, because through instances
// Embree 3.13.5's rtcOccluded16 on AVX-512 did not return for some packets, depending on what
// lay on the caller's stack: reproduced outside mirage with a box behind an instance and a
// function run just before the call, never with the same triangles flattened nor with
// rtcIntersect16 in its place; single rays have never hung in any render), and the scene has
// 1 to kMaxLights lights, each a point, spot or infinite light with a shader and no area. A hit is skipped for a light its geometric normal
// turns away (mi_sample_light would not sample it); a light that casts no shadow (its shader
// never calls mi_trace_shadow) wastes its prefetched rays: turn the option off for such scenes.
#pragma once
#include <cstdint>
#include <vector>

#include "engine/host/shader_runtime.h"
#include "engine/render/embree_scene.h"
#include "engine/render/render_worker.h"

namespace mirage {

class ShadowPrefetch {
public:
    static constexpr int kMaxLights = 4;

    ShadowPrefetch() = default;
    // `plain_occlusion`: shadow rays are single occlusion queries (see above); `enabled`: the
    // options allow the prefetch.
    ShadowPrefetch(const ShaderRuntime& runtime, bool plain_occlusion, bool enabled);

    bool active() const { return count_ > 0; }

    // The shadow rays of the hits of lanes 0..n-1 of an eye packet Embree has answered, into
    // out[i * kMaxLights + light] for lane i (light = 0 where nothing was prefetched). Counts
    // the rays traced in w.stats and records them in w.rays when recording.
    void trace(Worker& w, const EmbreeScene& scene, const RTCRayHit16& eye, int n, PrefetchedShadow* out) const;

    // The prefetched answer in a sample's kMaxLights entries for exactly this shadow query, or null.
    static const PrefetchedShadow* find(const PrefetchedShadow* sample, miTag light, const miVector& from,
                                        const miVector& to_light, float tnear, float tfar);

private:
    struct Light {
        miTag tag = 0;
        bool infinite = false;
        miVector origin{0, 0, 0};    // point and spot lights
        miVector to_light{0, 0, 0};  // infinite lights: toward the light, as mi_sample_light has it
    };
    Light lights_[kMaxLights];
    int count_ = 0;
};

}  // namespace mirage

// Shadow rays traced ahead, in coherent packets, for the first hits of an eye packet.
//
// Shaders ask for shadow rays one at a time (mi_sample_light calls the light shader, which calls
// mi_trace_shadow), and one rtcOccluded1 per ray is most of a direct-lighting render's Embree
// time. Sixteen neighbouring first hits seen from one light make a coherent packet, which
// Embree answers several times faster per ray. So the first time the shading of a sample asks
// for a shadow ray toward a prefetch light, the shadow rays toward that light of the first hits
// of its eye packet, from that sample on, are computed with exactly the arithmetic
// mi_sample_light and the tracer use (hit_point, toward_light_point, ray_epsilon), traced with
// one rtcOccluded16 and kept with their samples. When a sample's shading asks for a shadow ray,
// an exact match of light, origin, direction and range (bit for bit) takes the prefetched
// answer; anything else (a shader that moved the point, a bump-mapped normal that turned the
// light away, a reflection's hit) is traced on its own as before. A light no shader asks about
// (one that casts no shadows) costs nothing; rays traced ahead for hits whose material does not
// use the light are wasted (the summary's shadows line says how many were used). The picture is
// the same either way; only where the answer comes from changes.
//
// That needs Embree to answer a packet's lane exactly as the same ray alone, which it does in
// robust mode (EmbreeScene's scenes; shadow_prefetch_test.cpp checks it, edge-aimed rays
// included). Which rays are traced ahead depends on the eye packet and on which of its samples
// asks first, never on the thread; a --region that starts inside a pixel group traces fewer
// lanes ahead, with the same answers.
//
// Active when the tracer's shadow rays are plain occlusion queries (shadow on, sort or segments,
// no material with a shadow shader, no `face` flag), the options do not turn it off (the string
// option "shadow prefetch" off), every placement is flattened into Embree's top level (no
// Embree instance: objects placed more than once turn it off, because through instances
// Embree 3.13.5's rtcOccluded16 on AVX-512 did not return for some packets, depending on what
// lay on the caller's stack: reproduced outside mirage with a box behind an instance and a
// function run just before the call, never with the same triangles flattened nor with
// rtcIntersect16 in its place; single rays have never hung in any render), and the scene has
// 1 to kMaxLights lights, each a point, spot or infinite light with a shader and no area. A hit
// is skipped for a light its geometric normal turns away (mi_sample_light would not sample it).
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

    // Which prefetch light `light` is (0 .. kMaxLights-1), or -1.
    int light_index(miTag light) const;

    // The shadow rays toward prefetch light k of the hits in lanes first .. n-1 of an eye packet
    // Embree has answered, as one packet, into out[i * kMaxLights + k] for lane i (its light 0
    // where nothing was traced). Counts the rays in w.stats and records them in w.rays when
    // recording.
    void trace(Worker& w, const EmbreeScene& scene, const RTCRayHit16& eye, int first, int n, int k,
               PrefetchedShadow* out) const;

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

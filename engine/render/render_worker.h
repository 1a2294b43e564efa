// Per-thread render data shared by the tracer and the pixel sampler, and the small hashing and
// ray-offset helpers both use.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include <oneapi/tbb/cache_aligned_allocator.h>

#include "engine/host/thread_context.h"
#include "engine/render/embree_scene.h"
#include "engine/render/framebuffers.h"
#include "shader.h"

namespace mirage {

struct RenderStats {
    uint64_t eye_rays = 0, reflection_rays = 0, refraction_rays = 0, transparent_rays = 0,
             shadow_rays = 0, probe_rays = 0, environment_calls = 0, samples = 0;
    // Shadow rays traced ahead in packets (shadow_prefetch.h), and how many of them a shader's
    // shadow query used (the rest were extra Embree queries; shadow_rays counts the queries).
    uint64_t shadow_prefetched = 0, shadow_prefetch_used = 0;
    double seconds = 0;

    void add(const RenderStats& o) {
        eye_rays += o.eye_rays;
        reflection_rays += o.reflection_rays;
        refraction_rays += o.refraction_rays;
        transparent_rays += o.transparent_rays;
        shadow_rays += o.shadow_rays;
        probe_rays += o.probe_rays;
        environment_calls += o.environment_calls;
        samples += o.samples;
        shadow_prefetched += o.shadow_prefetched;
        shadow_prefetch_used += o.shadow_prefetch_used;
    }
    uint64_t rays() const {
        return eye_rays + reflection_rays + refraction_rays + transparent_rays + shadow_rays + probe_rays;
    }
};

// One Embree query as the renderer made it, for replaying through bare Embree (bench/).
struct RayRecord {
    float org[3], dir[3];
    float tnear, tfar;
    unsigned mask;
    uint8_t occluded;    // 1: rtcOccluded1 (or a lane of rtcOccluded16), 0: rtcIntersect1 (or
                         // a lane of rtcIntersect16)
    uint8_t packet = 0;  // 0: a single query; n > 0: the first of n lanes of one 16-ray packet;
                         // kPacketLane: a later lane of it
    static constexpr uint8_t kPacketLane = 255;
};

// An eye sample whose primary ray was traced ahead, in a packet with its neighbours
// (Tracer::intersect_eye_packet): its position in the pixel and its ray. Embree's answer stays
// in the packet (Worker::eye_packets) until the sample is shaded: read back lane by lane right
// after Embree's vector stores, it stalled the loads.
struct PrimaryRay {
    float dx, dy;
    miVector org, dir;
};

// A shadow query traced ahead for a first hit (shadow_prefetch.h): the light, the exact ray
// (origin, direction toward the light, tnear, tfar) and Embree's answer.
struct PrefetchedShadow {
    miTag light = 0;  // 0: an empty entry
    bool blocked = false;
    float ray[8] = {};  // from.xyz, to_light.xyz, tnear, tfar
};

// One eye sample of a pixel: its position in the pixel, its colour and what its first hit was.
struct EyeSample {
    float dx, dy;  // in [0, 1): offset from the pixel's lower-left corner
    miColor color;
    bool hit;
    float depth;   // camera-space distance along -z of the first hit
    miVector normal, point;
    miVector motion;  // raster-space motion of the first hit over the shutter (pixels)
    uint32_t label;
};

// A tile pixel's running filter sums.
struct FilterSum {
    float r, g, b, a, weight;
    miColor lo, hi;  // the range of the samples that reached it (clip filters)
    bool any;
};

// A render thread's data: the host context, the hit storage of each state depth, counters.
// Cache-line aligned (and so padded): two threads' Workers never share a line, which made a
// thread's every shader call (ctx.current) stall the other's reads of its last fields.
struct alignas(64) Worker {
    ThreadContext ctx;
    std::vector<std::unique_ptr<HitStorage>> storage;  // one per state the thread fills
    size_t next_storage = 0;
    RenderStats stats;
    std::vector<RayRecord>* rays = nullptr;  // when recording (RenderSettings::record_rays)
    // Per-thread buffers written at every sample, on cache lines of their own.
    template <class T>
    using Buffer = std::vector<T, tbb::cache_aligned_allocator<T>>;
    Buffer<EyeSample> samples;  // the pixel being sampled (reused: no allocation when warm)
    Buffer<FilterSum> sums;     // the tile being filtered
    std::unique_ptr<FramebufferPixels> framebuffers;  // user frame buffers (mi_fb_put), if the job has any
    // The first samples of a run of pixels of row primary_y from primary_x0, primary_per_pixel
    // per pixel, traced ahead in packets (pixel_sampler.cpp).
    Buffer<PrimaryRay> primaries;
    Buffer<RTCRayHit16> eye_packets;  // primaries[i]'s answer: lane i % 16 of eye_packets[i / 16]
    int primary_x0 = 0, primary_y = -1, primary_pixels = 0, primary_per_pixel = 0;
    // Their shadow queries traced ahead (ShadowPrefetch::kMaxLights per primary), per eye packet
    // the lights traced ahead so far (bit k: prefetch light k), and the sample being shaded's
    // packet and lane (sample_shadows: its entries; null: none).
    Buffer<PrefetchedShadow> shadows;
    Buffer<uint8_t> packet_lights;
    const PrefetchedShadow* sample_shadows = nullptr;
    size_t sample_packet = 0;
    int sample_lane = 0;
    // --debug-pixel (RenderSettings::debug_trace): the pixel whose samples are traced.
    ShaderTrace* debug_trace = nullptr;
    int debug_x = -1, debug_y = -1;

    HitStorage* hit_storage() {
        if (next_storage == storage.size()) storage.push_back(std::make_unique<HitStorage>());
        return storage[next_storage++].get();
    }
};

inline Worker& worker_of(const miState* s) { return *static_cast<Worker*>(context_of(s)->renderer_data); }

// Self-intersection: rays leave a surface a little above it, scaled to the magnitude of the
// point's coordinates (float precision of the hit point).
inline float ray_epsilon(const miVector& p) {
    const float m = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z), 1.0f});
    return 1e-4f * m;
}

}  // namespace mirage

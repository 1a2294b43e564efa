#include "engine/render/shadow_prefetch.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "engine/render/ray_packet.h"

namespace mirage {

ShadowPrefetch::ShadowPrefetch(const ShaderRuntime& runtime, bool plain_occlusion, bool enabled) {
    if (!plain_occlusion || !enabled) return;
    const std::vector<miTag>& tags = runtime.global_lights();
    if (tags.empty() || tags.size() > size_t(kMaxLights)) return;
    int n = 0;
    for (miTag t : tags) {
        const LightInstance* l = runtime.light(t);
        if (!l || !l->shader || l->light->area != AreaShape::none) return;  // all or nothing: see the header
        Light& p = lights_[n++];
        p.tag = t;
        p.infinite = l->light->type() == LightType::directional;
        p.origin = l->origin;
        // mi_sample_light: to_light = direction * -1, the light state's dir = to_light * -1, and
        // the tracer's shadow ray -dir: the same bits as direction * -1.
        p.to_light = {l->direction.x * -1.0f, l->direction.y * -1.0f, l->direction.z * -1.0f};
    }
    count_ = n;
}

void ShadowPrefetch::trace(Worker& w, const EmbreeScene& scene, const RTCRayHit16& eye, int n,
                           PrefetchedShadow* out) const {
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    // The hits: their points (as fill_state makes them), ray offsets and geometric normals.
    struct HitPoint {
        miVector p, ng;
        float eps, ng_dir;  // ng_dir: ng . the eye ray's direction
        bool hit;
    };
    HitPoint hits[16];
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < kMaxLights; ++k) out[size_t(i) * kMaxLights + size_t(k)].light = 0;
        HitPoint& h = hits[i];
        h.hit = eye.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        if (!h.hit) continue;
        h.p = hit_point(eye, i);
        h.eps = ray_epsilon(h.p);
        h.ng = scene.geometric_normal(eye, i);
        h.ng_dir = h.ng.x * eye.ray.dir_x[i] + h.ng.y * eye.ray.dir_y[i] + h.ng.z * eye.ray.dir_z[i];
    }
    // The queries, light by light, so that a packet's rays share their light.
    PrefetchedShadow* queries[16 * kMaxLights];
    int m = 0;
    for (int k = 0; k < count_; ++k) {
        const Light& l = lights_[k];
        for (int i = 0; i < n; ++i) {
            const HitPoint& h = hits[i];
            if (!h.hit) continue;
            miVector to_light = l.to_light;
            float tfar = kInfinity;
            if (!l.infinite) {
                float distance = 0;
                toward_light_point(h.p, l.origin, to_light, distance);
                tfar = distance - h.eps;  // the tracer's float(ls->dist) - eps, ls->dist = double(distance)
            }
            if (!(tfar > h.eps)) continue;
            // The light on the side the ray came from, else mi_sample_light would not sample it.
            if (h.ng_dir * (h.ng.x * to_light.x + h.ng.y * to_light.y + h.ng.z * to_light.z) >= 0) continue;
            PrefetchedShadow& e = out[size_t(i) * kMaxLights + size_t(k)];
            e.light = l.tag;
            const float ray[8] = {h.p.x, h.p.y, h.p.z, to_light.x, to_light.y, to_light.z, h.eps, tfar};
            std::memcpy(e.ray, ray, sizeof ray);
            queries[m++] = &e;
        }
    }
    for (int b = 0; b < m; b += 16) {
        const int lanes = std::min(16, m - b);
        // Made like the eye packets (occlusion reads only the ray part).
        alignas(64) RTCRayHit16 packet;
        alignas(64) int valid[16];
        for (int i = 0; i < 16; ++i) {
            const float* ray = queries[b + (i < lanes ? i : 0)]->ray;  // unused lanes repeat a valid ray
            valid[i] = i < lanes ? -1 : 0;
            set_packet_lane(packet, i, ray, ray + 3, ray[6], ray[7], kMaskShadow);
        }
        if (w.rays)
            for (int i = 0; i < lanes; ++i) {
                const float* ray = queries[b + i]->ray;
                w.rays->push_back(RayRecord{{ray[0], ray[1], ray[2]}, {ray[3], ray[4], ray[5]}, ray[6], ray[7], kMaskShadow, 1,
                                            i == 0 ? uint8_t(lanes) : RayRecord::kPacketLane});
            }
        RTCIntersectContext ictx;
        rtcInitIntersectContext(&ictx);
        ictx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        rtcOccluded16(valid, scene.scene(), &ictx, &packet.ray);
        for (int i = 0; i < lanes; ++i) queries[b + i]->blocked = packet.ray.tfar[i] < 0;  // -inf on a hit
    }
    w.stats.shadow_prefetched += uint64_t(m);
}

const PrefetchedShadow* ShadowPrefetch::find(const PrefetchedShadow* sample, miTag light, const miVector& from,
                                             const miVector& to_light, float tnear, float tfar) {
    const float ray[8] = {from.x, from.y, from.z, to_light.x, to_light.y, to_light.z, tnear, tfar};
    for (int k = 0; k < kMaxLights; ++k)
        if (sample[k].light == light && std::memcmp(sample[k].ray, ray, sizeof ray) == 0) return &sample[k];
    return nullptr;
}

}  // namespace mirage

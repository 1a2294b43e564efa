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

int ShadowPrefetch::light_index(miTag light) const {
    for (int k = 0; k < count_; ++k)
        if (lights_[k].tag == light) return k;
    return -1;
}

void ShadowPrefetch::trace(Worker& w, const EmbreeScene& scene, const RTCRayHit16& eye, int first, int n, int k,
                           PrefetchedShadow* out) const {
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    const Light& l = lights_[k];
    PrefetchedShadow* queries[16];
    int m = 0;
    for (int i = first; i < n; ++i) {
        PrefetchedShadow& e = out[size_t(i) * kMaxLights + size_t(k)];
        e.light = 0;
        if (eye.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
        // The hit point as fill_state makes it, the tracer's ray offset, the light's direction
        // and distance as mi_sample_light computes them.
        const miVector p = hit_point(eye, i);
        const float eps = ray_epsilon(p);
        miVector to_light = l.to_light;
        float tfar = kInfinity;
        if (!l.infinite) {
            float distance = 0;
            toward_light_point(p, l.origin, to_light, distance);
            tfar = distance - eps;  // the tracer's float(ls->dist) - eps, ls->dist = double(distance)
        }
        if (!(tfar > eps)) continue;
        // The light on the side the eye ray came from, else mi_sample_light would not sample it.
        const miVector ng = scene.geometric_normal(eye, i);
        const float ng_eye = ng.x * eye.ray.dir_x[i] + ng.y * eye.ray.dir_y[i] + ng.z * eye.ray.dir_z[i];
        if (ng_eye * (ng.x * to_light.x + ng.y * to_light.y + ng.z * to_light.z) >= 0) continue;
        e.light = l.tag;
        const float ray[8] = {p.x, p.y, p.z, to_light.x, to_light.y, to_light.z, eps, tfar};
        std::memcpy(e.ray, ray, sizeof ray);
        queries[m++] = &e;
    }
    if (m == 0) return;
    // Made like the eye packets (occlusion reads only the ray part).
    alignas(64) RTCRayHit16 packet;
    alignas(64) int valid[16];
    for (int i = 0; i < 16; ++i) {
        const float* ray = queries[i < m ? i : 0]->ray;  // unused lanes repeat a valid ray
        valid[i] = i < m ? -1 : 0;
        set_packet_lane(packet, i, ray, ray + 3, ray[6], ray[7], kMaskShadow);
    }
    if (w.rays)
        for (int i = 0; i < m; ++i) {
            const float* ray = queries[i]->ray;
            w.rays->push_back(RayRecord{{ray[0], ray[1], ray[2]}, {ray[3], ray[4], ray[5]}, ray[6], ray[7], kMaskShadow, 1,
                                        i == 0 ? uint8_t(m) : RayRecord::kPacketLane});
        }
    RTCIntersectContext ictx;
    rtcInitIntersectContext(&ictx);
    ictx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcOccluded16(valid, scene.scene(), &ictx, &packet.ray);
    for (int i = 0; i < m; ++i) queries[i]->blocked = packet.ray.tfar[i] < 0;  // -inf on a hit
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

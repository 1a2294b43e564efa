#include "bench/ray_replay.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <limits>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "engine/render/embree_scene.h"
#include "engine/render/ray_packet.h"

namespace mirage::bench {

RayKind kind_of_mask(unsigned mask) {
    // Shadow and probe first: their masks are single bits; a continue ray is transparency | eye.
    if (mask & kMaskProbe) return RayKind::probe;
    if (mask & kMaskShadow) return RayKind::shadow;
    if (mask & kMaskReflection) return RayKind::reflection;
    if (mask & kMaskRefraction) return RayKind::refraction;
    if (mask & kMaskTransparency) return RayKind::transparent;
    return RayKind::eye;
}

std::string_view kind_name(RayKind k) {
    static constexpr std::string_view names[] = {"eye", "shadow", "reflection", "refraction", "transparent", "probe"};
    return names[int(k)];
}

namespace {

double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// One chunk of the stream, as the tracer issues its queries (tracer.cpp: a fresh context,
// RTCRayHit with invalid ids, flags 0; eye packets as rtcIntersect16 with the coherent flag).
// A packet that starts in the chunk is replayed whole (its lanes may run past `end`, up to
// `stream_end`); lanes of one that started in the previous chunk are skipped.
uint64_t replay_chunk(RTCScene scene, const RayRecord* begin, const RayRecord* end, const RayRecord* stream_end,
                      ReplayMode mode) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    uint64_t hits = 0;
    for (const RayRecord* r = begin; r != end; ++r) {
        const bool packet = mode == ReplayMode::as_issued && r->packet != 0;
        if (packet && r->packet == RayRecord::kPacketLane) continue;
        if (packet) {
            // A packet as the renderer makes it (unused lanes repeat lane 0): eye rays from
            // Tracer::intersect_eye_packet, shadow rays from ShadowPrefetch::trace.
            const int n = int(std::min<ptrdiff_t>(r->packet, stream_end - r));
            alignas(64) RTCRayHit16 p;
            alignas(64) int valid[16];
            for (int i = 0; i < 16; ++i) {
                const RayRecord& q = r[i < n ? i : 0];
                valid[i] = i < n ? -1 : 0;
                set_packet_lane(p, i, q.org, q.dir, q.tnear, q.tfar, q.mask);
            }
            RTCIntersectContext pctx;
            rtcInitIntersectContext(&pctx);
            pctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
            if (r->occluded) {
                rtcOccluded16(valid, scene, &pctx, &p.ray);
                for (int i = 0; i < n; ++i) hits += p.ray.tfar[i] < 0 ? 1 : 0;
            } else {
                rtcIntersect16(valid, scene, &pctx, &p);
                for (int i = 0; i < n; ++i) hits += p.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? 1 : 0;
            }
            r += n - 1;
            if (r >= end) break;
            continue;
        }
        if (r->occluded) {
            RTCRay ray{};
            ray.org_x = r->org[0];
            ray.org_y = r->org[1];
            ray.org_z = r->org[2];
            ray.dir_x = r->dir[0];
            ray.dir_y = r->dir[1];
            ray.dir_z = r->dir[2];
            ray.tnear = r->tnear;
            ray.tfar = r->tfar;
            ray.mask = r->mask;
            rtcOccluded1(scene, &ctx, &ray);
            hits += ray.tfar == -std::numeric_limits<float>::infinity() ? 1 : 0;
        } else {
            RTCRayHit rh{};
            rh.ray.org_x = r->org[0];
            rh.ray.org_y = r->org[1];
            rh.ray.org_z = r->org[2];
            rh.ray.dir_x = r->dir[0];
            rh.ray.dir_y = r->dir[1];
            rh.ray.dir_z = r->dir[2];
            rh.ray.tnear = r->tnear;
            rh.ray.tfar = r->tfar;
            rh.ray.mask = r->mask;
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(scene, &ctx, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID ? 1 : 0;
        }
    }
    return hits;
}

}  // namespace

ReplayResult replay_rays(RTCScene scene, std::span<const RayRecord> rays, int threads, size_t tasks, ReplayMode mode) {
    ReplayResult res;
    res.queries = rays.size();
    if (rays.empty()) return res;
    tbb::task_arena arena(std::max(1, threads));
    arena.initialize();
    const size_t grain = std::max<size_t>(1, rays.size() / std::max<size_t>(1, tasks));
    std::atomic<uint64_t> hits{0};
    const double cpu0 = process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    arena.execute([&] {
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, rays.size(), grain),
            [&](const tbb::blocked_range<size_t>& b) {
                hits.fetch_add(replay_chunk(scene, rays.data() + b.begin(), rays.data() + b.end(), rays.data() + rays.size(), mode),
                               std::memory_order_relaxed);
            },
            tbb::simple_partitioner());
    });
    res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.cpu_seconds = process_cpu_seconds() - cpu0;
    res.hits = hits.load();
    return res;
}

}  // namespace mirage::bench

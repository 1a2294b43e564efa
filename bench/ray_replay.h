// Replaying a render's recorded Embree queries through bare Embree: rtcIntersect1 / rtcOccluded1,
// or as issued (eye packets through rtcIntersect16).
//
// The renderer appends every query it makes to RenderSettings::record_rays (RayRecord: origin,
// direction, tnear, tfar, mask, closest-hit or occlusion). Replaying that stream on the same
// Embree scene with the same thread count gives the time Embree alone needs for the render's
// rays: the floor the render time is compared with (bench_render.cpp).
#pragma once
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include <embree3/rtcore.h>

#include "engine/render/render_worker.h"

namespace mirage::bench {

// Ray kinds as the renderer's masks tell them (engine/render/embree_scene.h, RayMask).
enum class RayKind : int { eye, shadow, reflection, refraction, transparent, probe, count };
RayKind kind_of_mask(unsigned mask);
std::string_view kind_name(RayKind k);

struct ReplayResult {
    double wall_seconds = 0;  // the parallel loop only (arena already running)
    double cpu_seconds = 0;   // process CPU time over the same span
    uint64_t queries = 0;
    uint64_t hits = 0;        // closest-hit queries that hit plus occlusion queries that were blocked
};

// How the queries are replayed:
//   single     every query alone through rtcIntersect1 / rtcOccluded1 (the definition
//              of the Embree share: what bare Embree needs for these rays one at a time);
//   as_issued  as the renderer made them: its eye packets through rtcIntersect16 (coherent),
//              the rest alone (what Embree needed in the render itself).
enum class ReplayMode { single, as_issued };

// Replays `rays` on `scene` in `threads` oneTBB workers. The stream is cut into about
// `tasks` contiguous chunks run with the simple partitioner, as the renderer runs its tiles, so
// each worker gets rays in the order one render thread made them.
ReplayResult replay_rays(RTCScene scene, std::span<const RayRecord> rays, int threads, size_t tasks, ReplayMode mode);

}  // namespace mirage::bench

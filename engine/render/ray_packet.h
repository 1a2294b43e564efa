// Lanes of a 16-ray Embree packet (RTCRayHit16), set and read the way the tracer sets and reads
// its single rays (tracer.cpp): time 0, id 0, flags 0, no hit yet. Used by the tracer's eye
// packets, the shadow prefetch (occlusion through the packet's ray part), the bench's replay and
// the tests that compare packets with single rays.
#pragma once
#include <embree3/rtcore.h>

namespace mirage {

inline void set_packet_lane(RTCRayHit16& p, int i, const float org[3], const float dir[3], float tnear, float tfar,
                            unsigned mask) {
    p.ray.org_x[i] = org[0];
    p.ray.org_y[i] = org[1];
    p.ray.org_z[i] = org[2];
    p.ray.dir_x[i] = dir[0];
    p.ray.dir_y[i] = dir[1];
    p.ray.dir_z[i] = dir[2];
    p.ray.tnear[i] = tnear;
    p.ray.tfar[i] = tfar;
    p.ray.time[i] = 0;
    p.ray.mask[i] = mask;
    p.ray.id[i] = 0;
    p.ray.flags[i] = 0;
    p.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    p.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
}

// Lane i of a traced packet as the single ray and hit it would have been.
inline RTCRayHit packet_lane(const RTCRayHit16& p, int i) {
    RTCRayHit h{};
    h.ray.org_x = p.ray.org_x[i];
    h.ray.org_y = p.ray.org_y[i];
    h.ray.org_z = p.ray.org_z[i];
    h.ray.dir_x = p.ray.dir_x[i];
    h.ray.dir_y = p.ray.dir_y[i];
    h.ray.dir_z = p.ray.dir_z[i];
    h.ray.tnear = p.ray.tnear[i];
    h.ray.tfar = p.ray.tfar[i];
    h.ray.mask = p.ray.mask[i];
    h.hit.Ng_x = p.hit.Ng_x[i];
    h.hit.Ng_y = p.hit.Ng_y[i];
    h.hit.Ng_z = p.hit.Ng_z[i];
    h.hit.u = p.hit.u[i];
    h.hit.v = p.hit.v[i];
    h.hit.primID = p.hit.primID[i];
    h.hit.geomID = p.hit.geomID[i];
    h.hit.instID[0] = p.hit.instID[0][i];
    return h;
}

}  // namespace mirage

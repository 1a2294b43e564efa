#include "engine/render/shadow_prefetch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "engine/render/ray_packet.h"

namespace mirage {
namespace {

// The prefetch relies on Embree answering an occlusion packet's lane as it answers the same ray
// alone: a boolean, with no tie between triangles to break. Checked on a bumpy 16 x 16 grid of
// triangles with shadow-like bundles (points below, one light above), a quarter of them aimed
// exactly at the grid's vertices and edges. It holds in robust mode, which EmbreeScene uses;
// without RTC_SCENE_FLAG_ROBUST a ray through an edge was blocked in a packet and not alone.
TEST(ShadowPrefetch, OcclusionPacketLanesAnswerAsSingleRays) {
    constexpr int n = 16;
    RTCDevice device = rtcNewDevice(nullptr);
    ASSERT_NE(device, nullptr);
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);  // as EmbreeScene builds its scenes
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), size_t((n + 1) * (n + 1))));
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            float* p = v + 3 * (j * (n + 1) + i);
            p[0] = float(i);
            p[1] = float(j);
            p[2] = 5 + 0.3f * float((i * 7 + j * 3) % 5);  // bumpy: the triangles are not coplanar
        }
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), size_t(2 * n * n)));
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const unsigned a = unsigned(j * (n + 1) + i), b = a + 1, c = a + unsigned(n + 1), d = c + 1;
            unsigned* t = idx + 6 * (j * n + i);
            t[0] = a, t[1] = b, t[2] = d, t[3] = a, t[4] = d, t[5] = c;
        }
    rtcSetGeometryMask(g, kMaskShadow);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);

    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(0, 1);
    RTCIntersectContext single, coherent;
    rtcInitIntersectContext(&single);
    rtcInitIntersectContext(&coherent);
    coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    const float light[3] = {float(n) / 2, float(n) / 2, 20};
    size_t lanes = 0, blocked = 0;
    for (int packet = 0; packet < 16000; ++packet) {
        alignas(64) RTCRayHit16 p;  // as ShadowPrefetch::trace makes its packets
        alignas(64) int valid[16];
        float org[16][3], dir[16][3], tfar[16];
        const float cx = unit(rng) * n, cy = unit(rng) * n;
        for (int i = 0; i < 16; ++i) {
            // A point on the floor z = 0; its ray toward the light crosses the grid at (tx, ty).
            float tx = cx + float(i % 4) * 0.29f, ty = cy + float(i / 4) * 0.29f;
            if (packet % 4 == 0) {
                tx = std::floor(tx);
                ty = std::floor(ty) + (i % 2 ? 0.5f : 0.0f);
            }
            // Through (tx, ty, 5) from the light, continued to z = 0 (the grid is near z = 5).
            const float s = 20.0f / 15.0f;
            org[i][0] = light[0] + (tx - light[0]) * s;
            org[i][1] = light[1] + (ty - light[1]) * s;
            org[i][2] = 0;
            const float d[3] = {light[0] - org[i][0], light[1] - org[i][1], light[2] - org[i][2]};
            const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            for (int k = 0; k < 3; ++k) dir[i][k] = d[k] / len;
            tfar[i] = len - 1e-4f;
            valid[i] = (packet + i) % 5 == 0 ? 0 : -1;
            set_packet_lane(p, i, org[i], dir[i], 1e-4f, tfar[i], kMaskShadow);
        }
        rtcOccluded16(valid, scene, &coherent, &p.ray);
        for (int i = 0; i < 16; ++i) {
            if (!valid[i]) {
                EXPECT_EQ(p.ray.tfar[i], tfar[i]);  // an unused lane is untouched
                continue;
            }
            RTCRay one{};
            one.org_x = org[i][0], one.org_y = org[i][1], one.org_z = org[i][2];
            one.dir_x = dir[i][0], one.dir_y = dir[i][1], one.dir_z = dir[i][2];
            one.tnear = 1e-4f, one.tfar = tfar[i], one.mask = kMaskShadow;
            rtcOccluded1(scene, &single, &one);
            ++lanes;
            ASSERT_EQ(p.ray.tfar[i] < 0, one.tfar < 0) << "packet " << packet << " lane " << i;
            if (one.tfar < 0) ++blocked;
        }
    }
    EXPECT_GT(blocked, lanes * 4 / 5);  // the grid hides the light from most points
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
}

// find() takes an answer for exactly the query it was traced for: the same light and the same
// eight floats, bit for bit.
TEST(ShadowPrefetch, FindTakesOnlyTheExactQuery) {
    PrefetchedShadow sample[ShadowPrefetch::kMaxLights];
    sample[1].light = 7;
    sample[1].blocked = true;
    const float ray[8] = {1.5f, -2.25f, 3, 0.6f, 0.8f, 0, 3e-4f, 9.5f};
    std::copy(ray, ray + 8, sample[1].ray);
    const miVector from{ray[0], ray[1], ray[2]}, to{ray[3], ray[4], ray[5]};
    const PrefetchedShadow* found = ShadowPrefetch::find(sample, 7, from, to, ray[6], ray[7]);
    ASSERT_EQ(found, &sample[1]);
    EXPECT_TRUE(found->blocked);
    EXPECT_EQ(ShadowPrefetch::find(sample, 8, from, to, ray[6], ray[7]), nullptr);  // another light
    EXPECT_EQ(ShadowPrefetch::find(sample, 0, from, to, ray[6], ray[7]), nullptr);  // empty entries hold light 0
    for (int k = 0; k < 8; ++k) {
        float moved[8];
        std::copy(ray, ray + 8, moved);
        moved[k] = std::nextafter(moved[k], 100.0f);  // one ulp
        EXPECT_EQ(ShadowPrefetch::find(sample, 7, {moved[0], moved[1], moved[2]}, {moved[3], moved[4], moved[5]}, moved[6], moved[7]),
                  nullptr)
            << "float " << k;
    }
}

}  // namespace
}  // namespace mirage

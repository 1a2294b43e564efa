#include "engine/render/camera_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace mirage;

namespace {

void identity(miMatrix m) {
    for (int i = 0; i < 16; ++i) m[i] = (i % 5 == 0) ? 1.0f : 0.0f;
}

void translate(miMatrix m, float x, float y, float z) {
    identity(m);
    m[12] = x;
    m[13] = y;
    m[14] = z;
}

CameraModel make(int xres, int yres, float aperture, float focal, float aspect) {
    CameraModel c;
    c.camera.x_resolution = xres;
    c.camera.y_resolution = yres;
    c.camera.aperture = aperture;
    c.camera.focal = focal;
    c.camera.aspect = aspect;
    identity(c.camera_to_world);
    identity(c.world_to_camera);
    return c;
}

void expect_raster(const CameraModel& c, miVector p, float rx, float ry) {
    float x = -1, y = -1;
    ASSERT_TRUE(c.to_raster(p, x, y));
    EXPECT_NEAR(x, rx, 1e-4f);
    EXPECT_NEAR(y, ry, 1e-4f);
}

// The ray through (rx, ry) meets p: p - org is parallel to dir, in front.
void expect_through(const CameraModel& c, float rx, float ry, miVector p) {
    miVector o, d;
    c.primary_ray(rx, ry, o, d);
    EXPECT_NEAR(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z), 1.0f, 1e-6f);
    const miVector q{p.x - o.x, p.y - o.y, p.z - o.z};
    const float t = q.x * d.x + q.y * d.y + q.z * d.z;
    EXPECT_GT(t, 0);
    EXPECT_NEAR(o.x + t * d.x, p.x, 1e-4f);
    EXPECT_NEAR(o.y + t * d.y, p.y, 1e-4f);
    EXPECT_NEAR(o.z + t * d.z, p.z, 1e-4f);
}

}  // namespace

TEST(CameraModel, PerspectiveAtOriginKnownPixels) {
    // 640x480, aperture 1, focal 1, square pixels: the image plane spans x in [-0.5, 0.5] at z = -1.
    const CameraModel c = make(640, 480, 1, 1, 640.0f / 480.0f);
    expect_raster(c, {0, 0, -1}, 320, 240);
    expect_raster(c, {0, 0, -7}, 320, 240);
    expect_raster(c, {0.5f, 0, -1}, 640, 240);     // right edge
    expect_raster(c, {-0.5f, 0, -1}, 0, 240);      // left edge
    expect_raster(c, {0, 0.375f, -1}, 320, 480);   // top edge: half height 0.5 * 480 / 640
    expect_raster(c, {0, -0.375f, -1}, 320, 0);    // bottom edge is raster y 0
    expect_raster(c, {1, 0.75f, -2}, 640, 480);    // same direction, twice as far
    float x, y;
    EXPECT_FALSE(c.to_raster({0, 0, 1}, x, y));    // behind the camera
    EXPECT_FALSE(c.to_raster({0, 0, 0}, x, y));
}

TEST(CameraModel, CentreRayIsMinusZ) {
    const CameraModel c = make(640, 480, 1.5f, 2, 640.0f / 480.0f);
    miVector o, d;
    c.primary_ray(320, 240, o, d);
    EXPECT_FLOAT_EQ(o.x, 0);
    EXPECT_FLOAT_EQ(o.y, 0);
    EXPECT_FLOAT_EQ(o.z, 0);
    EXPECT_NEAR(d.x, 0, 1e-7f);
    EXPECT_NEAR(d.y, 0, 1e-7f);
    EXPECT_NEAR(d.z, -1, 1e-7f);
    // Pixel (0, 0) is the lower-left corner: its ray points left and down.
    c.primary_ray(0.5f, 0.5f, o, d);
    EXPECT_LT(d.x, 0);
    EXPECT_LT(d.y, 0);
}

TEST(CameraModel, PlacedByWorldToCamera) {
    // A camera at world (0, 0, 10) looking down -z: camera_to_world = translate(0, 0, 10).
    CameraModel c = make(200, 100, 1, 1, 2);
    translate(c.camera_to_world, 0, 0, 10);
    translate(c.world_to_camera, 0, 0, -10);
    expect_raster(c, {0, 0, 0}, 100, 50);
    expect_raster(c, {5, 0, 0}, 200, 50);     // 10 away, half aperture 0.5 -> x = 5 at the edge
    expect_raster(c, {0, -2.5f, 0}, 100, 0);  // half height 0.25 at focal 1 -> 2.5 at 10
    miVector o, d;
    c.primary_ray(100, 50, o, d);
    EXPECT_FLOAT_EQ(o.z, 10);
    EXPECT_NEAR(d.z, -1, 1e-7f);
    expect_through(c, 200, 50, {5, 0, 0});
}

TEST(CameraModel, RotatedCamera) {
    // A camera at world (3, 0, 0) looking down world -x (a 90 degree turn about y). The rows of
    // camera_to_world are the images of the camera axes: x -> (0, 0, -1), y -> (0, 1, 0),
    // z -> (1, 0, 0); world_to_camera is its inverse.
    CameraModel c = make(100, 100, 1, 1, 1);
    const float c2w[16] = {0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 3, 0, 0, 1};
    const float w2c[16] = {0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, 0, 0, 0, -3, 1};
    for (int i = 0; i < 16; ++i) {
        c.camera_to_world[i] = c2w[i];
        c.world_to_camera[i] = w2c[i];
    }
    miVector o, d;
    c.primary_ray(50, 50, o, d);
    EXPECT_NEAR(o.x, 3, 1e-6f);
    EXPECT_NEAR(d.x, -1, 1e-6f);
    expect_raster(c, {0, 0, 0}, 50, 50);
    expect_raster(c, {-7, 0, -5}, 100, 50);  // 10 ahead; camera right is world -z
    expect_raster(c, {-7, 5, 0}, 50, 100);
    expect_through(c, 100, 50, {-7, 0, -5});
}

TEST(CameraModel, Orthographic) {
    CameraModel c = make(100, 50, 4, 1, 2);
    c.camera.orthographic = miTRUE;
    expect_raster(c, {0, 0, -3}, 50, 25);
    expect_raster(c, {2, 1, -100}, 100, 50);   // aperture 4 wide, 2 high, depth irrelevant
    expect_raster(c, {-2, -1, 5}, 0, 0);       // behind the plane is still projected
    miVector o, d;
    c.primary_ray(100, 50, o, d);
    EXPECT_FLOAT_EQ(o.x, 2);
    EXPECT_FLOAT_EQ(o.y, 1);
    EXPECT_FLOAT_EQ(o.z, 0);
    EXPECT_FLOAT_EQ(d.x, 0);
    EXPECT_FLOAT_EQ(d.y, 0);
    EXPECT_FLOAT_EQ(d.z, -1);
}

TEST(CameraModel, Offsets) {
    // offset shifts the image centre by whole pixels.
    CameraModel c = make(640, 480, 1, 1, 640.0f / 480.0f);
    c.camera.x_offset = 10;
    c.camera.y_offset = -20;
    expect_raster(c, {0, 0, -1}, 330, 220);
    miVector o, d;
    c.primary_ray(330, 220, o, d);
    EXPECT_NEAR(d.x, 0, 1e-7f);
    EXPECT_NEAR(d.y, 0, 1e-7f);
}

TEST(CameraModel, AspectDiffersFromResolution) {
    // 400x400 pixels with aspect 2 (pixels twice as wide as tall): the image is half as high
    // as it is wide, so the top edge is at y = 0.25 on a plane of width 1.
    const CameraModel c = make(400, 400, 1, 1, 2);
    expect_raster(c, {0.5f, 0, -1}, 400, 200);
    expect_raster(c, {0, 0.25f, -1}, 200, 400);
    expect_raster(c, {0, -0.125f, -1}, 200, 100);
}

TEST(CameraModel, RoundTrip) {
    CameraModel c = make(320, 200, 1.2f, 1.7f, 1.5f);
    c.camera.x_offset = 3.5f;
    c.camera.y_offset = -1.25f;
    translate(c.camera_to_world, 1, 2, 3);
    translate(c.world_to_camera, -1, -2, -3);
    const miVector pts[] = {{1, 2, -5}, {0.3f, -0.4f, -2}, {4, 5, -20}, {-3, 1, -0.5f}};
    for (const miVector& p : pts) {
        float rx, ry;
        ASSERT_TRUE(c.to_raster(p, rx, ry));
        expect_through(c, rx, ry, p);
    }
    c.camera.orthographic = miTRUE;
    for (const miVector& p : pts) {
        float rx, ry;
        ASSERT_TRUE(c.to_raster(p, rx, ry));
        expect_through(c, rx, ry, p);
    }
    // And raster -> ray -> raster.
    c.camera.orthographic = miFALSE;
    miVector o, d;
    c.primary_ray(17.25f, 150.5f, o, d);
    float rx, ry;
    ASSERT_TRUE(c.to_raster({o.x + 4 * d.x, o.y + 4 * d.y, o.z + 4 * d.z}, rx, ry));
    EXPECT_NEAR(rx, 17.25f, 1e-3f);
    EXPECT_NEAR(ry, 150.5f, 1e-3f);
}

TEST(CameraModel, DegenerateCamera) {
    const CameraModel c = make(0, 0, 1, 1, 1);
    float x, y;
    EXPECT_FALSE(c.to_raster({0, 0, -1}, x, y));
    miVector o, d;
    c.primary_ray(0, 0, o, d);
    EXPECT_FLOAT_EQ(d.z, -1);
}

namespace {

// prepare()'s affine frame gives the exact path's rays (to float rounding) over the image.
void expect_prepared_matches_exact(CameraModel c) {
    CameraModel fast = c;
    fast.prepare();
    for (float ry = 0; ry <= float(c.camera.y_resolution); ry += 7.3f)
        for (float rx = 0; rx <= float(c.camera.x_resolution); rx += 5.9f) {
            miVector o1, d1, o2, d2;
            c.primary_ray(rx, ry, o1, d1);
            fast.primary_ray(rx, ry, o2, d2);
            EXPECT_NEAR(o1.x, o2.x, 2e-5f) << rx << "," << ry;
            EXPECT_NEAR(o1.y, o2.y, 2e-5f);
            EXPECT_NEAR(o1.z, o2.z, 2e-5f);
            EXPECT_NEAR(d1.x, d2.x, 2e-6f) << rx << "," << ry;
            EXPECT_NEAR(d1.y, d2.y, 2e-6f);
            EXPECT_NEAR(d1.z, d2.z, 2e-6f);
        }
}

}  // namespace

TEST(CameraModel, PreparedRaysMatchTheExactOnes) {
    CameraModel c = make(96, 72, 1.5f, 2.0f, 1.6f);
    c.camera.x_offset = 3.5f;
    c.camera.y_offset = -2;
    // Turned 30 degrees about y and moved: camera_to_world (row vectors, translation last).
    const float cs = std::cos(0.5235988f), sn = std::sin(0.5235988f);
    const float m[16] = {cs, 0, -sn, 0, 0, 1, 0, 0, sn, 0, cs, 0, 1, 2, 3, 1};
    std::copy(m, m + 16, c.camera_to_world);
    expect_prepared_matches_exact(c);
    c.camera.orthographic = miTRUE;
    expect_prepared_matches_exact(c);
    expect_prepared_matches_exact(make(0, 0, 1, 1, 1));  // degenerate: down the axis
}

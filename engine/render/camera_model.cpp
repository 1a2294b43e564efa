// Primary rays and the raster projection; see camera_model.h for the convention.
#include "engine/render/camera_model.h"

#include <cmath>

namespace mirage {

namespace {

struct D3 {
    double x, y, z;
};

// p * M with the homogeneous divide (row vector, translation in m[12..14]).
D3 point(const D3& p, const miMatrix m) {
    const double w = p.x * m[3] + p.y * m[7] + p.z * m[11] + m[15];
    D3 r{p.x * m[0] + p.y * m[4] + p.z * m[8] + m[12], p.x * m[1] + p.y * m[5] + p.z * m[9] + m[13],
         p.x * m[2] + p.y * m[6] + p.z * m[10] + m[14]};
    if (w != 1 && w != 0) r = {r.x / w, r.y / w, r.z / w};
    return r;
}

D3 vector(const D3& v, const miMatrix m) {
    return {v.x * m[0] + v.y * m[4] + v.z * m[8], v.x * m[1] + v.y * m[5] + v.z * m[9],
            v.x * m[2] + v.y * m[6] + v.z * m[10]};
}

miVector to_mi(const D3& v) { return {float(v.x), float(v.y), float(v.z)}; }

// Image-plane units per pixel, horizontally and vertically; false for a degenerate camera.
bool plane_scale(const miCamera& c, double& sx, double& sy) {
    if (c.aperture == 0 || c.aspect == 0 || c.x_resolution <= 0 || c.y_resolution <= 0) return false;
    sx = double(c.aperture) / c.x_resolution;                      // the plane is aperture wide
    sy = double(c.aperture) / double(c.aspect) / c.y_resolution;   // and aperture / aspect high
    return true;
}

}  // namespace

void CameraModel::prepare() {
    // The ray is affine in (rx, ry) before normalisation: camera-space (u, v, -focal) (or the
    // origin (u, v, 0)) with u, v affine in rx, ry, moved by a fixed matrix.
    prepared_ = false;
    double sx = 0, sy = 0;
    const bool ok = plane_scale(camera, sx, sy);
    const double u0 = ok ? (-camera.x_resolution / 2.0 - double(camera.x_offset)) * sx : 0;
    const double v0 = ok ? (-camera.y_resolution / 2.0 - double(camera.y_offset)) * sy : 0;
    const D3 ex = vector({ok ? sx : 0, 0, 0}, camera_to_world), ey = vector({0, ok ? sy : 0, 0}, camera_to_world);
    D3 base, fixed;
    if (camera.orthographic) {
        base = point({u0, v0, 0}, camera_to_world);
        fixed = vector({0, 0, -1}, camera_to_world);
    } else {
        base = vector({u0, v0, -double(camera.focal)}, camera_to_world);
        fixed = point({0, 0, 0}, camera_to_world);
    }
    // A projective camera_to_world (w != 1) is not affine: keep the exact path.
    if (camera_to_world[3] != 0 || camera_to_world[7] != 0 || camera_to_world[11] != 0 || camera_to_world[15] != 1)
        return;
    base_[0] = float(base.x), base_[1] = float(base.y), base_[2] = float(base.z);
    per_x_[0] = float(ex.x), per_x_[1] = float(ex.y), per_x_[2] = float(ex.z);
    per_y_[0] = float(ey.x), per_y_[1] = float(ey.y), per_y_[2] = float(ey.z);
    fixed_[0] = float(fixed.x), fixed_[1] = float(fixed.y), fixed_[2] = float(fixed.z);
    prepared_ = true;
}

void CameraModel::primary_ray(float rx, float ry, miVector& org, miVector& dir) const {
    if (prepared_) {
        const float v[3] = {base_[0] + rx * per_x_[0] + ry * per_y_[0], base_[1] + rx * per_x_[1] + ry * per_y_[1],
                            base_[2] + rx * per_x_[2] + ry * per_y_[2]};
        const float* d = camera.orthographic ? fixed_ : v;
        const float* o = camera.orthographic ? v : fixed_;
        const float len2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const float inv = len2 > 0 ? 1.0f / std::sqrt(len2) : 0.0f;
        org = {o[0], o[1], o[2]};
        dir = len2 > 0 ? miVector{d[0] * inv, d[1] * inv, d[2] * inv} : miVector{d[0], d[1], d[2]};
        return;
    }
    double sx = 0, sy = 0;
    if (!plane_scale(camera, sx, sy)) sx = sy = 0;  // degenerate: every ray down the axis
    const double u = (double(rx) - camera.x_resolution / 2.0 - double(camera.x_offset)) * sx;
    const double v = (double(ry) - camera.y_resolution / 2.0 - double(camera.y_offset)) * sy;
    D3 o{0, 0, 0}, d{0, 0, -1};
    if (camera.orthographic)
        o = {u, v, 0};
    else
        d = {u, v, -double(camera.focal)};
    o = point(o, camera_to_world);
    d = vector(d, camera_to_world);
    const double len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
    if (len > 0) d = {d.x / len, d.y / len, d.z / len};
    org = to_mi(o);
    dir = to_mi(d);
}

bool CameraModel::to_raster(const miVector& world, float& rx, float& ry) const {
    double sx = 0, sy = 0;
    if (!plane_scale(camera, sx, sy)) return false;
    const D3 c = point({world.x, world.y, world.z}, world_to_camera);
    double u = c.x, v = c.y;
    if (!camera.orthographic) {
        const double depth = -c.z;
        if (!(depth > 0)) return false;
        u = double(camera.focal) * c.x / depth;
        v = double(camera.focal) * c.y / depth;
    }
    rx = float(camera.x_resolution / 2.0 + u / sx + double(camera.x_offset));
    ry = float(camera.y_resolution / 2.0 + v / sy + double(camera.y_offset));
    return true;
}

}  // namespace mirage

// Primary rays from the camera, and the raster convention shared with mi_point_to_raster
// (engine/host/api/api_space.cpp): raster space has its origin at the lower-left corner of the
// image, x to the right, y up, one unit per pixel; pixel (i, j) covers [i, i+1) x [j, j+1), so
// its centre is (i + 0.5, j + 0.5). Camera space looks down -z, y up. The image plane is
// `aperture` wide and `aperture / aspect` high (mental ray's aspect is the film's width/height;
// pixels are square when aspect = xres / yres). For a raster point (rx, ry):
//   u = (rx - xres/2 - x_offset) * aperture / xres
//   v = (ry - yres/2 - y_offset) * aperture / (aspect * yres)
//   perspective: direction (u, v, -focal) from the origin; orthographic: origin (u, v, 0),
//   direction (0, 0, -1).
// Both are then moved to world (internal) space with camera_to_world (row vectors, p' = p * M).
// A camera with zero aperture, aspect or resolution projects nothing (to_raster is false) and
// shoots every ray down its axis.
#pragma once
#include "shader.h"

namespace mirage {

struct CameraModel {
    miCamera camera{};
    miMatrix camera_to_world{};
    miMatrix world_to_camera{};

    // Precomputes primary_ray's world-space frame from `camera` and the matrices; call after
    // setting them (primary_ray is exact without it, only slower).
    void prepare();
    // The primary ray through raster position (rx, ry), in world space; dir is unit length.
    void primary_ray(float rx, float ry, miVector& org, miVector& dir) const;
    // The raster position of a world-space point (the inverse: the ray through it meets the point);
    // false at or behind the eye of a perspective camera. Orthographic cameras project any depth.
    bool to_raster(const miVector& world, float& rx, float& ry) const;

private:
    // After prepare(): the world-space ray at raster (0, 0) and its change per raster unit
    // (perspective: the direction; orthographic: the origin).
    bool prepared_ = false;
    float base_[3] = {0, 0, 0}, per_x_[3] = {0, 0, 0}, per_y_[3] = {0, 0, 0}, fixed_[3] = {0, 0, 0};
};

}  // namespace mirage

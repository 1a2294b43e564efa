// What view-dependent approximations (`view`: lengths in raster pixels) know of the camera.
//
// An object is refined once for all its placements (RefinedScene), so the view used is that of
// the placement nearest the camera: the one that needs the finest tessellation. Without a
// camera (tests, or an object behind the eye of a perspective camera) view-dependent lengths
// are read in object space, and the caller says so with a warning.
#pragma once
#include <cmath>

#include "engine/core/matrix.h"

namespace mirage {

struct RefineView {
    bool available = false;
    Matrix4 object_to_camera;  // row vectors: p_camera = p_object * M; the camera looks down -z
    double focal = 1, aperture = 1;
    double x_resolution = 768;
    bool orthographic = false;

    // Raster pixels covered by a unit object-space length at object-space point (x, y, z),
    // seen side-on (the scale of the projection there, not a foreshortened one). 0 when the
    // point is at or behind the eye of a perspective camera.
    double pixels_per_unit(double x, double y, double z) const {
        const auto& m = object_to_camera.m;
        // The scale of the object-to-camera map: the largest axis length of its 3x3 part.
        double scale = 0;
        for (int r = 0; r < 3; ++r) {
            const double l = std::sqrt(m[size_t(r * 4)] * m[size_t(r * 4)] + m[size_t(r * 4 + 1)] * m[size_t(r * 4 + 1)] +
                                       m[size_t(r * 4 + 2)] * m[size_t(r * 4 + 2)]);
            scale = l > scale ? l : scale;
        }
        const double per_film_unit = x_resolution / (aperture > 0 ? aperture : 1);
        if (orthographic) return scale * per_film_unit;
        const double depth = -(x * m[2] + y * m[6] + z * m[10] + m[14]);
        if (!(depth > 0)) return 0;
        return scale * focal / depth * per_film_unit;
    }
};

}  // namespace mirage

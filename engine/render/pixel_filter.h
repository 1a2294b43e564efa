// Pixel filters: how the samples around a pixel are weighted into its value (the options'
// `filter box|triangle|gauss|mitchell|lanczos|clip mitchell|clip lanczos [w [h]]`).
//
// A filter is w x h pixels wide (full widths), centred on the pixel centre; a sample at offset
// (dx, dy) from it weighs f(dx / rx) * f(dy / ry) with rx = w/2, ry = h/2, and counts while
// -rx <= dx < rx and -ry <= dy < ry (half-open, so `box 1 1` takes exactly the pixel's own
// samples). With u = |d| / r in [0, 1):
//   box       1
//   triangle  1 - u
//   gauss     exp(-2 u^2) - exp(-2)      (sigma = r/2, shifted to reach 0 at the edge)
//   mitchell  Mitchell-Netravali, B = C = 1/3, over x = 2u in [0, 2) (negative lobes)
//   lanczos   sinc(x) sinc(x/2), x = 2u in [0, 2) (two lobes)
// Default sizes when the statement gives none (as mental ray's): box 1, triangle 2, gauss 3,
// mitchell 4, lanczos 4; one size sets both. `clip` clamps the filtered pixel to the range of
// the samples that reached it, removing the ringing of the negative lobes. Widths are limited
// to [0.01, 16] pixels.
#pragma once
#include "engine/scene/elements.h"

namespace mirage {

enum class FilterKind { box, triangle, gauss, mitchell, lanczos };

struct PixelFilter {
    FilterKind kind = FilterKind::box;
    float width = 1, height = 1;
    bool clip = false;

    // The 1-D profile at u = |d| / r (0 <= u < 1).
    float profile(float u) const;
    // The weight of a sample at (dx, dy) pixels from the pixel centre (0 outside the support).
    float weight(float dx, float dy) const;
    // How many neighbouring pixels on each side have samples that can reach a pixel.
    int margin_x() const;
    int margin_y() const;
    // "mitchell 4 4", "clip lanczos 4 4": for messages and image metadata.
    std::string description() const;
};

// The pixel filter of `options` (box 1 1 when absent or when there are no options).
PixelFilter pixel_filter_of(const Options* options);

}  // namespace mirage

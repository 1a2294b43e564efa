#include "engine/texture/texture_pixels.h"

#include <algorithm>
#include <cmath>

namespace mirage {

bool decode_inline_pixels(const std::vector<int64_t>& size, const std::vector<uint8_t>& bytes, PixelImage& out,
                          std::string& error) {
    if (size.size() < 2 || size[0] <= 0 || size[1] <= 0) {
        error = "an inline texture needs a width and a height";
        return false;
    }
    const int64_t depth = size.size() > 2 ? size[2] : 1;
    if (depth != 1 && depth != 2) {
        error = "inline texture depth (bytes per component) must be 1 or 2, found " + std::to_string(depth);
        return false;
    }
    const int64_t texels = size[0] * size[1];
    const int64_t per_texel = texels * depth;
    if (bytes.empty() || int64_t(bytes.size()) % per_texel != 0 || int64_t(bytes.size()) / per_texel > 4) {
        error = "inline texture of " + std::to_string(size[0]) + " x " + std::to_string(size[1]) + " at " +
                std::to_string(depth) + " byte(s) per component needs 1 to 4 components per pixel (" +
                std::to_string(per_texel) + ", " + std::to_string(2 * per_texel) + ", " + std::to_string(3 * per_texel) +
                " or " + std::to_string(4 * per_texel) + " bytes), found " + std::to_string(bytes.size()) + " bytes";
        return false;
    }
    out.width = int(size[0]);
    out.height = int(size[1]);
    out.channels = int(int64_t(bytes.size()) / per_texel);
    out.bits = int(depth * 8);
    out.values.resize(size_t(texels) * size_t(out.channels));
    for (size_t i = 0; i < out.values.size(); ++i) {
        if (depth == 1) out.values[i] = float(bytes[i]) / 255.0f;
        else out.values[i] = float((unsigned(bytes[2 * i]) << 8) | bytes[2 * i + 1]) / 65535.0f;
    }
    return true;
}

namespace {
int wrap(int i, int n) {
    i %= n;
    return i < 0 ? i + n : i;
}
}  // namespace

void lookup_inline_pixels(const PixelImage& img, float u, float v, bool bilinear, float* out) {
    const double fu = double(u) - std::floor(double(u)), fv = double(v) - std::floor(double(v));
    const int n = img.channels;
    if (!bilinear) {
        const int x = std::min(int(fu * img.width), img.width - 1), y = std::min(int(fv * img.height), img.height - 1);
        for (int c = 0; c < n; ++c) out[c] = img.texel(x, y)[c];
        return;
    }
    const double x = fu * img.width - 0.5, y = fv * img.height - 0.5;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float ax = float(x - x0), ay = float(y - y0);
    const float* t00 = img.texel(wrap(x0, img.width), wrap(y0, img.height));
    const float* t10 = img.texel(wrap(x0 + 1, img.width), wrap(y0, img.height));
    const float* t01 = img.texel(wrap(x0, img.width), wrap(y0 + 1, img.height));
    const float* t11 = img.texel(wrap(x0 + 1, img.width), wrap(y0 + 1, img.height));
    for (int c = 0; c < n; ++c)
        out[c] = (1 - ay) * ((1 - ax) * t00[c] + ax * t10[c]) + ay * ((1 - ax) * t01[c] + ax * t11[c]);
}

}  // namespace mirage

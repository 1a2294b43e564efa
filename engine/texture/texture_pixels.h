// Inline pixel textures: `color texture "t" [w h [depth]] 'hex bytes' ...` decoded to floats,
// and looked up without OpenImageIO (they are small, and no file backs them).
//
// Layout [mirage: mental ray's documentation does not say; see mi-scene-language.md §8]:
//   - `depth` is the bytes per component: 1 (8-bit, the default) or 2 (16-bit, big-endian, as
//     mrLiquid writes hex data);
//   - the number of components per pixel is the byte count / (w × h × depth), which must be
//     1 (grey), 2 (grey, alpha), 3 (R G B) or 4 (R G B A);
//   - pixels are row by row, left to right, and the FIRST row is the BOTTOM of the image (v = 0):
//     mental ray's images have their origin at the lower left.
// Values become 0..1 (byte / 255, word / 65535); the colour rule (texture_colour.h) is applied
// by the caller.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace mirage {

struct PixelImage {
    int width = 0, height = 0, channels = 0, bits = 8;
    std::vector<float> values;  // width × height × channels, bottom row first
    const float* texel(int x, int y) const { return values.data() + (size_t(y) * size_t(width) + size_t(x)) * size_t(channels); }
};

// Decodes the bytes of an inline texture; false with `error` set when the sizes do not agree.
bool decode_inline_pixels(const std::vector<int64_t>& size, const std::vector<uint8_t>& bytes, PixelImage& out,
                          std::string& error);

// Looks `img` up at mental ray coordinate (u, v) (origin lower left, repeated outside [0, 1):
// the integer part is dropped). `bilinear` false: the texel containing the point; true:
// bilinear between the four nearest texel centres (texel i's centre is at (i + 0.5) / width),
// wrapping at the edges. `out` gets `img.channels` values.
void lookup_inline_pixels(const PixelImage& img, float u, float v, bool bilinear, float* out);

}  // namespace mirage

// Preparing textures for the TextureSystem: tiled, MIP-mapped `.tx` files, made in-process with
// OpenImageIO's ImageBufAlgo::make_texture (what the `maketx` tool does; mirage never runs it).
#pragma once
#include <string>

namespace mirage {

struct ImageLayout {
    bool readable = false;
    int width = 0, height = 0, channels = 0;
    int bits = 8;
    bool is_integer = true;
    bool tiled = false, mipmapped = false;
    std::string colour_space;  // `colorspace`, else oiio:ColorSpace (empty: the file names none)
    std::string error;  // when not readable
};

// What the file holds (its first subimage), without reading pixels.
ImageLayout inspect_image(const std::string& path);

// Writes `dst`, a tiled (64 x 64) MIP-mapped texture of `src` with the same pixel format, to a
// temporary name renamed into place. False with `error` set.
bool make_tx(const std::string& src, const std::string& dst, std::string& error);

}  // namespace mirage

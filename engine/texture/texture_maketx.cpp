#include "engine/texture/texture_maketx.h"

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>
#include <filesystem>
#include <system_error>

namespace mirage {

ImageLayout inspect_image(const std::string& path) {
    ImageLayout out;
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        out.error = OIIO::geterror();
        if (out.error.empty()) out.error = "not an image OpenImageIO reads";
        return out;
    }
    const OIIO::ImageSpec& spec = in->spec();
    out.readable = true;
    out.width = spec.width;
    out.height = spec.height;
    out.channels = spec.nchannels;
    out.bits = int(spec.format.size() * 8);
    out.is_integer = !spec.format.is_floating_point();
    out.tiled = spec.tile_width > 0;
    // mirage's EXR outputs carry `colorspace` (OpenImageIO reads every EXR as oiio:ColorSpace
    // "Linear"); other files oiio:ColorSpace.
    out.colour_space = spec.get_string_attribute("colorspace", spec.get_string_attribute("oiio:ColorSpace"));
    OIIO::ImageSpec level;
    out.mipmapped = in->seek_subimage(0, 1, level);
    in->close();
    return out;
}

bool make_tx(const std::string& src, const std::string& dst, std::string& error) {
    OIIO::ImageSpec config;
    config.tile_width = config.tile_height = 64;
    config.attribute("maketx:filtername", "box");
    config.attribute("maketx:updatemode", 0);
    std::filesystem::path d(dst);
    const std::string tmp =
        (d.parent_path() / ("." + d.filename().string() + ".tmp" + std::to_string(::getpid()) + ".tx")).string();
    std::stringstream log;
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, src, tmp, config, &log)) {
        error = OIIO::geterror();
        if (error.empty()) error = log.str();
        std::remove(tmp.c_str());
        return false;
    }
    std::error_code ec;
    std::filesystem::rename(tmp, dst, ec);
    if (ec) {
        error = "cannot rename " + tmp + " to " + dst + ": " + ec.message();
        std::remove(tmp.c_str());
        return false;
    }
    return true;
}

}  // namespace mirage

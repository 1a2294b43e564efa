#include "engine/texture/texture_store.h"

#include <OpenImageIO/texture.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <iostream>
#include "engine/texture/texture_maketx.h"
#include "engine/texture/texture_search.h"

namespace mirage {

namespace {

OIIO::TextureSystem* ts_of(void* p) { return static_cast<OIIO::TextureSystem*>(p); }

std::string quoted_folders(const std::vector<std::string>& folders) {
    std::string s;
    for (size_t i = 0; i < folders.size(); ++i) s += (i ? ", " : "") + folders[i];
    return s;
}

// Grey, grey-alpha, RGB or RGBA values into RGBA (missing alpha 1).
void expand_channels(const float* in, int n, float rgba[4]) {
    switch (n) {
        case 1: rgba[0] = rgba[1] = rgba[2] = in[0]; rgba[3] = 1; break;
        case 2: rgba[0] = rgba[1] = rgba[2] = in[0]; rgba[3] = in[1]; break;
        case 3: rgba[0] = in[0]; rgba[1] = in[1]; rgba[2] = in[2]; rgba[3] = 1; break;
        default: std::memcpy(rgba, in, 4 * sizeof(float)); break;
    }
}

void set_fallback(float rgba[4]) { std::memcpy(rgba, kTextureFallbackColour, 4 * sizeof(float)); }

}  // namespace

TextureStore::TextureStore(TextureSettings settings, Diagnostics& diags)
    : settings_(std::move(settings)), diags_(diags),
      colour_(settings_.colour ? settings_.colour : &ColourConfig::builtin()) {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(/*shared=*/false);
    ts->attribute("max_memory_MB", float(std::max(1.0, settings_.cache_mb)));
    // Untiled files are read in 64 x 64 tiles, and files without MIP levels get them made in
    // memory, so that `filter` works on any file (the one-line note suggests --make-tx).
    ts->attribute("autotile", 64);
    ts->attribute("automip", 1);
    ts->attribute("accept_untiled", 1);
    ts->attribute("accept_unmipped", 1);
    ts->attribute("deduplicate", 1);
    system_ = ts;
}

TextureStore::~TextureStore() {
    OIIO::TextureSystem* ts = ts_of(system_);
    for (void* t : threads_) ts->destroy_thread_info(static_cast<OIIO::TextureSystem::Perthread*>(t));
    OIIO::TextureSystem::destroy(ts);
}

void TextureStore::message(TextureMessage level, const std::string& text) const {
    if (settings_.log) settings_.log(level, text);
    else if (level != TextureMessage::progress) std::cerr << "mirage: " << (level == TextureMessage::warning ? "warning: " : "") << text << "\n";
}

void TextureStore::report(bool error, const SourceLocation& loc, const std::string& id, const std::string& msg) {
    if (error) diags_.error(loc, id, msg);
    else diags_.warning(loc, id, msg);
}

const ImageTexture* TextureStore::fallback(const Texture& t, ImageTexture& img) {
    img.kind = ImageTexture::Kind::fallback;
    img.width = img.height = 1;
    img.channels = 4;
    message(TextureMessage::warning, "texture \"" + t.name + "\" renders as the fallback colour (1 0 0.8)");
    return &img;
}

bool TextureStore::decide_colour(const Texture& t, const std::string& profile_space, const std::string& file, int bits,
                                 bool is_integer, const std::string& metadata, ImageTexture& img) {
    TextureColourFacts facts;
    facts.name = t.name;
    facts.file = file;
    facts.kind = img.kind_of_data;
    facts.bits = bits;
    facts.is_integer = is_integer;
    facts.profile = t.colorprofile;
    facts.profile_space = profile_space.empty() ? t.colorprofile : profile_space;
    facts.metadata = metadata;
    std::string error;
    if (decide_texture_colour(*colour_, settings_.colour_rules, facts, img.colour, error)) return true;
    diags_.error(t.loc, "colour-space", "texture \"" + t.name + "\": " + error);
    return false;
}

const ImageTexture* TextureStore::prepare(const Texture& t, const std::string& scene_dir, const std::string& profile_space) {
    for (const auto& [element, image] : prepared_)
        if (element == &t) return image;
    auto owned = std::make_unique<ImageTexture>();
    ImageTexture& img = *owned;
    img.name = t.name;
    img.kind_of_data = t.type == Texture::Type::color ? 0 : t.type == Texture::Type::scalar ? 1 : 2;
    img.filter = t.filter;
    img.filter_scale = t.filter_scale ? float(*t.filter_scale) : 1.0f;
    if (!(img.filter_scale > 0)) img.filter_scale = 1;
    const ImageTexture* result = &img;
    const bool as_error = !settings_.fallback;

    if (t.source == Texture::Source::bytes) {
        std::string error;
        if (!decode_inline_pixels(t.size, t.bytes, img.pixels, error)) {
            report(as_error, t.loc, "texture-read", "texture \"" + t.name + "\": " + error);
            result = as_error ? nullptr : fallback(t, img);
        } else {
            img.kind = ImageTexture::Kind::pixels;
            img.width = img.pixels.width;
            img.height = img.pixels.height;
            img.channels = img.pixels.channels;
            if (!decide_colour(t, profile_space, "", img.pixels.bits, true, "", img)) {
                textures_.push_back(std::move(owned));
                prepared_.emplace_back(&t, nullptr);
                return nullptr;
            }
            message(TextureMessage::progress, "texture \"" + t.name + "\": inline " + std::to_string(img.width) + "x" +
                                                std::to_string(img.height) + ", " + std::to_string(img.channels) +
                                                " channel(s), " + std::to_string(img.pixels.bits) + "-bit; colour: " +
                                                describe_texture_colour(img.colour, *colour_));
        }
    } else {
        const std::vector<std::string> folders = texture_search_folders(scene_dir, settings_.dirs, settings_.use_environment);
        std::vector<std::string> tried;
        std::string path = find_texture_file(t.file, folders, tried);
        if (path.empty()) {
            const bool absolute = std::filesystem::path(t.file).is_absolute();
            report(as_error, t.loc, "missing-texture",
                   "texture \"" + t.name + "\": file \"" + t.file + "\" not found (" +
                       (absolute ? "absolute path " + t.file
                                 : folders.empty() ? std::string("no folders to search")
                                                   : "searched " + quoted_folders(folders)) +
                       "; add folders with -T DIR or MI_TEXTURE_PATH)");
            result = as_error ? nullptr : fallback(t, img);
        } else {
            ImageLayout layout = inspect_image(path);
            // A file of one tile or less gains nothing from tiles and MIP levels: no note for it.
            const bool small = layout.width <= 64 && layout.height <= 64;
            if (layout.readable && !(layout.tiled && layout.mipmapped)) {
                const std::string tx = existing_tx_for(path);
                if (!tx.empty()) {
                    path = tx;
                    layout = inspect_image(path);
                } else if (settings_.make_tx) {
                    std::string error;
                    const std::string dst = tx_path_for(path);
                    if (make_tx(path, dst, error)) {
                        message(TextureMessage::info, "texture \"" + t.name + "\": made " + dst + " (tiled, MIP-mapped) from " + path);
                        ++converted_;
                        path = dst;
                        layout = inspect_image(path);
                    } else {
                        message(TextureMessage::warning, "texture \"" + t.name + "\": --make-tx could not convert " + path +
                                                           ": " + error + "; reading it as it is");
                    }
                } else if (!small) {
                    message(TextureMessage::info, "texture \"" + t.name + "\": " + path + " is " +
                                                    (layout.tiled ? "" : "untiled") +
                                                    (!layout.tiled && !layout.mipmapped ? " and " : "") +
                                                    (layout.mipmapped ? "" : "without MIP levels") +
                                                    "; --make-tx would make a tiled, MIP-mapped " + tx_path_for(path));
                }
            }
            if (!layout.readable) {
                report(as_error, t.loc, "texture-read",
                       "texture \"" + t.name + "\": cannot read " + path + ": " + layout.error);
                result = as_error ? nullptr : fallback(t, img);
            } else {
                OIIO::TextureSystem* ts = ts_of(system_);
                img.kind = ImageTexture::Kind::file;
                img.path = path;
                img.width = layout.width;
                img.height = layout.height;
                img.channels = std::min(layout.channels, 4);
                img.tiled = layout.tiled;
                img.mipmapped = layout.mipmapped;
                const bool colour_ok =
                    decide_colour(t, profile_space, t.file, layout.bits, layout.is_integer, layout.colour_space, img);
                img.handle = ts->get_texture_handle(OIIO::ustring(path));
                if (!colour_ok) {
                    result = nullptr;
                } else if (!img.handle) {
                    report(as_error, t.loc, "texture-read",
                           "texture \"" + t.name + "\": cannot read " + path + ": " + ts->geterror());
                    result = as_error ? nullptr : fallback(t, img);
                } else {
                    if (t.size.size() >= 2 && (t.size[0] != layout.width || t.size[1] != layout.height))
                        message(TextureMessage::warning, "texture \"" + t.name + "\": " + path + " is " +
                                                           std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                                                           ", not the " + std::to_string(t.size[0]) + "x" +
                                                           std::to_string(t.size[1]) + " the scene says; using the file");
                    message(TextureMessage::progress, "texture \"" + t.name + "\": " + path + ", " +
                                                        std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                                                        ", " + std::to_string(layout.channels) + " channel(s), " +
                                                        std::to_string(layout.bits) + "-bit " +
                                                        (layout.is_integer ? "integer" : "float") + "; colour: " +
                                                        describe_texture_colour(img.colour, *colour_));
                }
            }
        }
    }
    textures_.push_back(std::move(owned));
    prepared_.emplace_back(&t, result);
    return result;
}

void* TextureStore::create_thread_data() {
    void* p = ts_of(system_)->create_thread_info();
    std::lock_guard<std::mutex> lock(threads_mutex_);
    threads_.push_back(p);
    return p;
}

namespace {

void fill_options(OIIO::TextureOpt& opt, int channels) {
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
    opt.firstchannel = 0;
    opt.subimage = 0;
    opt.fill = 1.0f;  // missing channels
    (void)channels;
}

}  // namespace

bool TextureStore::lookup(const ImageTexture& t, void* thread, float u, float v, const TextureFootprint& fp,
                          TextureFilterMode mode, float rgba[4], float width_scale) const {
    if (mode == TextureFilterMode::automatic) mode = t.filter ? TextureFilterMode::mipmap : TextureFilterMode::bilinear;
    float raw[4] = {0, 0, 0, 1};
    switch (t.kind) {
        case ImageTexture::Kind::fallback: set_fallback(rgba); return true;
        case ImageTexture::Kind::pixels:
            // Inline textures have no MIP levels: a MIP-mapped lookup is bilinear.
            lookup_inline_pixels(t.pixels, u, v, mode != TextureFilterMode::closest, raw);
            break;
        case ImageTexture::Kind::file: {
            OIIO::TextureOpt opt;
            fill_options(opt, t.channels);
            float scale = 1;
            switch (mode) {
                case TextureFilterMode::closest:
                    opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
                    opt.interpmode = OIIO::TextureOpt::InterpClosest;
                    break;
                case TextureFilterMode::bilinear:
                    opt.mipmode = OIIO::TextureOpt::MipModeNoMIP;
                    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
                    break;
                default:
                    opt.mipmode = OIIO::TextureOpt::MipModeAniso;
                    opt.interpmode = OIIO::TextureOpt::InterpBilinear;
                    scale = width_scale > 0 ? width_scale : t.filter_scale;
                    break;
            }
            opt.swidth = opt.twidth = scale;
            // mental ray (u, v) has its origin at the lower left, OpenImageIO (s, t) at the upper left.
            const float s = u, tt = 1.0f - v;
            if (!ts_of(system_)->texture(static_cast<OIIO::TextureSystem::TextureHandle*>(t.handle),
                                         static_cast<OIIO::TextureSystem::Perthread*>(thread), opt, s, tt, fp.dudx,
                                         -fp.dvdx, fp.dudy, -fp.dvdy, t.channels, raw)) {
                set_fallback(rgba);
                return false;
            }
            break;
        }
    }
    expand_channels(raw, t.channels, rgba);
    apply_texture_colour(t.colour, rgba);
    return true;
}

bool TextureStore::lookup_elliptical(const ImageTexture& t, void* thread, float u, float v, const TextureFootprint& axes,
                                     float max_eccentricity, bool bilinear, float rgba[4]) const {
    if (t.kind != ImageTexture::Kind::file)
        return lookup(t, thread, u, v, axes, bilinear ? TextureFilterMode::bilinear : TextureFilterMode::closest, rgba);
    OIIO::TextureOpt opt;
    fill_options(opt, t.channels);
    opt.mipmode = OIIO::TextureOpt::MipModeAniso;
    opt.interpmode = bilinear ? OIIO::TextureOpt::InterpBilinear : OIIO::TextureOpt::InterpClosest;
    opt.anisotropic = std::max(1, int(std::lround(max_eccentricity > 0 ? max_eccentricity : 20)));
    // The ellipse's axes are radii; OpenImageIO's derivatives are the full widths.
    float raw[4] = {0, 0, 0, 1};
    if (!ts_of(system_)->texture(static_cast<OIIO::TextureSystem::TextureHandle*>(t.handle),
                                 static_cast<OIIO::TextureSystem::Perthread*>(thread), opt, u, 1.0f - v, 2 * axes.dudx,
                                 -2 * axes.dvdx, 2 * axes.dudy, -2 * axes.dvdy, t.channels, raw)) {
        set_fallback(rgba);
        return false;
    }
    expand_channels(raw, t.channels, rgba);
    apply_texture_colour(t.colour, rgba);
    return true;
}

TextureStats TextureStore::stats() const {
    TextureStats s;
    for (const auto& t : textures_) {
        ++s.textures;
        if (t->kind == ImageTexture::Kind::file) ++s.files;
        else if (t->kind == ImageTexture::Kind::pixels) ++s.inline_textures;
        else ++s.fallbacks;
    }
    s.converted = converted_;
    s.cache_mb = settings_.cache_mb;
    OIIO::TextureSystem* ts = ts_of(system_);
    long long used = 0, bytes = 0;
    int unique = 0;
    float io = 0;
    ts->getattribute("stat:cache_memory_used", OIIO::TypeDesc::INT64, &used);
    ts->getattribute("stat:bytes_read", OIIO::TypeDesc::INT64, &bytes);
    ts->getattribute("stat:unique_files", OIIO::TypeDesc::INT, &unique);
    ts->getattribute("stat:fileio_time", OIIO::TypeDesc::FLOAT, &io);
    s.cache_bytes_used = used;
    s.bytes_read = bytes;
    s.unique_files = unique;
    s.io_seconds = io;
    return s;
}

std::string TextureStore::detailed_stats() const { return ts_of(system_)->getstats(2, true); }

std::string TextureStore::summary() const {
    const TextureStats s = stats();
    char line[256];
    std::snprintf(line, sizeof line,
                  "%d texture(s) (%d file, %d inline, %d fallback; %d converted), cache %.1f MB used of %.0f MB, "
                  "%.1f MB read from %d file(s) in %.3f s",
                  s.textures, s.files, s.inline_textures, s.fallbacks, s.converted, double(s.cache_bytes_used) / 1048576.0,
                  s.cache_mb, double(s.bytes_read) / 1048576.0, s.unique_files, s.io_seconds);
    return line;
}

}  // namespace mirage

// The texture system: image and inline-pixel textures of a render job, read through
// OpenImageIO's TextureSystem (file textures) or decoded once (inline pixels).
//
// prepare() runs at scene setup, once per texture element: it finds the file (texture_search.h),
// prefers a `.tx` beside it, converts with --make-tx (texture_maketx.h), opens it, resolves its
// TextureSystem handle and decides its colour space (texture_colour.h). A lookup then uses the
// handle and the calling thread's Perthread data (thread_data()): no file-name lookups, no
// allocation or locking beyond what OpenImageIO's TextureSystem does itself.
//
// Coordinates: mental ray's (u, v), origin at the LOWER left of the image, u to the right, v up;
// a coordinate outside [0, 1) repeats (the integer part is dropped). OpenImageIO's (s, t) has its
// origin at the upper left: s = u, t = 1 - v, and the t derivatives change sign.
//
// Diagnostic ids (docs/diagnostics.md): missing-texture (no file in any folder searched; the
// message lists them), texture-read (a file OpenImageIO cannot read, or inline pixels whose
// sizes do not agree). With `fallback` both are warnings and the texture becomes the flagged
// stand-in colour kTextureFallbackColour. colour-space (a per-texture colour space the config
// does not have) is always an error.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/core/diagnostics.h"
#include "engine/scene/elements.h"
#include "engine/texture/texture_colour.h"
#include "engine/texture/texture_pixels.h"

namespace mirage {

// The stand-in for a texture that could not be read (with --texture-fallback): magenta with a
// touch of blue-green removed, (1, 0, 0.8, 1), distinct from the fallback shaders' pure magenta.
inline constexpr float kTextureFallbackColour[4] = {1.0f, 0.0f, 0.8f, 1.0f};

// Messages that are not diagnostics: the colour decision (progress, -v 5), the --make-tx note
// (info), fallback and size warnings. The host routes them to its log (host_log.h).
enum class TextureMessage { progress, info, warning };
using TextureLog = std::function<void(TextureMessage level, const std::string& text)>;

struct TextureSettings {
    std::vector<std::string> dirs;  // -T DIR (repeatable)
    bool use_environment = true;    // MI_TEXTURE_PATH
    double cache_mb = 256;          // --texture-cache MB: the TextureSystem's tile cache
    bool fallback = false;          // --texture-fallback
    bool make_tx = false;           // --make-tx: convert untiled or un-MIP-mapped files first
    bool print_stats = false;       // --texture-stats: OpenImageIO's report after the summary
    const ColourConfig* colour = nullptr;       // the job's config; null: ColourConfig::builtin()
    std::vector<TextureSpaceRule> colour_rules;  // --texture-colorspace PATTERN=SPACE, in order
    TextureLog log;                 // empty: messages go to stderr
};

// The texture-space footprint of a lookup: how (u, v) change across one pixel in raster x and y
// (mental ray coordinates). All zero: no footprint known; the finest level is used.
struct TextureFootprint {
    float dudx = 0, dvdx = 0, dudy = 0, dvdy = 0;
    bool empty() const { return dudx == 0 && dvdx == 0 && dudy == 0 && dvdy == 0; }
};

enum class TextureFilterMode : uint8_t {
    automatic,   // the texture's own `filter` flag: MIP-mapped, else bilinear at the finest level
    closest,     // the texel containing the point, finest level
    bilinear,    // bilinear at the finest level
    mipmap,      // MIP-mapped (trilinear, anisotropic) with the footprint
};

struct ImageTexture {
    enum class Kind : uint8_t { file, pixels, fallback };
    Kind kind = Kind::fallback;
    std::string name;           // the element's name
    std::string path;           // the file read (file textures)
    int kind_of_data = 0;       // 0 colour, 1 scalar, 2 vector
    int width = 0, height = 0, channels = 4;
    bool filter = false;        // `filter`: pyramid (MIP) filtering
    float filter_scale = 1;     // `filter SCALE`: multiplies the footprint
    bool tiled = false, mipmapped = false;
    TextureColour colour;       // its colour space and the transform to the working space
    void* handle = nullptr;     // OIIO::TextureSystem::TextureHandle
    PixelImage pixels;          // inline textures
};

struct TextureStats {
    int textures = 0, files = 0, inline_textures = 0, fallbacks = 0, converted = 0;
    double cache_mb = 0;              // the cache's limit
    int64_t cache_bytes_used = 0;     // now
    int64_t bytes_read = 0;
    int unique_files = 0;
    double io_seconds = 0;
};

class TextureStore {
public:
    TextureStore(TextureSettings settings, Diagnostics& diags);
    ~TextureStore();
    TextureStore(const TextureStore&) = delete;
    TextureStore& operator=(const TextureStore&) = delete;

    // Prepares a file or inline-pixel texture (procedural ones are the runtime's). Null after an
    // error (reported, located at the texture statement); with `fallback`, the stand-in.
    // `scene_dir` is the scene file's folder (searched first); `profile_space` the colour space
    // the texture's `colorprofile` stands for (profile_colour_space()). The same element twice
    // gives the same texture.
    const ImageTexture* prepare(const Texture& t, const std::string& scene_dir, const std::string& profile_space = {});

    // The calling thread's OpenImageIO per-thread data, made on first use by this thread's
    // owner (the host keeps it in its ThreadContext); freed with the store.
    void* create_thread_data();

    // Looks `t` up at mental ray (u, v) with `footprint`; writes 4 channels to `rgba` (grey
    // images replicate into R, G, B; missing alpha is 1) converted to the working space. False:
    // OpenImageIO failed (rgba is the fallback colour). `thread` from create_thread_data().
    // `scale` > 0 replaces the texture's `filter` scale for MIP-mapped lookups.
    bool lookup(const ImageTexture& t, void* thread, float u, float v, const TextureFootprint& footprint,
                TextureFilterMode mode, float rgba[4], float scale = 0) const;
    // Elliptical lookup: the footprint's two vectors are the ellipse's axes in (u, v); the
    // eccentricity is limited to `max_eccentricity` (the minor axis grows); `bilinear` false
    // picks the closest texel within a level.
    bool lookup_elliptical(const ImageTexture& t, void* thread, float u, float v, const TextureFootprint& axes,
                           float max_eccentricity, bool bilinear, float rgba[4]) const;

    TextureStats stats() const;
    // The summary line's text: "3 textures (2 files, 1 inline), cache 12.0 MB of 256 MB, ..."
    std::string summary() const;
    // OpenImageIO's own statistics report (several lines), for --texture-stats.
    std::string detailed_stats() const;
    const TextureSettings& settings() const { return settings_; }
    const ColourConfig& colour() const { return *colour_; }

private:
    void message(TextureMessage level, const std::string& text) const;
    void report(bool error, const SourceLocation& loc, const std::string& id, const std::string& msg);
    const ImageTexture* fallback(const Texture& t, ImageTexture& img);
    bool decide_colour(const Texture& t, const std::string& profile_space, const std::string& file, int bits,
                       bool is_integer, const std::string& metadata, ImageTexture& img);

    TextureSettings settings_;
    Diagnostics& diags_;
    const ColourConfig* colour_;
    void* system_ = nullptr;  // OIIO::TextureSystem*
    std::vector<std::unique_ptr<ImageTexture>> textures_;
    std::vector<std::pair<const Texture*, const ImageTexture*>> prepared_;
    std::mutex threads_mutex_;     // only when a thread's data is made
    std::vector<void*> threads_;
    int converted_ = 0;
};

}  // namespace mirage

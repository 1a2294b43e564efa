// Image files: mental ray output statements mapped onto OpenImageIO writers.
#include "engine/render/image.h"

#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <memory>
#include <string_view>
#include <system_error>

#include "engine/build_info.h"

namespace mirage {

namespace OIIO = OIIO_NAMESPACE;
namespace fs = std::filesystem;

void FrameImage::resize(int w, int h) {
    width = std::max(w, 0);
    height = std::max(h, 0);
    const size_t n = size_t(width) * size_t(height);
    color.assign(n, miColor{0, 0, 0, 0});
    depth.assign(n, 0.0f);
    normal.assign(n, miVector{0, 0, 0});
    motion.assign(n, miVector{0, 0, 0});
    label.assign(n, 0u);
    coverage.assign(n, 0.0f);
    for (UserBuffer& u : user) {
        u.components = fb_components(u.type.data);
        if (u.type.data == FbData::tag) {
            u.labels.assign(n, 0u);
            u.data.clear();
        } else {
            u.data.assign(n * size_t(u.components), 0.0f);
            u.labels.clear();
        }
    }
}

const UserBuffer* FrameImage::find_user(std::string_view name) const {
    for (const UserBuffer& u : user)
        if (u.name == name) return &u;
    return nullptr;
}

const UserBuffer* FrameImage::user_by_index(int i) const {
    for (const UserBuffer& u : user)
        if (u.index == i) return &u;
    return nullptr;
}

bool parse_fb_type(std::string_view text, FbType& out) {
    std::string t(text);
    for (char& c : t) c = char(std::tolower(static_cast<unsigned char>(c)));
    const size_t us = t.find('_');
    const std::string base = t.substr(0, us), depth = us == std::string::npos ? "" : t.substr(us + 1);
    FbType r;
    if (depth == "16") r.depth = FbDepth::u16;
    else if (depth == "h") r.depth = FbDepth::half;
    else if (depth == "fp") r.depth = FbDepth::f32;
    else if (!depth.empty() || us != std::string::npos) return false;
    if (base == "rgba") r.data = FbData::rgba;
    else if (base == "rgb") r.data = FbData::rgb;
    else if (base == "a") r.data = FbData::alpha;
    else if (base == "s") r.data = FbData::scalar;
    else if (depth.empty() && base == "z") r.data = FbData::z;
    else if (depth.empty() && base == "n") r.data = FbData::n;
    else if (depth.empty() && base == "m") r.data = FbData::m;
    else if (depth.empty() && base == "tag") r.data = FbData::tag;
    else if (depth.empty() && base == "coverage") r.data = FbData::coverage;
    else return false;
    out = r;
    return true;
}

int fb_components(FbData d) {
    switch (d) {
        case FbData::rgba: return 4;
        case FbData::rgb:
        case FbData::n:
        case FbData::m: return 3;
        default: return 1;
    }
}

bool fb_is_colour(FbData d) { return d == FbData::rgba || d == FbData::rgb || d == FbData::alpha; }

namespace {

// Pixel types a format can store, as bits.
enum : unsigned { U8 = 1, U16 = 2, HALF = 4, FLOAT = 8, U32 = 16 };
enum class Pixel { u8, u16, half, f32, u32, none };

struct Format {
    const char* keyword;  // as written in `output`, lower case
    const char* oiio;     // OpenImageIO plugin name
    unsigned types;
};

// What mirage writes: mental ray's keywords first, then the extension spellings `-o` accepts.
// mental ray's other formats (ct, st, vt, nt, mt, zt, tt, bit, pic, qntpal, qntntsc, alias,
// map, ...) are its own or obsolete: no writer, so [output-format].
const Format kFormats[] = {
    {"exr", "openexr", HALF | FLOAT | U32}, {"png", "png", U8 | U16},
    {"tif", "tiff", U8 | U16 | HALF | FLOAT | U32}, {"tiff", "tiff", U8 | U16 | HALF | FLOAT | U32},
    {"tifu", "tiff", U8 | U16 | HALF | FLOAT | U32}, {"jpg", "jpeg", U8},
    {"jpeg", "jpeg", U8}, {"hdr", "hdr", FLOAT},
    {"ppm", "pnm", U8 | U16}, {"rgb", "sgi", U8 | U16},
    {"sgi", "sgi", U8 | U16}, {"iff", "iff", U8 | U16},
    {"rla", "rla", U8 | U16 | FLOAT}, {"tga", "targa", U8},
    {"bmp", "bmp", U8},
};
const char* kFormatList = "exr, png, tif (tiff, tifu), jpg, hdr, ppm, rgb (SGI), iff, rla, tga, bmp";

std::string lower(std::string_view s) {
    std::string r(s);
    for (char& c : r) c = char(std::tolower(static_cast<unsigned char>(c)));
    return r;
}

const Format* find_format(std::string_view keyword) {
    const std::string k = lower(keyword);
    for (const Format& f : kFormats)
        if (k == f.keyword) return &f;
    return nullptr;
}

// The first pixel type in the preference order the format can store.
Pixel choose_pixel(const FbType& t, unsigned caps) {
    static const std::pair<unsigned, Pixel> u8{U8, Pixel::u8}, u16{U16, Pixel::u16}, half{HALF, Pixel::half},
        f32{FLOAT, Pixel::f32}, u32{U32, Pixel::u32};
    std::vector<std::pair<unsigned, Pixel>> order;
    switch (t.data) {
        case FbData::z:
        case FbData::n:
        case FbData::m: order = {f32, half}; break;
        case FbData::tag: order = {u32, f32}; break;
        case FbData::coverage: order = {f32, half, u16, u8}; break;
        default:
            if (t.depth == FbDepth::u16) order = {u16, half, f32, u8};
            else if (t.depth == FbDepth::half) order = {half, f32, u16, u8};
            else if (t.depth == FbDepth::f32) order = {f32, half, u16, u8};
            else order = {u8, half, f32};
    }
    for (const auto& [bit, p] : order)
        if (caps & bit) return p;
    return Pixel::none;
}

OIIO::TypeDesc oiio_type(Pixel p) {
    switch (p) {
        case Pixel::u8: return OIIO::TypeDesc::UINT8;
        case Pixel::u16: return OIIO::TypeDesc::UINT16;
        case Pixel::half: return OIIO::TypeDesc::HALF;
        case Pixel::u32: return OIIO::TypeDesc::UINT32;
        default: return OIIO::TypeDesc::FLOAT;
    }
}

bool integer_pixel(Pixel p) { return p == Pixel::u8 || p == Pixel::u16; }

// Where a buffer's values are, raster order: pixel i's component c is f[i * stride + c] (or
// u[i] for labels).
struct Source {
    FbType type;
    const float* f = nullptr;
    const uint32_t* u = nullptr;
    size_t stride = 1;
    std::string layer;  // user buffers: the buffer's name (channel prefix in a layered file)
};

// One file output to write, after -o is applied.
struct Job {
    SourceLocation loc;
    std::string type, format, file;
    const std::vector<Setting>* params = nullptr;
    size_t statement = 0;  // position among the camera's output statements (then framebuffers)
    std::string colorprofile;
};

std::string extension_keyword(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    if (!ext.empty() && ext[0] == '.') ext.erase(0, 1);
    return lower(ext);
}

bool is_colour_type(const std::string& type) {
    FbType t;
    return parse_fb_type(type.empty() ? "rgba" : type, t) && (t.data == FbData::rgb || t.data == FbData::rgba);
}

// The buffer an output type names: a standard type, "fb<n>" or a user buffer's name. False: none.
bool resolve_source(const FrameImage& img, const std::string& type_text, Source& src) {
    const std::string type = type_text.empty() ? std::string("rgba") : type_text;
    const UserBuffer* ub = img.find_user(type);
    if (!ub && type.size() > 2 && lower(type.substr(0, 2)) == "fb" &&
        type.find_first_not_of("0123456789", 2) == std::string::npos && type.size() < 8)
        ub = img.user_by_index(std::stoi(type.substr(2)));
    if (ub) {
        src.type = ub->type;
        src.layer = ub->name;
        if (ub->type.data == FbData::tag) src.u = ub->labels.data();
        else src.f = ub->data.data(), src.stride = size_t(ub->components);
        return true;
    }
    if (!parse_fb_type(type, src.type)) return false;
    if (img.color.empty()) return true;  // an empty image: check() reports it
    switch (src.type.data) {
        case FbData::rgba:
        case FbData::rgb: src.f = &img.color[0].r, src.stride = 4; break;
        case FbData::alpha: src.f = &img.color[0].a, src.stride = 4; break;
        case FbData::scalar: return false;  // no standard scalar buffer
        case FbData::z: src.f = img.depth.data(); break;
        case FbData::n: src.f = &img.normal[0].x, src.stride = 3; break;
        case FbData::m: src.f = &img.motion[0].x, src.stride = 3; break;
        case FbData::tag: src.u = img.label.data(); break;
        case FbData::coverage: src.f = img.coverage.data(); break;
    }
    return true;
}

// The buffer's values in file order (top row first) for `nch` channels, as floats (labels:
// uint32 in `tags`). Integer files store straight (unassociated) colour: `straight` divides
// premultiplied 4-channel colour by alpha (where 0 < alpha < 1) before `encode` (null: none) is
// applied to R, G, B.
void gather(const FrameImage& img, const Source& src, int nch, bool straight, const ColourTransform* encode,
            std::vector<float>& px, std::vector<uint32_t>& tags) {
    const size_t w = size_t(img.width), h = size_t(img.height);
    if (src.u) {
        tags.assign(w * h, 0u);
        for (size_t fy = 0; fy < h; ++fy)
            for (size_t x = 0; x < w; ++x) tags[fy * w + x] = src.u[(h - 1 - fy) * w + x];
        return;
    }
    px.assign(w * h * size_t(nch), 0.0f);
    const bool colour = fb_is_colour(src.type.data) && src.type.data != FbData::alpha;
    for (size_t fy = 0; fy < h; ++fy) {
        const size_t ry = h - 1 - fy;  // raster row 0 is the bottom: the last file row
        for (size_t x = 0; x < w; ++x) {
            const float* p = src.f + (ry * w + x) * src.stride;
            float* o = &px[(fy * w + x) * size_t(nch)];
            float a = nch == 4 ? p[3] : 1.0f;
            const bool divide = straight && colour && nch == 4 && a > 0 && a < 1;
            for (int c = 0; c < nch; ++c) o[c] = divide && colour && c < 3 ? p[c] / a : p[c];
            if (encode && colour && nch >= 3) encode->apply_rgb(o);
        }
    }
}

template <class T>
std::vector<T> quantize(const std::vector<float>& px) {
    constexpr float top = float(std::numeric_limits<T>::max());
    std::vector<T> q(px.size());
    for (size_t i = 0; i < px.size(); ++i) {
        const float v = px[i] > 0 ? std::min(px[i], 1.0f) : 0.0f;  // NaN -> 0
        q[i] = T(std::lround(v * top));
    }
    return q;
}

void apply_params(const std::vector<Setting>* params, OIIO::ImageSpec& spec) {
    if (!params) return;
    for (const Setting& s : *params) {
        if (s.args.empty()) continue;
        const Value& v = s.args[0];
        if (s.key == "quality" && !v.numbers.empty()) {
            spec.attribute("CompressionQuality", int(v.numbers[0]));
        } else if (s.key == "compress" && !v.text.empty()) {
            spec.attribute("compression", lower(v.text));
        } else if (s.key == "dpi" && !v.numbers.empty()) {
            spec.attribute("XResolution", float(v.numbers[0]));
            spec.attribute("YResolution", float(v.numbers[0]));
            spec.attribute("ResolutionUnit", "in");
        }
    }
}

std::string now_utc() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y:%m:%d %H:%M:%S", &tm);
    return buf;
}

// EXR keeps every attribute; TIFF, PNG and JPEG keep standard ones only, so the render's facts
// also go into one ImageDescription line.
void apply_metadata(const OutputOptions& o, OIIO::ImageSpec& spec) {
    spec.attribute("Software", std::string("mirage ") + version_string());
    spec.attribute("DateTime", o.date_time.empty() ? now_utc() : o.date_time);
    std::string d = "mirage render";
    if (!o.scene_path.empty()) d += " of " + o.scene_path;
    if (!o.camera_name.empty()) d += ", camera " + o.camera_name;
    if (o.render_seconds >= 0) {
        char s[32];
        std::snprintf(s, sizeof s, "%.3g s", o.render_seconds);
        d += std::string(", ") + s;
    }
    if (!o.samples.empty()) d += ", samples " + o.samples;
    if (!o.filter.empty()) d += ", filter " + o.filter;
    spec.attribute("ImageDescription", d);
    if (!o.scene_path.empty()) spec.attribute("mirage:scene", o.scene_path);
    if (!o.camera_name.empty()) spec.attribute("mirage:camera", o.camera_name);
    if (!o.filter.empty()) spec.attribute("mirage:filter", o.filter);
    if (!o.samples.empty()) spec.attribute("mirage:samples", o.samples);
    if (o.render_seconds >= 0) spec.attribute("mirage:render_seconds", float(o.render_seconds));
}

// oiio:ColorSpace for the formats that keep it (PNG, TIFF, ...); OpenImageIO neither writes it
// into EXR headers nor reads it from them (every EXR reads as "Linear"), so the same name also
// goes into a plain `colorspace` string attribute, which EXR keeps.
void set_colour_space(OIIO::ImageSpec& spec, const std::string& space) {
    if (space.empty()) return;
    spec.attribute("oiio:ColorSpace", space);
    spec.attribute("colorspace", space);
}

std::string oiio_error(OIIO::ImageOutput* out) {
    std::string e = out ? out->geterror() : OIIO::geterror();
    while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
    return e.empty() ? std::string("unknown OpenImageIO error") : e;
}

// Writes `data` (file order, `data_type` per channel or TypeUnknown: native per-channel
// formats) to the job's file through a temporary file renamed into place.
bool write_atomic(const Job& job, const Format& fmt, const OIIO::ImageSpec& spec, OIIO::TypeDesc data_type,
                  const void* data, Diagnostics& diags) {
    const fs::path target(job.file);
    fs::path dir = target.parent_path();
    if (dir.empty()) dir = ".";
    const fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
    auto fail = [&](const std::string& why) {
        std::error_code ec;
        fs::remove(tmp, ec);
        diags.error(job.loc, "output-write", "cannot write image '" + job.file + "': " + why);
        return false;
    };
    auto out = OIIO::ImageOutput::create(fmt.oiio);
    if (!out) return fail(oiio_error(nullptr));
    if (!out->open(tmp.string(), spec)) return fail(oiio_error(out.get()));
    const bool wrote = out->write_image(data_type, data);
    std::string why = wrote ? std::string() : oiio_error(out.get());
    if (!out->close() && why.empty()) why = oiio_error(out.get());
    if (!why.empty()) return fail(why);
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) return fail(ec.message());
    return true;
}

// The checks every output passes before writing: its data, format, pixel type and file.
struct Checked {
    Source src;
    const Format* fmt = nullptr;
    Pixel pixel = Pixel::none;
    const ColourTransform* encode = nullptr;  // applied to the colour channels (null: none)
    std::string space;                        // oiio:ColorSpace (empty: none written)
};

// The colour transform and space name of an output: its colorprofile, else the integer encoding
// (integer colour files), else the working space. False: an unknown colorprofile (reported).
bool choose_colour(const Job& job, const OutputOptions& options, Checked& c, Diagnostics& diags) {
    const ColourConfig& config = options.colour ? *options.colour : ColourConfig::builtin();
    const bool integer = integer_pixel(c.pixel);
    if (!fb_is_colour(c.src.type.data)) {
        c.space = config.resolve("data");
        return true;
    }
    std::string error;
    if (!job.colorprofile.empty()) {
        const std::string named = options.profile_space ? options.profile_space(job.colorprofile) : job.colorprofile;
        c.space = config.resolve(named);
        c.encode = c.space.empty() ? nullptr : config.from_working(c.space, &error);
        if (!c.encode) {
            diags.error(job.loc, "colour-space",
                        "output '" + job.file + "': colorprofile \"" + job.colorprofile + "\"" +
                            (named != job.colorprofile ? " (color space \"" + named + "\")" : "") +
                            (c.space.empty() ? ": the OpenColorIO config '" + config.name() +
                                                   "' has no such colour space (it has: " + config.space_list() + ")"
                                             : ": " + error));
            return false;
        }
    } else if (integer) {
        c.encode = options.integer_encoding;
        c.space = options.integer_space;
        if (!c.encode) {
            c.encode = config.to_display("", "", &error);
            c.space = config.display_space();
            if (!c.encode) {
                diags.error(job.loc, "colour-config", "output '" + job.file + "': " + error);
                return false;
            }
        }
    } else {
        c.space = config.working_space();
    }
    if (c.encode && c.encode->identity()) c.encode = nullptr;
    return true;
}

// False: not to be written; *failed tells an error (else a warning: nothing to write).
bool check(const Job& job, const FrameImage& image, const OutputOptions& options, Checked& c, bool* failed,
           Diagnostics& diags) {
    *failed = false;
    if (!resolve_source(image, job.type, c.src)) {
        diags.warning(job.loc, "output-type",
                      "mirage has no '" + job.type + "' frame buffer to write; '" + job.file + "' is not written");
        return false;
    }
    *failed = true;
    c.fmt = find_format(job.format);
    if (!c.fmt) {
        diags.error(job.loc, "output-format",
                    "cannot write image format '" + job.format + "' (mirage writes " + kFormatList + ")");
        return false;
    }
    c.pixel = choose_pixel(c.src.type, c.fmt->types);
    if (c.pixel == Pixel::none) {
        const char* need = c.src.type.data == FbData::tag ? "32-bit integer or float" : "float";
        diags.error(job.loc, "output-format",
                    "image format '" + job.format + "' cannot hold the '" + job.type + "' output (it needs " + need +
                        " pixels: use exr or tif)");
        return false;
    }
    if (job.file.empty()) {
        diags.error(job.loc, "output-write", "output '" + job.type + "' has no file name");
        return false;
    }
    if (image.width <= 0 || image.height <= 0) {
        diags.error(job.loc, "output-write", "cannot write image '" + job.file + "': the image is empty");
        return false;
    }
    if (!choose_colour(job, options, c, diags)) return false;
    *failed = false;
    return true;
}

// Channel names of a buffer: `prefix` empty for the file's main layer.
std::vector<std::string> channel_names(const Source& src, int nch, const std::string& prefix) {
    std::vector<std::string> base;
    switch (src.type.data) {
        case FbData::rgba:
        case FbData::rgb: base = {"R", "G", "B", "A"}; break;
        case FbData::alpha: base = {"A"}; break;
        case FbData::scalar: base = {"Y"}; break;
        case FbData::z: base = {"Z"}; break;
        case FbData::n:
        case FbData::m: base = {"X", "Y", "Z"}; break;
        case FbData::tag: base = {"tag"}; break;
        case FbData::coverage: base = {"coverage"}; break;
    }
    base.resize(size_t(nch));
    std::string layer = prefix;
    if (layer.empty() && src.type.data == FbData::n && src.layer.empty()) layer = "N";
    if (layer.empty() && src.type.data == FbData::m && src.layer.empty()) layer = "M";
    if (layer.empty()) return base;
    if (nch == 1 && src.type.data != FbData::alpha && src.type.data != FbData::scalar) return {layer};
    for (std::string& n : base) n = layer + "." + n;
    return base;
}

int channel_count(const Source& src, const Format& fmt) {
    int nch = fb_components(src.type.data);
    if (nch == 4) {  // formats without alpha (jpg, hdr, ppm) get RGB
        auto probe = OIIO::ImageOutput::create(fmt.oiio);
        if (probe && !probe->supports("alpha")) nch = 3;
    }
    return nch;
}

bool write_one(const Job& job, const Checked& c, const FrameImage& image, const OutputOptions& options,
               Diagnostics& diags) {
    const int nch = channel_count(c.src, *c.fmt);
    const bool straight = integer_pixel(c.pixel) && fb_is_colour(c.src.type.data);
    std::vector<float> px;
    std::vector<uint32_t> tags;
    gather(image, c.src, nch, straight, c.encode, px, tags);

    OIIO::ImageSpec spec(image.width, image.height, nch, oiio_type(c.pixel));
    spec.channelnames = channel_names(c.src, nch, "");
    spec.alpha_channel = nch == 4 ? 3 : (c.src.type.data == FbData::alpha ? 0 : -1);
    apply_metadata(options, spec);
    set_colour_space(spec, c.space);
    if (straight && nch == 4) spec.attribute("oiio:UnassociatedAlpha", 1);  // already divided: keep as is
    apply_params(job.params, spec);

    if (c.src.u) {
        if (c.pixel == Pixel::u32) return write_atomic(job, *c.fmt, spec, OIIO::TypeDesc::UINT32, tags.data(), diags);
        px.resize(tags.size());  // float formats: exact up to 2^24
        for (size_t i = 0; i < tags.size(); ++i) px[i] = float(tags[i]);
        return write_atomic(job, *c.fmt, spec, OIIO::TypeDesc::FLOAT, px.data(), diags);
    }
    if (c.pixel == Pixel::u8) {
        const auto q = quantize<uint8_t>(px);
        return write_atomic(job, *c.fmt, spec, OIIO::TypeDesc::UINT8, q.data(), diags);
    }
    if (c.pixel == Pixel::u16) {
        const auto q = quantize<uint16_t>(px);
        return write_atomic(job, *c.fmt, spec, OIIO::TypeDesc::UINT16, q.data(), diags);
    }
    return write_atomic(job, *c.fmt, spec, OIIO::TypeDesc::FLOAT, px.data(), diags);
}

// Several outputs into one EXR: per-channel pixel types, native layout (each pixel's channels
// packed in file order, each in its own type).
bool write_layers(const std::vector<std::pair<const Job*, Checked>>& members, const FrameImage& image,
                  const OutputOptions& options, Diagnostics& diags) {
    const Job& last = *members.back().first;
    struct Channel {
        std::string name;
        OIIO::TypeDesc type;
        size_t member, component;
    };
    std::vector<Channel> channels;
    std::vector<std::vector<float>> px(members.size());
    std::vector<std::vector<uint32_t>> tags(members.size());
    bool main_taken = false;
    int alpha_channel = -1;
    for (size_t m = 0; m < members.size(); ++m) {
        const Checked& c = members[m].second;
        const int nch = fb_components(c.src.type.data);
        gather(image, c.src, nch, false, nullptr, px[m], tags[m]);
        std::string prefix;
        const bool colour = c.src.type.data == FbData::rgba || c.src.type.data == FbData::rgb;
        if (colour && !main_taken) main_taken = true;  // the first colour output is the main layer
        else if (!c.src.layer.empty()) prefix = c.src.layer;
        else if (colour) prefix = "rgba" + std::to_string(m);
        const std::vector<std::string> names = channel_names(c.src, nch, prefix);
        for (int k = 0; k < nch; ++k) {
            if (prefix.empty() && names[size_t(k)] == "A") alpha_channel = int(channels.size());
            channels.push_back({names[size_t(k)], oiio_type(c.pixel), m, size_t(k)});
        }
    }
    for (size_t i = 0; i < channels.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (channels[i].name == channels[j].name) {
                diags.error(last.loc, "output-write",
                            "cannot write image '" + last.file + "': two of its outputs make channel '" +
                                channels[i].name + "'");
                return false;
            }
    OIIO::ImageSpec spec(image.width, image.height, int(channels.size()), OIIO::TypeDesc::HALF);
    size_t stride = 0;
    spec.channelnames.clear();
    for (const Channel& ch : channels) {
        spec.channelnames.push_back(ch.name);
        spec.channelformats.push_back(ch.type);
        stride += ch.type.size();
    }
    spec.alpha_channel = alpha_channel;
    apply_metadata(options, spec);
    set_colour_space(spec, (options.colour ? *options.colour : ColourConfig::builtin()).working_space());
    apply_params(last.params, spec);

    const size_t n = size_t(image.width) * size_t(image.height);
    std::vector<unsigned char> data(n * stride);
    for (size_t i = 0; i < n; ++i) {
        unsigned char* p = &data[i * stride];
        for (const Channel& ch : channels) {
            const size_t nch = size_t(fb_components(members[ch.member].second.src.type.data));
            if (ch.type == OIIO::TypeDesc::UINT32) {
                const uint32_t v = tags[ch.member].empty() ? uint32_t(px[ch.member][i * nch + ch.component])
                                                           : tags[ch.member][i];
                std::memcpy(p, &v, 4);
            } else {
                float v = tags[ch.member].empty() ? px[ch.member][i * nch + ch.component] : float(tags[ch.member][i]);
                OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, &v, ch.type, p);
            }
            p += ch.type.size();
        }
    }
    return write_atomic(last, *members.back().second.fmt, spec, OIIO::TypeDesc::UNKNOWN, data.data(), diags);
}

const Setting* attribute(const Framebuffer& fb, const char* key) {
    const Setting* r = nullptr;
    for (const Setting& s : fb.attributes)
        if (s.key == key && !s.args.empty()) r = &s;
    return r;
}
bool attribute_on(const Framebuffer& fb, const char* key) {
    const Setting* s = attribute(fb, key);
    if (!s) return false;
    const Value& v = s->args[0];
    return v.kind == ValueKind::boolean ? v.boolean : (!v.numbers.empty() && v.numbers[0] != 0);
}

// The camera's file outputs in statement order, -o applied, then its framebuffer files.
std::vector<Job> jobs_for(const Camera& camera, const OutputOptions& options) {
    std::vector<Job> jobs;
    bool replaced = false;
    for (size_t i = 0; i < camera.outputs.size(); ++i) {
        const Output& o = camera.outputs[i];
        if (o.is_shader) continue;
        Job j{o.loc, o.type, o.format, o.file, &o.params, i, o.colorprofile};
        if (!options.override_path.empty() && !replaced && is_colour_type(o.type)) {
            j.file = options.override_path;
            // A recognised extension also decides the format; otherwise the statement's stays.
            if (find_format(extension_keyword(j.file))) j.format = extension_keyword(j.file);
            replaced = true;
        }
        jobs.push_back(std::move(j));
    }
    size_t pos = camera.outputs.size();
    for (const Framebuffer& fb : camera.framebuffers) {
        const Setting* file = attribute(fb, "filename");
        if (!file || file->args[0].text.empty()) continue;
        Job j;
        j.loc = fb.loc;
        j.file = file->args[0].text;
        const Setting* ft = attribute(fb, "filetype");
        j.format = ft ? ft->args[0].text : extension_keyword(j.file);
        const Setting* dt = attribute(fb, "datatype");
        // A primary buffer is the standard colour; other buffers are the user buffer so named.
        j.type = attribute_on(fb, "primary") ? (dt ? dt->args[0].text : std::string("rgba")) : fb.name;
        if (const Setting* cp = attribute(fb, "colorprofile")) j.colorprofile = cp->args[0].text;
        j.statement = pos++;
        jobs.push_back(std::move(j));
    }
    if (!options.override_path.empty() && !replaced)
        jobs.push_back(Job{SourceLocation{}, "rgba", extension_keyword(options.override_path), options.override_path,
                           nullptr, pos, {}});
    return jobs;
}

}  // namespace

bool write_outputs(const Camera& camera, const FrameImage& image, const OutputOptions& options, Diagnostics& diags) {
    bool ok = true;
    const std::vector<Job> jobs = jobs_for(camera, options);
    // EXR outputs naming the same file are one file, written at its last statement.
    auto layered = [](const Job& j) { return lower(j.format) == "exr"; };
    auto same_file = [](const Job& a, const Job& b) {
        std::error_code ec;
        return a.file == b.file || fs::weakly_canonical(a.file, ec) == fs::weakly_canonical(b.file, ec);
    };
    auto write_job = [&](size_t k) {
        const Job& job = jobs[k];
        if (layered(job)) {
            for (size_t later = k + 1; later < jobs.size(); ++later)
                if (layered(jobs[later]) && same_file(job, jobs[later])) return;  // written with the last
            std::vector<std::pair<const Job*, Checked>> members;
            for (size_t e = 0; e <= k; ++e) {
                if (!layered(jobs[e]) || !same_file(jobs[e], job)) continue;
                Checked c;
                bool failed = false;
                if (check(jobs[e], image, options, c, &failed, diags)) members.push_back({&jobs[e], c});
                else if (failed) ok = false;
            }
            if (members.size() == 1) ok = write_one(*members[0].first, members[0].second, image, options, diags) && ok;
            else if (!members.empty()) ok = write_layers(members, image, options, diags) && ok;
            return;
        }
        Checked c;
        bool failed = false;
        if (check(job, image, options, c, &failed, diags)) ok = write_one(job, c, image, options, diags) && ok;
        else if (failed) ok = false;
    };
    size_t next = 0, shader_ordinal = 0;
    for (size_t i = 0; i < camera.outputs.size(); ++i) {
        while (next < jobs.size() && jobs[next].statement < i) write_job(next++);
        if (!camera.outputs[i].is_shader) continue;
        if (options.run_output_shader) ok = options.run_output_shader(shader_ordinal) && ok;
        ++shader_ordinal;
    }
    while (next < jobs.size()) write_job(next++);
    return ok;
}

}  // namespace mirage

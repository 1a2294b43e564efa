// Frame-buffer layout of a job, per-sample folding of mi_fb_put values, output shaders.
#include "engine/render/framebuffers.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "engine/host/shader_runtime.h"
#include "engine/host/thread_context.h"

namespace mirage {

namespace {

const char* const kStandardNames[] = {"rgba", "z", "n", "m", "tag", "coverage"};
const FbData kStandardData[] = {FbData::rgba, FbData::z, FbData::n, FbData::m, FbData::tag, FbData::coverage};

bool default_filtered(FbData d) {
    return d == FbData::rgba || d == FbData::rgb || d == FbData::alpha || d == FbData::scalar;
}

// "+rgba_fp" -> type, filtering; false if the type is unknown.
bool parse_signed_type(std::string text, FbType& type, bool& filtered) {
    char sign = 0;
    if (!text.empty() && (text[0] == '+' || text[0] == '-')) sign = text[0], text.erase(0, 1);
    if (!parse_fb_type(text, type)) return false;
    filtered = sign ? sign == '+' : default_filtered(type.data);
    if (type.data == FbData::tag) filtered = false;
    return true;
}

const char* kTypeList = "rgba, rgb, a, s (each with _16, _h or _fp), z, n, m, tag, coverage";

// mental ray types mirage does not produce: a warning and no buffer, not an error (the scene is
// valid mental ray; shaders writing them get miFALSE from mi_fb_put).
bool known_unproduced(std::string t) {
    if (!t.empty() && (t[0] == '+' || t[0] == '-')) t.erase(0, 1);
    for (char& c : t) c = char(std::tolower(static_cast<unsigned char>(c)));
    return t == "bit" || t == "vta" || t == "vts" || t == "rgbe";
}

// Reports a type parse_signed_type refused; true if that is an error.
bool report_type(Diagnostics& diags, const SourceLocation& loc, const std::string& what, const std::string& type) {
    if (known_unproduced(type)) {
        diags.warning(loc, "framebuffer-unsupported",
                      what + "mirage does not produce the mental ray frame buffer type '" + type + "'; no buffer is made");
        return false;
    }
    diags.error(loc, "framebuffer-type", what + "unknown frame buffer type '" + type + "' (mirage has " + kTypeList + ")");
    return true;
}

const Setting* fb_attribute(const Framebuffer& fb, const char* key) {
    const Setting* r = nullptr;
    for (const Setting& s : fb.attributes)
        if (s.key == key && !s.args.empty()) r = &s;
    return r;
}

// on/off/true/false or a number; `fallback` if absent.
bool fb_flag(const Framebuffer& fb, const char* key, bool fallback) {
    const Setting* s = fb_attribute(fb, key);
    if (!s) return fallback;
    const Value& v = s->args[0];
    if (v.kind == ValueKind::boolean) return v.boolean;
    if (v.kind == ValueKind::number && !v.numbers.empty()) return v.numbers[0] != 0;
    if (v.kind == ValueKind::string) return v.text == "on" || v.text == "true";
    return fallback;
}

}  // namespace

int fb_sample_words(FbData d) {
    switch (d) {
        case FbData::rgba:
        case FbData::rgb:
        case FbData::alpha: return 4;  // shaders pass a miColor for every colour type
        case FbData::n:
        case FbData::m: return 3;
        default: return 1;
    }
}

const FramebufferSpec* FramebufferLayout::find(std::string_view name) const {
    for (const FramebufferSpec& s : user)
        if (s.name == name) return &s;
    for (const FramebufferSpec& s : standard)
        if (s.name == name) return &s;
    return nullptr;
}

const FramebufferSpec* FramebufferLayout::user_index(int index) const {
    for (const FramebufferSpec& s : user)
        if (s.index == index) return &s;
    return nullptr;
}

std::vector<uint32_t> FramebufferLayout::sample_words() const {
    int top = -1;
    for (const FramebufferSpec& s : user) top = std::max(top, s.index);
    std::vector<uint32_t> w(size_t(top + 1), 0u);
    for (const FramebufferSpec& s : user) w[size_t(s.index)] = uint32_t(fb_sample_words(s.type.data));
    return w;
}

void FramebufferLayout::add_user_buffers(FrameImage& image) const {
    image.user.clear();
    for (const FramebufferSpec& s : user) {
        UserBuffer b;
        b.name = s.name;
        b.index = s.index;
        b.type = s.type;
        b.components = fb_components(s.type.data);
        image.user.push_back(std::move(b));
    }
}

bool framebuffer_layout(const Camera& camera, const Options* options, FramebufferLayout& out, Diagnostics& diags) {
    bool ok = true;
    out = FramebufferLayout{};
    for (size_t i = 0; i < 6; ++i) {
        FramebufferSpec s;
        s.name = kStandardNames[i];
        s.type.data = kStandardData[i];
        s.type.depth = FbDepth::f32;
        s.filtered = default_filtered(s.type.data);
        s.rc_index = miUint(i);
        out.standard.push_back(std::move(s));
    }
    auto set_user = [&](FramebufferSpec s) {
        for (FramebufferSpec& u : out.user)
            if (u.index == s.index) {
                u = std::move(s);  // the last definition of an index wins
                return;
            }
        out.user.push_back(std::move(s));
    };
    // Old style: options `frame buffer n "type"` (every setting of the key, in order).
    if (options) {
        for (const Setting& st : options->settings) {
            if (st.key != "frame buffer" || st.args.empty() || st.args[0].numbers.empty()) continue;
            const double n = st.args[0].numbers[0];
            if (!(n >= 0 && n < kMaxUserBuffers) || n != std::floor(n)) {
                diags.error(st.args[0].loc, "framebuffer-index",
                            "frame buffer number must be 0.." + std::to_string(kMaxUserBuffers - 1));
                ok = false;
                continue;
            }
            FramebufferSpec s;
            s.loc = st.loc;
            s.index = int(n);
            s.name = "fb" + std::to_string(s.index);
            s.user = true;
            const std::string type = st.args.size() > 1 ? st.args[1].text : std::string("rgba");
            if (!parse_signed_type(type, s.type, s.filtered)) {
                if (report_type(diags, st.args.size() > 1 ? st.args[1].loc : st.loc, "", type)) ok = false;
                continue;
            }
            set_user(std::move(s));
        }
    }
    // mi3.6+: camera `framebuffer "name" ...`, in statement order after the old indices.
    int next = 0;
    for (const FramebufferSpec& u : out.user) next = std::max(next, u.index + 1);
    for (const Framebuffer& fb : camera.framebuffers) {
        const Setting* dt = fb_attribute(fb, "datatype");
        const std::string type = dt ? dt->args[0].text : std::string("rgba");
        FramebufferSpec s;
        s.loc = fb.loc;
        s.name = fb.name;
        if (!parse_signed_type(type, s.type, s.filtered)) {
            if (report_type(diags, dt ? dt->args[0].loc : fb.loc, "framebuffer '" + fb.name + "': ", type)) ok = false;
            continue;
        }
        s.filtered = fb_flag(fb, "filtering", s.filtered) && s.type.data != FbData::tag;
        const bool standard_type = s.type.data != FbData::scalar;
        if (fb_flag(fb, "primary", false)) {
            out.standard[0].filtered = s.filtered;
            continue;
        }
        if (!fb_flag(fb, "user", true) && standard_type) {
            for (FramebufferSpec& st : out.standard)
                if (st.type.data == s.type.data ||
                    (st.type.data == FbData::rgba && (s.type.data == FbData::rgb || s.type.data == FbData::alpha)))
                    st.filtered = s.filtered;
            continue;
        }
        if (next >= kMaxUserBuffers) {
            diags.error(fb.loc, "framebuffer-index",
                        "too many user frame buffers (at most " + std::to_string(kMaxUserBuffers) + ")");
            ok = false;
            continue;
        }
        s.user = true;
        s.index = next++;
        set_user(std::move(s));
    }
    std::sort(out.user.begin(), out.user.end(),
              [](const FramebufferSpec& a, const FramebufferSpec& b) { return a.index < b.index; });
    for (FramebufferSpec& u : out.user) u.rc_index = miUint(miRC_IMAGE_USER + u.index);
    // `output "+z" ...` / `"-fb1"`: the sign sets the buffer's filtering (3.5 and older).
    for (const Output& o : camera.outputs) {
        if (o.is_shader || !o.filter) continue;
        for (FramebufferSpec& s : out.standard)
            if (s.name == o.type || (s.type.data == FbData::rgba && (o.type.rfind("rgb", 0) == 0 || o.type.rfind("a", 0) == 0)))
                s.filtered = o.filter == '+';
        for (FramebufferSpec& u : out.user)
            if ((u.name == o.type) && u.type.data != FbData::tag) u.filtered = o.filter == '+';
    }
    return ok;
}

// ---------------------------------------------------------------- samples into pixels

FramebufferPixels::FramebufferPixels(const FramebufferLayout& layout) {
    store_.configure(layout.sample_words());
    for (const FramebufferSpec& s : layout.user) {
        Slot slot;
        slot.index = s.index;
        slot.data = s.type.data;
        slot.filtered = s.filtered && s.type.data != FbData::tag;
        slot.words = fb_sample_words(s.type.data);
        slots_.push_back(slot);
    }
    acc_.resize(slots_.size());
}

void FramebufferPixels::begin_pixel(ThreadContext& ctx, int x, int y) {
    ctx.framebuffers = &store_;
    store_.clear_sample();
    for (Accumulator& a : acc_) a = Accumulator{};
    centre_x_ = float(x) + 0.5f;
    centre_y_ = float(y) + 0.5f;
}

void FramebufferPixels::end_sample(ThreadContext&, float weight, float raster_x, float raster_y) {
    const float dx = raster_x - centre_x_, dy = raster_y - centre_y_, d2 = dx * dx + dy * dy;
    for (size_t i = 0; i < slots_.size(); ++i) {
        const Slot& s = slots_[i];
        if (!store_.written(s.index)) continue;
        Accumulator& a = acc_[i];
        const uint32_t* v = store_.value(s.index);
        if (s.filtered) {
            for (int c = 0; c < s.words; ++c) {
                float f;
                std::memcpy(&f, &v[c], 4);
                a.sum[c] += weight * f;
            }
            a.weight += weight;
        }
        if (a.samples == 0 || d2 < a.nearest_d2) {  // also the fallback when all weights are 0
            std::memcpy(a.nearest, v, size_t(s.words) * 4u);
            a.nearest_d2 = d2;
        }
        ++a.samples;
    }
    store_.clear_sample();
}

void FramebufferPixels::end_pixel(ThreadContext&, int x, int y, FrameImage& image) {
    if (x < 0 || y < 0 || x >= image.width || y >= image.height) return;
    const size_t p = image.index(x, y);
    for (size_t i = 0; i < slots_.size(); ++i) {
        const Slot& s = slots_[i];
        UserBuffer* ub = nullptr;
        for (UserBuffer& u : image.user)
            if (u.index == s.index) ub = &u;
        if (!ub) continue;
        const Accumulator& a = acc_[i];
        if (s.data == FbData::tag) {
            if (p < ub->labels.size()) ub->labels[p] = a.samples ? a.nearest[0] : 0u;
            continue;
        }
        const int comps = ub->components;
        float* out = ub->data.data() + p * size_t(comps);
        if (p * size_t(comps) + size_t(comps) > ub->data.size()) continue;
        float v[4] = {0, 0, 0, 0};
        if (a.samples && s.filtered && a.weight != 0) {
            for (int c = 0; c < s.words; ++c) v[c] = a.sum[c] / a.weight;
        } else if (a.samples) {
            for (int c = 0; c < s.words; ++c) std::memcpy(&v[c], &a.nearest[c], 4);
        }
        // A one-component colour buffer (a, a_16, ...) keeps the miColor's alpha.
        if (s.data == FbData::alpha) out[0] = v[3];
        else
            for (int c = 0; c < comps; ++c) out[c] = v[c];
    }
}

// ---------------------------------------------------------------- output shaders

bool run_output_shader(const ShaderRuntime& runtime, const miFunction* f, FrameImage& image, ThreadContext& ctx) {
    if (!f) return true;
    const int w = image.width, h = image.height;
    std::vector<miImg_image> views;
    views.reserve(6 + image.user.size());
    auto view = [&](float* data, int comps) {
        miImg_image v;
        v.width = w, v.height = h, v.components = comps, v.f = data;
        views.push_back(v);
        return &views.back();
    };
    FramebufferStore store;
    store.images.assign(size_t(miRC_IMAGE_USER) + kMaxUserBuffers, nullptr);
    if (w > 0 && h > 0) {
        store.images[miRC_IMAGE_RGBA] = view(&image.color[0].r, 4);
        store.images[miRC_IMAGE_Z] = view(image.depth.data(), 1);
        store.images[miRC_IMAGE_N] = view(&image.normal[0].x, 3);
        store.images[miRC_IMAGE_M] = view(&image.motion[0].x, 3);
        miImg_image tags;
        tags.width = w, tags.height = h, tags.components = 1, tags.u = image.label.data();
        views.push_back(tags);
        store.images[miRC_IMAGE_TAG] = &views.back();
        store.images[miRC_IMAGE_COVERAGE] = view(image.coverage.data(), 1);
        for (UserBuffer& u : image.user) {
            if (u.index < 0 || u.index >= kMaxUserBuffers) continue;
            miImg_image v;
            v.width = w, v.height = h, v.components = u.components;
            if (u.type.data == FbData::tag) v.u = u.labels.data();
            else v.f = u.data.data();
            views.push_back(v);
            store.images[size_t(miRC_IMAGE_USER + u.index)] = &views.back();
        }
    }
    FramebufferStore* previous = ctx.framebuffers;
    ctx.framebuffers = &store;
    ctx.runtime = &runtime;
    bool ok;
    {
        ThreadScope scope(ctx);
        miState state{};
        runtime.prepare_state(state, ctx);
        state.type = miRAY_OUTPUT;
        alignas(16) unsigned char result[256] = {};
        ok = runtime.call(f, result, &state, miSHADER_OUTPUT) != miFALSE;
    }
    ctx.framebuffers = previous;
    return ok;
}

}  // namespace mirage

#include "engine/render/pixel_sampler.h"

#include <algorithm>

#include "engine/host/state_data.h"
#include "engine/host/render_control.h"

namespace mirage {

namespace {

// The options' `samples min max` (`samples n`: min n - 2, max n; mi1 views: `min samples` and
// `max samples`) and `contrast r g b [a]` (a: the mean of r, g, b when omitted).
void sampling_of(const Options* o, int& min, int& max, float contrast[4]) {
    min = -2;
    max = 0;
    if (!o) return;
    auto number = [](const Value& v, double fallback) {
        return v.kind == ValueKind::number && !v.numbers.empty() ? v.numbers[0] : fallback;
    };
    for (const Setting& st : o->settings) {
        if (st.args.empty()) continue;
        if (st.key == "samples") {
            if (st.args.size() >= 2) {
                min = int(number(st.args[0], min));
                max = int(number(st.args[1], max));
            } else {
                max = int(number(st.args[0], max));
                min = max - 2;
            }
        } else if (st.key == "max samples") {
            max = int(number(st.args[0], max));
        } else if (st.key == "min samples") {
            min = int(number(st.args[0], min));
        } else if (st.key == "contrast" && st.args.size() >= 3) {
            for (int c = 0; c < 3; ++c) contrast[c] = float(number(st.args[size_t(c)], 0.1));
            contrast[3] = st.args.size() >= 4 ? float(number(st.args[3], 0.1))
                                              : (contrast[0] + contrast[1] + contrast[2]) / 3;
        }
    }
}

}  // namespace

SamplingSettings sampling_settings(const Options* options, int min_override, int max_override) {
    // mental ray's `samples min max`: 4^level samples per pixel, adaptively between the levels
    // (levels below 0, fewer than one sample per pixel, are taken as 0) [no sub-pixel sampling].
    SamplingSettings st;
    int min = 0, max = 0;
    sampling_of(options, min, max, st.contrast);
    if (min_override != -1000) min = min_override;
    if (max_override != -1000) max = max_override;
    if (min > max) min = max;
    st.level_max = std::clamp(max, 0, 5);
    st.level_min = std::clamp(min, 0, st.level_max);
    return st;
}

struct PixelSampler::PixelSamples {
    miColor sum{0, 0, 0, 0}, lo{0, 0, 0, 0}, hi{0, 0, 0, 0};
    float coverage = 0, depth = 0;
    miVector normal{0, 0, 0};
    uint32_t label = 0;
    int n = 0;
};

// The stratified side x side grid of samples of pixel (x, y), jittered by a hash of pixel,
// level and sample: the same numbers for any thread and tile.
PixelSampler::PixelSamples PixelSampler::sample_grid(Worker& w, int x, int y, int level) {
    const int side = 1 << level, n = side * side;
    PixelSamples p;
    p.n = n;
    for (int k = 0; k < n; ++k) {
        const Arena::Mark mark = w.ctx.arena.mark();
        w.next_storage = 0;
        w.ctx.par_random_counter = 0;
        w.ctx.shader_state.clear();
        const uint32_t seed = mix32(uint32_t(x) * 0x9e3779b1u ^ mix32(uint32_t(y) + 0x85ebca6bu)) ^
                              mix32(uint32_t(k) + (uint32_t(level) << 24));
        const float jx = (float(k % side) + unit_float(seed)) / float(side);
        const float jy = (float(k / side) + unit_float(seed ^ 0x68e31da4u)) / float(side);
        miState s;
        runtime_.prepare_state(s, w.ctx);
        s.type = miRAY_EYE;
        s.raster_x = float(x) + jx;
        s.raster_y = float(y) + jy;
        s.qmc_instance = uint32_t(k);
        camera_.primary_ray(s.raster_x, s.raster_y, s.org, s.dir);
        miColor c{0, 0, 0, 0};
        // The state holding the first hit: the sample's own, or the eye ray a lens shader shot.
        const miState* first = &s;
        if (const miFunction* lens = runtime_.lens()) {
            runtime_.call(lens, &c, &s, miSHADER_LENS);
            first = s.child;
        } else {
            tracer_.trace_primary(&c, &s);
        }
        if (first && first->pri) {
            p.coverage += 1;
            if (k == 0) {
                const miScalar* m = camera_.world_to_camera;
                p.depth = -(first->point.x * m[2] + first->point.y * m[6] + first->point.z * m[10] + m[14]);
                p.normal = first->normal;
                p.label = first->label;
            }
        }
        p.sum = {p.sum.r + c.r, p.sum.g + c.g, p.sum.b + c.b, p.sum.a + c.a};
        if (k == 0) {
            p.lo = p.hi = c;
        } else {
            p.lo = {std::min(p.lo.r, c.r), std::min(p.lo.g, c.g), std::min(p.lo.b, c.b), std::min(p.lo.a, c.a)};
            p.hi = {std::max(p.hi.r, c.r), std::max(p.hi.g, c.g), std::max(p.hi.b, c.b), std::max(p.hi.a, c.a)};
        }
        w.ctx.arena.release(mark);
    }
    return p;
}

// Adaptive refinement within the pixel: a level whose samples differ by more than the
// contrast in any channel is replaced by the next finer level, up to settings_.level_max. A pixel's
// own samples decide (mental ray also compares across neighbouring pixels [difference]); so
// that contrast can be seen at all, refinement starts from 4 samples when max > min = 0.
void PixelSampler::render_pixel(Worker& w, int x, int y, FrameImage& image) {
    int level = settings_.level_min;
    if (level == 0 && settings_.level_max > 0) level = 1;
    PixelSamples p = sample_grid(w, x, y, level);
    while (level < settings_.level_max && (p.hi.r - p.lo.r > settings_.contrast[0] || p.hi.g - p.lo.g > settings_.contrast[1] ||
                                 p.hi.b - p.lo.b > settings_.contrast[2] || p.hi.a - p.lo.a > settings_.contrast[3])) {
        ++level;
        p = sample_grid(w, x, y, level);
    }
    w.stats.samples += uint64_t(p.n);
    const float inv = 1.0f / float(p.n);
    const size_t i = image.index(x, y);
    image.color[i] = miColor{p.sum.r * inv, p.sum.g * inv, p.sum.b * inv, p.sum.a * inv};
    image.depth[i] = p.depth;
    image.normal[i] = p.normal;
    image.label[i] = p.label;
    image.coverage[i] = p.coverage * inv;
}

void PixelSampler::render_tile(Worker& w, int x0, int y0, int x1, int y1, FrameImage& image) {
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            if (render_abort_requested()) return;
            render_pixel(w, x, y, image);
        }
}

}  // namespace mirage

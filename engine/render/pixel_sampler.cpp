#include "engine/render/pixel_sampler.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/sobol.h"
#include "engine/host/render_control.h"
#include "engine/host/shader_trace.h"
#include "engine/host/state_data.h"
#include "engine/render/ray_packet.h"

namespace mirage {

namespace {

double number(const Value& v, double fallback) {
    return v.kind == ValueKind::number && !v.numbers.empty() ? v.numbers[0] : fallback;
}

// Classic settings: `samples`, `min samples`, `max samples`, `contrast`.
void classic_of(const Options* o, int& min, int& max, float contrast[4]) {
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

// Unified string options; true if unified sampling is on.
bool unified_of(const Options* o, double& min, double& max, float quality[4]) {
    bool on = false, explicit_switch = false, has_quality = false;
    for (const Parameter& p : o->string_options) {
        const Value& v = p.value;
        if (p.name == "unified sampling") {
            explicit_switch = true;
            on = v.kind == ValueKind::boolean ? v.boolean : number(v, 0) != 0;
        } else if (p.name == "samples quality" && v.kind == ValueKind::number && !v.numbers.empty()) {
            has_quality = true;
            for (int c = 0; c < 4; ++c) {
                const size_t i = v.numbers.size() >= 3 ? std::min(size_t(c), v.numbers.size() - 1) : 0;
                quality[c] = float(v.numbers[i]);
            }
            if (v.numbers.size() == 3) quality[3] = (quality[0] + quality[1] + quality[2]) / 3;
        } else if (p.name == "samples min") {
            min = number(v, min);
        } else if (p.name == "samples max") {
            max = number(v, max);
        }
    }
    return explicit_switch ? on : has_quality;
}

// The sample position hash of a pixel.
uint32_t pixel_seed(int x, int y) { return qmc::hash32(uint32_t(x) * 0x9e3779b1u ^ qmc::hash32(uint32_t(y) + 0x85ebca6bu)); }

// The scrambling seeds of pixel (x, y)'s sample positions, one per axis (made once per pixel).
struct PixelSeeds {
    uint32_t x, y;
};
PixelSeeds pixel_seeds(int x, int y) {
    const uint32_t seed = pixel_seed(x, y);
    return {qmc::hash32(seed ^ 0x68e31da4u), qmc::hash32(seed ^ 0xb5297a4du)};
}

// Where sample k of the pixel with these seeds lies in the pixel.
void sample_position(PixelSeeds seeds, int k, float& dx, float& dy) {
    dx = qmc::to_unit_float(qmc::owen_scramble(qmc::sobol(0, uint32_t(k)), seeds.x));
    dy = qmc::to_unit_float(qmc::owen_scramble(qmc::sobol(1, uint32_t(k)), seeds.y));
}

}  // namespace

std::string SamplingSettings::description() const {
    char buf[160];
    if (unified)
        std::snprintf(buf, sizeof buf, "unified %d..%d quality %g %g %g %g", count_min, count_max, double(quality[0]),
                      double(quality[1]), double(quality[2]), double(quality[3]));
    else
        std::snprintf(buf, sizeof buf, "classic %d..%d contrast %g %g %g %g", 1 << (2 * level_min),
                      1 << (2 * level_max), double(contrast[0]), double(contrast[1]), double(contrast[2]),
                      double(contrast[3]));
    return buf;
}

SamplingSettings sampling_settings(const Options* options, const miCamera& camera, int min_override, int max_override) {
    SamplingSettings st;
    int min = -2, max = 0;
    double umin = 1, umax = 100;
    if (options) {
        classic_of(options, min, max, st.contrast);
        st.unified = unified_of(options, umin, umax, st.quality);
        st.filter = pixel_filter_of(options);
    }
    if (st.unified) {
        if (min_override != -1000) umin = min_override;
        if (max_override != -1000) umax = max_override;
        st.count_max = int(std::clamp(std::ceil(umax), 1.0, 4096.0));
        st.count_min = int(std::clamp(std::ceil(umin), 1.0, double(st.count_max)));
        for (float& q : st.quality) q = std::max(q, 1e-3f);
    } else {
        if (min_override != -1000) min = min_override;
        if (max_override != -1000) max = max_override;
        if (min > max) min = max;
        st.level_max = std::clamp(max, 0, 5);
        st.level_min = std::clamp(min, 0, st.level_max);
    }
    st.window[0] = std::max(0, camera.window.xl);
    st.window[1] = std::max(0, camera.window.yl);
    st.window[2] = std::min(camera.x_resolution, camera.window.xh);
    st.window[3] = std::min(camera.y_resolution, camera.window.yh);
    return st;
}


// Classic sampling's first level: level min, but 1 when max > min = 0 (see the header).
int PixelSampler::first_level() const {
    const SamplingSettings& st = settings_;
    return st.level_min == 0 && st.level_max > 0 ? 1 : st.level_min;
}

int PixelSampler::first_pass() const {
    const SamplingSettings& st = settings_;
    if (st.unified) return std::min(std::max(st.count_min, 4), st.count_max);
    return 1 << (2 * first_level());
}

// The first-pass eye rays of the pixel group holding pixel x of row y, traced in packets of 16
// into w.primaries. Groups sit at multiples of their size (clipped only by the camera window),
// so the rays that travel together, and with them Embree's choice on an edge two triangles
// share exactly, are the same whatever the tiles or the region.
void PixelSampler::trace_ahead(Worker& w, int x, int y) {
    const int per = first_pass();
    const int group = std::max(1, 16 / per);
    const int x0 = std::max(settings_.window[0], x / group * group);
    const int x1 = std::min(settings_.window[2], (x / group + 1) * group);
    w.primaries.resize(size_t(x1 - x0) * size_t(per));
    size_t i = 0;
    for (int px = x0; px < x1; ++px) {
        const PixelSeeds seeds = pixel_seeds(px, y);
        for (int k = 0; k < per; ++k, ++i) {
            PrimaryRay& r = w.primaries[i];
            sample_position(seeds, k, r.dx, r.dy);
            camera_.primary_ray(float(px) + r.dx, float(y) + r.dy, r.org, r.dir);
        }
    }
    w.eye_packets.resize((w.primaries.size() + 15) / 16);
    if (tracer_.shadow_prefetch_active()) {
        // Nothing traced ahead yet (entries are filled when a sample first asks for a light).
        w.shadows.resize(w.primaries.size() * ShadowPrefetch::kMaxLights);
        for (PrefetchedShadow& e : w.shadows) e.light = 0;
        w.packet_lights.assign(w.eye_packets.size(), 0);
    }
    for (size_t b = 0; b < w.primaries.size(); b += 16)
        tracer_.intersect_eye_packet(w, w.primaries.data() + b, int(std::min<size_t>(16, w.primaries.size() - b)),
                                     w.eye_packets[b / 16]);
    w.primary_x0 = x0;
    w.primary_y = y;
    w.primary_pixels = x1 - x0;
    w.primary_per_pixel = per;
}

// Samples first .. first+count-1 of pixel (x, y), appended to w.samples. The first pass may
// have been traced ahead (trace_ahead).
void PixelSampler::take_samples(Worker& w, int x, int y, int first, int count) {
    const PrimaryRay* ahead = nullptr;
    if (first == 0 && y == w.primary_y && x >= w.primary_x0 && x < w.primary_x0 + w.primary_pixels)
        ahead = w.primaries.data() + size_t(x - w.primary_x0) * size_t(w.primary_per_pixel);
    const int ahead_count = ahead ? w.primary_per_pixel : 0;
    const PixelSeeds seeds = pixel_seeds(x, y);
    for (int k = first; k < first + count; ++k) {
        const Arena::Mark mark = w.ctx.arena.mark();
        w.next_storage = 0;
        w.ctx.par_random_counter = 0;
        w.ctx.shader_state.clear();
        EyeSample e{};
        miState s;
        runtime_.prepare_state(s, w.ctx);
        s.type = miRAY_EYE;
        s.qmc_instance = uint32_t(k);
        const PrimaryRay* pre = k < ahead_count ? ahead + k : nullptr;
        if (pre) {
            e.dx = pre->dx;
            e.dy = pre->dy;
            s.org = pre->org;
            s.dir = pre->dir;
        } else {
            sample_position(seeds, k, e.dx, e.dy);
        }
        s.raster_x = float(x) + e.dx;
        s.raster_y = float(y) + e.dy;
        if (w.ctx.trace) w.ctx.trace->begin_sample(k, s.raster_x, s.raster_y);
        if (!pre) camera_.primary_ray(s.raster_x, s.raster_y, s.org, s.dir);
        miColor c{0, 0, 0, 0};
        // The state holding the first hit: the sample's own, or the eye ray a lens shader shot.
        const miState* first_hit = &s;
        if (const miFunction* lens = runtime_.lens()) {
            runtime_.call(lens, &c, &s, miSHADER_LENS);
            first_hit = s.child;
        } else if (pre) {
            const size_t index = size_t(pre - w.primaries.data());
            if (tracer_.shadow_prefetch_active()) {
                w.sample_shadows = w.shadows.data() + index * ShadowPrefetch::kMaxLights;
                w.sample_packet = index / 16;
                w.sample_lane = int(index % 16);
            }
            tracer_.trace_primary_hit(&c, &s, packet_lane(w.eye_packets[index / 16], int(index % 16)));
            w.sample_shadows = nullptr;
        } else {
            tracer_.trace_primary(&c, &s);
        }
        e.color = c;
        if (w.ctx.trace) w.ctx.trace->end_sample(c);
        if (first_hit && first_hit->pri) {
            e.hit = true;
            const miScalar* m = camera_.world_to_camera;
            e.depth = -(first_hit->point.x * m[2] + first_hit->point.y * m[6] + first_hit->point.z * m[10] + m[14]);
            e.normal = first_hit->normal;
            e.point = first_hit->point;
            e.label = first_hit->label;
            const miVector& mv = first_hit->motion;
            if (mv.x != 0 || mv.y != 0 || mv.z != 0) {
                const miVector moved{e.point.x + mv.x, e.point.y + mv.y, e.point.z + mv.z};
                float x0, y0, x1, y1;
                if (camera_.to_raster(e.point, x0, y0) && camera_.to_raster(moved, x1, y1)) e.motion = {x1 - x0, y1 - y0, 0};
            }
        }
        if (w.framebuffers) w.framebuffers->end_sample(w.ctx, 1.0f, s.raster_x, s.raster_y);
        w.samples.push_back(e);
        w.ctx.arena.release(mark);
    }
}

// All the samples pixel (x, y) takes, by the sampling mode, in w.samples.
int PixelSampler::sample_pixel(Worker& w, int x, int y) {
    const SamplingSettings& st = settings_;
    w.samples.clear();
    // --debug-pixel: this pixel's samples record their shader calls (one test per pixel).
    w.ctx.trace = w.debug_trace && x == w.debug_x && y == w.debug_y ? w.debug_trace : nullptr;
    if (w.framebuffers) w.framebuffers->begin_pixel(w.ctx, x, y);
    if (!st.unified) {
        int level = first_level();
        take_samples(w, x, y, 0, first_pass());
        while (level < st.level_max) {
            miColor lo = w.samples[0].color, hi = lo;
            for (const EyeSample& e : w.samples) {
                lo = {std::min(lo.r, e.color.r), std::min(lo.g, e.color.g), std::min(lo.b, e.color.b), std::min(lo.a, e.color.a)};
                hi = {std::max(hi.r, e.color.r), std::max(hi.g, e.color.g), std::max(hi.b, e.color.b), std::max(hi.a, e.color.a)};
            }
            if (!(hi.r - lo.r > st.contrast[0] || hi.g - lo.g > st.contrast[1] || hi.b - lo.b > st.contrast[2] ||
                  hi.a - lo.a > st.contrast[3]))
                break;
            const int have = 1 << (2 * level);
            ++level;
            take_samples(w, x, y, have, (1 << (2 * level)) - have);  // the finer level keeps the coarser's samples
        }
        return int(w.samples.size());
    }
    int n = first_pass();
    take_samples(w, x, y, 0, n);
    while (n < st.count_max) {
        // The standard error of the mean, per channel, of the clamped sample values.
        double sum[4] = {0, 0, 0, 0}, sq[4] = {0, 0, 0, 0};
        for (const EyeSample& e : w.samples) {
            const float v[4] = {e.color.r, e.color.g, e.color.b, e.color.a};
            for (int c = 0; c < 4; ++c) {
                const double x01 = std::clamp(double(v[c]), 0.0, 1.0);
                sum[c] += x01;
                sq[c] += x01 * x01;
            }
        }
        bool converged = true;
        for (int c = 0; c < 4 && converged; ++c) {
            const double var = std::max(0.0, (sq[c] - sum[c] * sum[c] / n) / (n - 1));
            converged = std::sqrt(var / n) <= 0.02 / double(st.quality[c]);
        }
        if (converged) break;
        const int more = std::min(n, st.count_max - n);
        take_samples(w, x, y, n, more);
        n += more;
    }
    return n;
}

void PixelSampler::render_tile(Worker& w, int x0, int y0, int x1, int y1, FrameImage& image) {
    const PixelFilter& f = settings_.filter;
    const int mx = f.margin_x(), my = f.margin_y();
    const int* win = settings_.window;
    const int ex0 = std::max(x0 - mx, win[0]), ex1 = std::min(x1 + mx, win[2]);
    const int ey0 = std::max(y0 - my, win[1]), ey1 = std::min(y1 + my, win[3]);
    const int tw = x1 - x0;
    w.sums.assign(size_t(tw) * size_t(y1 - y0), FilterSum{});
    const float rx = f.width * 0.5f, ry = f.height * 0.5f;
    const bool plain_box = f.kind == FilterKind::box && f.width == 1 && f.height == 1 && !f.clip;
    // A lens shader shoots the eye rays itself (mi_trace_eye): nothing to trace ahead.
    const bool ahead = !runtime_.lens();
    w.primary_y = -1;
    float wx[17], wy[17];  // the profile toward each tile pixel of a sample's neighbourhood (margin <= 8)

    // Row-major over the tile and its margin: each tile pixel receives its neighbours' samples
    // in the same relative order whatever the tile's position, so sums are tiling-independent.
    for (int py = ey0; py < ey1; ++py)
        for (int px = ex0; px < ex1; ++px) {
            if (render_abort_requested()) return;
            if (ahead && !(py == w.primary_y && px >= w.primary_x0 && px < w.primary_x0 + w.primary_pixels))
                trace_ahead(w, px, py);
            const int n = sample_pixel(w, px, py);
            const bool own = px >= x0 && px < x1 && py >= y0 && py < y1;
            if (own) {
                // Auxiliary channels from the own sample nearest the centre that hit; the box
                // average of the own samples stands in if the filter gives the pixel no weight.
                const EyeSample* best = nullptr;
                float best_d = 2;
                miColor box{0, 0, 0, 0};
                int hits = 0;
                for (const EyeSample& e : w.samples) {
                    box = {box.r + e.color.r, box.g + e.color.g, box.b + e.color.b, box.a + e.color.a};
                    if (!e.hit) continue;
                    ++hits;
                    const float d = (e.dx - 0.5f) * (e.dx - 0.5f) + (e.dy - 0.5f) * (e.dy - 0.5f);
                    if (d < best_d) {
                        best_d = d;
                        best = &e;
                    }
                }
                const size_t i = image.index(px, py);
                image.color[i] = {box.r / float(n), box.g / float(n), box.b / float(n), box.a / float(n)};
                image.coverage[i] = float(hits) / float(n);
                image.depth[i] = best ? best->depth : 0;
                image.normal[i] = best ? best->normal : miVector{0, 0, 0};
                image.label[i] = best ? best->label : 0;
                image.motion[i] = best ? best->motion : miVector{0, 0, 0};
                if (w.framebuffers) w.framebuffers->end_pixel(w.ctx, px, py, image);
                w.stats.samples += uint64_t(n);
            }
            // `box 1 1` (the default) weighs exactly the pixel's own samples equally: the box
            // average above is the pixel.
            if (plain_box) continue;
            // The tile pixels this pixel's samples can reach.
            const int qx0 = std::max(x0, px - mx), qx1 = std::min(x1, px + mx + 1);
            const int qy0 = std::max(y0, py - my), qy1 = std::min(y1, py + my + 1);
            if (qx0 >= qx1 || qy0 >= qy1) continue;
            for (const EyeSample& e : w.samples) {
                for (int qx = qx0; qx < qx1; ++qx) {
                    const float d = float(px - qx) + e.dx - 0.5f;
                    wx[qx - qx0] = d < -rx || d >= rx ? 0.0f : f.profile(std::fabs(d) / rx);
                }
                for (int qy = qy0; qy < qy1; ++qy) {
                    const float d = float(py - qy) + e.dy - 0.5f;
                    wy[qy - qy0] = d < -ry || d >= ry ? 0.0f : f.profile(std::fabs(d) / ry);
                }
                for (int qy = qy0; qy < qy1; ++qy) {
                    if (wy[qy - qy0] == 0) continue;
                    for (int qx = qx0; qx < qx1; ++qx) {
                        const float wt = wx[qx - qx0] * wy[qy - qy0];
                        if (wt == 0) continue;
                        FilterSum& s = w.sums[size_t(qy - y0) * size_t(tw) + size_t(qx - x0)];
                        const miColor& c = e.color;
                        s.r += wt * c.r;
                        s.g += wt * c.g;
                        s.b += wt * c.b;
                        s.a += wt * c.a;
                        s.weight += wt;
                        if (!s.any) {
                            s.lo = s.hi = c;
                            s.any = true;
                        } else {
                            s.lo = {std::min(s.lo.r, c.r), std::min(s.lo.g, c.g), std::min(s.lo.b, c.b), std::min(s.lo.a, c.a)};
                            s.hi = {std::max(s.hi.r, c.r), std::max(s.hi.g, c.g), std::max(s.hi.b, c.b), std::max(s.hi.a, c.a)};
                        }
                    }
                }
            }
        }

    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const FilterSum& s = w.sums[size_t(y - y0) * size_t(tw) + size_t(x - x0)];
            if (!(s.weight > 1e-6f)) continue;  // no weight (a filter narrower than the samples): keep the box value
            const float inv = 1.0f / s.weight;
            miColor c{s.r * inv, s.g * inv, s.b * inv, s.a * inv};
            if (f.clip) {
                c.r = std::clamp(c.r, s.lo.r, s.hi.r);
                c.g = std::clamp(c.g, s.lo.g, s.hi.g);
                c.b = std::clamp(c.b, s.lo.b, s.hi.b);
                c.a = std::clamp(c.a, s.lo.a, s.hi.a);
            }
            image.color[image.index(x, y)] = c;
        }
}

}  // namespace mirage

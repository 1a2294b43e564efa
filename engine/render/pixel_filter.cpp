#include "engine/render/pixel_filter.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mirage {

namespace {

constexpr float kPi = 3.14159265358979323846f;

float sinc(float x) {
    if (std::fabs(x) < 1e-6f) return 1.0f;
    return std::sin(kPi * x) / (kPi * x);
}

// Mitchell and Netravali's cubic, B = C = 1/3, for x in [0, 2).
float mitchell(float x) {
    constexpr float B = 1.0f / 3.0f, C = 1.0f / 3.0f;
    if (x < 1)
        return ((12 - 9 * B - 6 * C) * x * x * x + (-18 + 12 * B + 6 * C) * x * x + (6 - 2 * B)) / 6;
    return ((-B - 6 * C) * x * x * x + (6 * B + 30 * C) * x * x + (-12 * B - 48 * C) * x + (8 * B + 24 * C)) / 6;
}

float default_size(FilterKind k) {
    switch (k) {
        case FilterKind::box: return 1;
        case FilterKind::triangle: return 2;
        case FilterKind::gauss: return 3;
        case FilterKind::mitchell:
        case FilterKind::lanczos: return 4;
    }
    return 1;
}

const char* kind_name(FilterKind k) {
    switch (k) {
        case FilterKind::box: return "box";
        case FilterKind::triangle: return "triangle";
        case FilterKind::gauss: return "gauss";
        case FilterKind::mitchell: return "mitchell";
        case FilterKind::lanczos: return "lanczos";
    }
    return "box";
}

int margin(float width) { return std::max(0, int(std::ceil(width * 0.5f - 0.5f))); }

}  // namespace

float PixelFilter::profile(float u) const {
    switch (kind) {
        case FilterKind::box: return 1;
        case FilterKind::triangle: return 1 - u;
        case FilterKind::gauss: return std::max(0.0f, std::exp(-2 * u * u) - std::exp(-2.0f));
        case FilterKind::mitchell: return mitchell(2 * u);
        case FilterKind::lanczos: return sinc(2 * u) * sinc(u);
    }
    return 1;
}

float PixelFilter::weight(float dx, float dy) const {
    const float rx = width * 0.5f, ry = height * 0.5f;
    if (dx < -rx || dx >= rx || dy < -ry || dy >= ry) return 0;
    return profile(std::fabs(dx) / rx) * profile(std::fabs(dy) / ry);
}

int PixelFilter::margin_x() const { return margin(width); }
int PixelFilter::margin_y() const { return margin(height); }

std::string PixelFilter::description() const {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s %g %g", clip ? "clip " : "", kind_name(kind), double(width), double(height));
    return buf;
}

PixelFilter pixel_filter_of(const Options* options) {
    PixelFilter f;
    if (!options) return f;
    for (const Setting& st : options->settings) {
        if (st.key != "filter" || st.args.empty()) continue;
        PixelFilter g;
        size_t i = 0;
        if (st.args[i].kind == ValueKind::string && st.args[i].text == "clip") {
            g.clip = true;
            ++i;
        }
        if (i >= st.args.size() || st.args[i].kind != ValueKind::string) continue;  // the reader checked the grammar
        const std::string& name = st.args[i].text;
        g.kind = name == "triangle" ? FilterKind::triangle
                 : name == "gauss"  ? FilterKind::gauss
                 : name == "mitchell" ? FilterKind::mitchell
                 : name == "lanczos"  ? FilterKind::lanczos
                                      : FilterKind::box;
        ++i;
        std::vector<float> sizes;
        for (; i < st.args.size(); ++i)
            if (st.args[i].kind == ValueKind::number && !st.args[i].numbers.empty())
                sizes.push_back(float(st.args[i].numbers[0]));
        g.width = sizes.empty() ? default_size(g.kind) : sizes[0];
        g.height = sizes.size() >= 2 ? sizes[1] : g.width;
        g.width = std::clamp(g.width, 0.01f, 16.0f);
        g.height = std::clamp(g.height, 0.01f, 16.0f);
        f = g;  // the last statement wins
    }
    return f;
}

}  // namespace mirage

// The pixel filters' profiles, supports, margins and the options they are read from, against
// values derived by hand.
#include "engine/render/pixel_filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mirage {
namespace {

Value word(const char* w) {
    Value v;
    v.kind = ValueKind::string;
    v.bare = true;
    v.text = w;
    return v;
}

Options options_with(std::vector<Value> args) {
    Options o;
    Setting s;
    s.key = "filter";
    s.args = std::move(args);
    o.settings.push_back(s);
    return o;
}

TEST(PixelFilter, ProfilesMatchTheirFormulas) {
    PixelFilter f;
    f.kind = FilterKind::triangle;
    EXPECT_FLOAT_EQ(f.profile(0.25f), 0.75f);
    f.kind = FilterKind::gauss;  // exp(-2 u^2) - exp(-2): 1 - e^-2 at 0, 0 at the edge
    EXPECT_NEAR(f.profile(0), 1 - std::exp(-2.0f), 1e-6);
    EXPECT_NEAR(f.profile(0.5f), std::exp(-0.5f) - std::exp(-2.0f), 1e-6);
    EXPECT_NEAR(f.profile(0.9999f), 0, 1e-3);
    f.kind = FilterKind::mitchell;  // B = C = 1/3 at x = 2u: (6 - 2B)/6 at 0; at x = 1 both pieces give 1/18
    EXPECT_NEAR(f.profile(0), 8.0f / 9.0f, 1e-6);
    EXPECT_NEAR(f.profile(0.5f), 1.0f / 18.0f, 1e-6);
    EXPECT_NEAR(f.profile(0.4999f), f.profile(0.5001f), 1e-3);  // continuous at the knot
    EXPECT_LT(f.profile(0.75f), 0);                               // the negative lobe (x = 1.5)
    f.kind = FilterKind::lanczos;  // sinc(2u) sinc(u): 0 at u = 1/2; at u = 1/4, sinc(1/2) sinc(1/4)
    EXPECT_NEAR(f.profile(0), 1, 1e-6);
    EXPECT_NEAR(f.profile(0.5f), 0, 1e-6);
    const float pi = 3.14159265f;
    EXPECT_NEAR(f.profile(0.25f), (std::sin(pi / 2) / (pi / 2)) * (std::sin(pi / 4) / (pi / 4)), 1e-5);
}

TEST(PixelFilter, SupportIsHalfOpenAndSeparable) {
    PixelFilter box;  // box 1 1: exactly the pixel's own samples
    EXPECT_EQ(box.weight(-0.5f, 0), 1);
    EXPECT_EQ(box.weight(0.5f, 0), 0);
    EXPECT_EQ(box.weight(0.49f, -0.49f), 1);
    PixelFilter tri;
    tri.kind = FilterKind::triangle;
    tri.width = 2;
    tri.height = 4;  // rx = 1, ry = 2
    EXPECT_FLOAT_EQ(tri.weight(0.5f, 1.0f), 0.5f * 0.5f);
    EXPECT_EQ(tri.weight(1.0f, 0), 0);
    EXPECT_EQ(tri.weight(0, 2.0f), 0);
}

TEST(PixelFilter, MarginsCoverEverySampleThatCanReachAPixel) {
    // A pixel's centre is 0.5 from its edges: a filter of half width r reaches ceil(r - 0.5)
    // neighbours each side.
    PixelFilter f;
    const std::pair<float, int> cases[] = {{1, 0}, {1.5f, 1}, {2, 1}, {3, 1}, {3.2f, 2}, {4, 2}, {16, 8}};
    for (auto [w, m] : cases) {
        f.width = f.height = w;
        EXPECT_EQ(f.margin_x(), m) << w;
        EXPECT_EQ(f.margin_y(), m) << w;
    }
}

TEST(PixelFilter, ReadFromOptionsWithMentalRaysDefaultSizes) {
    EXPECT_EQ(pixel_filter_of(nullptr).description(), "box 1 1");
    Options o = options_with({word("gauss")});
    EXPECT_EQ(pixel_filter_of(&o).description(), "gauss 3 3");
    o = options_with({word("triangle")});
    EXPECT_EQ(pixel_filter_of(&o).description(), "triangle 2 2");
    o = options_with({word("mitchell"), number_value(3, {}, true)});
    EXPECT_EQ(pixel_filter_of(&o).description(), "mitchell 3 3");
    o = options_with({word("clip"), word("lanczos")});
    EXPECT_EQ(pixel_filter_of(&o).description(), "clip lanczos 4 4");
    o = options_with({word("box"), number_value(2, {}, true), number_value(0.5, {}, false)});
    const PixelFilter f = pixel_filter_of(&o);
    EXPECT_EQ(f.width, 2);
    EXPECT_EQ(f.height, 0.5f);
    o = options_with({word("gauss"), number_value(1000, {}, true)});
    EXPECT_EQ(pixel_filter_of(&o).width, 16);  // limited
}

}  // namespace
}  // namespace mirage

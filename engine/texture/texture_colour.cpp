#include "engine/texture/texture_colour.h"

#include <cmath>

namespace mirage {

TextureColourRule texture_colour_rule(int kind, int bits_per_channel, bool is_integer) {
    if (kind != 0) return TextureColourRule::linear;  // scalar and vector textures hold data
    return is_integer && bits_per_channel == 8 ? TextureColourRule::srgb : TextureColourRule::linear;
}

float srgb_to_linear(float v) {
    if (v <= 0.04045f) return v / 12.92f;
    return std::pow((v + 0.055f) / 1.055f, 2.4f);
}

void apply_texture_colour(TextureColourRule rule, float* rgba, int n) {
    if (rule != TextureColourRule::srgb) return;
    for (int i = 0; i < n && i < 3; ++i) rgba[i] = srgb_to_linear(rgba[i]);
}

const char* texture_colour_rule_name(TextureColourRule rule) {
    return rule == TextureColourRule::srgb ? "8-bit sRGB-encoded, linearised after the lookup"
                                           : "linear, used as stored";
}

}  // namespace mirage

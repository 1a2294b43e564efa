// How mirage reads the colours of a texture: the one place that decides it.
//
// The rule, for now (OpenColorIO replaces this function later; nothing else decides colour):
//   - a colour texture stored as 8-bit integers is sRGB-encoded: its R, G and B are linearised
//     with the sRGB transfer function after the lookup; alpha is linear;
//   - every other storage (16- and 32-bit integers, half, float) is linear and used as it is;
//   - scalar and vector textures are data, never converted, whatever their storage.
// The decision is logged once per texture at -v 5 (engine/texture/texture_store.cpp).
//
// Linearising after the lookup means OpenImageIO filters the encoded values of 8-bit files:
// exact for closest-texel lookups and flat regions; across edges a filtered 8-bit lookup is
// slightly darker than filtering linear values. Float textures (or 8-bit files converted to
// float by the OCIO step to come) have no such bias.
#pragma once
#include <string>

namespace mirage {

enum class TextureColourRule { linear, srgb };

// The rule for a texture of `kind` (0 colour, 1 scalar, 2 vector: mental ray's texture types)
// whose pixels are stored with `bits_per_channel` bits, as integers when `is_integer`.
TextureColourRule texture_colour_rule(int kind, int bits_per_channel, bool is_integer);

// Applies the rule to the first three of `n` channels of `rgba` (in place).
void apply_texture_colour(TextureColourRule rule, float* rgba, int n);

// sRGB-encoded value (0..1) to linear.
float srgb_to_linear(float v);

// "sRGB-encoded 8-bit, linearised" / "linear": for the log line.
const char* texture_colour_rule_name(TextureColourRule rule);

}  // namespace mirage

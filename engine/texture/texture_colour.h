// How mirage reads the colours of a texture: the one place that decides a texture's colour space.
//
// The decision, in order (logged once per texture at -v 5, engine/texture/texture_store.cpp):
//   1. scalar and vector textures hold data: never converted, whatever else says;
//   2. a per-texture choice: the first --texture-colorspace PATTERN=SPACE whose PATTERN (a shell
//      glob) matches the texture's element name, its file name as written or that name's last
//      component; else the texture's `colorprofile` (engine/colour/colour_profile.h);
//   3. the file's own metadata, oiio:ColorSpace, when the config knows the name (an unknown name,
//      such as OpenImageIO's "Gamma2.2", is logged and passed over);
//   4. the rule: 8-bit integer storage is sRGB-encoded (the config's sRGB space), any other
//      storage (16- and 32-bit integers, half, float) is linear (its scene_linear role).
// A data space (`isdata`, mirage's "raw") is used as stored. A space other than the working
// space is converted to it by an OpenColorIO CPU transform made once per texture.
//
// The conversion runs after the lookup, on the filtered value (OpenImageIO 2.4's TextureSystem
// has no colour transform of its own): exact for closest-texel lookups and flat regions; across
// edges a filtered sRGB 8-bit lookup is slightly darker than filtering linear values. Files in
// a linear space (or converted beforehand) have no such bias.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "engine/colour/colour_config.h"

namespace mirage {

// --texture-colorspace PATTERN=SPACE.
struct TextureSpaceRule {
    std::string pattern, space;
};
// False (with `error`) when `text` has no '=' or an empty side.
bool parse_texture_space_rule(std::string_view text, TextureSpaceRule& out, std::string& error);
bool texture_space_rule_matches(const TextureSpaceRule& rule, const std::string& name, const std::string& file);

// What the decision reads about one texture.
struct TextureColourFacts {
    std::string name;           // the texture element's name
    std::string file;           // the file name as the scene writes it (empty: inline pixels)
    int kind = 0;               // 0 colour, 1 scalar, 2 vector (mental ray's texture types)
    int bits = 8;               // bits per channel as stored
    bool is_integer = true;
    std::string profile;        // the element's `colorprofile` (empty: none)
    std::string profile_space;  // the colour space it stands for
    std::string metadata;       // the file's oiio:ColorSpace (empty: none)
};

struct TextureColour {
    std::string space;   // canonical name of the texture's colour space; empty: data
    std::string reason;  // why, for the log line
    const ColourTransform* transform = nullptr;  // to the working space; null: used as stored
};

// False with `error` when a per-texture choice names a colour space the config does not have,
// or when the config cannot make the transform.
bool decide_texture_colour(const ColourConfig& config, const std::vector<TextureSpaceRule>& rules,
                           const TextureColourFacts& facts, TextureColour& out, std::string& error);

// "sRGB (file metadata oiio:ColorSpace \"sRGB\"), converted to Linear Rec.709 (sRGB) after the
// lookup": the log line's colour part.
std::string describe_texture_colour(const TextureColour& colour, const ColourConfig& config);

// Converts the first three channels of a looked-up RGBA value to the working space.
inline void apply_texture_colour(const TextureColour& colour, float rgba[4]) {
    if (colour.transform) colour.transform->apply_rgb(rgba);
}

}  // namespace mirage

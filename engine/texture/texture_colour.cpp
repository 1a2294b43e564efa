#include "engine/texture/texture_colour.h"

#include <fnmatch.h>

#include <filesystem>

namespace mirage {

bool parse_texture_space_rule(std::string_view text, TextureSpaceRule& out, std::string& error) {
    const size_t eq = text.rfind('=');
    if (eq == std::string_view::npos || eq == 0 || eq + 1 == text.size()) {
        error = "--texture-colorspace '" + std::string(text) + "': expected PATTERN=SPACE (e.g. '*_albedo.png=sRGB')";
        return false;
    }
    out.pattern = std::string(text.substr(0, eq));
    out.space = std::string(text.substr(eq + 1));
    return true;
}

bool texture_space_rule_matches(const TextureSpaceRule& rule, const std::string& name, const std::string& file) {
    auto match = [&](const std::string& s) { return !s.empty() && fnmatch(rule.pattern.c_str(), s.c_str(), 0) == 0; };
    return match(name) || match(file) || match(std::filesystem::path(file).filename().string());
}

bool decide_texture_colour(const ColourConfig& config, const std::vector<TextureSpaceRule>& rules,
                           const TextureColourFacts& facts, TextureColour& out, std::string& error) {
    out = {};
    if (facts.kind != 0) {
        out.reason = facts.kind == 1 ? "a scalar texture: data" : "a vector texture: data";
        return true;
    }
    std::string space;
    const TextureSpaceRule* rule = nullptr;
    for (const TextureSpaceRule& r : rules)
        if (texture_space_rule_matches(r, facts.name, facts.file)) {
            rule = &r;
            break;
        }
    if (rule) {
        space = config.resolve(rule->space);
        if (space.empty()) {
            error = "--texture-colorspace '" + rule->pattern + "=" + rule->space + "': the OpenColorIO config '" +
                    config.name() + "' has no colour space '" + rule->space + "' (it has: " + config.space_list() + ")";
            return false;
        }
        out.reason = "--texture-colorspace " + rule->pattern + "=" + rule->space;
    } else if (!facts.profile.empty()) {
        space = config.resolve(facts.profile_space);
        if (space.empty()) {
            error = "colorprofile \"" + facts.profile + "\"" +
                    (facts.profile_space != facts.profile ? " (color space \"" + facts.profile_space + "\")" : "") +
                    ": the OpenColorIO config '" + config.name() + "' has no such colour space (it has: " +
                    config.space_list() + ")";
            return false;
        }
        out.reason = "colorprofile \"" + facts.profile + "\"";
    }
    std::string passed_over;
    if (space.empty() && !facts.metadata.empty()) {
        space = config.resolve(facts.metadata);
        if (!space.empty()) out.reason = "file metadata oiio:ColorSpace \"" + facts.metadata + "\"";
        else passed_over = "; the file's oiio:ColorSpace \"" + facts.metadata + "\" is not in the config";
    }
    if (space.empty()) {
        if (facts.is_integer && facts.bits == 8) {
            space = config.srgb_space();
            if (space.empty()) {
                error = "8-bit textures are read as sRGB, but the OpenColorIO config '" + config.name() +
                        "' has no sRGB colour space; name one with --texture-colorspace PATTERN=SPACE";
                return false;
            }
            out.reason = "8-bit integer: sRGB-encoded" + passed_over;
        } else {
            space = config.linear_space();
            out.reason = (facts.is_integer ? std::to_string(facts.bits) + "-bit integer" : std::string("float")) +
                         ": linear" + passed_over;
        }
    }
    if (config.is_data(space)) {
        out.reason += ", a data space";
        out.space = space;
        return true;
    }
    out.space = space;
    const ColourTransform* t = config.to_working(space, &error);
    if (!t) return false;
    out.transform = t->identity() ? nullptr : t;
    return true;
}

std::string describe_texture_colour(const TextureColour& c, const ColourConfig& config) {
    if (c.space.empty()) return "data, used as stored (" + c.reason + ")";
    std::string s = c.space + " (" + c.reason + ")";
    if (c.transform) s += ", converted to " + config.working_space() + " after the lookup";
    else s += ", used as stored";
    return s;
}

}  // namespace mirage

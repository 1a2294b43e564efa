#include "engine/colour/colour_profile.h"

namespace mirage {

std::string profile_colour_space(const Database& db, const std::string& profile) {
    if (profile.empty()) return {};
    const Profile* p = db.find_as<Profile>(profile, ElementKind::colorprofile);
    if (!p) return profile;
    std::string space;
    for (const Setting& s : p->settings)
        if (s.key == "color space" && !s.args.empty() && !s.args[0].text.empty()) space = s.args[0].text;
    return space.empty() ? profile : space;
}

}  // namespace mirage

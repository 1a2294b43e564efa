// The scene's colour profiles: `colorprofile "p"` on a texture, an output or the options names a
// colorprofile element, whose `color space "NAME"` mirage reads as an OpenColorIO colour space
// (or alias, or role). A name with no such element (or an element without `color space`) is
// taken as the colour space name itself, so `colorprofile "sRGB"` needs no element. The
// element's `transform`, `white` and `gamma` are not read: the config defines the space.
#pragma once
#include <string>

#include "engine/scene/database.h"

namespace mirage {

// The colour space name `profile` stands for (empty `profile`: empty).
std::string profile_colour_space(const Database& db, const std::string& profile);

}  // namespace mirage

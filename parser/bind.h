// Binding: the generic values read from the scene are checked against the shader declarations
// once they are known. Reports undeclared shaders (once per declaration name), unknown
// parameters, type mismatches, and references to undefined named shaders.
#pragma once
#include <set>
#include <string>
#include <utility>

#include "engine/core/diagnostics.h"
#include "engine/scene/database.h"

namespace mirage {

struct BindState {
    std::set<std::pair<uint64_t, std::string>> reported;  // (location key, id) already reported
    std::set<std::string> undeclared;                      // declaration names already reported
};

// Checks every shader call in the database. Returns the number of errors it reported.
uint32_t bind_scene(const Database& db, Diagnostics& diags, bool undeclared_is_error, BindState& state);

}  // namespace mirage

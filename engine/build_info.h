// What this build of mirage is made of: its version and the versions of the libraries it runs
// with, as `mirage --version` prints them.
#pragma once
#include <string>

namespace mirage {

const char* version_string();
// One line per library, "name version", for the libraries linked into the engine.
std::string library_versions();

}  // namespace mirage

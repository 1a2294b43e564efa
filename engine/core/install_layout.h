// Where mirage finds its own files: relative to the running executable, the same in the build
// tree and in an install prefix (docs/shader-sdk.md), so a moved installation still works.
//   <bin>/../lib/mirage/shaders     shader libraries (`link "base.so"`)
//   <bin>/../share/mirage/include   declarations (`$include <base.mi>`)
#pragma once
#include <string>

namespace mirage {

// The folder of the running executable; empty if it cannot be determined.
std::string executable_dir();
// <bin>/../lib/mirage/shaders; empty if the executable's folder is unknown.
std::string builtin_shader_dir();
// <bin>/../share/mirage/include; empty if the executable's folder is unknown.
std::string builtin_include_dir();

}  // namespace mirage

# mirageConfig.cmake: find_package(mirage CONFIG) for shader authors.
#
# Provides
#   mirage::shader            INTERFACE target: the shader ABI headers (so that `#include <shader.h>`
#                             works), C99, position-independent code, hidden visibility (the
#                             DLLEXPORT entry points stay exported), libm. Nothing else to link:
#                             the mi_* functions resolve against mirage when it loads the library.
#   mirage::mirage            the installed program (IMPORTED executable), e.g. for add_test().
#   mirage::testkit           libmirage_testkit.so, the C shader test kit (mirage_testkit.h):
#                             link a unit-test program with it (docs/shader-sdk.md, "Tools").
#   mirage_add_shader_library(<name> SOURCES ... [DECLARATIONS <file.mi> ...] [NO_INSTALL])
#                             builds <name>.so and installs it with its declarations
#                             (mirageShaderLibrary.cmake documents it).
#   mirage_PREFIX             the installation this file belongs to
#   mirage_SHADER_DIR         <prefix>/lib/mirage/shaders, where the installed mirage finds
#                             `link "x.so"` libraries with no flags
#   mirage_MI_INCLUDE_DIR     <prefix>/share/mirage/include, where it finds `$include <x.mi>`
#   mirage_EXECUTABLE         <prefix>/bin/mirage
#
# Everything is computed from this file's own folder (<prefix>/lib/cmake/mirage), never from the
# paths mirage was built or installed at, so a moved installation keeps working.
get_filename_component(mirage_PREFIX "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
set(mirage_SHADER_DIR "${mirage_PREFIX}/lib/mirage/shaders")
set(mirage_MI_INCLUDE_DIR "${mirage_PREFIX}/share/mirage/include")
set(mirage_EXECUTABLE "${mirage_PREFIX}/bin/mirage")

# mirage::shader and mirage::mirage, written by install(EXPORT): relative to this folder too.
include("${CMAKE_CURRENT_LIST_DIR}/mirageTargets.cmake")
include("${CMAKE_CURRENT_LIST_DIR}/mirageShaderLibrary.cmake")

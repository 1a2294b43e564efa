# sdk/: what `cmake --install` lays out for shader authors, and the package files that find it.
#
# The installed tree (docs/shader-sdk.md describes it) is fixed relative to <prefix>, because the
# installed mirage finds its shader folder and its include folder from its own location,
# <prefix>/bin/../lib/mirage/shaders and <prefix>/bin/../share/mirage/include
# (engine/host/shader_library.cpp, apps/mirage/main.cpp). A moved prefix therefore keeps working,
# and so do the CMake package and the pkg-config file, which compute every path from their own
# location as well.
#
#   bin/mirage                                   the program
#   lib/mirage/shaders/*.so                      mirage's shader libraries (base.so)
#   share/mirage/include/*.mi                    their declarations (base.mi)
#   include/mirage/{shader.h,mirage_abi.h,mi_shader_if.h}
#                                                the shader ABI: -I <prefix>/include/mirage, so that
#                                                `#include <shader.h>` works unchanged
#   lib/cmake/mirage/                            find_package(mirage CONFIG): mirage::shader,
#                                                mirage::mirage, mirage_add_shader_library()
#   lib/pkgconfig/mirage-shader.pc               pkg-config for Make users
#   share/mirage/examples/                       example scenes, and sdk/ example shader sources
#   share/doc/mirage/                            README and docs/
include(CMakePackageConfigHelpers)

set(MIRAGE_INSTALL_SHADER_DIR lib/mirage/shaders)
set(MIRAGE_INSTALL_MI_DIR share/mirage/include)
set(MIRAGE_INSTALL_HEADER_DIR include/mirage)
set(MIRAGE_INSTALL_CMAKE_DIR lib/cmake/mirage)
set(MIRAGE_INSTALL_PKGCONFIG_DIR lib/pkgconfig)

# mirage::shader: what a shader library needs to compile against the ABI, and nothing to link
# (the mi_* functions resolve against the host at load time). In this build tree it points at
# shaderapi/include; installed, at include/mirage.
add_library(mirage_shader INTERFACE)
add_library(mirage::shader ALIAS mirage_shader)
set_target_properties(mirage_shader PROPERTIES EXPORT_NAME shader)
target_include_directories(mirage_shader INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaderapi/include>
  $<INSTALL_INTERFACE:${MIRAGE_INSTALL_HEADER_DIR}>)
# The headers are C99 (and valid C++); a plugin is position independent and exports only what
# DLLEXPORT marks (shader.h's entry points get default visibility, everything else is hidden).
target_compile_features(mirage_shader INTERFACE c_std_99)
set_property(TARGET mirage_shader PROPERTY INTERFACE_POSITION_INDEPENDENT_CODE ON)
target_compile_options(mirage_shader INTERFACE
  $<$<COMPILE_LANG_AND_ID:C,GNU,Clang,AppleClang>:-fvisibility=hidden>
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang,AppleClang>:-fvisibility=hidden;-fvisibility-inlines-hidden>)
if(UNIX)
  target_link_libraries(mirage_shader INTERFACE m)
endif()

install(FILES
    ${PROJECT_SOURCE_DIR}/shaderapi/include/shader.h
    ${PROJECT_SOURCE_DIR}/shaderapi/include/mirage_abi.h
    ${PROJECT_SOURCE_DIR}/shaderapi/include/mi_shader_if.h
  DESTINATION ${MIRAGE_INSTALL_HEADER_DIR})

install(TARGETS mirage_shader EXPORT mirageTargets)
install(EXPORT mirageTargets NAMESPACE mirage:: DESTINATION ${MIRAGE_INSTALL_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mirageConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES
    cmake/mirageConfig.cmake
    cmake/mirageShaderLibrary.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/mirageConfigVersion.cmake
  DESTINATION ${MIRAGE_INSTALL_CMAKE_DIR})

# mirage-shader.pc: prefix is ${pcfiledir}/../.., so the file is as relocatable as the tree.
configure_file(mirage-shader.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mirage-shader.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mirage-shader.pc DESTINATION ${MIRAGE_INSTALL_PKGCONFIG_DIR})

# Examples and documentation.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION share/mirage/examples)
# Sources only: nothing a local build or `make` may have left in the example folders.
install(DIRECTORY examples/ DESTINATION share/mirage/examples/sdk
  FILES_MATCHING PATTERN "*.c" PATTERN "*.cpp" PATTERN "*.h" PATTERN "*.mi" PATTERN "*.md"
                 PATTERN "CMakeLists.txt" PATTERN "Makefile")
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/doc/mirage)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION share/doc/mirage)

# Finds mirage's third-party libraries, all from Debian 12 packages, and exposes each as a clean
# imported target mirage::dep::<name>. Debian 12 ships a few broken CMake configs; the work-arounds
# are explained next to each (see ../shared/reference/renderer-anchors.md §4.6).
include_guard(GLOBAL)
find_package(PkgConfig REQUIRED)

# Embree 3: the config works; its target is plain `embree`.
find_package(embree 3.13 REQUIRED CONFIG)
add_library(mirage::dep::embree INTERFACE IMPORTED GLOBAL)
target_link_libraries(mirage::dep::embree INTERFACE embree)

# oneTBB: the config works.
find_package(TBB REQUIRED CONFIG)
add_library(mirage::dep::tbb INTERFACE IMPORTED GLOBAL)
target_link_libraries(mirage::dep::tbb INTERFACE TBB::tbb)

# OpenImageIO 2.4: the exported target names /usr/include/opencv4, which Debian does not install
# with it; generation fails on a missing include directory, so filter it out.
find_package(OpenImageIO 2.4 REQUIRED CONFIG)
foreach(prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
  get_target_property(dirs OpenImageIO::OpenImageIO ${prop})
  if(dirs)
    list(FILTER dirs EXCLUDE REGEX "opencv4")
    set_target_properties(OpenImageIO::OpenImageIO PROPERTIES ${prop} "${dirs}")
  endif()
endforeach()
add_library(mirage::dep::oiio INTERFACE IMPORTED GLOBAL)
target_link_libraries(mirage::dep::oiio INTERFACE OpenImageIO::OpenImageIO)

# OpenColorIO 2.1: the CMake config points at /include; pkg-config is right.
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET OpenColorIO>=2.1)
add_library(mirage::dep::ocio INTERFACE IMPORTED GLOBAL)
target_link_libraries(mirage::dep::ocio INTERFACE PkgConfig::OCIO)

# OpenSubdiv 3.5: the config names libosdCPU.a, which is not shipped; find the shared library.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/far/topologyRefiner.h REQUIRED)
find_library(OPENSUBDIV_CPU_LIBRARY osdCPU REQUIRED)
add_library(mirage::dep::opensubdiv INTERFACE IMPORTED GLOBAL)
target_include_directories(mirage::dep::opensubdiv INTERFACE ${OPENSUBDIV_INCLUDE_DIR})
target_link_libraries(mirage::dep::opensubdiv INTERFACE ${OPENSUBDIV_CPU_LIBRARY})

# CLI11 (header-only) for the command line.
find_package(CLI11 REQUIRED CONFIG)

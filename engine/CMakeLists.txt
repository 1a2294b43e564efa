# engine/: the scene database, and (in later stages) the plugin host and the renderer.

# core: locations, diagnostics and matrix math, shared by every part of mirage.
add_library(mirage_core STATIC core/source.cpp core/diagnostics.cpp core/matrix.cpp core/bulk_vector.cpp core/sobol.cpp
  core/install_layout.cpp)
add_library(mirage::core ALIAS mirage_core)
target_include_directories(mirage_core PUBLIC ${PROJECT_SOURCE_DIR})
mirage_target_warnings(mirage_core)

# scene: the scene database, instance flattening and the text dump. Knows nothing of MI syntax.
add_library(mirage_scene STATIC scene/database.cpp scene/flatten.cpp scene/dump.cpp scene/triangulate.cpp)
add_library(mirage::scene ALIAS mirage_scene)
target_link_libraries(mirage_scene PUBLIC mirage::core)
mirage_target_warnings(mirage_scene)

# build_info: versions of mirage and of the libraries it is built against (headers only, so
# linking it loads nothing).
add_library(mirage_build_info STATIC build_info.cpp)
add_library(mirage::build_info ALIAS mirage_build_info)
target_compile_definitions(mirage_build_info PRIVATE MIRAGE_VERSION_STRING="${PROJECT_VERSION}")
foreach(dep embree oiio ocio opensubdiv tbb)
  target_include_directories(mirage_build_info SYSTEM PRIVATE
    $<TARGET_PROPERTY:mirage::dep::${dep},INTERFACE_INCLUDE_DIRECTORIES>)
endforeach()
target_include_directories(mirage_build_info PUBLIC ${PROJECT_SOURCE_DIR})

if(MIRAGE_BUILD_TESTS)
  add_executable(engine_tests core/matrix_test.cpp scene/flatten_test.cpp scene/triangulate_test.cpp)
  target_link_libraries(engine_tests PRIVATE mirage::scene GTest::gtest_main)
  mirage_target_warnings(engine_tests)
  gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
endif()
add_subdirectory(colour)
add_subdirectory(texture)
add_subdirectory(refine)
add_subdirectory(host)
add_subdirectory(render)

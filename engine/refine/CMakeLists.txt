# refine/: geometry that is not plain polygons made into triangles (RefinedMesh): free-form
# surfaces, subdivision surfaces (OpenSubdiv) and displacement, under the `approximate`
# statements. Knows the scene's geometry and nothing of Embree, shaders or MI syntax.
file(GLOB refine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER refine_sources EXCLUDE REGEX "_test\\.cpp$")
add_library(mirage_refine STATIC ${refine_sources})
add_library(mirage::refine ALIAS mirage_refine)
target_link_libraries(mirage_refine PUBLIC mirage::scene PRIVATE mirage::dep::opensubdiv)
mirage_target_warnings(mirage_refine)

if(MIRAGE_BUILD_TESTS)
  file(GLOB refine_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  add_executable(refine_tests ${refine_test_sources})
  # mirage::parser is defined after engine/ in the top-level CMakeLists (resolved at generation).
  target_link_libraries(refine_tests PRIVATE mirage::refine mirage::parser mirage::dep::opensubdiv GTest::gtest_main)
  # The example scenes with free-form surfaces (tests/render/scenes) are read by freeform_test.
  target_compile_definitions(refine_tests PRIVATE MIRAGE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  mirage_target_warnings(refine_tests)
  gtest_discover_tests(refine_tests TEST_PREFIX "refine." DISCOVERY_TIMEOUT 60)
endif()

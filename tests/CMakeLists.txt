# tests/: the data-driven suites (golden dumps, malformed inputs, the shared corpus). Unit tests
# live next to the code they test and are added by each folder's CMakeLists.txt.

add_executable(scene_file_tests golden_test.cpp malformed_test.cpp corpus_test.cpp cli_test.cpp test_support.cpp)
target_link_libraries(scene_file_tests PRIVATE mirage::parser GTest::gtest_main)
target_compile_definitions(scene_file_tests PRIVATE
  MIRAGE_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  MIRAGE_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus"
  MIRAGE_BINARY="$<TARGET_FILE:mirage>")
add_dependencies(scene_file_tests mirage mirage_base_shaders)
mirage_target_warnings(scene_file_tests)
gtest_discover_tests(scene_file_tests DISCOVERY_TIMEOUT 60)
add_subdirectory(abi)
add_subdirectory(shaders)
add_subdirectory(render)
add_subdirectory(debug_pixel)
add_subdirectory(sdk)

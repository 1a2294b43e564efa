# Rendered pictures: analytic checks and determinism, through the mirage program.
add_executable(render_picture_tests render_analytic_test.cpp render_interrupt_test.cpp render_regression_test.cpp render_sampling_test.cpp render_area_light_test.cpp ../test_support.cpp)
target_link_libraries(render_picture_tests PRIVATE mirage::parser mirage::dep::oiio GTest::gtest_main)
target_compile_definitions(render_picture_tests PRIVATE
  MIRAGE_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
  MIRAGE_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus"
  MIRAGE_BINARY="$<TARGET_FILE:mirage>")
add_dependencies(render_picture_tests mirage mirage_base_shaders mirage_base_mi)
mirage_target_warnings(render_picture_tests)
gtest_discover_tests(render_picture_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60)

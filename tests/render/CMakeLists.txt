# Rendered pictures: analytic checks and determinism, through the mirage program.
add_executable(render_picture_tests render_analytic_test.cpp render_interrupt_test.cpp render_regression_test.cpp output_shader_test.cpp ../test_support.cpp)
target_link_libraries(render_picture_tests PRIVATE mirage::parser mirage::dep::oiio GTest::gtest_main)
target_compile_definitions(render_picture_tests PRIVATE
  MIRAGE_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
  MIRAGE_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus"
  MIRAGE_BINARY="$<TARGET_FILE:mirage>"
  MIRAGE_OUTPUT_SHADER_DIR="${CMAKE_CURRENT_BINARY_DIR}/so")
# The output shader of output_shader_test.cpp, built as a shader author would.
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/so/output_invert.so
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/so
  COMMAND ${CMAKE_C_COMPILER} -shared -fPIC -I ${PROJECT_SOURCE_DIR}/shaderapi/include
          ${CMAKE_CURRENT_SOURCE_DIR}/output_invert.c -o ${CMAKE_CURRENT_BINARY_DIR}/so/output_invert.so
  DEPENDS output_invert.c ${PROJECT_SOURCE_DIR}/shaderapi/include/shader.h
  COMMENT "cc -shared -fPIC -I shaderapi/include output_invert.c -o output_invert.so"
  VERBATIM)
add_custom_target(render_output_shaders DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/so/output_invert.so)
add_dependencies(render_picture_tests mirage mirage_base_shaders mirage_base_mi render_output_shaders)
mirage_target_warnings(render_picture_tests)
gtest_discover_tests(render_picture_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60)

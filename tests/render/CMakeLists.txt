# Rendered pictures: analytic checks and determinism, through the mirage program.
# Test shaders of the tracing tests, built by the shader author's plain command.
set(trace_shader_dir ${CMAKE_CURRENT_BINARY_DIR}/shaders)
add_custom_command(
  OUTPUT ${trace_shader_dir}/trace_shaders.so
  COMMAND ${CMAKE_COMMAND} -E make_directory ${trace_shader_dir}
  COMMAND ${CMAKE_C_COMPILER} -shared -fPIC -I ${PROJECT_SOURCE_DIR}/shaderapi/include
          ${CMAKE_CURRENT_SOURCE_DIR}/shaders/trace_shaders.c -o ${trace_shader_dir}/trace_shaders.so -lm
  DEPENDS shaders/trace_shaders.c ${PROJECT_SOURCE_DIR}/shaderapi/include/shader.h
  COMMENT "cc -shared -fPIC -I shaderapi/include trace_shaders.c -o trace_shaders.so"
  VERBATIM)
add_custom_target(trace_test_shaders DEPENDS ${trace_shader_dir}/trace_shaders.so)

add_executable(render_picture_tests render_analytic_test.cpp render_interrupt_test.cpp render_regression_test.cpp
               render_tracing_test.cpp render_sampling_test.cpp render_area_light_test.cpp ../test_support.cpp)
target_link_libraries(render_picture_tests PRIVATE mirage::parser mirage::dep::oiio GTest::gtest_main)
target_compile_definitions(render_picture_tests PRIVATE
  MIRAGE_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
  MIRAGE_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus"
  MIRAGE_BINARY="$<TARGET_FILE:mirage>"
  MIRAGE_TRACE_SHADER_DIR="${trace_shader_dir}")
add_dependencies(render_picture_tests mirage mirage_base_shaders mirage_base_mi trace_test_shaders)
mirage_target_warnings(render_picture_tests)
gtest_discover_tests(render_picture_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60)

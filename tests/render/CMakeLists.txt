# Rendered pictures: analytic checks and determinism, through the mirage program.
add_executable(render_picture_tests render_analytic_test.cpp render_interrupt_test.cpp render_regression_test.cpp
  render_camera_test.cpp render_command_test.cpp ../test_support.cpp)
target_link_libraries(render_picture_tests PRIVATE mirage::parser mirage::dep::oiio GTest::gtest_main)
target_compile_definitions(render_picture_tests PRIVATE
  MIRAGE_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
  MIRAGE_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus"
  MIRAGE_BINARY="$<TARGET_FILE:mirage>")
add_dependencies(render_picture_tests mirage mirage_base_shaders mirage_base_mi cli_test_shaders)
# A shader that crashes, for the exit-code tests (render_command_test.cpp), built like any
# mental ray shader: cc -shared -fPIC -I shaderapi/include.
set(cli_shader_dir ${CMAKE_CURRENT_BINARY_DIR}/cli_shaders)
add_custom_command(
  OUTPUT ${cli_shader_dir}/crash_shader.so
  COMMAND ${CMAKE_COMMAND} -E make_directory ${cli_shader_dir}
  COMMAND ${CMAKE_C_COMPILER} -shared -fPIC -I ${PROJECT_SOURCE_DIR}/shaderapi/include
          ${PROJECT_SOURCE_DIR}/tests/cli/crash_shader.c -o ${cli_shader_dir}/crash_shader.so
  DEPENDS ${PROJECT_SOURCE_DIR}/tests/cli/crash_shader.c ${PROJECT_SOURCE_DIR}/shaderapi/include/shader.h
  COMMENT "cc -shared -fPIC -I shaderapi/include crash_shader.c -o crash_shader.so"
  VERBATIM)
add_custom_target(cli_test_shaders DEPENDS ${cli_shader_dir}/crash_shader.so)
target_compile_definitions(render_picture_tests PRIVATE MIRAGE_CLI_SHADER_DIR="${cli_shader_dir}")
mirage_target_warnings(render_picture_tests)
gtest_discover_tests(render_picture_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60)

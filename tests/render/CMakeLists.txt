# Rendered pictures: analytic checks and determinism, through the mirage program.

# The test shaders these tests load, each built exactly as a shader author would:
# cc -shared -fPIC -I shaderapi/include source.c -o name.so (no link library).
set(render_test_shader_dir ${CMAKE_CURRENT_BINARY_DIR}/shaders)
set(render_test_shaders)
function(render_test_shader name source)
  set(out ${render_test_shader_dir}/${name}.so)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${render_test_shader_dir}
    COMMAND ${CMAKE_C_COMPILER} -shared -fPIC -I ${PROJECT_SOURCE_DIR}/shaderapi/include ${source} -o ${out} -lm
    DEPENDS ${source} ${PROJECT_SOURCE_DIR}/shaderapi/include/shader.h
    COMMENT "cc -shared -fPIC -I shaderapi/include ${name}.c -o ${name}.so"
    VERBATIM)
  set(render_test_shaders ${render_test_shaders} ${out} PARENT_SCOPE)
endfunction()
render_test_shader(trace_shaders ${CMAKE_CURRENT_SOURCE_DIR}/shaders/trace_shaders.c)
render_test_shader(crash_shader ${PROJECT_SOURCE_DIR}/tests/cli/crash_shader.c)
render_test_shader(output_invert ${CMAKE_CURRENT_SOURCE_DIR}/shaders/output_invert.c)
render_test_shader(fb_writer ${CMAKE_CURRENT_SOURCE_DIR}/shaders/fb_writer.c)
render_test_shader(footprint_probe ${CMAKE_CURRENT_SOURCE_DIR}/shaders/footprint_probe.c)
add_custom_target(render_test_shaders DEPENDS ${render_test_shaders})

add_executable(render_picture_tests
  render_analytic_test.cpp
  render_area_light_test.cpp
  render_camera_test.cpp
  render_colour_test.cpp
  render_command_test.cpp
  render_framebuffer_test.cpp
  render_geometry_test.cpp
  render_interrupt_test.cpp
  render_output_shader_test.cpp
  render_regression_test.cpp
  render_sampling_test.cpp
  render_shadow_modes_test.cpp
  render_shadow_prefetch_test.cpp
  render_texture_test.cpp
  render_tracing_test.cpp
  ../test_support.cpp)
target_link_libraries(render_picture_tests PRIVATE mirage::parser mirage::dep::oiio GTest::gtest_main)
target_compile_definitions(render_picture_tests PRIVATE
  MIRAGE_TESTS_DIR="${PROJECT_SOURCE_DIR}/tests"
  MIRAGE_CORPUS_DIR="${PROJECT_SOURCE_DIR}/../shared/corpus"
  MIRAGE_BINARY="$<TARGET_FILE:mirage>"
  # Every test shader is in one folder; each suite names it its own way.
  MIRAGE_TRACE_SHADER_DIR="${render_test_shader_dir}"
  MIRAGE_CLI_SHADER_DIR="${render_test_shader_dir}"
  MIRAGE_OUTPUT_SHADER_DIR="${render_test_shader_dir}"
  MIRAGE_FB_SHADER_DIR="${render_test_shader_dir}"
  MIRAGE_TEXTURE_SHADER_DIR="${render_test_shader_dir}")
add_dependencies(render_picture_tests mirage mirage_base_shaders mirage_base_mi render_test_shaders)
mirage_target_warnings(render_picture_tests)
gtest_discover_tests(render_picture_tests TEST_PREFIX "render." DISCOVERY_TIMEOUT 60)

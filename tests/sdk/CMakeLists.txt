# The shader SDK end to end: install this build to a scratch prefix, move it, build every
# sdk/examples library out of tree against it with find_package(mirage) and with pkg-config,
# render each example scene with the moved mirage and check its picture against hand-derived
# values (sdk_install_test.sh says each step, sdk_examples.sh holds the examples' checks). Needs
# the whole build (it installs it): run after building.
find_program(MIRAGE_OIIOTOOL oiiotool)
find_program(MIRAGE_PKG_CONFIG NAMES pkg-config pkgconf)
find_program(MIRAGE_MAKE NAMES make gmake)
foreach(tool MIRAGE_OIIOTOOL MIRAGE_PKG_CONFIG MIRAGE_MAKE)
  if(NOT ${tool})
    # The test still runs and fails, saying what is missing.
    message(WARNING "sdk test: ${tool} not found (scripts/install-deps.sh installs it)")
    set(${tool} "")
  endif()
endforeach()
add_test(NAME sdk.install_build_render
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk_install_test.sh
    --build-dir ${CMAKE_BINARY_DIR}
    --config $<CONFIG>
    --source-dir ${PROJECT_SOURCE_DIR}
    --cmake ${CMAKE_COMMAND}
    --generator "${CMAKE_GENERATOR}"
    --cc ${CMAKE_C_COMPILER}
    --cxx ${CMAKE_CXX_COMPILER}
    --oiiotool "${MIRAGE_OIIOTOOL}"
    --pkg-config "${MIRAGE_PKG_CONFIG}"
    --make "${MIRAGE_MAKE}")
set_tests_properties(sdk.install_build_render PROPERTIES LABELS sdk TIMEOUT 300)

# The displacement example's shader, called as a displacement shader through the shader bench
# (mirage does not render displacement yet; sdk/examples/wave_displace/README.md). Built by the
# plain shader author's command, as in tests/shaders.
set(wave_displace_dir ${CMAKE_CURRENT_BINARY_DIR}/so)
set(wave_displace_src ${PROJECT_SOURCE_DIR}/sdk/examples/wave_displace)
add_custom_command(
  OUTPUT ${wave_displace_dir}/wave_displace.so
  COMMAND ${CMAKE_COMMAND} -E make_directory ${wave_displace_dir}
  COMMAND ${CMAKE_C_COMPILER} -shared -fPIC -I ${PROJECT_SOURCE_DIR}/shaderapi/include
          ${wave_displace_src}/wave_displace.c -o ${wave_displace_dir}/wave_displace.so -lm
  DEPENDS ${wave_displace_src}/wave_displace.c ${PROJECT_SOURCE_DIR}/shaderapi/include/shader.h
  COMMENT "cc -shared -fPIC -I shaderapi/include wave_displace.c -o wave_displace.so"
  VERBATIM)
add_custom_target(sdk_wave_displace DEPENDS ${wave_displace_dir}/wave_displace.so)
add_executable(sdk_example_tests wave_displace_test.cpp)
target_link_libraries(sdk_example_tests PRIVATE mirage::shader_bench GTest::gtest_main)
mirage_shader_host(sdk_example_tests)
add_dependencies(sdk_example_tests sdk_wave_displace)
target_compile_definitions(sdk_example_tests PRIVATE
  MIRAGE_WAVE_DISPLACE_DIR="${wave_displace_dir}" MIRAGE_WAVE_DISPLACE_MI_DIR="${wave_displace_src}")
mirage_target_warnings(sdk_example_tests)
gtest_discover_tests(sdk_example_tests TEST_PREFIX "sdk." DISCOVERY_TIMEOUT 60)

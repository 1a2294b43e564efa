# Mental-ray-style shaders in C, each built by exactly the command a shader author runs:
#     cc -shared -fPIC -I shaderapi/include shader.c -o shader.so
# (no link library: the mi_* symbols come from the host at load time), then loaded and checked.
set(mr_shader_dir ${CMAKE_CURRENT_BINARY_DIR}/so)
set(mr_shader_outputs)
foreach(name mr_material mr_light mr_texture mr_lens mr1_lambert)
  add_custom_command(
    OUTPUT ${mr_shader_dir}/${name}.so
    COMMAND ${CMAKE_COMMAND} -E make_directory ${mr_shader_dir}
    COMMAND ${CMAKE_C_COMPILER} -shared -fPIC -I ${PROJECT_SOURCE_DIR}/shaderapi/include
            ${CMAKE_CURRENT_SOURCE_DIR}/${name}.c -o ${mr_shader_dir}/${name}.so
    DEPENDS ${name}.c ${PROJECT_SOURCE_DIR}/shaderapi/include/shader.h
            ${PROJECT_SOURCE_DIR}/shaderapi/include/mirage_abi.h
    COMMENT "cc -shared -fPIC -I shaderapi/include ${name}.c -o ${name}.so"
    VERBATIM)
  list(APPEND mr_shader_outputs ${mr_shader_dir}/${name}.so)
endforeach()
add_custom_target(mr_shaders DEPENDS ${mr_shader_outputs})

add_executable(mr_shader_tests mr_shaders_test.cpp)
target_link_libraries(mr_shader_tests PRIVATE mirage::shader_bench GTest::gtest_main)
mirage_shader_host(mr_shader_tests)
add_dependencies(mr_shader_tests mr_shaders)
target_compile_definitions(mr_shader_tests PRIVATE MIRAGE_MR_SHADER_DIR="${mr_shader_dir}")
mirage_target_warnings(mr_shader_tests)
gtest_discover_tests(mr_shader_tests TEST_PREFIX "mr." DISCOVERY_TIMEOUT 60)

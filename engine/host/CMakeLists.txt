# host/: the plugin host side of the shader ABI: parameter block layout and filling, and loading
# shader libraries and resolving shaders in them.
add_library(mirage_host STATIC param_layout.cpp shader_library.cpp)
add_library(mirage::host ALIAS mirage_host)
target_link_libraries(mirage_host PUBLIC mirage::scene mirage::shaderapi ${CMAKE_DL_LIBS})
mirage_target_warnings(mirage_host)

if(MIRAGE_BUILD_TESTS)
  add_executable(host_tests param_layout_test.cpp)
  # mirage::parser is defined after engine/ in the top-level CMakeLists; a link to a target that
  # appears later in the same project resolves at generation time.
  target_link_libraries(host_tests PRIVATE mirage::host mirage::parser GTest::gtest_main)
  mirage_target_warnings(host_tests)
  gtest_discover_tests(host_tests DISCOVERY_TIMEOUT 60)

  # Loading real shader libraries: the C test plugins in testdata/.
  add_subdirectory(testdata)
  add_executable(shader_library_tests shader_library_test.cpp)
  target_link_libraries(shader_library_tests PRIVATE mirage::host GTest::gtest_main)
  add_dependencies(shader_library_tests host_testplugin_t_ok host_testplugin_t_v3
    host_testplugin_t_undef host_testplugin_t_order_a host_testplugin_t_order_b)
  target_compile_definitions(shader_library_tests PRIVATE
    MIRAGE_TEST_PLUGIN_DIR="$<TARGET_FILE_DIR:host_testplugin_t_ok>"
    MIRAGE_TEST_ORDER_A_DIR="$<TARGET_FILE_DIR:host_testplugin_t_order_a>"
    MIRAGE_TEST_ORDER_B_DIR="$<TARGET_FILE_DIR:host_testplugin_t_order_b>"
    MIRAGE_TEST_PLUGIN_SUFFIX="${CMAKE_SHARED_MODULE_SUFFIX}")
  mirage_target_warnings(shader_library_tests)
  gtest_discover_tests(shader_library_tests DISCOVERY_TIMEOUT 60)
endif()

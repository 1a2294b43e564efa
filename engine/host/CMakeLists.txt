# host/: the plugin host side of the shader ABI: parameter blocks, loading shader libraries,
# the shader runtime (functions, connections, phenomena, lifecycle), the log, the fault guard.
# The exported mi_* functions are in api/ (an OBJECT library linked by mirage_shader_host()).
add_library(mirage_host STATIC
  param_layout.cpp shader_library.cpp
  thread_context.cpp host_log.cpp
  shader_runtime.cpp shader_eval.cpp shader_lifecycle.cpp shader_trace.cpp shader_trace_format.cpp)
add_library(mirage::host ALIAS mirage_host)
target_link_libraries(mirage_host PUBLIC mirage::scene mirage::texture mirage::shaderapi ${CMAKE_DL_LIBS} Threads::Threads)
mirage_target_warnings(mirage_host)

# shader_bench: calls shaders on a constructed state outside a render (tests, the test kit). The
# one host file that reads .mi text, so it is its own library on top of the parser.
add_library(mirage_shader_bench STATIC shader_bench.cpp)
add_library(mirage::shader_bench ALIAS mirage_shader_bench)
target_link_libraries(mirage_shader_bench PUBLIC mirage::host mirage::parser)
mirage_target_warnings(mirage_shader_bench)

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
add_subdirectory(api)

# Fault guard: catching crashes of shader plugins (fault_guard.h).
target_sources(mirage_host PRIVATE fault_guard.cpp)
if(MIRAGE_BUILD_TESTS)
  add_executable(fault_guard_tests fault_guard_test.cpp)
  target_link_libraries(fault_guard_tests PRIVATE mirage::host GTest::gtest_main)
  add_dependencies(fault_guard_tests host_testplugin_t_crash)
  target_compile_definitions(fault_guard_tests PRIVATE
    MIRAGE_TEST_PLUGIN_DIR="$<TARGET_FILE_DIR:host_testplugin_t_crash>"
    MIRAGE_TEST_PLUGIN_SUFFIX="${CMAKE_SHARED_MODULE_SUFFIX}")
  mirage_target_warnings(fault_guard_tests)
  gtest_discover_tests(fault_guard_tests DISCOVERY_TIMEOUT 60)
endif()

if(MIRAGE_BUILD_TESTS)
  # The runtime end to end with the C shaders of testdata/t_graph.c (a real shared library).
  add_executable(shader_runtime_tests shader_runtime_test.cpp)
  target_link_libraries(shader_runtime_tests PRIVATE mirage::shader_bench GTest::gtest_main)
  mirage_shader_host(shader_runtime_tests)
  add_dependencies(shader_runtime_tests host_testplugin_t_graph)
  target_compile_definitions(shader_runtime_tests PRIVATE
    MIRAGE_TEST_PLUGIN_DIR="$<TARGET_FILE_DIR:host_testplugin_t_graph>")
  mirage_target_warnings(shader_runtime_tests)
  gtest_discover_tests(shader_runtime_tests DISCOVERY_TIMEOUT 60)
endif()

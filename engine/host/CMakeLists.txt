# host/: the plugin host side of the shader ABI: parameter block layout and filling.
add_library(mirage_host STATIC param_layout.cpp)
add_library(mirage::host ALIAS mirage_host)
target_link_libraries(mirage_host PUBLIC mirage::scene)
mirage_target_warnings(mirage_host)

if(MIRAGE_BUILD_TESTS)
  add_executable(host_tests param_layout_test.cpp)
  # mirage::parser is defined after engine/ in the top-level CMakeLists; a link to a target that
  # appears later in the same project resolves at generation time.
  target_link_libraries(host_tests PRIVATE mirage::host mirage::parser GTest::gtest_main)
  mirage_target_warnings(host_tests)
  gtest_discover_tests(host_tests DISCOVERY_TIMEOUT 60)
endif()

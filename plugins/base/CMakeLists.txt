# base.mi: mirage's declarations of the base shader library (base.so, the mib_* shaders).
# It is copied next to the binaries as <build>/share/mirage/include/base.mi, the folder
# mirage searches last for $include, so `$include <base.mi>` works without -I flags.
set(MIRAGE_BASE_MI_SRC ${CMAKE_CURRENT_SOURCE_DIR}/base.mi)
set(MIRAGE_BASE_MI_OUT ${CMAKE_BINARY_DIR}/share/mirage/include/base.mi)

add_custom_command(
  OUTPUT ${MIRAGE_BASE_MI_OUT}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/mirage/include
  COMMAND ${CMAKE_COMMAND} -E copy ${MIRAGE_BASE_MI_SRC} ${MIRAGE_BASE_MI_OUT}
  DEPENDS ${MIRAGE_BASE_MI_SRC}
  COMMENT "Copying base.mi to share/mirage/include"
  VERBATIM)
add_custom_target(mirage_base_mi ALL DEPENDS ${MIRAGE_BASE_MI_OUT})

install(FILES ${MIRAGE_BASE_MI_SRC} DESTINATION share/mirage/include)

if(MIRAGE_BUILD_TESTS)
  # base.mi is found through the default include folder and used for the type checks.
  add_test(NAME base_mi_include
           COMMAND $<TARGET_FILE:mirage> --parse-only ${CMAKE_CURRENT_SOURCE_DIR}/base_mi_include_test.mi)
  # A wrongly typed mib_illum_lambert parameter must be rejected.
  add_test(NAME base_mi_type_error
           COMMAND $<TARGET_FILE:mirage> --parse-only ${CMAKE_CURRENT_SOURCE_DIR}/base_mi_type_error_test.mi)
  set_tests_properties(base_mi_type_error PROPERTIES WILL_FAIL TRUE)
  # ... and for the right reason: the declared type of "diffuse", not some other error.
  add_test(NAME base_mi_type_error_message
           COMMAND $<TARGET_FILE:mirage> --parse-only ${CMAKE_CURRENT_SOURCE_DIR}/base_mi_type_error_test.mi)
  set_tests_properties(base_mi_type_error_message PROPERTIES
    PASS_REGULAR_EXPRESSION "\"diffuse\" is declared color.*\\[type-mismatch\\]")
endif()

# base.so: mirage's implementation of the mib_* shaders, one source file per family in src/
# (each file's head comment documents its shaders), built against shaderapi/ only, exactly as an
# outside author would build a library: C99, hidden visibility except the DLLEXPORT entry points,
# mi_* left undefined until the host loads it. It lands in <build>/lib/mirage/shaders, the folder
# mirage searches last for `link`, so `link "base.so"` needs no flags.
file(GLOB MIRAGE_BASE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(mirage_base_shaders MODULE ${MIRAGE_BASE_SOURCES})
target_link_libraries(mirage_base_shaders PRIVATE mirage::shaderapi)
set_target_properties(mirage_base_shaders PROPERTIES
  OUTPUT_NAME base PREFIX ""
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/mirage/shaders)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(mirage_base_shaders PRIVATE -Wall -Wextra -Werror -Wshadow)
endif()
if(UNIX)
  target_link_libraries(mirage_base_shaders PRIVATE m)
endif()
add_dependencies(mirage_base_shaders mirage_base_mi)
install(TARGETS mirage_base_shaders LIBRARY DESTINATION lib/mirage/shaders)

if(MIRAGE_BUILD_TESTS)
  # One test file per family: each shader called through the host on a constructed state
  # (engine/host/shader_bench.h) and compared with the numbers its definition gives.
  file(GLOB MIRAGE_BASE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.cpp)
  # These use the C shader test kit (mirage_testkit.h), which holds its own host: they are a
  # separate program that links libmirage_testkit.so and no host of its own.
  set(MIRAGE_BASE_KIT_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/color_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/tests/texproc_test.cpp)
  list(REMOVE_ITEM MIRAGE_BASE_TESTS ${MIRAGE_BASE_KIT_TESTS})
  add_executable(base_shader_kit_tests ${MIRAGE_BASE_KIT_TESTS})
  target_link_libraries(base_shader_kit_tests PRIVATE mirage::testkit GTest::gtest_main)
  mirage_target_warnings(base_shader_kit_tests)
  add_dependencies(base_shader_kit_tests mirage_base_shaders)
  gtest_discover_tests(base_shader_kit_tests TEST_PREFIX "base." DISCOVERY_TIMEOUT 60)
  if(MIRAGE_BASE_TESTS)
    add_executable(base_shader_tests ${MIRAGE_BASE_TESTS})
    target_link_libraries(base_shader_tests PRIVATE mirage::shader_bench mirage::dep::oiio GTest::gtest_main)
    mirage_shader_host(base_shader_tests)
    mirage_target_warnings(base_shader_tests)
    add_dependencies(base_shader_tests mirage_base_shaders)
    gtest_discover_tests(base_shader_tests TEST_PREFIX "base." DISCOVERY_TIMEOUT 60)
  endif()
endif()

# shaderapi/: the shader C ABI. shader.h (and mirage_abi.h) are the specification; plugins see
# nothing but this directory. Header-only: an INTERFACE library carrying the include path.
add_library(mirage_shaderapi INTERFACE)
add_library(mirage::shaderapi ALIAS mirage_shaderapi)
target_include_directories(mirage_shaderapi INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

if(MIRAGE_BUILD_TESTS)
  # The header must be valid strict C99: compile a translation unit that uses it with -Werror.
  # Linked into the layout test so the C compiler's layout can be compared with C++'s.
  add_library(mirage_shaderapi_c_check STATIC tests/compile_as_c.c)
  target_link_libraries(mirage_shaderapi_c_check PUBLIC mirage::shaderapi)
  set_target_properties(mirage_shaderapi_c_check PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(mirage_shaderapi_c_check PRIVATE
      -std=c99 -Wall -Wextra -pedantic -Werror -Wshadow -Wconversion)
  endif()
  if(UNIX)
    target_link_libraries(mirage_shaderapi_c_check PUBLIC m)
  endif()

  # Pins sizeof/offsetof of every public struct, every enum value and the macro semantics.
  add_executable(shaderapi_abi_tests tests/abi_layout_test.cpp)
  target_link_libraries(shaderapi_abi_tests PRIVATE mirage::shaderapi mirage_shaderapi_c_check
    GTest::gtest_main)
  mirage_target_warnings(shaderapi_abi_tests)
  gtest_discover_tests(shaderapi_abi_tests TEST_PREFIX "shaderapi." DISCOVERY_TIMEOUT 60)

  # A mental-ray-style shader source must build into a shared object with no link library
  # (mi_* stay undefined until the host loads it): exactly the documented command line.
  add_test(NAME shaderapi.example_shader_builds
    COMMAND ${CMAKE_C_COMPILER} -shared -fPIC -I ${CMAKE_CURRENT_SOURCE_DIR}/include
            ${CMAKE_CURRENT_SOURCE_DIR}/tests/example_shader.c
            -o ${CMAKE_CURRENT_BINARY_DIR}/example_shader.so)
  # The same source is also warning-free under strict C99.
  add_test(NAME shaderapi.example_shader_builds_strict
    COMMAND ${CMAKE_C_COMPILER} -std=c99 -Wall -Wextra -pedantic -Werror -shared -fPIC
            -I ${CMAKE_CURRENT_SOURCE_DIR}/include
            ${CMAKE_CURRENT_SOURCE_DIR}/tests/example_shader.c
            -o ${CMAKE_CURRENT_BINARY_DIR}/example_shader_strict.so)
endif()

# The API reference: Doxygen over include/, read through doc/doxygen_filter.sed (the headers use
# plain C comments). `cmake --build build --target docs` writes build/docs/api/{html,xml}; any
# Doxygen warning fails it.
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(MIRAGE_DOCS_OUTPUT_DIR ${PROJECT_BINARY_DIR}/docs/api)
  set(MIRAGE_SHADERAPI_INCLUDE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/include)
  set(MIRAGE_DOXYGEN_FILTER ${CMAKE_CURRENT_SOURCE_DIR}/doc/doxygen_filter.sed)
  configure_file(doc/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
  # A fresh tree each time: pages of removed declarations must not linger.
  add_custom_target(docs
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${MIRAGE_DOCS_OUTPUT_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${MIRAGE_DOCS_OUTPUT_DIR}
    COMMAND ${DOXYGEN_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "Doxygen: the shader API reference in ${MIRAGE_DOCS_OUTPUT_DIR}"
    VERBATIM)
  if(MIRAGE_BUILD_TESTS)
    add_test(NAME docs.api_reference
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/doc/api_reference_test.sh
              --cmake ${CMAKE_COMMAND} --build-dir ${PROJECT_BINARY_DIR} --output-dir ${MIRAGE_DOCS_OUTPUT_DIR})
    set_tests_properties(docs.api_reference PROPERTIES LABELS "docs;sdk" TIMEOUT 120 RUN_SERIAL ON)
  endif()
else()
  message(STATUS "doxygen not found (scripts/install-deps.sh installs it): no docs target")
endif()

# colour/: colour management through OpenColorIO, the only folder that includes its headers. The
# config, its working space and cached CPU transforms (colour_config.h); mirage's own config
# (config.ocio), copied beside the build's binaries as <build>/share/mirage/ocio/config.ocio
# (where an installed mirage has it too) and compiled in for when that file is missing.
set(MIRAGE_OCIO_CONFIG_SRC ${CMAKE_CURRENT_SOURCE_DIR}/config.ocio)
configure_file(${MIRAGE_OCIO_CONFIG_SRC} ${CMAKE_BINARY_DIR}/share/mirage/ocio/config.ocio COPYONLY)
file(READ ${MIRAGE_OCIO_CONFIG_SRC} MIRAGE_OCIO_CONFIG_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/builtin_config.cpp
  CONTENT "// Generated from engine/colour/config.ocio by CMake: mirage's own OpenColorIO config.\nnamespace mirage {\nextern const char* const kMirageBuiltinOcioConfig;\nconst char* const kMirageBuiltinOcioConfig = R\"ocio(@MIRAGE_OCIO_CONFIG_TEXT@)ocio\";\n}  // namespace mirage\n"
  @ONLY)
install(FILES ${MIRAGE_OCIO_CONFIG_SRC} DESTINATION share/mirage/ocio)

add_library(mirage_colour STATIC colour_config.cpp colour_profile.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_config.cpp)
add_library(mirage::colour ALIAS mirage_colour)
target_link_libraries(mirage_colour PUBLIC mirage::scene PRIVATE mirage::dep::ocio)
mirage_target_warnings(mirage_colour)

if(MIRAGE_BUILD_TESTS)
  add_executable(colour_tests colour_config_test.cpp)
  target_compile_definitions(colour_tests PRIVATE MIRAGE_OCIO_CONFIG_SRC="${MIRAGE_OCIO_CONFIG_SRC}")
  target_link_libraries(colour_tests PRIVATE mirage::colour mirage::dep::ocio GTest::gtest_main)
  mirage_target_warnings(colour_tests)
  gtest_discover_tests(colour_tests TEST_PREFIX "colour." DISCOVERY_TIMEOUT 60)
endif()

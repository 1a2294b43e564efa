# testkit/: the shader test kit. libmirage_testkit.so (a C API over ShaderBench for unit tests of
# shaders, mirage_testkit.h) and the standard test scene of mirage-shadertest (scene/).

# libmirage_testkit.so links the host and the reader whole, so their static libraries are
# position independent. -fno-semantic-interposition keeps calls inside them direct and
# inlinable, as in the executables (the library exports only mi_* and mtk_*, nothing interposes).
set(MIRAGE_TESTKIT_ENGINE_LIBS mirage_core mirage_scene mirage_parser mirage_host mirage_shader_bench
    mirage_texture mirage_colour mirage_build_info mirage_shader_api)
set_target_properties(${MIRAGE_TESTKIT_ENGINE_LIBS} PROPERTIES POSITION_INDEPENDENT_CODE ON)
foreach(lib ${MIRAGE_TESTKIT_ENGINE_LIBS})
  target_compile_options(${lib} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-semantic-interposition>)
endforeach()

# libmirage_testkit.so: mirage_testkit.h over ShaderBench, with the host's mi_* functions inside.
# The version script exports exactly the mi_* list the mirage program exports to plugins
# (engine/host/api/exported_symbols.list) plus mtk_*; everything of the engine stays local, so a
# test program sees nothing but the C API.
file(STRINGS ${MIRAGE_EXPORTS_LIST} mirage_export_lines REGEX "^[ ]*[A-Za-z_][A-Za-z0-9_]*;")
set(mirage_testkit_map "{\n  global:\n")
foreach(line ${mirage_export_lines})
  string(STRIP "${line}" line)
  string(APPEND mirage_testkit_map "    ${line}\n")
endforeach()
string(APPEND mirage_testkit_map "    mtk_*;\n  local:\n    *;\n};\n")
set(MIRAGE_TESTKIT_MAP ${CMAKE_CURRENT_BINARY_DIR}/mirage_testkit.map)
file(CONFIGURE OUTPUT ${MIRAGE_TESTKIT_MAP} CONTENT "${mirage_testkit_map}" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MIRAGE_EXPORTS_LIST})

add_library(mirage_testkit SHARED mirage_testkit.cpp $<TARGET_OBJECTS:mirage_shader_api>)
add_library(mirage::testkit ALIAS mirage_testkit)
target_link_libraries(mirage_testkit PRIVATE mirage::shader_bench mirage::host mirage::build_info)
target_include_directories(mirage_testkit PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/shaderapi/include>
  $<INSTALL_INTERFACE:include/mirage>)
target_link_options(mirage_testkit PRIVATE "LINKER:--version-script=${MIRAGE_TESTKIT_MAP}" "LINKER:--no-undefined")
set_property(TARGET mirage_testkit APPEND PROPERTY LINK_DEPENDS ${MIRAGE_TESTKIT_MAP})
set_target_properties(mirage_testkit PROPERTIES EXPORT_NAME testkit OUTPUT_NAME mirage_testkit
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
mirage_target_warnings(mirage_testkit)
install(TARGETS mirage_testkit EXPORT mirageTargets LIBRARY DESTINATION lib)
install(FILES include/mirage_testkit.h DESTINATION include/mirage)
configure_file(mirage-testkit.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mirage-testkit.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mirage-testkit.pc DESTINATION lib/pkgconfig)

# The standard scene of mirage-shadertest (apps/mirage-shadertest), beside the binaries as in
# an installation: <build>/share/mirage/testkit.
set(MIRAGE_TESTKIT_SCENE_OUT ${CMAKE_BINARY_DIR}/share/mirage/testkit)
file(GLOB MIRAGE_TESTKIT_SCENE_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scene/*.mi)
set(testkit_scene_outputs)
foreach(f ${MIRAGE_TESTKIT_SCENE_FILES})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${MIRAGE_TESTKIT_SCENE_OUT}/${n}
    COMMAND ${CMAKE_COMMAND} -E copy ${f} ${MIRAGE_TESTKIT_SCENE_OUT}/${n} DEPENDS ${f} VERBATIM)
  list(APPEND testkit_scene_outputs ${MIRAGE_TESTKIT_SCENE_OUT}/${n})
endforeach()
add_custom_target(mirage_testkit_scene ALL DEPENDS ${testkit_scene_outputs})
install(FILES ${MIRAGE_TESTKIT_SCENE_FILES} DESTINATION share/mirage/testkit)

if(MIRAGE_BUILD_TESTS)
  # A C99 program using the kit as an outside author would: only mirage_testkit.h and shader.h.
  add_executable(testkit_c_test tests/testkit_c_test.c)
  target_link_libraries(testkit_c_test PRIVATE mirage::testkit)
  set_target_properties(testkit_c_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(testkit_c_test PRIVATE -Wall -Wextra -Werror -pedantic)
  endif()
  add_dependencies(testkit_c_test mirage_base_shaders mirage_base_mi)
  add_test(NAME testkit.c_program COMMAND testkit_c_test)
endif()

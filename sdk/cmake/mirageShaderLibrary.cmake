# mirage_add_shader_library(<name>
#                           SOURCES <file.c|file.cpp> ...
#                           [DECLARATIONS <file.mi> ...]
#                           [NO_INSTALL])
#
# Builds one shader library: a MODULE library <name>.so (no "lib" prefix, as `link "<name>.so"`
# expects) compiled against mirage::shader, and linked against nothing of mirage. In the build
# tree it is written to <build>/lib/mirage/shaders/<name>.so and its declaration files are copied
# to <build>/share/mirage/include/, the same layout as an installed mirage, so that
#     mirage -L <build>/lib/mirage/shaders -I <build>/share/mirage/include scene.mi
# renders with the fresh build. Unless NO_INSTALL is given, `cmake --install` puts the library in
# <install prefix>/lib/mirage/shaders and the declarations in <install prefix>/share/mirage/include:
# installed into mirage's own prefix (mirage_PREFIX), mirage finds both with no flags; anywhere
# else, point -L/-I (or MI_LIBRARY_PATH/MI_RAY_INCPATH) at those folders.
#
# <name> is also the CMake target's name; add include folders, definitions or link libraries to
# it as to any target.
include_guard(GLOBAL)

function(mirage_add_shader_library name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NO_INSTALL" "" "SOURCES;DECLARATIONS")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "mirage_add_shader_library(${name}): unknown arguments ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "mirage_add_shader_library(${name}): SOURCES is required")
  endif()

  add_library(${name} MODULE ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE mirage::shader)
  set_target_properties(${name} PROPERTIES
    PREFIX ""
    SUFFIX ".so"
    OUTPUT_NAME ${name}
    POSITION_INDEPENDENT_CODE ON
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib/mirage/shaders")

  set(copies)
  foreach(decl IN LISTS arg_DECLARATIONS)
    get_filename_component(decl_abs "${decl}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    get_filename_component(decl_name "${decl}" NAME)
    set(out "${CMAKE_BINARY_DIR}/share/mirage/include/${decl_name}")
    add_custom_command(
      OUTPUT "${out}"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${CMAKE_BINARY_DIR}/share/mirage/include"
      COMMAND ${CMAKE_COMMAND} -E copy "${decl_abs}" "${out}"
      DEPENDS "${decl_abs}"
      COMMENT "Copying ${decl_name} to share/mirage/include"
      VERBATIM)
    list(APPEND copies "${out}")
    if(NOT arg_NO_INSTALL)
      install(FILES "${decl_abs}" DESTINATION share/mirage/include)
    endif()
  endforeach()
  if(copies)
    add_custom_target(${name}_declarations ALL DEPENDS ${copies})
    add_dependencies(${name} ${name}_declarations)
  endif()

  if(NOT arg_NO_INSTALL)
    install(TARGETS ${name} LIBRARY DESTINATION lib/mirage/shaders)
  endif()
endfunction()

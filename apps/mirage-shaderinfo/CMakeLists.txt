# mirage-shaderinfo: lists what a shader library and its declarations provide and checks them
# against each other. It loads the library like mirage does, so it exports the host's mi_*
# functions to it (mirage_shader_host).
add_executable(mirage-shaderinfo main.cpp shader_info.cpp shader_info_format.cpp elf_exports.cpp)
target_link_libraries(mirage-shaderinfo PRIVATE mirage::parser mirage::host mirage::build_info CLI11::CLI11)
mirage_shader_host(mirage-shaderinfo)
mirage_target_warnings(mirage-shaderinfo)
install(TARGETS mirage-shaderinfo RUNTIME DESTINATION bin)

if(MIRAGE_BUILD_TESTS)
  # Two libraries broken on purpose (testdata/*.c with their declarations): a declared shader
  # without its symbol, a wrong _version. Built like any shader library, into the test folder.
  set(shaderinfo_test_dir ${CMAKE_CURRENT_BINARY_DIR}/testlibs)
  foreach(name broken_missing broken_version)
    add_library(shaderinfo_${name} MODULE testdata/${name}.c)
    target_link_libraries(shaderinfo_${name} PRIVATE mirage::shaderapi)
    set_target_properties(shaderinfo_${name} PROPERTIES OUTPUT_NAME ${name} PREFIX ""
      C_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${shaderinfo_test_dir})
    add_dependencies(mirage-shaderinfo shaderinfo_${name})
  endforeach()

  # Golden text and JSON (testdata/*.txt, *.json; MIRAGE_UPDATE_GOLDEN=1 rewrites them). Paths
  # are given relative to the working folder, so the output names no absolute path.
  set(td ${CMAKE_CURRENT_SOURCE_DIR}/testdata)
  foreach(format text json)
    set(flag "")
    set(ext txt)
    if(format STREQUAL "json")
      set(flag --json)
      set(ext json)
    endif()
    # base.so: its declaration is found by the layout rule (share/mirage/include/base.mi). Exit
    # code 1: base.mi declares the mib_geo_* geometry shaders and mib_lightmap_write, which
    # base.so does not implement (yet); the golden text lists them.
    mirage_golden_output_test(NAME shaderinfo.base.${format} EXPECTED ${td}/base.${ext} EXIT_CODE 1
      WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
      COMMAND $<TARGET_FILE:mirage-shaderinfo> ${flag} lib/mirage/shaders/base.so)
    foreach(name broken_missing broken_version)
      mirage_golden_output_test(NAME shaderinfo.${name}.${format} EXPECTED ${td}/${name}.${ext} EXIT_CODE 1
        WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
        REPLACE ${shaderinfo_test_dir} testlibs
        COMMAND $<TARGET_FILE:mirage-shaderinfo> ${flag} ${shaderinfo_test_dir}/${name}.so testdata/${name}.mi)
    endforeach()
  endforeach()
  # Exit code 2: an unreadable library; no declaration file found.
  add_test(NAME shaderinfo.unreadable COMMAND mirage-shaderinfo ${td}/broken_missing.mi ${td}/broken_missing.mi)
  set_tests_properties(shaderinfo.unreadable PROPERTIES PASS_REGULAR_EXPRESSION "is not a 64-bit little-endian ELF file")
  # ... with exit code 2 and nothing on stdout.
  mirage_golden_output_test(NAME shaderinfo.unreadable.exit EXPECTED ${td}/empty.txt EXIT_CODE 2
    COMMAND $<TARGET_FILE:mirage-shaderinfo> ${td}/broken_missing.mi)
  mirage_golden_output_test(NAME shaderinfo.no_declarations.exit EXPECTED ${td}/empty.txt EXIT_CODE 2
    COMMAND $<TARGET_FILE:mirage-shaderinfo> ${shaderinfo_test_dir}/broken_missing.so)
  add_test(NAME shaderinfo.no_declarations COMMAND mirage-shaderinfo ${shaderinfo_test_dir}/broken_missing.so)
  set_tests_properties(shaderinfo.no_declarations PROPERTIES PASS_REGULAR_EXPRESSION "no declaration file for")
endif()

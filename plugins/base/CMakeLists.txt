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

# Golden-output tests of a command's stdout (OpenImageIO style: the expected text is committed
# beside the test; MIRAGE_UPDATE_GOLDEN=1 in the environment rewrites it, a human reviews the diff).
#
#   mirage_golden_output_test(NAME <test> EXPECTED <file> [EXIT_CODE <n>] [WORKING_DIRECTORY <dir>]
#                             [REPLACE <text> <with> ...] COMMAND <program> <args...>)
#
# The test runs the command, replaces each REPLACE text in its stdout (absolute folders, so golden
# files name none), and compares the result with EXPECTED line for line; it also checks the exit
# code (default 0). The script mode below is what the test runs.
set(MIRAGE_GOLDEN_SCRIPT ${CMAKE_CURRENT_LIST_FILE})

function(mirage_golden_output_test)
  cmake_parse_arguments(G "" "NAME;EXPECTED;EXIT_CODE;WORKING_DIRECTORY" "REPLACE;COMMAND" ${ARGN})
  if(NOT DEFINED G_EXIT_CODE)
    set(G_EXIT_CODE 0)
  endif()
  if(NOT G_WORKING_DIRECTORY)
    set(G_WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endif()
  # Lists travel to the script joined by '|' (a ';' would split the -D argument).
  string(REPLACE ";" "|" cmd "${G_COMMAND}")
  string(REPLACE ";" "|" rep "${G_REPLACE}")
  add_test(NAME ${G_NAME}
           COMMAND ${CMAKE_COMMAND} "-DCMD=${cmd}" "-DREPLACE=${rep}" -DEXPECTED=${G_EXPECTED}
                   -DEXIT_CODE=${G_EXIT_CODE} -DWORKDIR=${G_WORKING_DIRECTORY} -P ${MIRAGE_GOLDEN_SCRIPT})
endfunction()

if(CMAKE_SCRIPT_MODE_FILE AND DEFINED CMD)
  string(REPLACE "|" ";" CMD "${CMD}")
  string(REPLACE "|" ";" REPLACE "${REPLACE}")
  execute_process(COMMAND ${CMD} WORKING_DIRECTORY ${WORKDIR}
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  list(LENGTH REPLACE n)
  set(i 0)
  while(i LESS n)
    list(GET REPLACE ${i} from)
    math(EXPR j "${i} + 1")
    list(GET REPLACE ${j} to)
    string(REPLACE "${from}" "${to}" out "${out}")
    math(EXPR i "${i} + 2")
  endwhile()
  if(DEFINED ENV{MIRAGE_UPDATE_GOLDEN})
    file(WRITE ${EXPECTED} "${out}")
    message(STATUS "updated ${EXPECTED}")
  endif()
  if(NOT rc STREQUAL EXIT_CODE)
    message(FATAL_ERROR "exit code ${rc}, expected ${EXIT_CODE}\nstdout:\n${out}\nstderr:\n${err}")
  endif()
  file(READ ${EXPECTED} expected)
  if(NOT out STREQUAL expected)
    get_filename_component(base ${EXPECTED} NAME)
    file(WRITE ${WORKDIR}/${base}.actual "${out}")
    execute_process(COMMAND diff -u ${EXPECTED} ${WORKDIR}/${base}.actual OUTPUT_VARIABLE d)
    message(FATAL_ERROR "stdout differs from ${EXPECTED} (actual: ${WORKDIR}/${base}.actual):\n${d}\nstderr:\n${err}")
  endif()
endif()

# The shader SDK end to end: install this build to a scratch prefix, move it, build
# sdk/examples/constant_material out of tree against it with find_package(mirage) and with
# pkg-config, render the example scene with the moved mirage and check the picture's colour
# (sdk_install_test.sh says each step). Needs the whole build (it installs it): run after building.
find_program(MIRAGE_OIIOTOOL oiiotool)
find_program(MIRAGE_PKG_CONFIG NAMES pkg-config pkgconf)
find_program(MIRAGE_MAKE NAMES make gmake)
foreach(tool MIRAGE_OIIOTOOL MIRAGE_PKG_CONFIG MIRAGE_MAKE)
  if(NOT ${tool})
    # The test still runs and fails, saying what is missing.
    message(WARNING "sdk test: ${tool} not found (scripts/install-deps.sh installs it)")
    set(${tool} "")
  endif()
endforeach()
add_test(NAME sdk.install_build_render
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk_install_test.sh
    --build-dir ${CMAKE_BINARY_DIR}
    --config $<CONFIG>
    --source-dir ${PROJECT_SOURCE_DIR}
    --cmake ${CMAKE_COMMAND}
    --generator "${CMAKE_GENERATOR}"
    --cc ${CMAKE_C_COMPILER}
    --oiiotool "${MIRAGE_OIIOTOOL}"
    --pkg-config "${MIRAGE_PKG_CONFIG}"
    --make "${MIRAGE_MAKE}")
set_tests_properties(sdk.install_build_render PROPERTIES LABELS sdk TIMEOUT 180)

# mirage --debug-pixel: the printed ray tree of one pixel against a golden file
# (MIRAGE_UPDATE_GOLDEN=1 ctest -R debug_pixel rewrites it; review the diff).
mirage_golden_output_test(NAME debug_pixel.mirror_lambert
  EXPECTED ${CMAKE_CURRENT_SOURCE_DIR}/mirror_lambert.expected
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMAND $<TARGET_FILE:mirage> mirror_lambert.mi -v 2 --debug-pixel 4 4)
# Usage errors: a pixel outside the image, and -o (nothing is written).
add_test(NAME debug_pixel.outside COMMAND $<TARGET_FILE:mirage> mirror_lambert.mi --debug-pixel 8 0
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(debug_pixel.outside PROPERTIES
  PASS_REGULAR_EXPRESSION "--debug-pixel 8 0 lies outside the 8x8 image")
add_test(NAME debug_pixel.with_output COMMAND $<TARGET_FILE:mirage> mirror_lambert.mi -o x.exr --debug-pixel 1 1
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(debug_pixel.with_output PROPERTIES
  PASS_REGULAR_EXPRESSION "--debug-pixel renders one pixel and writes no image")

# parser/: the .mi reader (both dialects) into the scene database. Knows nothing of rendering.
add_library(mirage_parser STATIC
  lexer.cpp fast_scan.cpp token_stream.cpp reader.cpp bind.cpp
  parse_common.cpp parse_declare.cpp parse_camera.cpp parse_elements.cpp parse_object.cpp parse_freeform.cpp)
add_library(mirage::parser ALIAS mirage_parser)
target_link_libraries(mirage_parser PUBLIC mirage::scene)
mirage_target_warnings(mirage_parser)

if(MIRAGE_BUILD_TESTS)
  add_executable(parser_tests lexer_test.cpp reader_test.cpp)
  target_link_libraries(parser_tests PRIVATE mirage::parser GTest::gtest_main)
  mirage_target_warnings(parser_tests)
  gtest_discover_tests(parser_tests DISCOVERY_TIMEOUT 60)
endif()

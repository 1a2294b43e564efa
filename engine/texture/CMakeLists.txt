# texture/: the texture system. Image files through OpenImageIO's TextureSystem, inline pixel
# textures, the colour decision, the search path and .tx conversion. Knows the scene's Texture
# elements and nothing of shaders or MI syntax; the mi_lookup_* functions that use it are in
# engine/host/api/api_textures.cpp.
add_library(mirage_texture STATIC
  texture_colour.cpp texture_pixels.cpp texture_search.cpp texture_maketx.cpp texture_store.cpp)
add_library(mirage::texture ALIAS mirage_texture)
target_link_libraries(mirage_texture PUBLIC mirage::scene mirage::colour PRIVATE mirage::dep::oiio)
mirage_target_warnings(mirage_texture)

if(MIRAGE_BUILD_TESTS)
  file(GLOB texture_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  add_executable(texture_tests ${texture_test_sources})
  target_link_libraries(texture_tests PRIVATE mirage::texture mirage::dep::oiio GTest::gtest_main)
  mirage_target_warnings(texture_tests)
  gtest_discover_tests(texture_tests TEST_PREFIX "texture." DISCOVERY_TIMEOUT 60)
endif()

# render/: the ray tracer: Embree geometry, camera rays, images and the render loop.
add_library(mirage_render STATIC
  camera_model.cpp
  displacement_shading.cpp
  embree_scene.cpp
  framebuffers.cpp
  image.cpp
  pixel_filter.cpp
  pixel_sampler.cpp
  renderer.cpp
  shadow_prefetch.cpp
  tracer.cpp
)
add_library(mirage::render ALIAS mirage_render)
target_link_libraries(mirage_render PUBLIC mirage::scene mirage::refine mirage::colour mirage::host mirage::dep::embree mirage::dep::oiio mirage::dep::tbb mirage::build_info)
mirage_target_warnings(mirage_render)

if(MIRAGE_BUILD_TESTS)
  file(GLOB render_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  add_executable(render_tests ${render_test_sources})
  # mirage::parser is defined after engine/ in the top-level CMakeLists (resolved at generation).
  target_link_libraries(render_tests PRIVATE mirage::render mirage::parser GTest::gtest_main)
  mirage_target_warnings(render_tests)
  gtest_discover_tests(render_tests DISCOVERY_TIMEOUT 60)
endif()

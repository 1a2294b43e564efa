# mirage-shadertest: one shader on the standard test scene (testkit/scene), rendered by the
# mirage program beside it.
add_executable(mirage-shadertest main.cpp test_scene.cpp)
target_link_libraries(mirage-shadertest PRIVATE mirage::parser mirage::build_info CLI11::CLI11)
mirage_target_warnings(mirage-shadertest)
add_dependencies(mirage-shadertest mirage mirage_testkit_scene)
install(TARGETS mirage-shadertest RUNTIME DESTINATION bin)

if(MIRAGE_BUILD_TESTS)
  # mib_illum_phong on the standard scene against testdata/phong.exr, with the metric of the
  # regression scenes (tests/render/README.md): a pixel fails beyond 0.01 in a channel, at most
  # 0.5 % may fail, none beyond 0.1 (idiff). MIRAGE_UPDATE_REFERENCES=1 rewrites the reference.
  set(ref ${CMAKE_CURRENT_SOURCE_DIR}/testdata/phong.exr)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/phong.exr)
  add_test(NAME shadertest.phong_reference
    COMMAND sh -c "\"$0\" mib_illum_phong --param 'diffuse=0.7 0.25 0.1' --param 'specular=0.6 0.6 0.6' \
--param 'exponent=40' --param 'ambient=0.7 0.25 0.1' --param 'ambience=0.05 0.05 0.05' \
--resolution 96 72 --threads 2 -o \"$1\" && \
if [ -n \"$MIRAGE_UPDATE_REFERENCES\" ]; then cp \"$1\" \"$2\"; fi && \
idiff -fail 0.01 -failpercent 0.5 -hardfail 0.1 \"$1\" \"$2\""
      $<TARGET_FILE:mirage-shadertest> ${out} ${ref})
  # The scene it writes: the shader, its parameters and the rig's lights in the material.
  add_test(NAME shadertest.print_scene
    COMMAND mirage-shadertest mib_illum_phong --param "diffuse=0.7 0.25 0.1" --print-scene)
  set_tests_properties(shadertest.print_scene PROPERTIES PASS_REGULAR_EXPRESSION
    "material \"testkit_material\" \"mib_illum_phong\" \\(\"diffuse\" 0.7 0.25 0.1, \"lights\" \\[\"testkit_key_i\", \"testkit_fill_i\", \"testkit_rim_i\"\\]\\) end material")
  add_test(NAME shadertest.unknown_shader COMMAND mirage-shadertest mib_no_such_shader --print-scene)
  set_tests_properties(shadertest.unknown_shader PROPERTIES WILL_FAIL TRUE)
  add_test(NAME shadertest.unknown_param COMMAND mirage-shadertest mib_illum_phong --param "colour=1 0 0" --print-scene)
  set_tests_properties(shadertest.unknown_param PROPERTIES
    PASS_REGULAR_EXPRESSION "shader \"mib_illum_phong\" has no parameter \"colour\"")
endif()

# Benchmarks: stand-alone programs, not tests (ctest does not run them). See README.md here;
# bench/run_reader_bench.sh builds them in Release and runs the reader benchmark.

# Writes the synthetic polygon scene the reader benchmark reads (needs no mirage library).
add_executable(mirage_gen_polygon_scene gen_polygon_scene.cpp)
mirage_target_warnings(mirage_gen_polygon_scene)

# Times mirage::Reader on one file and reports throughput and peak memory against geometry size.
add_executable(mirage_bench_reader bench_reader.cpp)
target_link_libraries(mirage_bench_reader PRIVATE mirage::parser)
mirage_target_warnings(mirage_bench_reader)

# Plugin shader call against built-in code on a simply shaded Embree frame (bench_shader_call.cpp).
# Measured by hand, never run by CI. The shaders are a C99 MODULE built against shaderapi/ only,
# like any plugin; their mi_* calls resolve against the executable (mirage_shader_host).
find_package(benchmark REQUIRED CONFIG)
add_library(bench_shader_call_plugin MODULE shader_call_plugin.c)
target_link_libraries(bench_shader_call_plugin PRIVATE mirage::shaderapi)
set_target_properties(bench_shader_call_plugin PROPERTIES
  OUTPUT_NAME shader_call_plugin PREFIX ""
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  C_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/shaders)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(bench_shader_call_plugin PRIVATE -Wall -Wextra -Werror)
endif()

add_executable(bench_shader_call bench_shader_call.cpp shader_call_builtin.c)
target_link_libraries(bench_shader_call PRIVATE mirage::shader_bench mirage::dep::embree benchmark::benchmark)
mirage_shader_host(bench_shader_call)
add_dependencies(bench_shader_call bench_shader_call_plugin)
# `link "shader_call_plugin.so"` is found through ShaderBenchOptions::library_dirs.
target_compile_definitions(bench_shader_call PRIVATE
  MIRAGE_BENCH_PLUGIN_DIR="$<TARGET_FILE_DIR:bench_shader_call_plugin>")
mirage_target_warnings(bench_shader_call)

# Render time against the same rays through bare Embree (bench_render.cpp, ray_replay.h), and
# the side-by-side with Embree's pathtracer tutorial (run_embree_comparison.sh). Measured by
# hand in a Release build, never run by CI.
add_executable(bench_render bench_render.cpp ray_replay.cpp)
target_link_libraries(bench_render PRIVATE mirage::parser mirage::host mirage::render mirage::dep::tbb CLI11::CLI11)
mirage_shader_host(bench_render)
mirage_target_warnings(bench_render)

# Tessellation throughput and memory per triangle of engine/refine (bench_refine.cpp), with the
# Embree BVH those triangles need. Measured by hand, never run by CI.
add_executable(bench_refine bench_refine.cpp)
target_link_libraries(bench_refine PRIVATE mirage::parser mirage::refine mirage::dep::embree)
mirage_target_warnings(bench_refine)

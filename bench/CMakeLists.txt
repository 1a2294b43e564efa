# Benchmarks: stand-alone programs, not tests (ctest does not run them). See README.md here;
# bench/run_reader_bench.sh builds them in Release and runs the reader benchmark.

# Writes the synthetic polygon scene the reader benchmark reads (needs no mirage library).
add_executable(mirage_gen_polygon_scene gen_polygon_scene.cpp)
mirage_target_warnings(mirage_gen_polygon_scene)

# Times mirage::Reader on one file and reports throughput and peak memory against geometry size.
add_executable(mirage_bench_reader bench_reader.cpp)
target_link_libraries(mirage_bench_reader PRIVATE mirage::parser)
mirage_target_warnings(mirage_bench_reader)

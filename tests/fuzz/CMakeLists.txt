# libFuzzer targets. Built only with MIRAGE_FUZZ=ON (clang); cmake/MirageFuzz.cmake has already
# instrumented every library with ASan, UBSan and fuzzer coverage.
#
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
#         -DMIRAGE_FUZZ=ON -DMIRAGE_BUILD_TESTS=OFF -DMIRAGE_BUILD_BENCH=OFF
#   cmake --build build-fuzz --target fuzz_reader
#   build-fuzz/bin/fuzz_reader -max_total_time=60 CORPUS_DIR
#
# scripts/test.sh does this with the seed corpus (tests/golden, tests/malformed, shared corpus).
if(NOT MIRAGE_FUZZ)
  return()
endif()

add_executable(fuzz_reader fuzz_reader.cpp)
target_link_libraries(fuzz_reader PRIVATE mirage::parser)
target_compile_options(fuzz_reader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_reader PRIVATE -fsanitize=fuzzer,address,undefined)
mirage_target_warnings(fuzz_reader)

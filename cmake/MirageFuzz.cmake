# Sanitizer and libFuzzer instrumentation for MIRAGE_FUZZ builds.
#
# include(MirageFuzz) must come before the first add_library/add_executable: with MIRAGE_FUZZ=ON it
# adds, to every target created afterwards in this directory tree, the instrumentation libFuzzer
# needs (-fsanitize=fuzzer-no-link: coverage feedback without libFuzzer's main) plus ASan and
# UBSan, so the libraries a fuzz target links are instrumented like the target itself. Each fuzz
# target then adds -fsanitize=fuzzer on its own compile and link lines (see tests/fuzz/).
#
# UBSan is made fatal (-fno-sanitize-recover) so that undefined behaviour is a finding, not a log
# line. The build needs clang and its runtimes (Debian 12: clang, libclang-rt-14-dev).
include_guard(GLOBAL)

if(NOT MIRAGE_FUZZ)
  return()
endif()

if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "MIRAGE_FUZZ=ON needs clang (libFuzzer): configure with "
    "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ (found ${CMAKE_CXX_COMPILER_ID}).")
endif()

set(MIRAGE_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined
  -fno-omit-frame-pointer -fno-optimize-sibling-calls)

# Fail at configure time, with the fix, when the libFuzzer/ASan runtimes are not installed.
include(CheckCXXSourceCompiles)
include(CMakePushCheckState)
cmake_push_check_state(RESET)
set(CMAKE_REQUIRED_QUIET ON)
string(JOIN " " CMAKE_REQUIRED_FLAGS ${MIRAGE_SANITIZE_FLAGS} -fsanitize=fuzzer)
set(CMAKE_REQUIRED_LINK_OPTIONS ${MIRAGE_SANITIZE_FLAGS} -fsanitize=fuzzer)
check_cxx_source_compiles([[
#include <cstddef>
#include <cstdint>
extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }
]] MIRAGE_HAVE_LIBFUZZER)
cmake_pop_check_state()
if(NOT MIRAGE_HAVE_LIBFUZZER)
  message(FATAL_ERROR "MIRAGE_FUZZ=ON: clang cannot link a -fsanitize=fuzzer,address,undefined "
    "program. On Debian 12 install libclang-rt-14-dev (scripts/install-deps.sh does).")
endif()

add_compile_options(${MIRAGE_SANITIZE_FLAGS} -fsanitize=fuzzer-no-link)
add_link_options(${MIRAGE_SANITIZE_FLAGS})
message(STATUS "mirage: MIRAGE_FUZZ=ON, every target is built with ASan, UBSan and fuzzer coverage")

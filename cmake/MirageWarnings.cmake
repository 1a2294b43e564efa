# mirage_target_warnings(target): the warning set every first-party target builds with.
function(mirage_target_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
      -Wno-sign-conversion -Werror=return-type)
  endif()
endfunction()

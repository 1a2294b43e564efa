# Builds mirror_lens.so against an installed mirage, with nothing but its CMake package:
#
#     cmake -S . -B build -DCMAKE_PREFIX_PATH=<mirage prefix>
#     cmake --build build
#     cmake --install build --prefix <mirage prefix>    # then `mirage scene.mi` needs no flags
#
# Without installing: mirage -L build/lib/mirage/shaders -I build/share/mirage/include scene.mi
cmake_minimum_required(VERSION 3.20)
project(mirror_lens LANGUAGES C)

find_package(mirage 0.1 CONFIG REQUIRED)

mirage_add_shader_library(mirror_lens
  SOURCES mirror_lens.c
  DECLARATIONS mirror_lens.mi)

# Builds lambert_lights.so against an installed mirage, with nothing but its CMake package:
#
#     cmake -S . -B build -DCMAKE_PREFIX_PATH=<mirage prefix>
#     cmake --build build
#     cmake --install build --prefix <mirage prefix>    # then `mirage scene.mi` needs no flags
#
# Without installing: mirage -L build/lib/mirage/shaders -I build/share/mirage/include scene.mi
cmake_minimum_required(VERSION 3.20)
project(lambert_lights LANGUAGES C)

find_package(mirage 0.1 CONFIG REQUIRED)

mirage_add_shader_library(lambert_lights
  SOURCES lambert_lights.c
  DECLARATIONS lambert_lights.mi)

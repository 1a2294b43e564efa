# Builds toon_material.so against an installed mirage, with nothing but its CMake package:
#
#     cmake -S . -B build -DCMAKE_PREFIX_PATH=<mirage prefix>
#     cmake --build build
#     cmake --install build --prefix <mirage prefix>    # then `mirage scene.mi` needs no flags
#
# Without installing: mirage -L build/lib/mirage/shaders -I build/share/mirage/include scene.mi
cmake_minimum_required(VERSION 3.20)
project(cpp_light_iterator LANGUAGES CXX)

find_package(mirage 0.1 CONFIG REQUIRED)

mirage_add_shader_library(toon_material
  SOURCES toon_material.cpp
  DECLARATIONS toon_material.mi)

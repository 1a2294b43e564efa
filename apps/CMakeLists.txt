add_subdirectory(mirage)
add_subdirectory(mirage-shaderinfo)
add_subdirectory(mirage-shadertest)

add_subdirectory(mirage)
add_subdirectory(mirage-shaderinfo)

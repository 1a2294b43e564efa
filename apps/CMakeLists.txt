add_subdirectory(mirage)

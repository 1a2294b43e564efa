# mirage's own shader plugins and their .mi declaration files.
add_subdirectory(base)

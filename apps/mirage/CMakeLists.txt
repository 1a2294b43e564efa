add_executable(mirage main.cpp render_job.cpp)
target_link_libraries(mirage PRIVATE mirage::parser mirage::host mirage::render mirage::colour mirage::build_info CLI11::CLI11)
# Shader plugins resolve their mi_* calls against this executable: export exactly those.
mirage_shader_host(mirage)
mirage_target_warnings(mirage)
# Installed as <prefix>/bin/mirage; the relative layout above is what makes a moved prefix work.
install(TARGETS mirage EXPORT mirageTargets RUNTIME DESTINATION bin)

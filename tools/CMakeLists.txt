add_executable(constraint_cli constraint_main.cc)
set_target_properties(constraint_cli PROPERTIES OUTPUT_NAME constraint)
target_link_libraries(constraint_cli PRIVATE constraint::constraint constraint::lp CLI11::CLI11 fmt::fmt)
target_compile_options(constraint_cli PRIVATE ${CONSTRAINT_WARNING_FLAGS})

add_executable(thesis_tables thesis_tables.cc)
target_link_libraries(thesis_tables PRIVATE constraint::constraint constraint::lp fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(thesis_tables PRIVATE ${CONSTRAINT_WARNING_FLAGS})
target_compile_definitions(thesis_tables PRIVATE CONSTRAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

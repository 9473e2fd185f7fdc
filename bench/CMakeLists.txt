add_executable(thesis_tables thesis_tables.cc)
target_link_libraries(thesis_tables PRIVATE constraint::constraint constraint::lp fmt::fmt nlohmann_json::nlohmann_json)
target_compile_options(thesis_tables PRIVATE ${CONSTRAINT_WARNING_FLAGS})
target_compile_definitions(thesis_tables PRIVATE CONSTRAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Planted-root property check at scale (the generators are shared with the tests).
add_executable(planted_roots planted_roots.cc)
target_link_libraries(planted_roots PRIVATE constraint::constraint fmt::fmt nlohmann_json::nlohmann_json)
target_include_directories(planted_roots PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(planted_roots PRIVATE ${CONSTRAINT_WARNING_FLAGS})

# CAD-scale assemblies through the CAD path: generated (bolted parts, four-bars, hinges)
# beside one four-bar, and the .asmt files of data/asmt.
add_executable(cad_assemblies cad_assemblies.cc)
target_link_libraries(cad_assemblies PRIVATE constraint::constraint constraint::asmt fmt::fmt)
target_compile_options(cad_assemblies PRIVATE ${CONSTRAINT_WARNING_FLAGS})
target_compile_definitions(cad_assemblies PRIVATE CONSTRAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Robot IK in batches: a compiled IkSolver per arm, one thread and two, beside the
# whole pipeline per target.
add_executable(ik_batch ik_batch.cc)
target_link_libraries(ik_batch PRIVATE constraint::constraint fmt::fmt)
target_compile_options(ik_batch PRIVATE ${CONSTRAINT_WARNING_FLAGS})
target_compile_definitions(ik_batch PRIVATE CONSTRAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Gears, a rack and pinion and a screw press through the CAD path, beside the same
# assemblies with their couplings dropped.
add_executable(couplings_bench couplings.cc)
set_target_properties(couplings_bench PROPERTIES OUTPUT_NAME couplings)
target_link_libraries(couplings_bench PRIVATE constraint::constraint fmt::fmt)
target_compile_options(couplings_bench PRIVATE ${CONSTRAINT_WARNING_FLAGS})

# The elimination planner beside every candidate it chooses from, searched to the end.
add_executable(planner_bench planner.cc)
set_target_properties(planner_bench PROPERTIES OUTPUT_NAME planner)
target_link_libraries(planner_bench PRIVATE constraint::constraint fmt::fmt)
target_compile_options(planner_bench PRIVATE ${CONSTRAINT_WARNING_FLAGS})
target_compile_definitions(planner_bench PRIVATE CONSTRAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# libFuzzer targets of the file readers (CONSTRAINT_BUILD_FUZZERS, clang only): a bench
# target, not part of the test suite. bench/fuzz/run_fuzzers.sh builds and runs them.
function(constraint_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${CONSTRAINT_WARNING_FLAGS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE CONSTRAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endfunction()

constraint_add_fuzzer(mechanism_file_fuzzer constraint::constraint)
constraint_add_fuzzer(asmt_fuzzer constraint::asmt)
if(TARGET constraint::step)
  constraint_add_fuzzer(step_joint_file_fuzzer constraint::step)
else()
  message(STATUS "step_joint_file_fuzzer: off (no STEP plugin)")
endif()

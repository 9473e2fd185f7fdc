# Small programs, one use of the library each (DESIGN.md, "Layout").
foreach(example inverse_kinematics solve_file slider_crank)
  add_executable(${example} ${example}.cc)
  target_link_libraries(${example} PRIVATE constraint::constraint fmt::fmt)
  target_compile_options(${example} PRIVATE ${CONSTRAINT_WARNING_FLAGS})
endforeach()

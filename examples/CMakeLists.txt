# Small programs, one use of the library each (README, "Layout").
foreach(example inverse_kinematics solve_file slider_crank)
  add_executable(${example} ${example}.cc)
  target_link_libraries(${example} PRIVATE constraint::constraint fmt::fmt)
  target_compile_options(${example} PRIVATE ${CONSTRAINT_WARNING_FLAGS})
endforeach()

# Embedding from C: links only the C interface.
add_executable(drag_four_bar drag_four_bar.c)
target_link_libraries(drag_four_bar PRIVATE constraint::c)
set_target_properties(drag_four_bar PROPERTIES C_STANDARD 99 LINKER_LANGUAGE CXX)
target_compile_options(drag_four_bar PRIVATE -Wall -Wextra -Wpedantic)
if(TARGET constraint::step)  # needs the STEP plugin (OpenCASCADE)
  add_executable(step_assembly step_assembly.cc)
  target_link_libraries(step_assembly PRIVATE constraint::step)
  target_compile_options(step_assembly PRIVATE ${CONSTRAINT_WARNING_FLAGS})
endif()

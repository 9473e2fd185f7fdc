# The stable C interface for CAD hosts (README, "Embedding in a CAD host").
add_library(constraint_c constraint_c.cc constraint_c_ik.cc)
add_library(constraint::c ALIAS constraint_c)
target_include_directories(constraint_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/constraint/c_api>)
target_link_libraries(constraint_c PUBLIC constraint PRIVATE $<BUILD_INTERFACE:fmt::fmt>)
target_compile_options(constraint_c PRIVATE ${CONSTRAINT_WARNING_FLAGS})
set_target_properties(constraint_c PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME c
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_compile_definitions(constraint_c PRIVATE
  CONSTRAINT_VERSION_STRING="${PROJECT_VERSION}")
if(NOT BUILD_SHARED_LIBS)
  # A static C API is C++ inside: a C host links it with the C compiler, so the installed
  # target carries the C++ runtime (a shared one has it as its own dependency).
  target_link_libraries(constraint_c INTERFACE $<INSTALL_INTERFACE:stdc++> $<INSTALL_INTERFACE:m>)
endif()
install(TARGETS constraint_c EXPORT constraintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES constraint_c.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/constraint/c_api)

# constraint_add_plugin(<name> SOURCES <file>...)
#
# A plugin library constraint_<name>, exported and installed as constraint::<name>: its
# headers under <plugin>/include (installed beside the library's), the house warnings,
# position-independent code and the project's version. Callers add their own
# dependencies with target_link_libraries; every plugin links constraint::constraint.
function(constraint_add_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES")
  set(target constraint_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(constraint::${name} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>)
  target_link_libraries(${target} PUBLIC constraint::constraint)
  target_compile_options(${target} PRIVATE ${CONSTRAINT_WARNING_FLAGS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  install(TARGETS ${target} EXPORT constraintTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# Reader of OndselSolver (FreeCAD Assembly) .asmt files; no external dependency. The text
# into its syntax (asmt_parse.cc, with asmt_expression.cc), what that means
# (asmt_mapping.cc), the public entry points (asmt_file.cc) and the Reader (asmt_reader.cc).
add_library(constraint_asmt src/asmt_file.cc src/asmt_parse.cc src/asmt_expression.cc
                            src/asmt_mapping.cc src/asmt_reader.cc)
add_library(constraint::asmt ALIAS constraint_asmt)
target_include_directories(constraint_asmt PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(constraint_asmt PUBLIC constraint::constraint PRIVATE fmt::fmt)
target_compile_options(constraint_asmt PRIVATE ${CONSTRAINT_WARNING_FLAGS})
set_target_properties(constraint_asmt PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME asmt
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
install(TARGETS constraint_asmt EXPORT constraintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

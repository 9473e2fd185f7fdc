# Reader of OndselSolver (FreeCAD Assembly) .asmt files; no external dependency. The text
# into its syntax (asmt_parse.cc, with asmt_expression.cc), what that means
# (asmt_mapping.cc), the public entry points (asmt_file.cc) and the Reader (asmt_reader.cc).
constraint_add_plugin(asmt SOURCES src/asmt_file.cc src/asmt_parse.cc src/asmt_expression.cc
                                   src/asmt_mapping.cc src/asmt_reader.cc)
target_link_libraries(constraint_asmt PRIVATE fmt::fmt)

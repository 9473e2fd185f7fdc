option(CONSTRAINT_WITH_PLPLOT "constraint plot on PLplot and its cairo drivers" ON)

# The plot command's pieces, in a library of their own so that they can be tested apart
# from the command line: the result-file reader, the options and the drawing.
add_library(constraint_plot STATIC plot_data.cc joint_plot_options.cc plot_command.cc
                                   output_path.cc)
target_link_libraries(constraint_plot PUBLIC constraint::constraint PRIVATE fmt::fmt
                                              nlohmann_json::nlohmann_json constraint_json_fields)
target_include_directories(constraint_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(constraint_plot PRIVATE ${CONSTRAINT_WARNING_FLAGS})
if(CONSTRAINT_WITH_PLPLOT)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(PLPLOT IMPORTED_TARGET plplot)
  endif()
  if(NOT PLPLOT_FOUND)
    message(WARNING "PLplot not found (libplplot-dev): `constraint plot` will report that it "
                    "is not available (CONSTRAINT_WITH_PLPLOT=OFF)")
    set(CONSTRAINT_WITH_PLPLOT OFF)
  endif()
endif()
if(CONSTRAINT_WITH_PLPLOT)
  target_sources(constraint_plot PRIVATE joint_plot.cc)
  target_link_libraries(constraint_plot PRIVATE PkgConfig::PLPLOT)
else()
  target_sources(constraint_plot PRIVATE joint_plot_stub.cc)
endif()

add_executable(constraint_cli constraint_main.cc ik_command.cc)
set_target_properties(constraint_cli PROPERTIES OUTPUT_NAME constraint)
target_link_libraries(constraint_cli PRIVATE constraint::constraint constraint::lp constraint::asmt constraint_plot
                                             CLI11::CLI11 fmt::fmt)
if(TARGET constraint::step)  # STEP files (OpenCASCADE); without it a .step file is refused
  target_link_libraries(constraint_cli PRIVATE constraint::step)
  target_compile_definitions(constraint_cli PRIVATE CONSTRAINT_HAVE_STEP=1)
endif()
target_compile_options(constraint_cli PRIVATE ${CONSTRAINT_WARNING_FLAGS})
target_compile_definitions(constraint_cli PRIVATE CONSTRAINT_VERSION_STRING="${PROJECT_VERSION}")
install(TARGETS constraint_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

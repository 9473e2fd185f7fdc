file(GLOB_RECURSE CONSTRAINT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
if(CONSTRAINT_BUILD_FUZZERS)
  # A fuzzing tree (clang) holds the readers and the formulation, not the search: its
  # corner-table kernels use GCC's __builtin_shuffle, which clang lacks.
  list(FILTER CONSTRAINT_SOURCES EXCLUDE REGEX
       "/(solve/(branch_and_prune|corner_tables|trapezoid_pruner|elimination_planner|two_phase_search)|plugin/pruner_registry|host/assembly_session|solve_mechanism)\\.cc$")
endif()
add_library(constraint ${CONSTRAINT_SOURCES})
add_library(constraint::constraint ALIAS constraint)
target_include_directories(constraint PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# Boost, nlohmann_json and CGAL are used header-only, so they stay out of the exported link
# interface. fmt is a compiled library: a static libconstraint names it (as LINK_ONLY) and
# the package config then finds it.
target_link_libraries(constraint PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:Boost::boost> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> fmt::fmt $<BUILD_INTERFACE:CGAL::CGAL>)
target_compile_options(constraint PRIVATE ${CONSTRAINT_WARNING_FLAGS})
if(CONSTRAINT_WITH_TBB)
  target_link_libraries(constraint PRIVATE TBB::tbb)
  target_compile_definitions(constraint PRIVATE CONSTRAINT_HAVE_TBB=1)
endif()
set_target_properties(constraint PROPERTIES CXX_VISIBILITY_PRESET default POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# Installable, so a CAD host can find_package(constraint) and link constraint::constraint.
# Every public header is installed: the public ones include only each other, Eigen and
# the standard library (solve/corner_tables.h is internal in spirit but solve/pruner.h
# includes it, so it is installed too).
install(TARGETS constraint EXPORT constraintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/constraint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(NOT CONSTRAINT_BUILD_FUZZERS)  # the C API is a session: it needs the search
  add_subdirectory(c_api)
endif()

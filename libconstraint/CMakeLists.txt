# The library is built stage by stage (docs/ARCHITECTURE.md): each stage folder holds
# include/constraint/<stage>/ and src/, and compiles as an object library that sees only
# its own headers and those of the stages it names below it, so an upward include fails
# the build. The stages' objects then make up the one installed library `constraint`.
#
# constraint_add_stage(<stage> [DEPENDS <stage>...] [LIBRARIES <target>...])
#   DEPENDS: the stages below it that it may include (transitively).
#   LIBRARIES: third-party targets its sources use (Eigen comes with algebra).
set(CONSTRAINT_STAGES "")
function(constraint_add_stage stage)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "DEPENDS;LIBRARIES")
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/src/*.cc)
  if(CONSTRAINT_BUILD_FUZZERS)
    # A fuzzing tree (clang) holds the readers and the formulation, not the search: its
    # corner-table kernels use GCC's __builtin_shuffle, which clang lacks.
    list(FILTER sources EXCLUDE REGEX
         "/(branch_and_prune|corner_tables|trapezoid_pruner|elimination_planner|two_phase_search|pruner_registry|assembly_session|solve_mechanism|solve_by_parts|ik_solver)\\.cc$")
  endif()
  set(target constraint_stage_${stage})
  add_library(${target} OBJECT ${sources})
  target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/include)
  foreach(below IN LISTS ARG_DEPENDS)
    target_link_libraries(${target} PUBLIC constraint_stage_${below})
  endforeach()
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES})
  target_compile_options(${target} PRIVATE ${CONSTRAINT_WARNING_FLAGS})
  set_target_properties(${target} PROPERTIES CXX_VISIBILITY_PRESET default POSITION_INDEPENDENT_CODE ON)
  set(CONSTRAINT_STAGES ${CONSTRAINT_STAGES} ${stage} PARENT_SCOPE)
endfunction()

set(tbb "")
if(CONSTRAINT_WITH_TBB)
  set(tbb TBB::tbb)
endif()
# From the bottom up; each names only what it includes.
constraint_add_stage(algebra)
target_link_libraries(constraint_stage_algebra PUBLIC Eigen3::Eigen)
constraint_add_stage(model DEPENDS algebra LIBRARIES fmt::fmt)
constraint_add_stage(graph DEPENDS model LIBRARIES Boost::boost)
constraint_add_stage(system DEPENDS algebra)
constraint_add_stage(formulate DEPENDS system graph LIBRARIES fmt::fmt)
constraint_add_stage(search DEPENDS system LIBRARIES fmt::fmt Boost::boost ${tbb})
constraint_add_stage(strategy DEPENDS search formulate LIBRARIES fmt::fmt ${tbb})
constraint_add_stage(analyze DEPENDS search formulate LIBRARIES fmt::fmt CGAL::CGAL ${tbb})
constraint_add_stage(pipeline DEPENDS strategy analyze LIBRARIES fmt::fmt ${tbb})
constraint_add_stage(io DEPENDS pipeline LIBRARIES fmt::fmt nlohmann_json::nlohmann_json)
constraint_add_stage(host DEPENDS pipeline LIBRARIES fmt::fmt)
# The JSON field readers of io/internal/ (json_fields.h, json_joint_fields.h), shared by the
# mechanism file, the STEP joints file (plugins/step) and the plot's result-file reader
# (tools): header-only and private, so neither installed nor exported. Link it PRIVATE,
# and as $<BUILD_INTERFACE:constraint_json_fields> from an installed target.
add_library(constraint_json_fields INTERFACE)
target_include_directories(constraint_json_fields INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/io/internal>)
target_link_libraries(constraint_json_fields INTERFACE
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:fmt::fmt>)
target_link_libraries(constraint_stage_io PRIVATE constraint_json_fields)
if(CONSTRAINT_WITH_TBB)
  target_compile_definitions(constraint_stage_search PRIVATE CONSTRAINT_HAVE_TBB=1)
  target_compile_definitions(constraint_stage_strategy PRIVATE CONSTRAINT_HAVE_TBB=1)
  target_compile_definitions(constraint_stage_pipeline PRIVATE CONSTRAINT_HAVE_TBB=1)
  target_compile_definitions(constraint_stage_analyze PRIVATE CONSTRAINT_HAVE_TBB=1)
endif()

add_library(constraint)
add_library(constraint::constraint ALIAS constraint)
target_include_directories(constraint PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
foreach(stage IN LISTS CONSTRAINT_STAGES)
  target_sources(constraint PRIVATE $<TARGET_OBJECTS:constraint_stage_${stage}>)
  target_include_directories(constraint PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${stage}/include>)
  install(DIRECTORY ${stage}/include/constraint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
# Boost, nlohmann_json and CGAL are used header-only, so they stay out of the exported link
# interface. fmt is a compiled library: a static libconstraint names it (as LINK_ONLY) and
# the package config then finds it.
target_link_libraries(constraint PUBLIC Eigen3::Eigen PRIVATE fmt::fmt ${tbb})
set_target_properties(constraint PROPERTIES CXX_VISIBILITY_PRESET default POSITION_INDEPENDENT_CODE ON
  LINKER_LANGUAGE CXX VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# Installable, so a CAD host can find_package(constraint) and link constraint::constraint.
# Every public header is installed: the public ones include only each other, Eigen and
# the standard library (search/corner_tables.h is internal in spirit but search/pruner.h
# includes it, so it is installed too).
install(TARGETS constraint EXPORT constraintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/constraint DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(NOT CONSTRAINT_BUILD_FUZZERS)  # the C API is a session: it needs the search
  add_subdirectory(c_api)
endif()

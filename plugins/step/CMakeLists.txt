# STEP assemblies through OpenCASCADE (XCAF): reading the tree, names, colours and
# placements, a joints side file, joint inference from geometry, and writing solved
# placements back. Built only when CONSTRAINT_WITH_OCCT is ON and OpenCASCADE is found;
# its public headers use OpenCASCADE types, so there is no stub.
if(NOT CONSTRAINT_WITH_OCCT)
  message(STATUS "STEP plugin (plugins/step): off (CONSTRAINT_WITH_OCCT=OFF)")
  return()
endif()
find_package(OpenCASCADE CONFIG QUIET
  COMPONENTS FoundationClasses ModelingData ModelingAlgorithms Visualization
             ApplicationFramework DataExchange)
if(NOT OpenCASCADE_FOUND)
  message(WARNING "OpenCASCADE not found: building without the STEP plugin (plugins/step); "
                  "install it with scripts/deps.sh")
  return()
endif()
message(STATUS "STEP plugin (plugins/step): OpenCASCADE ${OpenCASCADE_VERSION}")

file(GLOB CONSTRAINT_STEP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(constraint_step ${CONSTRAINT_STEP_SOURCES})
add_library(constraint::step ALIAS constraint_step)
target_include_directories(constraint_step PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
# OpenCASCADE's imported targets carry no include directory; as a SYSTEM directory its
# headers' own warnings stay out of ours.
target_include_directories(constraint_step SYSTEM PUBLIC ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(constraint_step
  PUBLIC constraint::constraint TKernel TKMath TKG3d TKBRep
  PRIVATE TKGeomBase TKTopAlgo TKLCAF TKCAF TKXCAF TKXSBase TKSTEP TKXDESTEP
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:fmt::fmt>
          $<BUILD_INTERFACE:constraint_json_fields>)
target_compile_options(constraint_step PRIVATE ${CONSTRAINT_WARNING_FLAGS})
set_target_properties(constraint_step PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME step
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
install(TARGETS constraint_step EXPORT constraintTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

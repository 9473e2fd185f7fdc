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
constraint_add_plugin(step SOURCES ${CONSTRAINT_STEP_SOURCES})
# OpenCASCADE's imported targets carry no include directory; as a SYSTEM directory its
# headers' own warnings stay out of ours.
target_include_directories(constraint_step SYSTEM PUBLIC ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(constraint_step
  PUBLIC TKernel TKMath TKG3d TKBRep
  PRIVATE TKGeomBase TKTopAlgo TKLCAF TKCAF TKXCAF TKXSBase TKSTEP TKXDESTEP
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:fmt::fmt>
          $<BUILD_INTERFACE:constraint_json_fields>)

find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE CONSTRAINT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(NOT TARGET constraint_cli)  # the command-line tests need the program
  list(FILTER CONSTRAINT_TEST_SOURCES EXCLUDE REGEX "/tools/")
endif()
# Two executables: the unit tests (ctest label "fast", the set CI also runs under the
# sanitizers) and the thesis mechanisms of tests/cases/ with the command-line tests of
# tests/tools/ (label "slow": whole searches, minutes in all).
set(CONSTRAINT_SLOW_TEST_SOURCES ${CONSTRAINT_TEST_SOURCES})
list(FILTER CONSTRAINT_SLOW_TEST_SOURCES INCLUDE REGEX "/(cases|tools)/")
list(FILTER CONSTRAINT_TEST_SOURCES EXCLUDE REGEX "/(cases|tools)/")
set_source_files_properties(tools/cli_test.cc PROPERTIES
                            COMPILE_DEFINITIONS CONSTRAINT_VERSION_STRING="${PROJECT_VERSION}")
set(CONSTRAINT_TEST_ENVIRONMENT "")
if(CONSTRAINT_SANITIZE)
  # The plot command's font and drawing libraries keep memory until exit by design.
  set(CONSTRAINT_TEST_ENVIRONMENT
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()
foreach(tests constraint_tests constraint_slow_tests)
  if(tests STREQUAL "constraint_tests")
    set(sources ${CONSTRAINT_TEST_SOURCES})
    set(label fast)
  else()
    set(sources ${CONSTRAINT_SLOW_TEST_SOURCES})
    set(label slow)
  endif()
  add_executable(${tests} ${sources})
  target_link_libraries(${tests} PRIVATE constraint::constraint GTest::gtest_main GTest::gmock fmt::fmt nlohmann_json::nlohmann_json)
  target_link_libraries(${tests} PRIVATE constraint::lp)  # the real LP pruner or its stub
  target_link_libraries(${tests} PRIVATE constraint::asmt)  # the .asmt reader
  if(TARGET constraint::step)  # the STEP plugin (OpenCASCADE); its tests skip without it
    target_link_libraries(${tests} PRIVATE constraint::step TKPrim TKBO TKTopAlgo TKGeomBase)
    target_compile_definitions(${tests} PRIVATE CONSTRAINT_HAVE_STEP=1)
  endif()
  target_include_directories(${tests} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${tests} PRIVATE ${CONSTRAINT_WARNING_FLAGS})
  target_compile_definitions(${tests} PRIVATE CONSTRAINT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  if(TARGET constraint_cli)
    target_compile_definitions(${tests} PRIVATE CONSTRAINT_CLI="$<TARGET_FILE:constraint_cli>")
    add_dependencies(${tests} constraint_cli)
  endif()
  gtest_discover_tests(${tests} DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 LABELS ${label} ENVIRONMENT "${CONSTRAINT_TEST_ENVIRONMENT}")
endforeach()

# The C interface from plain C99 programs (no C++ in the tests themselves): each is one
# executable and one fast test.
find_package(Threads REQUIRED)
function(constraint_add_c_test target source test timeout)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE constraint::c m Threads::Threads)
  set_target_properties(${target} PROPERTIES C_STANDARD 99 LINKER_LANGUAGE CXX)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                         $<$<BOOL:${CONSTRAINT_WARNINGS_AS_ERRORS}>:-Werror>)
  add_test(NAME ${test} COMMAND ${target} ${ARGN})
  set_tests_properties(${test} PROPERTIES TIMEOUT ${timeout} LABELS fast
                       ENVIRONMENT "${CONSTRAINT_TEST_ENVIRONMENT}")
endfunction()
# Build, solve, drag and IK from C.
constraint_add_c_test(c_api_test c_api/c_api_test.c CApi.FromAPlainCProgram 120
                      ${PROJECT_SOURCE_DIR}/data/assemblies/four-bar.json
                      ${PROJECT_SOURCE_DIR}/data/mechanisms/ur5-ik.json)
# Couplings: two meshing gears built, solved and dragged from C.
constraint_add_c_test(c_api_coupling_test c_api/c_api_coupling_test.c CApi.GearsMeshThroughACoupling 60
                      ${PROJECT_SOURCE_DIR}/data/assemblies/gear-pair.json)
# Compound joints: an angle joint's chain built at the solve.
constraint_add_c_test(c_api_compound_test c_api/c_api_compound_test.c
                      CApi.CompoundJointsAreBuiltAtTheSolve 60)

# The installed package from outside (tests/package): a C++ and a C consumer.
add_test(NAME Package.ConsumersBuildAgainstTheInstalledPackage
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package -DCXX=${CMAKE_CXX_COMPILER}
                 -DC=${CMAKE_C_COMPILER} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                 -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DCONFIG=$<CONFIG>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/package_test.cmake)
set_tests_properties(Package.ConsumersBuildAgainstTheInstalledPackage PROPERTIES TIMEOUT 300)

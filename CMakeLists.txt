cmake_minimum_required(VERSION 3.20)
project(constraint VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CONSTRAINT_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CONSTRAINT_IS_TOP_LEVEL ON)
endif()

option(CONSTRAINT_BUILD_TESTS "Build the GoogleTest suite" ${CONSTRAINT_IS_TOP_LEVEL})
option(CONSTRAINT_BUILD_TOOLS "Build the constraint command-line program" ON)
option(CONSTRAINT_BUILD_EXAMPLES "Build the examples" ${CONSTRAINT_IS_TOP_LEVEL})
option(CONSTRAINT_BUILD_BENCH "Build the benchmark programs" ${CONSTRAINT_IS_TOP_LEVEL})
option(CONSTRAINT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CONSTRAINT_BUILD_FUZZERS "Build the libFuzzer targets of the file readers (bench/fuzz; clang only)" OFF)
option(CONSTRAINT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(CONSTRAINT_WITH_TBB "Parallel branch and prune on oneTBB (--threads)" ON)
option(CONSTRAINT_WITH_CLP "The LP pruner plugin on CoinOR Clp (plugins/lp)" ON)
option(CONSTRAINT_WITH_OCCT "The STEP assembly plugin on OpenCASCADE (plugins/step)" ON)
option(CONSTRAINT_BUILD_PYTHON "The Python module on pybind11 (python/), when Python 3 and pybind11 are found" ON)

set(CONSTRAINT_WARNING_FLAGS -Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports std::string concatenation inside libstdc++ as overlapping memcpy at
  # -O3 (GCC bug 105329, a false positive fixed in GCC 13).
  list(APPEND CONSTRAINT_WARNING_FLAGS -Wno-restrict)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The solver's 4-double vector type only passes between always-inline kernels, so
  # GCC's notes about its (AVX) calling convention concern no real call.
  list(APPEND CONSTRAINT_WARNING_FLAGS -Wno-psabi)
endif()
if(CONSTRAINT_WARNINGS_AS_ERRORS)
  list(APPEND CONSTRAINT_WARNING_FLAGS -Werror)
endif()
if(CONSTRAINT_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "CONSTRAINT_BUILD_FUZZERS needs clang (libFuzzer): the fuzzers are not built "
                  "(configure with CC=clang CXX=clang++)")
  set(CONSTRAINT_BUILD_FUZZERS OFF)
endif()
if(CONSTRAINT_SANITIZE OR CONSTRAINT_BUILD_FUZZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CONSTRAINT_BUILD_FUZZERS)
  # Coverage feedback from the whole library; only the fuzz targets link libFuzzer's main.
  # A fuzzing tree builds the library without the search (libconstraint/CMakeLists.txt),
  # so nothing else that needs it.
  add_compile_options(-fsanitize=fuzzer-no-link)
  foreach(part TESTS TOOLS EXAMPLES BENCH)
    set(CONSTRAINT_BUILD_${part} OFF)
  endforeach()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(CGAL REQUIRED)  # header-only here: box intersection for clustering
if(CONSTRAINT_WITH_TBB)
  find_package(TBB CONFIG)
  if(NOT TBB_FOUND)
    message(WARNING "oneTBB not found: building without parallel search (CONSTRAINT_WITH_TBB=OFF)")
    set(CONSTRAINT_WITH_TBB OFF)
  endif()
endif()

if(CONSTRAINT_BUILD_PYTHON AND (CONSTRAINT_SANITIZE OR CONSTRAINT_BUILD_FUZZERS))
  # A sanitized module would need the sanitizer runtime preloaded into the interpreter.
  message(STATUS "Python module not built in a sanitized build (CONSTRAINT_BUILD_PYTHON=OFF)")
  set(CONSTRAINT_BUILD_PYTHON OFF)
endif()
if(CONSTRAINT_BUILD_PYTHON AND NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # The interpreter scripts/deps.sh's packages (python3-numpy, python3-pytest) serve is
  # taken over a python3 earlier on PATH that lacks them (pyenv, a bare venv);
  # -DPython3_EXECUTABLE=... chooses another.
  find_program(CONSTRAINT_PYTHON_ON_PATH python3)
  mark_as_advanced(CONSTRAINT_PYTHON_ON_PATH)
  execute_process(COMMAND ${CONSTRAINT_PYTHON_ON_PATH} -c "import numpy, pytest"
                  RESULT_VARIABLE constraint_python_on_path_lacks OUTPUT_QUIET ERROR_QUIET)
  if(NOT constraint_python_on_path_lacks EQUAL 0)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the module")
  endif()
endif()
if(CONSTRAINT_BUILD_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(WARNING "Python 3 (python3-dev) or pybind11 (pybind11-dev) not found: the Python "
                    "module is not built (CONSTRAINT_BUILD_PYTHON=OFF; scripts/deps.sh installs them)")
    set(CONSTRAINT_BUILD_PYTHON OFF)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
if(BUILD_SHARED_LIBS)
  # Installed programs and plugins find the installed libraries beside them.
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

add_subdirectory(libconstraint)
add_subdirectory(plugins)
if(CONSTRAINT_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(tools)
endif()

# The package: constraint::constraint, constraint::c and the plugins that were built, for
# find_package(constraint); constraint-c.pc for C hosts that use pkg-config. The config
# finds only what the exported link interfaces name (see cmake/constraintConfig.cmake.in).
get_target_property(CONSTRAINT_LIBRARY_TYPE constraint TYPE)
set(CONSTRAINT_STATIC OFF)
if(CONSTRAINT_LIBRARY_TYPE STREQUAL "STATIC_LIBRARY")
  set(CONSTRAINT_STATIC ON)
endif()
get_target_property(CONSTRAINT_LP_LINKS constraint_lp LINK_LIBRARIES)
set(CONSTRAINT_LP_HAVE_CLP OFF)
if("PkgConfig::CLP" IN_LIST CONSTRAINT_LP_LINKS)
  set(CONSTRAINT_LP_HAVE_CLP ON)
endif()
set(CONSTRAINT_PACKAGE_HAS_STEP OFF)
if(TARGET constraint_step)
  set(CONSTRAINT_PACKAGE_HAS_STEP ON)
endif()
install(EXPORT constraintTargets NAMESPACE constraint::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/constraint)
configure_package_config_file(cmake/constraintConfig.cmake.in
  ${PROJECT_BINARY_DIR}/constraintConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/constraint)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/constraintConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/constraintConfig.cmake
  ${PROJECT_BINARY_DIR}/constraintConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/constraint)
set(CONSTRAINT_PC_LIBS "-lconstraint_c")
if(CONSTRAINT_STATIC)
  # A static C API carries the C++ library and its compiled dependencies.
  string(APPEND CONSTRAINT_PC_LIBS " -lconstraint -lfmt")
  if(CONSTRAINT_WITH_TBB)
    string(APPEND CONSTRAINT_PC_LIBS " -ltbb")
  endif()
  string(APPEND CONSTRAINT_PC_LIBS " -lstdc++ -lm -lpthread")
endif()
# Relocatable: the prefix is found from the .pc file's own place.
file(RELATIVE_PATH CONSTRAINT_PC_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
configure_file(cmake/constraint-c.pc.in ${PROJECT_BINARY_DIR}/constraint-c.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/constraint-c.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(CONSTRAINT_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(CONSTRAINT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CONSTRAINT_BUILD_FUZZERS)
  add_subdirectory(bench/fuzz)
endif()
if(CONSTRAINT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CONSTRAINT_BUILD_PYTHON)  # after enable_testing(): python/ adds its pytest files to ctest
  add_subdirectory(python)
endif()

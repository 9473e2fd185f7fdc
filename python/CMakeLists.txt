# The Python module `constraint` on pybind11 (README, "Python"): the pipeline, assemblies
# built in code and IkSolver, with results as dicts and numpy arrays. Configured by the
# top-level CMakeLists.txt only when Python 3 and pybind11 were found.
# NO_EXTRAS: no LTO (a long serial link that warns inside libstdc++) and no stripping.
pybind11_add_module(constraint_python NO_EXTRAS
  src/module.cc src/convert.cc src/solve_binding.cc src/assembly_binding.cc src/ik_binding.cc)
set_target_properties(constraint_python PROPERTIES OUTPUT_NAME constraint)
target_include_directories(constraint_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(constraint_python PRIVATE constraint::constraint constraint::asmt)
if(TARGET constraint::step)  # STEP files (OpenCASCADE); without it a .step file is refused
  target_link_libraries(constraint_python PRIVATE constraint::step)
  target_compile_definitions(constraint_python PRIVATE CONSTRAINT_HAVE_STEP=1)
endif()
find_package(Threads REQUIRED)
target_link_libraries(constraint_python PRIVATE Threads::Threads)
target_compile_options(constraint_python PRIVATE ${CONSTRAINT_WARNING_FLAGS})
target_compile_definitions(constraint_python PRIVATE CONSTRAINT_VERSION_STRING="${PROJECT_VERSION}")

# Installed into the interpreter's site-packages directory, taken relative to its prefix
# and placed under CMAKE_INSTALL_PREFIX (lib/python3/dist-packages on Debian).
if(NOT CONSTRAINT_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.prefix)"
                  OUTPUT_VARIABLE constraint_python_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(constraint_python_dir "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  if(constraint_python_prefix AND Python3_SITEARCH MATCHES "^${constraint_python_prefix}/")
    file(RELATIVE_PATH constraint_python_dir "${constraint_python_prefix}" "${Python3_SITEARCH}")
  endif()
  set(CONSTRAINT_PYTHON_INSTALL_DIR "${constraint_python_dir}" CACHE STRING
      "Where the Python module is installed, relative to CMAKE_INSTALL_PREFIX")
endif()
if(BUILD_SHARED_LIBS)
  file(RELATIVE_PATH constraint_python_to_lib "${CMAKE_INSTALL_PREFIX}/${CONSTRAINT_PYTHON_INSTALL_DIR}"
       "${CMAKE_INSTALL_FULL_LIBDIR}")
  set_target_properties(constraint_python PROPERTIES INSTALL_RPATH "$ORIGIN/${constraint_python_to_lib}")
endif()
install(TARGETS constraint_python LIBRARY DESTINATION ${CONSTRAINT_PYTHON_INSTALL_DIR})

# One ctest test per file of python/tests (label "fast"), on the module of this build;
# nothing is written into the source tree (no pytest cache, no bytecode).
set(constraint_python_tests_run OFF)
if(CONSTRAINT_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE constraint_python_test_deps OUTPUT_QUIET ERROR_QUIET)
  if(constraint_python_test_deps EQUAL 0)
    set(constraint_python_tests_run ON)
  else()
    message(WARNING "numpy or pytest missing for ${Python3_EXECUTABLE} (python3-numpy, "
                    "python3-pytest; scripts/deps.sh installs them): the Python tests are not added")
  endif()
endif()
if(constraint_python_tests_run)
  file(GLOB constraint_python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${constraint_python_tests})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME Python.${test_name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(Python.${test_name} PROPERTIES TIMEOUT 600 LABELS fast
      ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:constraint_python>;CONSTRAINT_DATA_DIR=${PROJECT_SOURCE_DIR}/data;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

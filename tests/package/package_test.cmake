# The installed package from outside: installs the build into a fresh prefix, then
# configures, builds and runs the consumers in cxx/ and c/ against that prefix only.
# Run as cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=... -DC=... -DLIBDIR=lib
#              [-DLAUNCHER=ccache] [-DCONFIG=Release] -P package_test.cmake
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR CXX C LIBDIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "package_test.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()
set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${prefix})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok\n${out}")
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} --config ${CONFIG})
run("installed program" ${prefix}/bin/constraint --version)

set(common -DCMAKE_BUILD_TYPE=${CONFIG} -DCMAKE_PREFIX_PATH=${prefix})
if(LAUNCHER)
  list(APPEND common -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER} -DCMAKE_C_COMPILER_LAUNCHER=${LAUNCHER})
endif()
# Fresh consumer builds each time, so that a stale cache cannot hide a broken package.
file(REMOVE_RECURSE ${WORK_DIR}/cxx ${WORK_DIR}/c ${WORK_DIR}/c-pc)

run("configure the C++ consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/cxx
    -B ${WORK_DIR}/cxx ${common} -DCMAKE_CXX_COMPILER=${CXX})
run("build the C++ consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/cxx)
run("run the C++ consumer" ${WORK_DIR}/cxx/cxx_consumer
    ${SOURCE_DIR}/data/mechanisms/spherical-wrist.json 2)

run("configure the C consumer (find_package)" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/c
    -B ${WORK_DIR}/c ${common} -DCMAKE_C_COMPILER=${C})
run("build the C consumer (find_package)" ${CMAKE_COMMAND} --build ${WORK_DIR}/c)
run("run the C consumer (find_package)" ${WORK_DIR}/c/c_consumer
    ${SOURCE_DIR}/data/assemblies/four-bar.json 2 1)

# pkg-config from the prefix alone: its own directory, not the system's default path
# before it.
set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
run("configure the C consumer (pkg-config)" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/package/c
    -B ${WORK_DIR}/c-pc ${common} -DCMAKE_C_COMPILER=${C} -DUSE_PKG_CONFIG=ON)
run("build the C consumer (pkg-config)" ${CMAKE_COMMAND} --build ${WORK_DIR}/c-pc)
run("run the C consumer (pkg-config)" ${WORK_DIR}/c-pc/c_consumer
    ${SOURCE_DIR}/data/assemblies/four-bar.json 2 1)

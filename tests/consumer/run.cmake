# ctest driver for the package tests (tests/CMakeLists.txt, consumer_*):
#   -DMODE=install -DBUILD_DIR -DPREFIX            install the build tree into a fresh prefix
#   -DMODE=example -DPREFIX -DWORK -DSOURCE -DPROGRAM [-DFIT_INPUT] [-DOUTPUTS] [-DLAUNCHER]
#       configure and build the example in SOURCE against PREFIX, run PROGRAM. With FIT_INPUT the
#       installed bsfit first fits it to WORK/input.json and the program runs on
#       "WORK/input.json WORK/out"; every file in OUTPUTS (comma-separated, relative to WORK)
#       must then exist. LAUNCHER: the build's compiler launcher (ccache), passed on.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed: ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

if(MODE STREQUAL "install")
  file(REMOVE_RECURSE "${PREFIX}")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${PREFIX}")
  return()
endif()

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
run(${CMAKE_COMMAND} -S "${SOURCE}" -B "${WORK}/build" -G Ninja -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${PREFIX} "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
run(${CMAKE_COMMAND} --build "${WORK}/build")
set(args)
if(FIT_INPUT)
  run("${PREFIX}/bin/bsfit" "${FIT_INPUT}" -o "${WORK}/input.json" --quiet)
  set(args "${WORK}/input.json" "${WORK}/out")
endif()
run("${WORK}/build/${PROGRAM}" ${args})
string(REPLACE "," ";" outputs "${OUTPUTS}")
foreach(f ${outputs})
  if(NOT EXISTS "${WORK}/${f}")
    message(FATAL_ERROR "${PROGRAM} did not write ${f}")
  endif()
endforeach()

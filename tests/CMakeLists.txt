# One test file per header or tool. test_<header>.cpp files test bsolid::core alone;
# io_<name>.cpp files test the adapters in bsolid::io; view_<part>.cpp files the parts of
# bsolid_view that need no window; cli_*.cmake files drive the tools.
find_package(GTest REQUIRED)
include(GoogleTest)

set(BSOLID_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data")
get_filename_component(BSOLID_SHARED_DATA "${BSOLID_SHARED_DATA}" ABSOLUTE)

function(bsolid_add_gtest name)
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${BSOLID_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    BSOLID_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    BSOLID_DATA="${PROJECT_SOURCE_DIR}/data"
    BSOLID_SHARED_DATA="${BSOLID_SHARED_DATA}"
    BSOLID_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

file(GLOB core_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${core_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE bsolid::core)
  bsolid_add_gtest(${name})
endforeach()

# test_solvers also calls the compiled form of the solvers and evaluate_points, from a file built as a user of
# bsolid::core_compiled is (BSOLID_COMPILED_CORE), in one program with the header-only form.
target_sources(test_solvers PRIVATE solvers/compiled_form.cpp)
set_source_files_properties(solvers/compiled_form.cpp PROPERTIES
  COMPILE_DEFINITIONS BSOLID_COMPILED_CORE)
target_link_libraries(test_solvers PRIVATE $<TARGET_FILE:bsolid_core_compiled>)
add_dependencies(test_solvers bsolid_core_compiled)

if(BSOLID_BUILD_IO)
  file(GLOB io_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io_*.cpp)
  find_package(VTK 9 REQUIRED COMPONENTS ${BSOLID_VTK_COMPONENTS})
  foreach(src ${io_tests})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    # Tests may read outputs back with VTK and OpenMesh readers directly.
    target_link_libraries(${name} PRIVATE bsolid::bsolid ${VTK_LIBRARIES} OpenMeshCore)
    bsolid_add_gtest(${name})
  endforeach()
  # The tests of the label-volume reader's private parts (src/io/inputs/) include their headers,
  # "io/inputs/...", as the library's sources do.
  foreach(name io_label_image io_label_mask io_slice_contours io_slicing_axis)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  endforeach()
  # So do the tests of the .osim reader's parts (src/io/osim/), "io/osim/...", which parse XML.
  find_package(tinyxml2 CONFIG REQUIRED)
  foreach(name io_osim_xml io_osim_functions io_osim_kinematics io_osim_readers)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${name} PRIVATE tinyxml2::tinyxml2)
  endforeach()
  # view_<part>.cpp files test a part of bsolid_view that needs no window (src/view/<part>.cpp,
  # "view/<part>.hpp"): the test builds that source itself and links bsolid::bsolid, not
  # bsolid_view, so that it runs without VTK's rendering or an X display.
  file(GLOB view_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/view_*.cpp)
  foreach(src ${view_tests})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "^view_" "" part ${name})
    add_executable(${name} ${src} ${PROJECT_SOURCE_DIR}/src/view/${part}.cpp)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(${name} PRIVATE bsolid::bsolid)
    bsolid_add_gtest(${name})
  endforeach()
  # CLI end-to-end tests: each cli_<tool>.py runs the installed-layout tools as a user would.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.py)
  foreach(script ${cli_tests})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${script}
      --bin $<TARGET_FILE_DIR:bsfit> --data ${PROJECT_SOURCE_DIR}/data
      --test-data ${CMAKE_CURRENT_SOURCE_DIR}/data --shared-data ${BSOLID_SHARED_DATA}
      --work ${CMAKE_CURRENT_BINARY_DIR}/cli/${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
  endforeach()
  # Its cases each have a hang guard of their own (400 s); together they took 130 s on 2 cores.
  set_tests_properties(cli_fuzz_regressions PROPERTIES TIMEOUT 1500)
  # The sections on the shared real data (BSOLID_SHARED_DATA), one test each (`ctest -L shared`):
  # shared_<tool>.py --section NAME exits 77 without its data, so ctest shows it skipped, not passed.
  set(shared_sections bsfit_volume:tibialis_anterior bsfit_volume:anconeus
    bsfit_labels:totalsegmentator bsrender:opensim_bones bssketch:opensim_bones bssketch:gait2392
    profiles:gait2392)
  foreach(entry ${shared_sections})
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 tool)
    list(GET parts 1 section)
    set(name shared_${tool}_${section})
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/shared_${tool}.py
      --section ${section} --bin $<TARGET_FILE_DIR:bsfit> --data ${PROJECT_SOURCE_DIR}/data
      --test-data ${CMAKE_CURRENT_SOURCE_DIR}/data --shared-data ${BSOLID_SHARED_DATA}
      --work ${CMAKE_CURRENT_BINARY_DIR}/cli/${name})
    set_tests_properties(${name} PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 LABELS shared)
  endforeach()
  # Issue 15's regression corpus: `ctest -L fuzz` runs it (and the fuzz targets' corpora, fuzz/).
  set_tests_properties(cli_fuzz_regressions PROPERTIES LABELS fuzz)
  # Issue 28's black-box CLI fuzzer (fuzz/cli_fuzz.py, `ctest -L fuzz`): mutated inputs and command
  # lines through every tool, each run under a 10 s clock and 4 GB of address space. A fixed count of
  # cases from seed 1 (so CI runs the cases a local run does), about 75 s on 2 cores;
  # BSOLID_CLI_FUZZ_SCALE=N in the environment runs N times as many.
  add_test(NAME cli_fuzz COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/fuzz/cli_fuzz.py
    --bin $<TARGET_FILE_DIR:bsfit> --source ${PROJECT_SOURCE_DIR} --shared ${BSOLID_SHARED_DATA}
    --work ${CMAKE_CURRENT_BINARY_DIR}/cli/cli_fuzz --cases 300 --seed 1 --jobs 2)
  set_tests_properties(cli_fuzz PROPERTIES LABELS fuzz TIMEOUT 900 PROCESSORS 2 SKIP_RETURN_CODE 77)
  # Issue 27's hard shapes (`ctest -L hard`): two fits at a time, so two processors; the sanitizer
  # builds, several times slower, fit them at 5 mm slices only (BSOLID_SANITIZED).
  set_tests_properties(cli_hard_shapes cli_hard_shapes_thigh PROPERTIES LABELS hard PROCESSORS 2)
  # Issue 28's bounded-work cases under ulimit -v and signals (`ctest -L bounded`).
  set_tests_properties(cli_memory_limit cli_interrupt PROPERTIES LABELS bounded)
  if(BSOLID_SANITIZE)
    set_tests_properties(cli_hard_shapes PROPERTIES ENVIRONMENT BSOLID_SANITIZED=1)
    # Address-space limits (ulimit -v) cannot hold ASan's shadow memory: the test skips (77).
    set_tests_properties(cli_memory_limit PROPERTIES ENVIRONMENT BSOLID_SANITIZED=1)
    # So can the fuzzer's limit per case: it runs against the Release tools only (skips, 77).
    set_tests_properties(cli_fuzz PROPERTIES ENVIRONMENT BSOLID_SANITIZED=1)
  endif()
endif()

# OpenSim round trip (tests/osim): OpenSim 4.6 from PyPI, installed by the first test that needs
# it into a venv under the build tree, is the reference; they skip only when pip cannot reach it.
add_executable(hill_probe osim/hill_probe.cpp)
target_link_libraries(hill_probe PRIVATE bsolid::core)
target_compile_options(hill_probe PRIVATE ${BSOLID_WARNINGS})
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(BSOLID_OSIM_VENV ${CMAKE_CURRENT_BINARY_DIR}/opensim-venv)
add_test(NAME osim_hill COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/osim/osim_hill.py
  --probe $<TARGET_FILE:hill_probe> --venv ${BSOLID_OSIM_VENV}
  --work ${CMAKE_CURRENT_BINARY_DIR}/osim/hill)
set_tests_properties(osim_hill PROPERTIES TIMEOUT 1800 SKIP_RETURN_CODE 77)
if(BSOLID_BUILD_IO)
  add_test(NAME osim_pose COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/osim/osim_pose.py
    --bsosim $<TARGET_FILE:bsosim> --venv ${BSOLID_OSIM_VENV} --shared-data ${BSOLID_SHARED_DATA}
    --work ${CMAKE_CURRENT_BINARY_DIR}/osim/pose)
  set_tests_properties(osim_pose PROPERTIES TIMEOUT 1800 SKIP_RETURN_CODE 77)
  add_test(NAME osim_muscle COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/osim/osim_muscle.py
    --bin $<TARGET_FILE_DIR:bsosim> --venv ${BSOLID_OSIM_VENV} --shared-data ${BSOLID_SHARED_DATA}
    --work ${CMAKE_CURRENT_BINARY_DIR}/osim/muscle)
  set_tests_properties(osim_muscle PROPERTIES TIMEOUT 1800 SKIP_RETURN_CODE 77)
  add_test(NAME osim_personalise COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/osim/osim_personalise.py
    --bin $<TARGET_FILE_DIR:bsosim> --venv ${BSOLID_OSIM_VENV} --shared-data ${BSOLID_SHARED_DATA}
    --maps ${PROJECT_SOURCE_DIR}/data/maps --work ${CMAKE_CURRENT_BINARY_DIR}/osim/personalise)
  set_tests_properties(osim_personalise PROPERTIES TIMEOUT 1800 SKIP_RETURN_CODE 77)
  # The cohort workflow (workflow/Snakefile) under Snakemake 9 from PyPI, in a venv made once under
  # the build tree (`ctest -L workflow`); skipped without the shared data or PyPI.
  add_test(NAME workflow_cohort COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/workflow/workflow_cohort.py
    --bin $<TARGET_FILE_DIR:bsfit> --workflow ${PROJECT_SOURCE_DIR}/workflow --maps ${PROJECT_SOURCE_DIR}/data/maps
    --shared-data ${BSOLID_SHARED_DATA} --venv ${CMAKE_CURRENT_BINARY_DIR}/workflow-venv
    --work ${CMAKE_CURRENT_BINARY_DIR}/workflow/cohort)
  set_tests_properties(workflow_cohort PROPERTIES TIMEOUT 1800 SKIP_RETURN_CODE 77 LABELS workflow
    PROCESSORS 2)
  # The same on a one-node SLURM cluster the test starts (slurm-wlm, munge), or locally where the
  # daemons cannot start; one SLURM test at a time.
  add_test(NAME workflow_slurm COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/workflow/workflow_slurm.py
    --bin $<TARGET_FILE_DIR:bsfit> --workflow ${PROJECT_SOURCE_DIR}/workflow --maps ${PROJECT_SOURCE_DIR}/data/maps
    --shared-data ${BSOLID_SHARED_DATA} --venv ${CMAKE_CURRENT_BINARY_DIR}/workflow-venv
    --work ${CMAKE_CURRENT_BINARY_DIR}/workflow/slurm)
  # It waits on the executor's status checks most of the time: one processor.
  set_tests_properties(workflow_slurm PROPERTIES TIMEOUT 1800 SKIP_RETURN_CODE 77 LABELS workflow
    PROCESSORS 1 RESOURCE_LOCK slurm_cluster)
endif()

# The examples/ are the package tests: consumer_install installs the build tree once into a fresh
# prefix (a fixture), then each consumer_<example> configures and builds an example against it with
# find_package(bsolid) and runs it. core_fit and fibre_architecture use bsolid::core alone;
# io_convert converts a solid that the installed bsfit fits from the bundled contours.
set(consumer_prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer/prefix)
set(consumer_driver ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
add_test(NAME consumer_install COMMAND ${CMAKE_COMMAND} -DMODE=install
  -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${consumer_prefix} -P ${consumer_driver})
set_tests_properties(consumer_install PROPERTIES TIMEOUT 600 RESOURCE_LOCK install_tree
  FIXTURES_SETUP bsolid_installed)
set(consumer_examples core_fit fibre_architecture)
if(BSOLID_BUILD_IO)
  list(APPEND consumer_examples io_convert)
endif()
foreach(example ${consumer_examples})
  set(extra)
  if(example STREQUAL "io_convert")
    set(extra -DFIT_INPUT=${PROJECT_SOURCE_DIR}/data/soleus-contours.json
              -DOUTPUTS=out.vtu,out.bezier.vtu)
  endif()
  add_test(NAME consumer_${example} COMMAND ${CMAKE_COMMAND} -DMODE=example
    -DPREFIX=${consumer_prefix} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer/${example}
    -DSOURCE=${PROJECT_SOURCE_DIR}/examples/${example} -DPROGRAM=${example} ${extra}
    "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
    -P ${consumer_driver})
  set_tests_properties(consumer_${example} PROPERTIES TIMEOUT 600 RESOURCE_LOCK install_tree
    FIXTURES_REQUIRED bsolid_installed)
endforeach()

# Every public core header compiles on its own: one generated translation unit per header (the
# parts of contraction.hpp in contraction/ too, as contraction_<part>.cpp).
file(GLOB core_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/bsolid/*.hpp
  ${PROJECT_SOURCE_DIR}/include/bsolid/contraction/*.hpp)
set(header_units)
foreach(h ${core_headers})
  file(RELATIVE_PATH header ${PROJECT_SOURCE_DIR}/include/bsolid ${h})
  string(REGEX REPLACE "\\.hpp$" "" header ${header})
  string(REPLACE "/" "_" name ${header})
  set(unit ${CMAKE_CURRENT_BINARY_DIR}/headers/${name}.cpp)
  file(CONFIGURE OUTPUT ${unit} CONTENT "#include <bsolid/${header}.hpp>\n")
  list(APPEND header_units ${unit})
endforeach()
add_library(core_headers_compile_alone OBJECT ${header_units})
target_link_libraries(core_headers_compile_alone PRIVATE bsolid::core)
target_compile_options(core_headers_compile_alone PRIVATE ${BSOLID_WARNINGS})
# And against the compiled core, where the headers see only the solvers' declarations.
add_library(core_headers_compile_alone_compiled OBJECT ${header_units})
target_link_libraries(core_headers_compile_alone_compiled PRIVATE bsolid::core_compiled)
target_compile_options(core_headers_compile_alone_compiled PRIVATE ${BSOLID_WARNINGS})

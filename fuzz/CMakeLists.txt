# libFuzzer targets, one per reader family: JSON inputs, label volumes, meshes, OpenSim models,
# label tables
# (-DBSOLID_BUILD_FUZZ=ON, clang only: the top level adds -fsanitize=fuzzer-no-link,address to
# everything so the readers are instrumented too).
#   ctest -L fuzz           each target once over its seeds and kept corpus (the regressions)
#   ctest -L fuzz-run       a bounded run of each: a fixed number of inputs from seed 1, about 25 s
#                           on a 2-core machine, so that CI's run is the one measured here
#                           (BSOLID_FUZZ_SCALE multiplies the counts; -max_total_time caps a slow one)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(BSOLID_FUZZ_SCALE 1 CACHE STRING "Multiplies the inputs of each bounded fuzz run (ctest -L fuzz-run)")
# Inputs per target in about 25 s at -O1 with ASan (measured: json 5,386, volume ~350, mesh
# 5,254-9,012, osim ~37,000 in 25 s).
set(fuzz_runs_json 4000)
set(fuzz_runs_volume 300)
set(fuzz_runs_mesh 4000)
set(fuzz_runs_osim 30000)
set(fuzz_runs_labels 30000)
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_custom_target(fuzz_seeds ALL
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.py ${PROJECT_SOURCE_DIR} ${seeds}
  COMMENT "fuzz seeds from data/ and tests/data/fuzz-regressions/")
foreach(t json volume mesh osim labels)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE bsolid::bsolid)
  target_compile_options(fuzz_${t} PRIVATE ${BSOLID_WARNINGS} -fsanitize=fuzzer)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_${t} fuzz_seeds)
  # fuzz/corpus/TARGET/: inputs a run found (crashers once fixed, new coverage), kept in git.
  set(kept)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set(kept ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  endif()
  # -runs=0: every input of the directories once, no mutation; any crash fails the test.
  add_test(NAME fuzz_${t}_regressions
    COMMAND fuzz_${t} -runs=0 -rss_limit_mb=2048 -timeout=30 ${seeds}/${t} ${kept})
  set_tests_properties(fuzz_${t}_regressions PROPERTIES LABELS fuzz TIMEOUT 600
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  # New inputs go to a scratch corpus in the build tree; a crash leaves crash-* there to keep.
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch/${t})
  file(MAKE_DIRECTORY ${scratch})
  # fuzz/TARGET.dict: the words a reader looks for (keys, element names), so that byte mutations
  # build inputs that get past the parser to the checks behind it.
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${t}.dict)
  endif()
  math(EXPR runs "${fuzz_runs_${t}} * ${BSOLID_FUZZ_SCALE}")
  add_test(NAME fuzz_${t}_run
    COMMAND fuzz_${t} -runs=${runs} -max_total_time=120 -seed=1 -rss_limit_mb=2048 -timeout=20 ${dict}
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/ -print_final_stats=1 ${scratch} ${seeds}/${t} ${kept})
  set_tests_properties(fuzz_${t}_run PROPERTIES LABELS fuzz-run TIMEOUT 300
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endforeach()

# Google Benchmark suite (not part of ctest): cmake -DBSOLID_BUILD_BENCH=ON, then
#   build/bench/bsolid_bench --benchmark_counters_tabular=true
find_package(benchmark REQUIRED)
add_executable(bsolid_bench bench_fit.cpp bench_evaluate.cpp bench_certificate.cpp bench_nearest.cpp
               alloc_counter.cpp)
target_link_libraries(bsolid_bench PRIVATE bsolid::core benchmark::benchmark benchmark::benchmark_main)
target_compile_options(bsolid_bench PRIVATE ${BSOLID_WARNINGS})
# The old fold certificate, the baseline of bench_certificate.cpp, lives beside its test.
target_include_directories(bsolid_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# Accuracy of the two Stage-3 samplings (prints a table; see README).
add_executable(bsolid_sampling_accuracy sampling_accuracy.cpp)
target_link_libraries(bsolid_sampling_accuracy PRIVATE bsolid::core)

find_package(benchmark REQUIRED)
add_executable(droptort_bench bench_kernel.cpp)
target_link_libraries(droptort_bench PRIVATE droptort_core benchmark::benchmark)
# BM_divider's lane loop vectorized as the kernel's are (CMakeLists.txt: DROPTORT_LANE_LOOP_FLAGS).
set_source_files_properties(bench_kernel.cpp PROPERTIES COMPILE_OPTIONS "${DROPTORT_LANE_LOOP_FLAGS}")
add_executable(droptort_bench_savings bench_savings.cpp)
target_link_libraries(droptort_bench_savings PRIVATE droptort_search)

find_package(benchmark REQUIRED)
add_executable(droptort_bench bench_kernel.cpp)
target_link_libraries(droptort_bench PRIVATE droptort_core benchmark::benchmark)

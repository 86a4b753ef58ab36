# Google Benchmark micro-benchmarks of the DEM core (force computation, neighbour rebuild, one step,
# the contact kernel) on the study's 60,500-particle state. Run: build/bench/bench_kernels
find_package(benchmark REQUIRED)
add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE slagdem_core benchmark::benchmark)
target_compile_options(bench_kernels PRIVATE -Wall -Wextra)

# Google Benchmark targets (not tests): `cmake --build build --target bench_astar && build/bench/bench_astar`.
add_executable(bench_astar astar_bench.cpp)
target_link_libraries(bench_astar PRIVATE gmaponet::baselines benchmark::benchmark)
target_compile_definitions(bench_astar PRIVATE GMAPONET_DATA_DIR="${GMAPONET_DATA_DIR}")
gmaponet_warnings(bench_astar)

add_executable(bench_smoother smoother_bench.cpp)
target_link_libraries(bench_smoother PRIVATE gmaponet::opt benchmark::benchmark)
gmaponet_warnings(bench_smoother)

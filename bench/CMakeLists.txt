find_package(benchmark REQUIRED)

# Scenes shared by the benchmarks (and usable by tests).
add_library(grainlab_bench_scenes STATIC dense_packing.cpp core_placement.cpp)
target_link_libraries(grainlab_bench_scenes PUBLIC grainlab_core Threads::Threads PRIVATE grainlab_warnings)
# The benchmarks sit above every layer: "bench/dense_packing.hpp" from the root.
target_include_directories(grainlab_bench_scenes PUBLIC ${PROJECT_SOURCE_DIR})

add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE grainlab_bench_scenes benchmark::benchmark grainlab_warnings)

add_executable(bench_side_by_side side_by_side.cpp)
target_link_libraries(bench_side_by_side PRIVATE grainlab_bench_scenes grainlab_warnings)

# 1 and 2 threads, quiet and beside a busy core (helper `threads`).
add_executable(bench_threads bench_threads.cpp)
target_link_libraries(bench_threads PRIVATE grainlab_bench_scenes benchmark::benchmark grainlab_warnings)

# The automatic step's bound alone.
add_executable(bench_bound bench_bound.cpp)
target_link_libraries(bench_bound PRIVATE grainlab_bench_scenes benchmark::benchmark grainlab_warnings)

# The round trip of a cache line between two cores (the host's two-thread mode).
add_executable(bench_core_latency core_latency.cpp)
target_link_libraries(bench_core_latency PRIVATE grainlab_bench_scenes grainlab_warnings)

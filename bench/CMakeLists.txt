find_package(benchmark REQUIRED)

# Scenes shared by the benchmarks (and usable by tests).
add_library(grainlab_bench_scenes STATIC dense_packing.cpp)
target_link_libraries(grainlab_bench_scenes PUBLIC grainlab_core PRIVATE grainlab_warnings)

add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE grainlab_bench_scenes benchmark::benchmark grainlab_warnings)

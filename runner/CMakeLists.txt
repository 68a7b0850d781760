# grainlab_runner: the run loop, observers and their outputs, without Lua.
# It links what it includes: the core and the writers.
add_library(grainlab_runner STATIC
  frames.cpp
  outputs.cpp
  progress.cpp
  provenance.cpp
  run_loop.cpp
)
grainlab_layer_include(grainlab_runner runner)
target_link_libraries(grainlab_runner PUBLIC grainlab_core grainlab_io PRIVATE grainlab_warnings)

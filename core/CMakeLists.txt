# The engine: no Lua, VTK or HDF5 in here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_library(grainlab_core STATIC
  archive.cpp
  broad_phase.cpp
  clump_template.cpp
  clumps.cpp
  contact_kernels.cpp
  contact_model.cpp
  contact_models.cpp
  model_hertz_mindlin.cpp
  model_linear.cpp
  model_linear_avx512.cpp
  disks.cpp
  field_measure.cpp
  fill.cpp
  integrator.cpp
  material.cpp
  region.cpp
  memory.cpp
  rolling_equivalence.cpp
  measure.cpp
  scene.cpp
  servo.cpp
  shear_cell.cpp
  state_hash.cpp
  stepper.cpp
  tensor2.cpp
  thread_governor.cpp
  thread_team.cpp
  time_step.cpp
  wall.cpp
)
grainlab_layer_include(grainlab_core core)
target_link_libraries(grainlab_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE grainlab_warnings)

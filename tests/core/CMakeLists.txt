# Physics tests of the engine: every test compares a measured number with
# theory or with an independent computation written in the test.
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

add_executable(test_core
  scenes.cpp
  test_broad_phase.cpp
  test_clump_integrator.cpp
  test_clumps.cpp
  test_collision.cpp
  test_contact_avx512.cpp
  test_hertz_mindlin.cpp
  test_determinism.cpp
  test_energy.cpp
  test_fill.cpp
  test_hard_cases.cpp
  test_intent.cpp
  test_invariance.cpp
  test_momentum.cpp
  test_rolling.cpp
  test_shear_cell.cpp
  test_tensor_measure.cpp
  test_threads.cpp
  test_time_step.cpp
  test_time_step_bound.cpp
  test_validation.cpp
  test_wall_contact.cpp
)
target_link_libraries(test_core PRIVATE grainlab_core GTest::gtest_main grainlab_warnings)
# The slowest tests take seconds, several times that under the sanitizers.
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
# Eigen's AVX-512 reductions inline GCC 12's _mm512_extractf64x4_pd, whose
# header initialises a variable with itself on purpose (`__Y = __Y`); GCC then
# warns "may be used uninitialized" at -O2 with -march=native ("is used
# uninitialized" in the sanitizer build). False positive, in the compiler's
# own header (core/integrator_avx512.hpp suppresses the same two), for the
# dense eigensolver of this test only.
set_source_files_properties(test_time_step_bound.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized;-Wno-uninitialized")

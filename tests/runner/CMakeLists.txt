# The runner driving whole runs without Lua. It reads the history back
# through HDF5's own reader, so it links HDF5 directly.
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
set(HDF5_PREFER_PARALLEL OFF)  # see io/CMakeLists.txt
find_package(HDF5 REQUIRED COMPONENTS C)
include(GoogleTest)

add_executable(test_runner test_runner.cpp)
target_link_libraries(test_runner PRIVATE grainlab_runner GTest::gtest_main HDF5::HDF5 grainlab_warnings)
gtest_discover_tests(test_runner)

# test_io reads what grainlab_io writes back through VTK's and HDF5's own
# readers, so it links both libraries directly.
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOXMLParser)
set(HDF5_PREFER_PARALLEL OFF)  # see io/CMakeLists.txt
find_package(HDF5 REQUIRED COMPONENTS C)
include(GoogleTest)

add_executable(test_io test_io.cpp)
target_link_libraries(test_io PRIVATE
  grainlab_io
  GTest::gtest_main
  VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOXMLParser
  HDF5::HDF5
)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(test_io PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
endif()
if(TARGET grainlab_warnings)  # the project's shared set, with its -Werror switch
  target_link_libraries(test_io PRIVATE grainlab_warnings)
endif()
gtest_discover_tests(test_io)

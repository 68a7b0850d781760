# grainlab_io: VTK time series and HDF5 histories. VTK and HDF5 stay private:
# the public headers only use standard types, so users need neither.

# FindHDF5 probes with the C compiler; enable C here when the including
# project did not (no C sources are compiled).
get_property(_grainlab_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
if(NOT "C" IN_LIST _grainlab_languages)
  enable_language(C)
endif()

find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMisc IOXML)
# Debian can have the MPI build of HDF5 next to the serial one (this machine
# has libhdf5-openmpi-dev, and hdf5.pc points at it); the history writer is
# serial, so ask for the serial build explicitly.
set(HDF5_PREFER_PARALLEL OFF)
find_package(HDF5 REQUIRED COMPONENTS C)
if(HDF5_IS_PARALLEL)
  message(FATAL_ERROR "grainlab_io needs a serial HDF5 (libhdf5-dev), found a parallel one: "
                      "${HDF5_C_INCLUDE_DIRS}")
endif()

add_library(grainlab_io STATIC
  atomic_file.cpp
  output_claim.cpp
  vtk_series.cpp
  vtk_writer_thread.cpp
  hdf5_history.cpp
  sha256.cpp
  checkpoint_file.cpp
)
# Users write #include "io/vtk_series.hpp"; io/ sees only its own headers and
# the core's, whose archive it writes (io/checkpoint_file.hpp), so it links the core.
grainlab_layer_include(grainlab_io io)
target_compile_features(grainlab_io PUBLIC cxx_std_17)
target_link_libraries(grainlab_io PUBLIC grainlab_core)
# Imported targets put their include directories in as SYSTEM, so VTK's and
# HDF5's own warnings stay out of ours.
target_link_libraries(grainlab_io PRIVATE
  VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc VTK::IOXML
  HDF5::HDF5
)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(grainlab_io PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
endif()
if(TARGET grainlab_warnings)  # the project's shared set, with its -Werror switch
  target_link_libraries(grainlab_io PRIVATE grainlab_warnings)
endif()

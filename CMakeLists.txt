cmake_minimum_required(VERSION 3.25)
# C is enabled because CMake's FindHDF5 needs it.
project(grainlab VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Developer mode (tools/build.sh, tools/test.sh and the presets set it): the
# tests, the benchmarks and warnings as errors. Off, a plain configure builds
# the executable alone and needs neither GoogleTest nor Google Benchmark.
option(GRAINLAB_DEVELOPER "Developer mode: tests, benchmarks, -Werror" OFF)
option(GRAINLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRAINLAB_TSAN "Build with ThreadSanitizer" OFF)
option(GRAINLAB_NATIVE "Tune for the building machine (-march=native)" ON)
option(GRAINLAB_WERROR "Treat warnings as errors" ${GRAINLAB_DEVELOPER})
option(GRAINLAB_TESTS "Build the tests" ${GRAINLAB_DEVELOPER})
option(GRAINLAB_BENCH "Build the benchmarks" ${GRAINLAB_DEVELOPER})

# Warnings for our own targets only (third-party headers come in as SYSTEM).
add_library(grainlab_warnings INTERFACE)
target_compile_options(grainlab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                       $<$<BOOL:${GRAINLAB_WERROR}>:-Werror>)
# Nothing reads errno after a math call; without this every sqrt in a contact
# kernel carries a branch to the library call that would set it.
add_compile_options(-fno-math-errno)
# The sanitizers keep -march=native when it is on, so that they check the
# code Release runs (the AVX-512 integrator on a CPU that has it).
if(GRAINLAB_NATIVE)
  add_compile_options(-march=native)
endif()
if(GRAINLAB_SANITIZE AND GRAINLAB_TSAN)
  message(FATAL_ERROR "GRAINLAB_SANITIZE (ASan+UBSan) and GRAINLAB_TSAN cannot be combined")
endif()
if(GRAINLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRAINLAB_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Layers, each on those before it: core <- io <- runner <- lua-bindings. A
# layer's include root (in the build tree) holds only a link to its own
# folder, and it links the layers it includes: an upward include (the core
# including io/..., io including runner/...) is "no such file", refused by the
# build, not only by convention.
function(grainlab_layer_include target folder)
  set(root "${PROJECT_BINARY_DIR}/layers/${folder}")
  file(MAKE_DIRECTORY "${root}")
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${folder}" "${root}/${folder}" SYMBOLIC)
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${root}>")
endfunction()
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(runner)
add_subdirectory(lua-bindings)
# Namespaced names, for a project that adds grainlab as a subdirectory.
add_library(grainlab::core ALIAS grainlab_core)
add_library(grainlab::io ALIAS grainlab_io)
add_library(grainlab::runner ALIAS grainlab_runner)
add_library(grainlab::lua ALIAS grainlab_lua)

if(GRAINLAB_TESTS)
  include(CTest)
  add_subdirectory(tests)
endif()
if(GRAINLAB_BENCH)
  add_subdirectory(bench)
endif()

# Installation: `cmake --install build --prefix P` puts the executable in
# P/bin and everything it reads at run time under P/share/grainlab (the
# executable looks there, relative to itself: lua-bindings/main.cpp).
include(GNUInstallDirs)
# `cmake --install` and cpack install what is built; they do not build all
# (the tests and benchmarks) first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)
set(grainlab_share ${CMAKE_INSTALL_DATADIR}/grainlab)
install(TARGETS grainlab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scripts/ DESTINATION ${grainlab_share}/scripts PATTERN "__pycache__" EXCLUDE)
install(DIRECTORY examples/ DESTINATION ${grainlab_share}/examples)
install(PROGRAMS tools/pvpython DESTINATION ${grainlab_share}/tools)
install(FILES tools/pvpython_bootstrap.py DESTINATION ${grainlab_share}/tools)

# `cpack -G DEB` in the build folder: a Debian package of the same files,
# its library dependencies found by dpkg-shlibdeps.
set(CPACK_PACKAGE_NAME grainlab)
set(CPACK_PACKAGE_CONTACT "grainlab developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "2D discrete element research workbench scripted in Lua")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)

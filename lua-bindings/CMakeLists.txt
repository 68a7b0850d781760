# The Lua module and the `grainlab` executable. Debian's C++ build of Lua:
# Lua errors are C++ exceptions, so our destructors run when they unwind.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LUA REQUIRED IMPORTED_TARGET lua5.4-c++)

add_library(grainlab_lua STATIC
  lua_handles.cpp
  lua_module.cpp
  lua_scene.cpp
  lua_shear.cpp
  lua_util.cpp
  observers.cpp
  provenance.cpp
  run_loop.cpp
)
grainlab_layer_include(grainlab_lua lua-bindings)
target_link_libraries(grainlab_lua PUBLIC grainlab_runner grainlab_core grainlab_io PkgConfig::LUA PRIVATE grainlab_warnings)
# guarded<F> checks every binding's stack balance (lua_util.hpp) in debug and
# sanitizer builds, or when asked for.
option(GRAINLAB_STACK_CHECK "Check the Lua stack balance of every binding call" OFF)
if(GRAINLAB_STACK_CHECK OR GRAINLAB_SANITIZE OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_definitions(grainlab_lua PUBLIC GRAINLAB_STACK_CHECK)
endif()
target_compile_definitions(grainlab_lua PRIVATE GRAINLAB_VERSION="${PROJECT_VERSION}"
                                                GRAINLAB_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")

add_executable(grainlab main.cpp)
target_link_libraries(grainlab PRIVATE grainlab_lua grainlab_warnings)
target_compile_definitions(grainlab PRIVATE GRAINLAB_VERSION="${PROJECT_VERSION}"
                                            GRAINLAB_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
# The commit the outputs record (lua-bindings/provenance.cpp), as of the
# build, not of the last configure: write_commit.cmake runs at every build and
# rewrites grainlab_commit.inc only when HEAD or its "-dirty" changes.
add_custom_target(grainlab_commit_header
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/grainlab_commit.inc
          -P ${CMAKE_CURRENT_SOURCE_DIR}/write_commit.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/grainlab_commit.inc
  VERBATIM)
add_dependencies(grainlab_lua grainlab_commit_header)
target_include_directories(grainlab_lua PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

# build/grainlab, where the README says it is.
set_target_properties(grainlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

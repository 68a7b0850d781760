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
# The commit the outputs record (lua-bindings/provenance.cpp), as of the last
# configure (tools/build.sh and tools/test.sh configure every time), with
# "-dirty" when the tree had uncommitted changes. Only provenance.cpp sees it,
# so a new commit recompiles one file.
set(grainlab_commit "unknown")
find_package(Git QUIET)
if(Git_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  OUTPUT_VARIABLE head RESULT_VARIABLE failed OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT failed)
    set(grainlab_commit ${head})
    execute_process(COMMAND ${GIT_EXECUTABLE} diff --quiet HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    RESULT_VARIABLE dirty ERROR_QUIET)
    if(dirty)
      string(APPEND grainlab_commit "-dirty")
    endif()
  endif()
endif()
set_source_files_properties(provenance.cpp PROPERTIES COMPILE_DEFINITIONS GRAINLAB_GIT_COMMIT="${grainlab_commit}")

# build/grainlab, where the README says it is.
set_target_properties(grainlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Random-call fuzzing of the Lua API (fuzz_api.lua): two seeds, each in its
# own scratch directory, since calls with default output paths write into the
# working directory.
foreach(run "1;3000" "2;5000")
  list(GET run 0 seed)
  list(GET run 1 calls)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/seed${seed})
  file(MAKE_DIRECTORY ${work})
  add_test(NAME fuzz_api_seed${seed}
           COMMAND grainlab ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_api.lua seed=${seed} calls=${calls} dir=${work}/out
           WORKING_DIRECTORY ${work})
  set_tests_properties(fuzz_api_seed${seed} PROPERTIES TIMEOUT 120 LABELS fuzz)
endforeach()

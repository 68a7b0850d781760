# Lua script tests, run by the real grainlab executable.
set(lua_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(exe $<TARGET_FILE:grainlab>)

foreach(t api_errors resting_disk determinism)
  add_test(NAME lua_${t} COMMAND grainlab ${lua_dir}/${t}.lua WORKING_DIRECTORY ${lua_dir})
endforeach()
add_test(NAME lua_outputs COMMAND grainlab ${lua_dir}/outputs.lua dir=${CMAKE_CURRENT_BINARY_DIR}/out-test)

# Servo, measurements, sample generation and the biaxial protocol.
foreach(t servo stress_tensor strains generation)
  add_test(NAME lua_${t} COMMAND grainlab ${lua_dir}/${t}.lua WORKING_DIRECTORY ${lua_dir})
endforeach()
# Runs the protocol twice in separate processes (bit-for-bit repeatability).
add_test(NAME lua_biaxial_small COMMAND grainlab ${lua_dir}/biaxial_small.lua exe=${exe}
         out=${CMAKE_CURRENT_BINARY_DIR}/biaxial-small WORKING_DIRECTORY ${lua_dir})

# Runs of grainlab whose exit status and output are checked by expect.lua.
function(expect name script args status pattern)
  add_test(NAME lua_${name} COMMAND grainlab ${lua_dir}/expect.lua exe=${exe} script=${lua_dir}/${script}
           "args=${args}" status=${status} "pattern=${pattern}")
endfunction()
expect(error_location error_location.lua "" fail "error_location%.lua:3: disk: radius must be > 0, got %-1")
expect(error_traceback error_location.lua "" fail "stack traceback")
expect(params_override params.lua "count=25 want_count=25 name=b want_name=b" ok "params: ok")
expect(params_unknown params.lua "cout=25" fail "unknown parameter 'cout'")
expect(params_type params.lua "count=many" fail "parameter count must be a number")
expect(params_undeclared no_params.lua "x=1" fail "declares no parameters")
expect(missing_script no_such_file.lua "" fail "cannot open")
add_test(NAME lua_checkpoint COMMAND grainlab ${lua_dir}/checkpoint.lua dir=${CMAKE_CURRENT_BINARY_DIR}
         WORKING_DIRECTORY ${lua_dir})
expect(guard_domain guard_domain.lua "" fail "step [0-9]+: body [0-9]+ left the domain at")
add_test(NAME lua_output_faults COMMAND grainlab ${lua_dir}/output_faults.lua WORKING_DIRECTORY ${lua_dir})
# The reference hash was recorded with the default (-march=native) build; the
# sanitizer build targets baseline x86-64, whose arithmetic differs in the
# last bits, so it has no reference to compare with.
if(GRAINLAB_NATIVE AND NOT GRAINLAB_SANITIZE)
  add_test(NAME lua_reference_hash COMMAND grainlab ${lua_dir}/reference_hash.lua WORKING_DIRECTORY ${lua_dir})
endif()
add_test(NAME lua_interrupt COMMAND grainlab ${lua_dir}/interrupt.lua exe=${exe} dir=${CMAKE_CURRENT_BINARY_DIR})

# Lua script tests, run by the real grainlab executable.
set(lua_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(exe $<TARGET_FILE:grainlab>)

foreach(t api_errors resting_disk determinism)
  add_test(NAME lua_${t} COMMAND grainlab ${lua_dir}/${t}.lua WORKING_DIRECTORY ${lua_dir})
endforeach()
add_test(NAME lua_outputs COMMAND grainlab ${lua_dir}/outputs.lua dir=${CMAKE_CURRENT_BINARY_DIR}/out-test)
add_test(NAME lua_provenance COMMAND grainlab ${lua_dir}/provenance.lua dir=${CMAKE_CURRENT_BINARY_DIR}/out-provenance)
add_test(NAME lua_contacts COMMAND grainlab ${lua_dir}/contacts.lua WORKING_DIRECTORY ${lua_dir})
add_test(NAME lua_gravity_change COMMAND grainlab ${lua_dir}/gravity_change.lua WORKING_DIRECTORY ${lua_dir})
# examples/settle, biaxial and simple_shear run small: each history's provenance
# and every column's units and description (h5dump -A); a separate results file.
add_test(NAME lua_history_metadata COMMAND grainlab ${lua_dir}/history_metadata.lua exe=${exe}
         examples=${PROJECT_SOURCE_DIR}/examples dir=${CMAKE_CURRENT_BINARY_DIR}/out-history-metadata)
add_test(NAME lua_frames COMMAND grainlab ${lua_dir}/frames.lua exe=${exe} examples=${PROJECT_SOURCE_DIR}/examples
         dir=${CMAKE_CURRENT_BINARY_DIR}/out-frames)

# Servo, measurements, sample generation and the biaxial protocol.
foreach(t servo stress_tensor strains generation protocol_library shear_cell)
  add_test(NAME lua_${t} COMMAND grainlab ${lua_dir}/${t}.lua WORKING_DIRECTORY ${lua_dir})
endforeach()
# The simple shear protocol: sigma_v held, theta_sigma's rotation, boundary vs
# inner strain rate, restart mid-shear bit-identical (a few seconds).
add_test(NAME lua_simple_shear_small COMMAND grainlab ${lua_dir}/simple_shear_small.lua
         dir=${CMAKE_CURRENT_BINARY_DIR}/simple-shear-small WORKING_DIRECTORY ${lua_dir})
# The simple shear servo's speed cap at a slow rate: sigma_v held (~5 s).
add_test(NAME lua_simple_shear_slow COMMAND grainlab ${lua_dir}/simple_shear_slow.lua WORKING_DIRECTORY ${lua_dir})
# Runs the protocol twice in separate processes (bit-for-bit repeatability).
add_test(NAME lua_biaxial_small COMMAND grainlab ${lua_dir}/biaxial_small.lua exe=${exe}
         out=${CMAKE_CURRENT_BINARY_DIR}/biaxial-small WORKING_DIRECTORY ${lua_dir})

# Runs of grainlab whose exit status and output are checked by expect.lua.
# Further arguments (absent=PATTERN, lines=N) go to expect.lua as they are.
function(expect name script args status pattern)
  add_test(NAME lua_${name} COMMAND grainlab ${lua_dir}/expect.lua exe=${exe} script=${lua_dir}/${script}
           "args=${args}" status=${status} "pattern=${pattern}" ${ARGN})
endfunction()
expect(error_location error_location.lua "" fail "error_location%.lua:3: disk: radius must be > 0, got %-1")
expect(error_traceback error_location.lua "" fail "stack traceback")
expect(params_override params.lua "count=25 want_count=25 name=b want_name=b" ok "params: ok")
expect(params_unknown params.lua "cout=25" fail "unknown parameter 'cout'")
expect(params_type params.lua "count=many" fail "parameter count must be a number")
expect(params_undeclared no_params.lua "x=1" 1 "grainlab.scene: key=value arguments were given" "absent=went on past")
expect(missing_script no_such_file.lua "" fail "cannot open")
add_test(NAME lua_checkpoint COMMAND grainlab ${lua_dir}/checkpoint.lua dir=${CMAKE_CURRENT_BINARY_DIR}
         WORKING_DIRECTORY ${lua_dir})
expect(guard_domain guard_domain.lua "" fail "step [0-9]+: body [0-9]+ left the domain at")
add_test(NAME lua_output_faults COMMAND grainlab ${lua_dir}/output_faults.lua WORKING_DIRECTORY ${lua_dir})
# The reference hash depends on whether the target has fused multiply-add
# (the compiler then contracts a*b+c): -march=native on an FMA CPU, or not
# (baseline x86-64, as tools/test.sh portable). Each class has its recorded hash.
include(CheckCXXSourceCompiles)
unset(grainlab_target_has_fma CACHE)   # the flags may differ from the last configure
if(GRAINLAB_NATIVE)
  set(CMAKE_REQUIRED_FLAGS -march=native)
endif()
check_cxx_source_compiles("#ifndef __FMA__\n#error no FMA\n#endif\nint main() { return 0; }" grainlab_target_has_fma)
unset(CMAKE_REQUIRED_FLAGS)
if(grainlab_target_has_fma)
  set(fp_class fma)
else()
  set(fp_class plain)
endif()
add_test(NAME lua_reference_hash COMMAND grainlab ${lua_dir}/reference_hash.lua fp=${fp_class}
         WORKING_DIRECTORY ${lua_dir})
add_test(NAME lua_interrupt COMMAND grainlab ${lua_dir}/interrupt.lua exe=${exe} dir=${CMAKE_CURRENT_BINARY_DIR})

# Outputs on a full disk (a link to /dev/full): the error, the previous
# checkpoint kept, no temporary file, no crash or noise from HDF5 at exit.
set(full_dir ${CMAKE_CURRENT_BINARY_DIR}/disk-full)
file(MAKE_DIRECTORY ${full_dir})
expect(disk_full_checkpoint disk_full.lua "mode=checkpoint dir=${full_dir}" 0 "disk_full checkpoint: ok"
       "absent=HDF5: infinite loop")
expect(disk_full_autosave disk_full.lua "mode=autosave dir=${full_dir}" 1
       "disk_full%.lua:47: checkpoint: cannot write '[^']*disk%-full%-autosave%.h5': No space left on device"
       "absent=HDF5: infinite loop")
expect(disk_full_history disk_full.lua "mode=history dir=${full_dir}" 1
       "HDF5 file '[^']*disk%-full%-history%.h5': cannot create the file: unable to create file: No space left on device"
       "absent=FL,FL")
set_tests_properties(lua_disk_full_checkpoint lua_disk_full_autosave lua_disk_full_history PROPERTIES
                     SKIP_REGULAR_EXPRESSION "skipped, this system has no /dev/full")
# However a script ends, its outputs are complete and the exit code is the one asked for.
add_test(NAME lua_exit_paths COMMAND grainlab ${lua_dir}/exit_paths.lua exe=${exe}
         dir=${CMAKE_CURRENT_BINARY_DIR}/exit-paths)
# Outputs that clash within a run (refused at declaration) or across processes (a lock).
add_test(NAME lua_output_clash COMMAND grainlab ${lua_dir}/output_clash.lua exe=${exe}
         dir=${CMAKE_CURRENT_BINARY_DIR}/output-clash WORKING_DIRECTORY ${lua_dir})
add_test(NAME lua_input_words COMMAND grainlab ${lua_dir}/input_words.lua dir=${CMAKE_CURRENT_BINARY_DIR}
         WORKING_DIRECTORY ${lua_dir})
expect(dt_warning_above dt_warning.lua "dt=1" fail
       "warning: step 0: the fixed dt = 1 s is [0-9.e+]+ times the rigorous stability bound")
expect(dt_warning_below dt_warning.lua "dt=1e-6" 0 "dt_warning: stepped" "absent=grainlab: warning")
# The biaxial protocol's assumptions and criteria (small samples), and the
# example's records of them.
add_test(NAME lua_biaxial_protocol COMMAND grainlab ${lua_dir}/biaxial_protocol.lua dir=${CMAKE_CURRENT_BINARY_DIR}
         WORKING_DIRECTORY ${lua_dir})
add_test(NAME lua_biaxial_example COMMAND grainlab ${lua_dir}/biaxial_example.lua exe=${exe}
         example=${PROJECT_SOURCE_DIR}/examples/biaxial.lua out=${CMAKE_CURRENT_BINARY_DIR}/biaxial-example
         WORKING_DIRECTORY ${lua_dir})
# examples/simple_shear.lua recipe=consolidation: the target porosity after consolidation.
add_test(NAME lua_simple_shear_porosity COMMAND grainlab ${lua_dir}/simple_shear_porosity.lua exe=${exe}
         example=${PROJECT_SOURCE_DIR}/examples/simple_shear.lua out=${CMAKE_CURRENT_BINARY_DIR}/simple-shear-porosity
         WORKING_DIRECTORY ${lua_dir})
expect(biaxial_sigma2_warning ../../examples/biaxial.lua
       "count=300 inertial_number=1e-3 final_strain=0.02 frames=1 tolerance=1e-4 out=${CMAKE_CURRENT_BINARY_DIR}/biaxial-warn"
       ok "biaxial.shear: warning: sigma_2 = .* off the confining stress")
# The first SIGINT stops endless Lua code and a long fill, with a clean shutdown.
add_test(NAME lua_interrupt_lua COMMAND grainlab ${lua_dir}/interrupt_lua.lua exe=${exe}
         dir=${CMAKE_CURRENT_BINARY_DIR}/interrupt-lua)
add_test(NAME lua_checkpoint_faults COMMAND grainlab ${lua_dir}/checkpoint_faults.lua dir=${CMAKE_CURRENT_BINARY_DIR}
         WORKING_DIRECTORY ${lua_dir})
# The study driver and its collector end to end, reduced (2 experiments x 2
# seeds, 200 grains), through GNU parallel; a rerun skips what is done.
add_test(NAME lua_study_small COMMAND grainlab ${lua_dir}/study_small.lua exe=${exe}
         examples=${PROJECT_SOURCE_DIR}/examples out=${CMAKE_CURRENT_BINARY_DIR}/study-small
         WORKING_DIRECTORY ${lua_dir})
# The accuracy study and its collector end to end, reduced (rate and skin
# knobs, 2 seeds, 300 grains): the changes and the I -> 0 extrapolation.
add_test(NAME lua_accuracy_small COMMAND grainlab ${lua_dir}/accuracy_small.lua exe=${exe}
         examples=${PROJECT_SOURCE_DIR}/examples out=${CMAKE_CURRENT_BINARY_DIR}/accuracy-small
         WORKING_DIRECTORY ${lua_dir})
# Handles and tokens that cannot alias; a fill that fails adds nothing.
add_test(NAME lua_handles COMMAND grainlab ${lua_dir}/handles.lua WORKING_DIRECTORY ${lua_dir})
# Every binding called once; in debug and sanitizer builds each checks its stack balance.
add_test(NAME lua_stack_balance COMMAND grainlab ${lua_dir}/stack_balance.lua dir=${CMAKE_CURRENT_BINARY_DIR}/stack-balance
         WORKING_DIRECTORY ${lua_dir})

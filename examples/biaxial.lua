-- The paper's biaxial test (SPEC "Biaxial test"): grains in a 1:2 sample with
-- frictionless walls (lateral ones at a tenth of the particles' stiffness),
-- isotropic consolidation to 1 MPa, then shear to 12% axial strain at a
-- chosen inertial number with the lateral walls servo-held at 1 MPa.
--   grainlab examples/biaxial.lua                          1500 disks with rolling resistance (RL)
--   grainlab examples/biaxial.lua family=clumps delta=1.10 binary clumps (CP)
--   grainlab examples/biaxial.lua count=5792               the paper's full size
--   grainlab examples/biaxial.lua recipe=consolidation porosity=0.17
--                                      porosity 0.17 after consolidation (not at generation)
--   grainlab examples/biaxial.lua ramp=0.002 tolerance=0.01   platen ramp, sigma_2 tolerance
-- Writes out/biaxial-<family>/: VTK frames (biaxial.pvd: consolidation and shear, each frame
-- labelled by its field data `phase`), history.h5 (with the results as
-- attributes, and whether the assumptions held: shear_confining_held,
-- shear_sigma2_max_deviation, consolidation_converged, consolidation_ended_by,
-- generation_relax_ended_by, porosity_generation, porosity_shear_start,
-- shear_inertial_number_median) and biaxial.png (q and eps_v against eps_1).
local sample = require("grainlab.sample")
local paper = require("grainlab.paper")
local biaxial = require("grainlab.biaxial")
local measure = require("grainlab.measure")

local p = grainlab.params{
    family = "disks",          -- "disks" (RL: rolling resistance) or "clumps" (CP: binary clumps)
    count = 1500,              -- grains; the box keeps the paper's density (90 x 180 mm at 5792)
    delta = 1.10,              -- clump spacing; for disks, mu_r is its equivalent unless mu_r is given
    mu_r = -1,                 -- rolling friction for disks (< 0: equivalent of delta, exact formula)
    kr = 500,                  -- rolling stiffness per disk [N m]
    confining = 1e6,           -- [Pa]
    inertial_number = 1e-4,    -- loading rate, I = eps_dot d sqrt(rho / p)
    final_strain = 0.12,
    porosity = 0.14,           -- the target: at generation (recipe "generation") or after consolidation
    recipe = "generation",     -- "generation" or "consolidation" (biaxial.prepare: reduced friction while consolidating)
    porosity_generation = 0.2, -- recipe "consolidation": the loose generation the consolidation starts from
    damping = 0.7,             -- local damping (PFC's legacy value)
    shear_damping = -1,        -- local damping from the start of shear on (< 0: damping throughout)
    viscous = 0,               -- viscous normal damping of the grains' contacts, fraction of critical
    shear_viscous = -1,        -- viscous normal damping from the start of shear on (< 0: viscous throughout)
    dt_safety = 0.8,           -- time step = dt_safety x the critical step bound
    skin = -1,                 -- neighbour-list skin [m] (< 0: 0.2 x mean radius)
    seed = 1,
    out = "",                  -- default out/biaxial-<family>
    frames = 24,               -- VTK frames over the shear (0: the first and the last only)
    plot = true,               -- draw the PNG at the end
    consolidation_frames_every = 500,  -- steps between frames while consolidating (recipe "generation")
    threads = 1,               -- 1 to 64: the same results bit for bit
    ramp = 0,                  -- axial strain over which the platen speed ramps up linearly (0: abrupt start)
    tolerance = 0.02,          -- sigma_2 may leave the confining stress by this (relative) before a warning
}
if p.family ~= "disks" and p.family ~= "clumps" then
    error("family must be 'disks' or 'clumps', got '" .. p.family .. "'")
end
if p.recipe ~= "generation" and p.recipe ~= "consolidation" then
    error("recipe must be 'generation' or 'consolidation', got '" .. p.recipe .. "'")
end
local out = p.out ~= "" and p.out or ("out/biaxial-" .. p.family)
os.execute("mkdir -p " .. out)
local width = 0.09 * math.sqrt(p.count / 5792)
local height = 2 * width
local density, diameter = 2650, 1.75e-3

local wall_t0 = grainlab.clock()
local scene = grainlab.scene{local_damping = p.damping, threads = p.threads, dt_safety = p.dt_safety,
                              skin = p.skin}
local grain, mu_r, label = paper.grain_material(scene, {family = p.family, delta = p.delta, mu_r = p.mu_r, kr = p.kr,
                                                          damping_ratio = p.viscous})
local stiff_wall = scene:material{kn = 5e8, ks = 2.5e8, friction = 0}
local soft_wall = scene:material{kn = 5e7, ks = 2.5e7, friction = 0}
local walls = scene:box{xmin = 0, ymin = 0, xmax = width, ymax = height, material = stiff_wall,
                        left_material = soft_wall, right_material = soft_wall, extend = 0.25}
print(string.format("biaxial: %d grains (%s) in %.1f x %.1f mm", p.count, label, width * 1e3, height * 1e3))

local t0 = os.clock()
local by_generation = p.recipe == "generation"
local _, generated = sample.generate{scene = scene, material = grain, region = {0, 0, width, height}, count = p.count,
                                     radius = {0.75e-3, 1.0e-3}, seed = p.seed,
                                     porosity = by_generation and p.porosity or p.porosity_generation,
                                     template = p.family == "clumps" and scene:clump_template{delta = p.delta} or nil}
-- One VTK series, biaxial.pvd, from the start of consolidation to the end of
-- shear; each frame's field data `phase` says which ("consolidation", "shear").
local phase = "consolidation"
local function series(s)
    s:vtk{dir = out, name = "biaxial", every = 0, phase = function() return phase end}
end
local lateral, axial, consolidated, friction_factor
if by_generation then
    series(scene)
    local framing = p.frames > 0 and scene:every(p.consolidation_frames_every, function() scene:frame() end)
    lateral, axial, consolidated = biaxial.consolidate{scene = scene, walls = walls, stress = {p.confining, p.confining}}
    if framing then
        scene:cancel(framing)
        scene:frame()   -- the consolidated state
    end
else
    local prep = biaxial.prepare{scene = scene, walls = walls, material = grain, stress = {p.confining, p.confining},
                                 porosity = p.porosity, checkpoint = out .. "/generated.ckpt.h5"}
    scene:close()
    -- From here on the chosen copy is the scene.
    scene, walls, grain, lateral, axial = prep.scene, prep.walls, prep.material, prep.lateral, prep.axial
    consolidated, friction_factor = prep.consolidation, prep.friction
    scene:set{threads = p.threads}
    -- The consolidations ran in trial copies: the series starts at the chosen one's end.
    phase = "consolidated"
    series(scene)
end
local g = measure.geometry(walls)
print(string.format("after consolidation: porosity %.4f, coordination %.2f, contact stress (%.4g, %.4g) Pa",
                    consolidated.porosity, scene:coordination(), scene:stress(g.area)))

if p.shear_damping >= 0 then scene:set{local_damping = p.shear_damping} end
if p.shear_viscous >= 0 then grain:set{damping_ratio = p.shear_viscous} end
local shear_steps = math.floor(p.final_strain / (p.inertial_number / (diameter * math.sqrt(density / p.confining))) /
                               scene:dt())
phase = "shear"
if p.frames > 0 then scene:every(math.max(1, shear_steps // p.frames), function() scene:frame() end) end
local steps0 = scene:steps()
local rows, rate, sheared = biaxial.shear{scene = scene, walls = walls, lateral = lateral, axial = axial,
                                          confining = p.confining, inertial_number = p.inertial_number,
                                          final_strain = p.final_strain, diameter = diameter, density = density,
                                          ramp_strain = p.ramp, stress_tolerance = p.tolerance,
                                          history = out .. "/history.h5", record_every = math.max(1, shear_steps // 400)}
local shear_steps_done = scene:steps() - steps0
scene:close()

local r = biaxial.results(rows)
biaxial.print_results(r, label)
print(string.format("shear: %d steps, strain rate %.4g 1/s, inertial number %.3g (median achieved %.3g); "
                    .. "%.1f s CPU, %.1f s wall in all (%d thread%s)",
                    shear_steps_done, rate, p.inertial_number, sheared.inertial_number_median, os.clock() - t0,
                    grainlab.clock() - wall_t0, p.threads, p.threads == 1 and "" or "s"))
local attributes = {family = p.family, grains = p.count, inertial_number = p.inertial_number,
                    strain_rate = rate, confining = p.confining, local_damping = p.damping,
                    shear_local_damping = p.shear_damping >= 0 and p.shear_damping or p.damping,
                    viscous_damping = p.viscous,
                    shear_viscous_damping = p.shear_viscous >= 0 and p.shear_viscous or p.viscous,
                    dt_safety = p.dt_safety, skin = p.skin, kr = p.kr, mu_r = mu_r,
                    delta = p.delta, shear_steps = shear_steps_done, seed = p.seed, recipe = p.recipe,
                    porosity_target = p.porosity, consolidation_friction_factor = friction_factor or 1,
                    porosity_generation = generated.porosity, porosity_shear_start = rows[1].porosity,
                    generation_relax_ended_by = generated.relax_ended_by,
                    generation_relax_steps = generated.relax_steps,
                    generation_unbalanced = generated.unbalanced,
                    generation_overlap_max = generated.overlap_max, generation_overlap_mean = generated.overlap_mean}
biaxial.record(attributes, consolidated, sheared)
for k, v in pairs(r) do attributes[k] = v end
for k, v in pairs(biaxial.definitions) do attributes["definition_" .. k] = v end
grainlab.write_attributes(out .. "/history.h5", attributes)
local plot = string.format("/usr/bin/python3 %q %q %q", grainlab.scripts_dir .. "/plot_biaxial.py",
                           out .. "/history.h5", out .. "/biaxial.png")
if not p.plot then print("plot: skipped (plot=false)")
elseif os.execute(plot) then print("plot: " .. out .. "/biaxial.png") else print("plot failed: " .. plot) end
require("grainlab.render").print_command(out .. "/biaxial.pvd")

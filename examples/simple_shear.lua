-- The paper's simple shear test (SPEC "Simple shear test"): grains in a
-- square cell whose walls have the particles' stiffness and friction,
-- anisotropic consolidation to sigma_v = 1.2 MPa, sigma_h = 0.8 MPa, then
-- shear with the side walls turning about their mid-points (gamma = sin(w t))
-- and sigma_v servo-held, to gamma = 25% at a chosen inertial number.
--   grainlab examples/simple_shear.lua                           2000 disks with rolling resistance (RL)
--   grainlab examples/simple_shear.lua family=clumps delta=1.10  binary clumps (CP)
--   grainlab examples/simple_shear.lua count=5148                the paper's full size (120 x 120 mm)
--   grainlab examples/simple_shear.lua recipe=consolidation porosity=0.152
--                                      porosity 0.152 after consolidation (not at generation)
-- Writes out/simple_shear-<family>/: VTK frames, history.h5 (results and
-- their definitions as root attributes) and simple_shear.png (theta_sigma and
-- theta_strain_rate, tau/sigma_v and eps_v against gamma).
local sample = require("grainlab.sample")
local paper = require("grainlab.paper")
local simple_shear = require("grainlab.simple_shear")
local measure = require("grainlab.measure")
local biaxial = require("grainlab.biaxial")

local p = grainlab.params{
    family = "disks",          -- "disks" (RL: rolling resistance) or "clumps" (CP: binary clumps)
    count = 2000,              -- grains; the cell keeps the paper's density (120 x 120 mm at 5148)
    delta = 1.10,              -- clump spacing; for disks, mu_r is its equivalent unless mu_r is given
    mu_r = -1,                 -- rolling friction for disks (< 0: equivalent of delta, exact formula)
    kr = 500,                  -- rolling stiffness per disk [N m]
    sigma_v = 1.2e6,           -- [Pa]
    sigma_h = 0.8e6,           -- [Pa]
    inertial_number = 1e-4,    -- shear rate, I = gamma_dot d sqrt(rho / p), p = (sigma_v + sigma_h) / 2
    final_gamma = 0.25,
    ramp = 0.002,              -- gamma over which w ramps up linearly (0: abrupt start)
    tolerance = 0.01,          -- sigma_v may leave its target by this (relative) before a warning
    porosity = 0.14,           -- the target: at generation (recipe "generation") or after consolidation
    recipe = "generation",     -- "generation" or "consolidation" (reduced friction while consolidating, biaxial.prepare)
    porosity_generation = 0.2, -- recipe "consolidation": the loose generation the consolidation starts from
    friction_bracket = "0,1",  -- recipe "consolidation": the factors of the friction the search starts from
                               -- (at full size the frictionless trial of clumps consolidates slowly: >1.1e6 steps)
    damping = 0.7,             -- local damping (PFC's legacy value)
    shear_damping = -1,        -- local damping from the start of shear on (< 0: damping throughout)
    viscous = 0,               -- viscous normal damping of the grains' contacts, fraction of critical
    shear_viscous = -1,        -- viscous normal damping from the start of shear on (< 0: viscous throughout)
    dt_safety = 0.8,           -- time step = dt_safety x the critical step bound
    skin = -1,                 -- neighbour-list skin [m] (< 0: 0.2 x mean radius)
    seed = 1,
    out = "",                  -- default out/simple_shear-<family>
    frames = 24,               -- VTK frames over the shear (0: the first and the last only)
    plot = true,               -- draw the PNG at the end
    threads = 1,               -- 1 to 64: the same results bit for bit
}
if p.recipe ~= "generation" and p.recipe ~= "consolidation" then
    error("recipe must be 'generation' or 'consolidation', got '" .. p.recipe .. "'")
end
local bracket = {tonumber(p.friction_bracket:match("^([^,]+),")), tonumber(p.friction_bracket:match(",([^,]+)$"))}
if not bracket[1] or not bracket[2] then
    error("friction_bracket: give two factors 'low,high', got '" .. p.friction_bracket .. "'")
end
if p.family ~= "disks" and p.family ~= "clumps" then
    error("family must be 'disks' or 'clumps', got '" .. p.family .. "'")
end
local out = p.out ~= "" and p.out or ("out/simple_shear-" .. p.family)
os.execute("mkdir -p " .. out)
local side = 0.12 * math.sqrt(p.count / 5148)
local density, diameter = 2650, 1.75e-3

local wall_t0 = grainlab.clock()
local scene = grainlab.scene{local_damping = p.damping, threads = p.threads, dt_safety = p.dt_safety,
                              skin = p.skin}
local grain, mu_r, label = paper.grain_material(scene, {family = p.family, delta = p.delta, mu_r = p.mu_r, kr = p.kr,
                                                          damping_ratio = p.viscous})
-- Walls with the particles' stiffness and friction (no rolling resistance on a wall).
local wall = scene:material{kn = 5e8, ks = 2.5e8, friction = 0.5}
-- Long walls: a corner stays covered while the walls shift by gamma H / 2 and the sides lengthen by 1/cos(phi).
local walls = scene:box{xmin = 0, ymin = 0, xmax = side, ymax = side, material = wall, extend = 0.25}
print(string.format("simple shear: %d grains (%s) in %.1f x %.1f mm", p.count, label, side * 1e3, side * 1e3))

local t0 = os.clock()
local by_generation = p.recipe == "generation"
local _, generated = sample.generate{scene = scene, material = grain, region = {0, 0, side, side}, count = p.count,
                                     radius = {0.75e-3, 1.0e-3}, seed = p.seed,
                                     porosity = by_generation and p.porosity or p.porosity_generation,
                                     template = p.family == "clumps" and scene:clump_template{delta = p.delta} or nil}
local lateral, vertical, consolidated, friction_factor
if by_generation then
    lateral, vertical, consolidated = simple_shear.consolidate{scene = scene, walls = walls, sigma_v = p.sigma_v,
                                                               sigma_h = p.sigma_h, wall_material = wall}
else
    -- Copies of the generated sample consolidated with the grains' friction reduced, until the
    -- porosity after consolidation is the target (biaxial.prepare's search, this test's consolidation).
    local wall_index = wall:id() + 1
    local prep = biaxial.prepare{scene = scene, walls = walls, material = grain, stress = {p.sigma_h, p.sigma_v},
                                 porosity = p.porosity, checkpoint = out .. "/generated.ckpt.h5",
                                 friction = bracket,
                                 consolidate_with = function(c)
                                     return simple_shear.consolidate{scene = c.scene, walls = c.walls,
                                                                     sigma_v = p.sigma_v, sigma_h = p.sigma_h,
                                                                     wall_material = c.scene:materials()[wall_index],
                                                                     quiet = true}
                                 end}
    scene:close()
    -- From here on the chosen copy is the scene.
    scene, walls, grain, lateral, vertical = prep.scene, prep.walls, prep.material, prep.lateral, prep.axial
    consolidated, friction_factor = prep.consolidation, prep.friction
    scene:set{threads = p.threads}
end
local sxx, syy, sxy = scene:stress(measure.geometry(walls).area)
local theta_consolidated = grainlab.principal(sxx, syy, sxy)
if theta_consolidated < 0 then theta_consolidated = theta_consolidated + 180 end
print(string.format("after consolidation (%s, frictionless walls): porosity %.4f, coordination %.2f, Love-Weber "
                    .. "stress (%.4g, %.4g, %.4g) Pa, theta_sigma %.2f deg (%.2f before levelling: lean %.3g "
                    .. "in %d steps)", consolidated.ended_by, consolidated.porosity, scene:coordination(), sxx, syy,
                    sxy, theta_consolidated, consolidated.level_theta_before, consolidated.level_gamma,
                    consolidated.level_steps))

if p.shear_damping >= 0 then scene:set{local_damping = p.shear_damping} end
if p.shear_viscous >= 0 then grain:set{damping_ratio = p.shear_viscous} end
local run = simple_shear.start{scene = scene, walls = walls, lateral = lateral, vertical = vertical,
                               cell = consolidated.cell, sigma_v = p.sigma_v, inertial_number = p.inertial_number, diameter = diameter,
                               density = density, ramp_gamma = p.ramp}
local shear_steps = math.floor(math.asin(p.final_gamma) / run.omega / scene:dt())
scene:vtk{dir = out, name = "simple_shear", every = p.frames > 0 and math.max(1, shear_steps // p.frames) or 0}
local rows, sheared = simple_shear.advance(run, {final_gamma = p.final_gamma, history = out .. "/history.h5",
                                                 stress_tolerance = p.tolerance})
scene:close()

local r = simple_shear.results(rows)
simple_shear.print_results(r, label)
local achieved = {}
for _, row in ipairs(rows) do achieved[#achieved + 1] = row.inertial_number end
table.sort(achieved)
print(string.format("shear: %d steps, w %.4g 1/s, inertial number %.3g (median achieved %.3g), sigma_v held within "
                    .. "%.2f%% after gamma = 1%%; %.1f s CPU, %.1f s wall in all (%d thread%s)",
                    sheared.steps, run.omega, p.inertial_number, achieved[(#achieved + 1) // 2],
                    100 * sheared.max_deviation, os.clock() - t0, grainlab.clock() - wall_t0, p.threads,
                    p.threads == 1 and "" or "s"))
local attributes = {family = p.family, grains = p.count, inertial_number = p.inertial_number,
                    inertial_number_median = achieved[(#achieved + 1) // 2], omega = run.omega,
                    sigma_v = p.sigma_v, sigma_h = p.sigma_h, local_damping = p.damping,
                    shear_local_damping = p.shear_damping >= 0 and p.shear_damping or p.damping,
                    viscous_damping = p.viscous,
                    shear_viscous_damping = p.shear_viscous >= 0 and p.shear_viscous or p.viscous,
                    dt_safety = p.dt_safety, skin = p.skin, kr = p.kr, mu_r = mu_r,
                    delta = p.delta, seed = p.seed, ramp_gamma = p.ramp, band = run.band,
                    vertical_max_speed = run.max_speed, shear_steps = sheared.steps,
                    sigma_v_max_deviation = sheared.max_deviation, sigma_v_held = sheared.held and 1 or 0,
                    sigma_v_tolerance = p.tolerance, porosity_generation = generated.porosity,
                    porosity_shear_start = rows[1].porosity, theta_sigma_consolidated = theta_consolidated,
                    recipe = p.recipe, porosity_target = p.porosity,
                    consolidation_friction_factor = friction_factor or 1}
for k, v in pairs(consolidated) do
    if type(v) == "boolean" then v = v and 1 or 0 end
    if type(v) == "number" or type(v) == "string" then attributes["consolidation_" .. k] = v end
end
for k, v in pairs(r) do attributes[k] = v end
for k, v in pairs(simple_shear.definitions) do attributes["definition_" .. k] = v end
attributes.definition_theta = "atan2(2 s_xy, s_xx - s_yy) / 2 [deg] as an inclination in [0, 180): angle from +x to the major "
    .. "(most compressive) principal direction; compression positive for stress and strain rate"
attributes.definition_consolidation_level = "levelling after consolidation: the side walls leaned by consolidation_level_gamma "
    .. "(lateral servo off, sigma_v held) until theta_sigma was within 0.5 deg of 90 at three checks 50 steps apart; "
    .. "_theta_before/_after [deg], _sxx_before/_after the Love-Weber s_xx [Pa], _steps, _converged"
attributes.definition_theta_sigma_consolidated = "theta of the Love-Weber stress after consolidation and levelling "
    .. "[deg], in [0, 180)"
attributes.definition_gamma = "sin(w t) = tan(phi), phi the side walls' counter-clockwise tilt from the vertical"
grainlab.write_attributes(out .. "/history.h5", attributes)
local plot = string.format("/usr/bin/python3 %q %q %q", grainlab.scripts_dir .. "/plot_simple_shear.py",
                           out .. "/simple_shear.png", out .. "/history.h5")
if not p.plot then print("plot: skipped (plot=false)")
elseif os.execute(plot) then print("plot: " .. out .. "/simple_shear.png") else print("plot failed: " .. plot) end
require("grainlab.render").print_command(out .. "/simple_shear.pvd")

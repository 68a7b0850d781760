-- The biaxial protocol's assumptions, each checked on a small sample (300
-- grains) against an independent measurement (grainlab.measure on the walls,
-- the scene's own energies), not against the protocol's own report alone:
--  part=cap        shear at I = 3e-4 with the cap from the strain rate:
--                  sigma_2 within 2% of the confining stress at every row and
--                  by the servo's every-step maximum; the same sample (restored
--                  copy) with a cap a fifth of what dilation needs: the
--                  protocol reports the confinement lost, beyond 2%
--  part=consolidation  what ended it is recorded, and the criteria hold when
--                  measured afresh; a step limit is reported as such
--  part=relaxation disks at porosity 0.14 end on the unbalanced force ratio,
--                  frictionless clumps (unjammed at 0.14) on the released energy
--  part=porosity   biaxial.prepare: porosity after consolidation within 0.005
--                  of its target for disks and for clumps
--  part=ramp       the platen speed ramp on an empty box: the time to 1%
--                  strain grows by exactly ramp_strain / rate
--  part=results    E and nu interpolated to q_max/2 on rows of a known curve
local p = grainlab.params{part = "all", dir = "."}
local check = require("check")
local sample = require("grainlab.sample")
local biaxial = require("grainlab.biaxial")
local measure = require("grainlab.measure")

local density, diameter, confining = 2650, 1.75e-3, 1e6
local function build(family, count)
    local width = 0.09 * math.sqrt(count / 5792)
    local scene = grainlab.scene{local_damping = 0.7}
    local mu_r = family == "disks" and grainlab.equivalent_rolling_friction(1.10) or 0
    local grain = scene:material{density = density, kn = 5e8, ks = 2.5e8, friction = 0.5, rolling_friction = mu_r,
                                 rolling_stiffness = family == "disks" and 500 or 0}
    local stiff = scene:material{kn = 5e8, ks = 2.5e8, friction = 0}
    local soft = scene:material{kn = 5e7, ks = 2.5e7, friction = 0}
    local walls = scene:box{xmin = 0, ymin = 0, xmax = width, ymax = 2 * width, material = stiff,
                            left_material = soft, right_material = soft, extend = 0.25}
    return scene, walls, grain, {0, 0, width, 2 * width}
end
local function generated(family, porosity)
    local scene, walls, grain, region = build(family, 300)
    local _, report = sample.generate{scene = scene, material = grain, region = region, count = 300,
                                      radius = {0.75e-3, 1e-3}, porosity = porosity, seed = 1, quiet = true,
                                      template = family == "clumps" and scene:clump_template{delta = 1.10} or nil}
    return scene, walls, grain, report
end
local function want(cond, text) if not cond then error(text, 2) end print("ok: " .. text) end

local function part(name) return p.part == "all" or p.part == name end

if part("cap") then
    local scene, walls = generated("disks", 0.14)
    local lateral, axial = biaxial.consolidate{scene = scene, walls = walls, stress = {confining, confining}, quiet = true}
    local file = p.dir .. "/biaxial_protocol_cap.ckpt.h5"
    scene:checkpoint(file)
    local rows, rate, r = biaxial.shear{scene = scene, walls = walls, lateral = lateral, axial = axial,
                                        confining = confining, inertial_number = 3e-4, diameter = diameter,
                                        density = density, record_every = 200, quiet = true}
    -- Independently: sigma_2 from the lateral walls' forces at every row.
    local worst = 0
    for _, row in ipairs(rows) do worst = math.max(worst, math.abs(row.s2 - confining) / confining) end
    want(rows[#rows].eps1 >= 0.12, string.format("cap: sheared to eps1 = %.2f%%", 100 * rows[#rows].eps1))
    want(worst < 0.02 and r.sigma2_max_deviation < 0.02 and r.confining_held,
         string.format("cap: I = 3e-4, cap %.3g m/s = 5 eps_dot W0: sigma_2 within %.3g%% of 1 MPa at every row, "
                       .. "%.3g%% at worst over every step (tolerance 2%%)", r.lateral_max_speed, 100 * worst,
                       100 * r.sigma2_max_deviation))
    check.near(r.lateral_max_speed, 5 * rate * measure.geometry(walls).width / (1 - rows[#rows].eps2), 1e-9,
               "cap: the cap is 5 x eps_dot x W0")
    -- The same sample with a cap a fifth of eps_dot W0: the walls cannot follow the dilation.
    local s2 = grainlab.restore(file)
    local w2, by_id = {}, {}
    for _, w in ipairs(s2:walls()) do by_id[w:id()] = w end
    for name, w in pairs(walls) do w2[name] = by_id[w:id()] end
    local servos = s2:servos()
    local rows2, _, r2 = biaxial.shear{scene = s2, walls = w2, lateral = servos[1], axial = servos[2],
                                       confining = confining, inertial_number = 3e-4, diameter = diameter,
                                       density = density, record_every = 200, speed_factor = 0.2, quiet = true}
    local worst2 = 0
    for _, row in ipairs(rows2) do worst2 = math.max(worst2, math.abs(row.s2 - confining) / confining) end
    want(not r2.confining_held and worst2 > 0.02 and r2.sigma2_max_deviation >= worst2 - 1e-12,
         string.format("cap: with a fifth of the cap sigma_2 leaves 1 MPa by %.3g%% (rows), %.3g%% (every step): "
                       .. "reported as not held", 100 * worst2, 100 * r2.sigma2_max_deviation))
    os.remove(file)
end

if part("consolidation") then
    local scene, walls = generated("disks", 0.14)
    local tol = 5e-3
    local lateral, axial, c = biaxial.consolidate{scene = scene, walls = walls, stress = {confining, confining},
                                                  tolerance = tol, quiet = true}
    want(c.converged and (c.ended_by == "per-wall stress" or c.ended_by == "quiescence"),
         "consolidation: ended by " .. c.ended_by .. " after " .. c.steps .. " steps")
    local g = measure.geometry(walls)
    for name, w in pairs(g.walls) do
        want(math.abs(w.sigma - confining) / confining < tol,
             string.format("consolidation: %s wall at %.6g Pa, within %.2g of 1 MPa", name, w.sigma, tol))
    end
    local unb, ke, el = scene:unbalanced_force_ratio(), scene:kinetic_energy(), scene:elastic_energy()
    want(unb < 1e-3 and ke < 1e-4 * el,
         string.format("consolidation: unbalanced force ratio %.3g < 1e-3, kinetic/elastic %.3g < 1e-4", unb, ke / el))
    check.near(c.porosity, 1 - scene:solid_area() / g.area, 1e-12, "consolidation: recorded porosity")
    -- A step limit is reported (with on_limit = "warn"), not passed off as converged.
    local s2, w2 = generated("disks", 0.14)
    local _, _, c2 = biaxial.consolidate{scene = s2, walls = w2, stress = {confining, confining}, max_steps = 300,
                                         on_limit = "warn", quiet = true}
    want(c2.ended_by == "step limit" and not c2.converged and c2.steps == 300,
         "consolidation: stopped at max_steps = 300 is recorded as 'step limit', not converged")
    check.fails(function()
        local s3, w3 = generated("disks", 0.14)
        biaxial.consolidate{scene = s3, walls = w3, stress = {confining, confining}, max_steps = 300, quiet = true}
    end, "not converged after 300 steps", "consolidation: a step limit is an error by default")
end

if part("relaxation") then
    local scene, _, _, r = generated("disks", 0.14)
    want(r.relax_ended_by == "unbalanced" and scene:unbalanced_force_ratio() < 1e-3,
         string.format("relaxation: disks at 0.14 ended by %s (unbalanced force ratio %.3g < 1e-3, %d steps)",
                       r.relax_ended_by, scene:unbalanced_force_ratio(), r.relax_steps))
    local s2, _, _, r2 = generated("clumps", 0.14)
    -- The growth's stored energy is gone (below 1e-6 of it), measured afresh;
    -- e0 from the report's kinetic energy over its ratio to e0.
    local el, ke = s2:elastic_energy(), s2:kinetic_energy()
    local e0 = ke / r2.kinetic_ratio
    want(r2.relax_ended_by == "released" and r2.relax_steps < 200000 and el < 1e-6 * e0,
         string.format("relaxation: clumps at 0.14 ended by %s after %d steps (coordination %.2f, elastic %.3g J, "
                       .. "kinetic %.3g of the growth's elastic energy)", r2.relax_ended_by, r2.relax_steps,
                       r2.coordination, el, r2.kinetic_ratio))
    want(r.overlap_max < 0.1 and not r.overlap_warning,
         string.format("generation: disks at 0.14 overlap up to %.3g of the smaller radius (< 0.1: no warning)",
                       r.overlap_max))
    local _, _, _, r3 = generated("disks", 0.02)
    want(r3.overlap_warning and r3.overlap_max > 0.1,
         string.format("generation: disks at 0.02 overlap up to %.3g of the smaller radius: warned", r3.overlap_max))
end

if part("porosity") then
    for _, case in ipairs{{"disks", 0.175}, {"clumps", 0.15}} do
        local family, target = case[1], case[2]
        local scene, walls, grain = generated(family, 0.2)
        local prep = biaxial.prepare{scene = scene, walls = walls, material = grain, stress = {confining, confining},
                                     porosity = target, checkpoint = p.dir .. "/biaxial_protocol_" .. family .. ".ckpt.h5",
                                     quiet = true}
        local g = measure.geometry(prep.walls)
        local n = 1 - prep.scene:solid_area() / g.area
        want(math.abs(n - target) < 0.005,
             string.format("porosity: %s consolidated with the friction x %.3g: porosity %.4f, target %.3f (+- 0.005), "
                           .. "%d trials", family, prep.friction, n, target, #prep.trials))
        local m = prep.material:get()
        want(m.friction == 0.5, family .. ": the friction is restored to 0.5 before shear")
        os.remove(p.dir .. "/biaxial_protocol_" .. family .. ".ckpt.h5")
    end
end

if part("ramp") then
    -- An empty box: the walls move as prescribed. Without a ramp 1% takes
    -- 0.01 / rate; a linear ramp over 2 ramp_strain / rate reaches ramp_strain
    -- at its end, so 1% takes ramp_strain / rate longer. The ramp's speed is
    -- updated every 10 steps (a lag of at most 10 steps), and the stop test
    -- runs every 50 steps after it: within 60 steps.
    local function run(ramp)
        local scene = grainlab.scene{dt = 1e-6}
        local m = scene:material{kn = 5e8, ks = 2.5e8, friction = 0}
        local walls = scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.04, material = m, extend = 0.25}
        local lateral = scene:servo{walls = {walls.left, walls.right}, stress = 0, span = {walls.bottom, walls.top}}
        local axial = scene:servo{walls = {walls.bottom, walls.top}, stress = 0, span = {walls.left, walls.right}}
        local before = scene:steps()
        biaxial.shear{scene = scene, walls = walls, lateral = lateral, axial = axial, confining = 1e6, strain_rate = 2,
                      final_strain = 0.01, diameter = diameter, density = density, ramp_strain = ramp, quiet = true,
                      stress_tolerance = 1e9}
        return scene:steps() - before
    end
    local plain, ramped = run(0), run(0.004)
    local extra = ramped - plain
    want(math.abs(extra - 0.004 / 2 / 1e-6) <= 60,
         string.format("ramp: over 0.4%% strain at 2/s, 1%% takes %d steps more than without (%d expected, +- 60)",
                       extra, 2000))
end

if part("results") then
    -- A piecewise-linear curve: q = 2e8 eps1 to 0.2% (4e5 Pa), then slope 5e7
    -- to 1.2 MPa at 1.8%, then flat; eps2 = -0.3 eps1. Rows at its kink and
    -- every 0.3% from 0.2%: linear interpolation is exact between them, and
    -- q_max/2 = 6e5 Pa is reached at eps1 = 0.6% exactly, between the rows at
    -- 0.5% and 0.8%: E = 6e5 / 0.006 = 1e8. (The first row above q_max/2
    -- would give 7e5 / 0.008 = 0.875e8.)
    local function q_of(e)
        if e <= 0.002 then return 2e8 * e end
        return math.min(1.2e6, 4e5 + 5e7 * (e - 0.002))
    end
    local rows = {{eps1 = 0, eps2 = 0, epsv = 0, q = 0}}
    for k = 0, 40 do
        local e = 0.002 + 0.003 * k
        rows[#rows + 1] = {eps1 = e, eps2 = -0.3 * e, epsv = 0.7 * e, q = q_of(e)}
    end
    local r = biaxial.results(rows)
    check.near(r.E, 1e8, 1e-12, "results: E interpolated to q_max/2")
    check.near(r.nu, 0.3, 1e-12, "results: nu on the same secant")
    check.near(r.eps1_50, 0.006, 1e-12, "results: eps1 at q_max/2")
end
print("biaxial_protocol: ok")

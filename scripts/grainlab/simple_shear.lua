-- The simple shear test as a protocol (SPEC "Simple shear test", "Servo
-- control"): anisotropic consolidation with four servo walls, then shear in a
-- cell whose side walls turn about their mid-points while the top and bottom
-- walls translate in opposite directions (core/shear_cell.hpp: the coupling
-- is computed by the core every step) and a servo holds sigma_v on them.
--   local simple_shear = require("grainlab.simple_shear")
--   local lateral, vertical, c = simple_shear.consolidate{scene =, walls =, sigma_v = 1.2e6, sigma_h = 0.8e6}
--   local run = simple_shear.start{scene =, walls =, lateral =, vertical =, cell = c.cell, inertial_number =,
--                                  diameter =, density =}
--   local rows, report = simple_shear.advance(run, {final_gamma = 0.25, history = "h.h5"})
--   local r = simple_shear.results(rows)        -- non-coaxiality at 1, 2, 5, 10, 25%, peak tau/sigma_v, dilatancy
--   scene:checkpoint(file, simple_shear.state(run)); ... simple_shear.resume(restored, grainlab.restore(file))
--
-- Conventions (compression positive for stress and strain rate):
--   gamma = sin(phase), d(phase)/dt = w: the side walls turn counter-clockwise
--     for w > 0 and the top wall moves towards -x; gamma = tan(phi), phi the
--     side walls' tilt from the vertical (= -d u_x / d y of the cell).
--   theta = atan2(2 s_xy, s_xx - s_yy) / 2 (grainlab.principal, in (-90, 90])
--     degrees, recorded as an inclination in [0, 180): the angle from +x to
--     the MAJOR principal direction (the most compressive); 90 after the
--     anisotropic consolidation (sigma_v > sigma_h), towards 45 under shear.
--   strain rate d = -(L + L^T) / 2 from a velocity gradient L = d v_i / d x_j,
--     with L from the walls' motion (boundary) or from a least-squares fit of
--     the bodies' velocities in the inner region (the cell shrunk by `band`).
--   non-coaxiality = theta_sigma - theta_strain_rate, folded into (-90, 90].
--
-- consolidate{scene, walls, sigma_v = 1.2e6, sigma_h = 0.8e6, wall_material, level = true,
--             level_tolerance = 0.5, level_steps = 20000, and biaxial.consolidate's options}
--   The biaxial protocol's consolidation to {sigma_h, sigma_v}, then (level)
--   the levelling of the packing's residual shear stress: the side walls lean
--   by the small strain that brings theta_sigma within level_tolerance
--   degrees of 90 (the report's level_* fields: theta before and after, the
--   lean gamma, steps, converged, s_xx before and after, the lateral servo
--   being off meanwhile); c.cell is the shear cell holding that lean, for start.
-- start{scene, walls, lateral, vertical, cell, sigma_v = 1.2e6, inertial_number | omega,
--       diameter, density, pressure, ramp_gamma = 0, speed_factor = 10, max_speed,
--       alpha (the vertical servo's relaxation factor; default: the consolidation's),
--       band = 2 diameter, sample_every = 20}
--   The rate: w = I / (d sqrt(rho / p)) with p the mean stress at the start
--   (pressure, default (sigma_v + sigma_h) / 2 of the servos' targets), or w
--   directly. With ramp_gamma > 0, w grows linearly in time from 0 until gamma
--   reaches ramp_gamma. The vertical servo's speed cap during shear is
--   max_speed, by default speed_factor x w x H0 (the top and bottom walls may
--   then move speed_factor times as fast as a dilation rate equal to the
--   shear rate needs), never the consolidation's cap. The margin is for the
--   sample's stress fluctuations (force chains buckle), which the servo must
--   follow faster than the mean dilation: at 300 grains a factor 2 let
--   sigma_v stray 2.5% from its target, 10 kept it within 0.4%. The vertical
--   servo holds the mean of the top and bottom walls' stresses (servo:set{mean
--   = true}, one speed for both): the two differ by the vertical load the
--   frictional side walls carry (4% above and 5% below the target seen), and
--   a law per wall, each chasing its own wall with a gain that depends on its
--   contacts, held the mean off its target: at I = 3e-5, 600 disks (mu_r
--   0.068), by 2.5%, 7.5% and 1.1% (seeds 1-3), up to 2.1% at 5148 grains;
--   the mean law holds it within 0.03-0.07% there. The lateral servo is
--   disabled: the side walls move with the cell. With `cell` (the
--   consolidation's, c.cell) the shear goes on from the levelled lean in that
--   cell; without, a new cell starts from the walls as they stand.
-- advance(run, {final_gamma = 0.25, record_every, history, stress_tolerance = 0.01,
--         transient_gamma = 0.01, on_stress = "warn" | "stop", quiet})
--   Runs until gamma reaches final_gamma (tested every step). sigma_v (the
--   vertical servo's mean wall stress) is watched every step from
--   transient_gamma on: if it leaves its target by more than
--   stress_tolerance (relative) the protocol warns once (or raises with
--   on_stress = "stop"); the report gives the largest deviation.
local options = require("grainlab.options")
local measure = require("grainlab.measure")
local restore = require("grainlab.restore")
local biaxial = require("grainlab.biaxial")
local column_meta = require("grainlab.columns")
local simple_shear = {}

local function fold(deg)
    while deg <= -90 do deg = deg + 180 end
    while deg > 90 do deg = deg - 180 end
    return deg
end

-- A principal direction from grainlab.principal ((-90, 90]) as an inclination in
-- [0, 180): the vertical is then inside the range, and a history that starts
-- at 90 and turns towards 45 does not jump between 90 and -90.
local function inclination(deg) return deg < 0 and deg + 180 or deg end

local function warn(text) io.stderr:write(options.caller() .. text .. "\n") end

local consolidate_spec = {
    scene = {type = "scene", required = true},
    walls = {type = "walls", required = true},
    sigma_v = {type = "number", default = 1.2e6, check = options.above(0)},
    sigma_h = {type = "number", default = 0.8e6, check = options.above(0)},
    wall_material = {type = "material"},
    alpha = {type = "number"}, max_speed = {type = "number"}, tolerance = {type = "number"},
    hold = {type = "integer"}, unbalanced = {type = "number"}, kinetic = {type = "number"},
    check_every = {type = "integer"}, max_steps = {type = "integer"}, on_limit = {type = "string"},
    quiet = {type = "boolean"},
    level = {type = "boolean", default = true},
    level_tolerance = {type = "number", default = 0.5, check = options.open(0, 45)},
    level_steps = {type = "integer", default = 20000, check = options.at_least(1)},
}

-- Degrees of the major principal direction of the sample's Love-Weber stress
-- as an inclination in [0, 180) (90: vertical), and the tensor.
local function stress_direction(scene, walls)
    local sxx, syy, sxy = scene:stress(measure.geometry(walls).area)
    return inclination(grainlab.principal(sxx, syy, sxy)), sxx, syy, sxy
end

-- Levelling. A consolidated packing keeps a residual shear stress: with
-- frictionless walls, a couple of the top and bottom walls' normal forces
-- off their mid-points balanced by the side walls' (a 5148-grain sample came
-- out 3-4 degrees off the vertical, a 600-grain one 1 degree). The cell's
-- side walls then lean by the small strain that removes it (a shear servo on
-- the Love-Weber s_xy: w = -s_xy / (G tau)), with the lateral servo off and
-- the vertical one holding sigma_v, until theta_sigma is within `tolerance`
-- degrees of 90 at three checks in a row. G is a low guess of the packing's
-- shear modulus, 5 p (21 p was measured at 600 grains): the check interval is
-- 50 steps and tau = 1000 steps, so each check removes 1 - 0.05 G_true / G of
-- the residual, stable for any G_true below 40 x the guess. |w| is capped so
-- that the lean grows at most 1e-3 in 2000 steps (a quasi-static motion: the
-- strains involved are ~1e-4). Returns the cell held at its lean (nil when
-- nothing needed levelling) and a report.
local function level_shear_stress(scene, walls, lateral, tolerance, max_steps)
    local theta, sxx, syy, sxy = stress_direction(scene, walls)
    local report = {theta_before = theta, theta_after = theta, gamma = 0, steps = 0, converged = true,
                    sxx_before = sxx, sxx_after = sxx}
    if math.abs(theta - 90) <= tolerance then return nil, report end
    lateral:set{enabled = false}
    for _, name in ipairs{"left", "right"} do walls[name]:set_velocity(0, 0) end
    local cell = scene:shear_cell{bottom = walls.bottom, right = walls.right, top = walls.top, left = walls.left,
                                  omega = 0}
    local every, tau = 50, 1000 * scene:dt()
    local shear_modulus = 5 * 0.5 * (sxx + syy)
    local w_max = 5e-7 / scene:dt()
    local within, steps = 0, 0
    while within < 3 do
        if steps >= max_steps then report.converged = false; break end
        cell:set_omega(math.max(-w_max, math.min(w_max, -sxy / (shear_modulus * tau))))
        scene:run{steps = every}
        steps = steps + every
        theta, sxx, syy, sxy = stress_direction(scene, walls)
        within = math.abs(theta - 90) <= tolerance and within + 1 or 0
    end
    cell:set_omega(0)
    cell:hold(true)
    report.theta_after, report.gamma, report.steps, report.sxx_after = theta, cell:gamma(), steps, sxx
    return cell, report
end

-- Anisotropic consolidation: the biaxial protocol's, with stress {sigma_h, sigma_v}
-- (per-wall stress and quiescence criteria: grainlab.biaxial). With
-- wall_material, the walls are frictionless while the sample consolidates (their
-- friction would lock in the shear tractions of the sample's compaction, a
-- principal direction tilted off the vertical) and get their friction back
-- afterwards, also if the consolidation raises. Returns the lateral and
-- vertical servos and the consolidation report.
function simple_shear.consolidate(opts)
    local o = options.check("simple_shear.consolidate", opts, consolidate_spec)
    local pass = {}
    for k, v in pairs(o) do
        if k ~= "sigma_v" and k ~= "sigma_h" and k ~= "wall_material" and not k:find("^level") then pass[k] = v end
    end
    pass.stress = {o.sigma_h, o.sigma_v}
    local function consolidate_and_level()
        local lateral, vertical, report = biaxial.consolidate(pass)
        if o.level then
            local cell, levelled = level_shear_stress(o.scene, o.walls, lateral, o.level_tolerance, o.level_steps)
            report.cell = cell
            for k, v in pairs(levelled) do report["level_" .. k] = v end
            if not levelled.converged then
                warn(string.format(": simple_shear.consolidate: levelling did not bring theta_sigma within %g degrees "
                                   .. "of 90 in %d steps (%.2f now)", o.level_tolerance, levelled.steps,
                                   levelled.theta_after))
            end
        end
        return lateral, vertical, report
    end
    if not o.wall_material then return consolidate_and_level() end
    local saved = restore.save{materials = {o.wall_material}}
    local lateral, vertical, report = restore.protect({materials = {o.wall_material}}, function()
        o.wall_material:set{friction = 0}
        return consolidate_and_level()
    end)
    saved:restore()
    report.walls = "frictionless during consolidation"
    return lateral, vertical, report
end

local start_spec = {
    scene = {type = "scene", required = true},
    walls = {type = "walls", required = true},
    lateral = {type = "servo", required = true},
    vertical = {type = "servo", required = true},
    sigma_v = {type = "number", default = 1.2e6, check = options.above(0)},
    inertial_number = {type = "number", check = options.above(0)},
    omega = {type = "number", check = options.above(0)},
    diameter = {type = "number", check = options.above(0)},
    density = {type = "number", check = options.above(0)},
    pressure = {type = "number", check = options.above(0)},
    ramp_gamma = {type = "number", default = 0, check = options.closed(0, 0.5)},
    speed_factor = {type = "number", default = 10, check = options.above(0)},
    max_speed = {type = "number", check = options.above(0)},
    alpha = {type = "number", check = options.open(0, 2)},
    band = {type = "number", check = options.at_least(0)},
    sample_every = {type = "integer", default = 20, check = options.at_least(1)},
    cell = {type = "shear_cell"},
}

-- The walls' order in scene:walls() (scene:box makes them bottom, right, top, left).
local wall_names = {"bottom", "right", "top", "left"}

-- Position of a servo in scene:servos() (handles are fresh userdata: compared by settings).
local function servo_index(scene, servo)
    local want = servo:get()
    for k, s in ipairs(scene:servos()) do
        local got, same = s:get(), true
        for key, v in pairs(want) do same = same and got[key] == v end
        if same then return k end
    end
    options.fail("simple_shear.state", "servo not found in scene:servos()")
end

-- The measurement snapshot of a run (one per step, grainlab.measure).
local function make_tracker(run)
    local scene, cell = run.scene, run.cell
    return measure.tracker{scene = scene, walls = run.walls, derive = function(snap)
        local g = cell:geometry()
        snap.gamma = cell:gamma()
        local sxx, syy, sxy = scene:stress(g.area)
        snap.sxx, snap.syy, snap.sxy = sxx, syy, sxy
        local inner = grainlab.inset(g.corners, run.band)
        local ixx, iyy, ixy = scene:region_stress(inner)
        snap.inner_sxx, snap.inner_syy, snap.inner_sxy = ixx, iyy, ixy
        snap.theta_sigma = inclination((grainlab.principal(sxx, syy, sxy)))
        snap.theta_sigma_inner = inclination((grainlab.principal(ixx, iyy, ixy)))
        -- Strain rates (compression positive) from the boundary and the inner fit.
        local bxx, bxy, byx, byy = cell:boundary_gradient()
        local L = run.fit_mean(inner)
        snap.rate_b_xx, snap.rate_b_yy, snap.rate_b_xy = -bxx, -byy, -0.5 * (bxy + byx)
        snap.rate_xx, snap.rate_yy, snap.rate_xy = -L.xx, -L.yy, -0.5 * (L.xy + L.yx)
        snap.spin = 0.5 * (L.yx - L.xy)
        snap.theta_strain_rate = inclination((grainlab.principal(snap.rate_xx, snap.rate_yy, snap.rate_xy)))
        snap.theta_strain_rate_boundary = inclination((grainlab.principal(snap.rate_b_xx, snap.rate_b_yy, snap.rate_b_xy)))
        snap.noncoaxiality = fold(snap.theta_sigma - snap.theta_strain_rate)
        snap.noncoaxiality_boundary = fold(snap.theta_sigma - snap.theta_strain_rate_boundary)
        snap.sigma_v, snap.sigma_h = snap.sigma_y, snap.sigma_x   -- wall normal stresses (grainlab.measure)
        snap.eps_v = 1 - g.area / run.area0                        -- from the start of shear (a resumed run too)
        snap.tau_xy = sxy
        snap.stress_ratio = sxy / syy
        for _, name in ipairs(wall_names) do
            local w = snap.geometry.walls[name]
            snap["wall_" .. name .. "_normal"] = w.sigma * w.length   -- [N per m of thickness], compression > 0
            snap["wall_" .. name .. "_shear"] = w.tau * w.length      -- the bodies' load along the wall's tangent
        end
        local p = 0.5 * (sxx + syy)
        snap.gamma_rate = cell:omega() * math.cos(cell:phase())
        snap.inertial_number = snap.gamma_rate * run.diameter * math.sqrt(run.density / math.max(p, 1e-300))
    end}
end

-- Mean of the inner best-fit velocity gradient over the samples since the last
-- record (single fits are noisy: the bodies' fluctuations about the mean field).
local function make_fit_accumulator(run)
    local sum = {xx = 0, xy = 0, yx = 0, yy = 0}
    local n = 0
    local function sample()
        local inner = grainlab.inset(run.cell:geometry().corners, run.band)
        local xx, xy, yx, yy = run.scene:velocity_gradient(inner)
        sum.xx, sum.xy, sum.yx, sum.yy = sum.xx + xx, sum.xy + xy, sum.yx + yx, sum.yy + yy
        n = n + 1
    end
    run.fit_mean = function(inner)
        if n == 0 then
            local xx, xy, yx, yy = run.scene:velocity_gradient(inner)
            return {xx = xx, xy = xy, yx = yx, yy = yy}
        end
        return {xx = sum.xx / n, xy = sum.xy / n, yx = sum.yx / n, yy = sum.yy / n}
    end
    run.fit_reset = function()
        sum.xx, sum.xy, sum.yx, sum.yy, n = 0, 0, 0, 0, 0
    end
    run.fit_sample = sample
end

local function attach(run)
    make_fit_accumulator(run)
    run.tracker = make_tracker(run)
    return run
end

function simple_shear.start(opts)
    local o = options.check("simple_shear.start", opts, start_spec)
    if (o.inertial_number == nil) == (o.omega == nil) then
        options.fail("simple_shear.start", "give inertial_number or omega (one of them)")
    end
    if o.inertial_number and not (o.diameter and o.density) then
        options.fail("simple_shear.start", "inertial_number needs diameter and density")
    end
    local scene, walls = o.scene, o.walls
    local p = o.pressure or 0.5 * (o.vertical:get().stress + o.lateral:get().stress)
    local w = o.omega or o.inertial_number / (o.diameter * math.sqrt(o.density / p))
    local g0 = measure.geometry(walls)
    local h0 = g0.height
    -- Time for the phase to reach ramp_gamma with w growing linearly from 0: w t_r / 2 = asin(ramp_gamma).
    local ramp_time = o.ramp_gamma > 0 and 2 * math.asin(o.ramp_gamma) / w or 0
    local max_speed = o.max_speed or o.speed_factor * w * h0
    local run = {scene = scene, walls = walls, lateral = o.lateral, vertical = o.vertical, sigma_v = o.sigma_v,
                 omega = w, pressure = p, ramp_gamma = o.ramp_gamma, max_speed = max_speed,
                 diameter = o.diameter or 0, density = o.density or 0,
                 band = o.band or 2 * (o.diameter or 0), sample_every = o.sample_every, h0 = h0, w0 = g0.width,
                 area0 = g0.area}
    restore.protect({servos = {o.lateral, o.vertical}, walls = {walls.bottom, walls.right, walls.top, walls.left}},
                    function()
        o.lateral:set{enabled = false}
        -- The mean of the top and bottom walls' stresses is sigma_v (see above, core/servo.hpp).
        o.vertical:set{stress = o.sigma_v, max_speed = max_speed, alpha = o.alpha, enabled = true, mean = true}
        for _, name in ipairs{"left", "right"} do walls[name]:set_velocity(0, 0) end
        if o.cell then
            o.cell:restart{omega = w, ramp_time = ramp_time}
            run.cell = o.cell
        else
            run.cell = scene:shear_cell{bottom = walls.bottom, right = walls.right, top = walls.top,
                                        left = walls.left, omega = w, ramp_time = ramp_time}
        end
    end)
    return attach(run)
end

local advance_spec = {
    final_gamma = {type = "number", default = 0.25, check = options.open(0, 0.9)},
    record_every = {type = "integer", check = options.at_least(1)},
    history = {type = "string"},
    stress_tolerance = {type = "number", default = 0.01, check = options.above(0)},
    transient_gamma = {type = "number", default = 0.01, check = options.at_least(0)},
    on_stress = {type = "string", default = "warn", one_of = {"warn", "stop"}},
    max_steps = {type = "integer", check = options.at_least(1)},
    quiet = {type = "boolean", default = false},
}

-- The history's columns, in this order (HDF5 columns of the history table).
simple_shear.columns = {"gamma", "sigma_v", "sigma_h", "tau_xy", "stress_ratio", "sxx", "syy", "sxy", "inner_sxx",
                        "inner_syy", "inner_sxy", "rate_xx", "rate_yy", "rate_xy", "rate_b_xx", "rate_b_yy",
                        "rate_b_xy", "spin", "theta_sigma", "theta_sigma_inner", "theta_strain_rate",
                        "theta_strain_rate_boundary", "noncoaxiality", "noncoaxiality_boundary", "eps_v", "porosity",
                        "inertial_number", "gamma_rate", "wall_bottom_normal", "wall_bottom_shear",
                        "wall_right_normal", "wall_right_shear", "wall_top_normal", "wall_top_shear",
                        "wall_left_normal", "wall_left_shear", "unbalanced", "coordination"}

function simple_shear.advance(run, opts)
    local o = options.check("simple_shear.advance", opts or {}, advance_spec)
    local scene, cell = run.scene, run.cell
    local final = o.final_gamma
    -- Steps to go at the full rate (a ramp adds half its time): for the record period and the limit.
    local ramp_time = 2 * math.asin(run.ramp_gamma) / run.omega
    local remaining = math.max(0, math.asin(final) - cell:phase()) / run.omega
                      + (cell:elapsed() < ramp_time and 0.5 * ramp_time or 0)
    local expected = math.ceil(remaining / scene:dt())
    local record_every = o.record_every or math.max(1, expected // 400)
    local sampler = scene:every(math.max(1, math.min(run.sample_every, record_every)), run.fit_sample)
    local rows = {}
    local function record()
        local snap = run.tracker:now()
        local row = {}
        for _, name in ipairs(simple_shear.columns) do row[name] = snap[name] end
        rows[#rows + 1] = row
        run.fit_reset()
    end
    if o.history then
        local names = {}   -- the history has coordination of its own
        for _, name in ipairs(simple_shear.columns) do
            if name ~= "coordination" then names[#names + 1] = name end
        end
        scene:history{file = o.history, every = record_every,
                      columns = run.tracker:columns(names, column_meta.simple_shear)}
    end
    local recorder = scene:every(record_every, record)
    if not o.quiet then
        print(string.format("shear: w = %.4g 1/s (inertial number %.3g at p = %.4g Pa), about %d steps to gamma = %.0f%%; "
                            .. "vertical servo cap %.3g m/s", run.omega,
                            run.omega * run.diameter * math.sqrt(run.density / run.pressure), run.pressure, expected,
                            100 * final, run.max_speed))
    end
    local report = {max_deviation = 0, max_deviation_gamma = 0, held = true, steps = 0}
    local warned = false
    local steps0 = scene:steps()
    local ok, err = pcall(scene.run, scene, {steps = o.max_steps or (2 * expected + 1000), check_every = 1,
        ["until"] = function()
            local g = cell:gamma()
            if g >= o.transient_gamma then
                local dev = math.abs(run.vertical:stress() / run.sigma_v - 1)
                if dev > report.max_deviation then report.max_deviation, report.max_deviation_gamma = dev, g end
                if dev > o.stress_tolerance then
                    report.held = false
                    if o.on_stress == "stop" then
                        options.fail("simple_shear.advance", string.format(
                            "sigma_v %.4g Pa is %.2f%% off its target %.4g Pa at gamma = %.4f (tolerance %.2f%%)",
                            run.vertical:stress(), 100 * dev, run.sigma_v, g, 100 * o.stress_tolerance))
                    elseif not warned then
                        warned = true
                        warn(string.format("simple_shear: sigma_v %.4g Pa is %.2f%% off its target at gamma = %.4f "
                                           .. "(tolerance %.2f%%); the run goes on", run.vertical:stress(),
                                           100 * dev, g, 100 * o.stress_tolerance))
                    end
                end
            end
            return g >= final
        end,
        progress = function()
            local g = cell:gamma()
            return g / final, string.format("gamma %.2f%%  sigma_v %.4g MPa", 100 * g, run.vertical:stress() / 1e6)
        end})
    scene:cancel(recorder)
    scene:cancel(sampler)
    if not ok then error(err, 0) end
    record()
    report.steps = scene:steps() - steps0
    report.gamma = cell:gamma()
    if cell:gamma() < final then
        options.fail("simple_shear.advance", string.format("stopped at gamma = %.4f before %.4f (step limit)",
                                                           cell:gamma(), final))
    end
    return rows, report
end

-- The protocol's own numbers for a checkpoint (scene:checkpoint(file, state)).
function simple_shear.state(run)
    local s = {simple_shear_omega = run.omega, simple_shear_sigma_v = run.sigma_v, simple_shear_pressure = run.pressure,
               simple_shear_ramp_gamma = run.ramp_gamma, simple_shear_max_speed = run.max_speed,
               simple_shear_diameter = run.diameter, simple_shear_density = run.density, simple_shear_band = run.band,
               simple_shear_sample_every = run.sample_every, simple_shear_h0 = run.h0, simple_shear_w0 = run.w0,
               simple_shear_area0 = run.area0}
    for _, name in ipairs{"lateral", "vertical"} do s["simple_shear_servo_" .. name] = servo_index(run.scene, run[name]) end
    return s
end

-- A run continued on a restored scene: the walls, servos and cell from the
-- scene, the rest from the checkpoint's numbers. It assumes the scene's first
-- four walls are the cell's, in scene:box's order (bottom, right, top, left),
-- and its first shear cell is the run's.
function simple_shear.resume(scene, numbers)
    local all = scene:walls()
    local walls = {}
    for k, name in ipairs(wall_names) do walls[name] = all[k] end
    local servos = scene:servos()
    local run = {scene = scene, walls = walls, cell = scene:shear_cells()[1],
                 lateral = servos[numbers.simple_shear_servo_lateral],
                 vertical = servos[numbers.simple_shear_servo_vertical]}
    for _, k in ipairs{"omega", "sigma_v", "pressure", "ramp_gamma", "max_speed", "diameter", "density", "band",
                       "sample_every", "h0", "w0", "area0"} do
        run[k] = numbers["simple_shear_" .. k]
    end
    run.sample_every = math.tointeger(run.sample_every)
    attach(run)
    return run
end

simple_shear.definitions = {
    noncoaxiality = "theta_sigma - theta_strain_rate [deg], folded into (-90, 90]; theta = atan2(2 s_xy, s_xx - s_yy)/2 "
        .. "as an inclination in [0, 180), "
        .. "the angle from +x to the major (most compressive) principal direction; stress from the contacts "
        .. "(Love-Weber over the cell), strain rate from the least-squares velocity gradient of the bodies in the "
        .. "inner region (the cell shrunk by `band`), averaged over the record interval; the mean over the rows "
        .. "with gamma within min(0.5%, gamma/2) of the named value",
    stress_ratio_max = "peak tau_xy / sigma_yy over the shear, both from the Love-Weber sample stress (compression positive)",
    eps_v_final = "volumetric strain at the end, 1 - A/A0 (A0 the cell's area at the start of shear), compression "
        .. "positive (negative: dilation)",
    eps_v_max = "largest volumetric contraction during shear, max(1 - A/A0)",
    dilatancy = "-d eps_v / d gamma, least-squares slope over the last 5% of gamma (positive: dilating)",
}

local function window_mean(rows, field, g)
    local half = math.min(0.005, 0.5 * g)
    local sum, n = 0, 0
    for _, r in ipairs(rows) do
        if math.abs(r.gamma - g) <= half then sum, n = sum + r[field], n + 1 end
    end
    return n > 0 and sum / n or nil
end

simple_shear.result_gammas = {0.01, 0.02, 0.05, 0.10, 0.25}

function simple_shear.results(rows)
    local r = {stress_ratio_max = -math.huge, eps_v_max = -math.huge}
    for _, row in ipairs(rows) do
        r.stress_ratio_max = math.max(r.stress_ratio_max, row.stress_ratio)
        r.eps_v_max = math.max(r.eps_v_max, row.eps_v)
    end
    local last = rows[#rows]
    r.eps_v_final = last.eps_v
    for _, g in ipairs(simple_shear.result_gammas) do
        local tag = string.format("%g", 100 * g)
        r["noncoaxiality_" .. tag] = window_mean(rows, "noncoaxiality", g)
        r["theta_sigma_" .. tag] = window_mean(rows, "theta_sigma", g)
        r["theta_strain_rate_" .. tag] = window_mean(rows, "theta_strain_rate", g)
    end
    -- Slope of eps_v against gamma over the last 5%.
    local sx, sy, sxx, sxy, n = 0, 0, 0, 0, 0
    for _, row in ipairs(rows) do
        if row.gamma >= last.gamma - 0.05 then
            sx, sy, sxx, sxy, n = sx + row.gamma, sy + row.eps_v, sxx + row.gamma ^ 2, sxy + row.gamma * row.eps_v, n + 1
        end
    end
    if n >= 2 and n * sxx - sx * sx > 0 then r.dilatancy = -(n * sxy - sx * sy) / (n * sxx - sx * sx) end
    return r
end

function simple_shear.print_results(r, label)
    print("simple shear results" .. (label and (" (" .. label .. ")") or "") .. ":")
    print(string.format("  peak tau/sigma_v %.4f, eps_v final %.4f (max contraction %.4f), dilatancy %s",
                        r.stress_ratio_max, r.eps_v_final, r.eps_v_max,
                        r.dilatancy and string.format("%.4f", r.dilatancy) or "n/a"))
    for _, g in ipairs(simple_shear.result_gammas) do
        local tag = string.format("%g", 100 * g)
        local function f(v) return v and string.format("%6.2f", v) or "   n/a" end
        print(string.format("  gamma %4s%%: theta_sigma %s, theta_strain_rate %s, non-coaxiality %s deg", tag,
                            f(r["theta_sigma_" .. tag]), f(r["theta_strain_rate_" .. tag]),
                            f(r["noncoaxiality_" .. tag])))
    end
    for k, v in pairs(simple_shear.definitions) do print(string.format("  %s: %s", k, v)) end
end

return simple_shear

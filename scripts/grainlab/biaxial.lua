-- The biaxial test as a protocol (SPEC "Biaxial test", "Servo control"):
-- consolidation with all four walls servo-controlled, then shear with the top
-- and bottom walls moving at a constant axial strain rate while the lateral
-- walls hold the confining stress. Compression positive throughout.
--   local biaxial = require("grainlab.biaxial")
--   local lateral, axial, c = biaxial.consolidate{scene =, walls =, stress = {sx, sy}}
--   local rows, rate, s = biaxial.shear{scene =, walls =, lateral =, axial =, confining =,
--                                       inertial_number =, diameter =, density =, ...}
--   local r = biaxial.results(rows)       -- q_max, q_res, E, nu, eps_v,max
--   biaxial.record(attributes, c, s)       -- what held and what ended each phase, for the HDF5 attributes
-- Options are checked (grainlab.options: unknown keys, types, ranges, at the
-- caller's file:line); a phase that raises leaves the servos, walls and
-- materials it changed as they were (grainlab.restore). Geometry and
-- stresses come from grainlab.measure (one snapshot per step).
--
-- consolidate{scene, walls, stress = {sx, sy}, alpha = 0.5, max_speed = 0.1,
--     tolerance = 5e-3, hold = 2000, unbalanced = 1e-3, kinetic = 1e-4,
--     check_every = 100, max_steps = 2000000, on_limit = "error" | "warn", quiet}
--   Ends when, over the last `hold` steps, (1) every wall's stress stayed
--   within `tolerance` of its target (per wall, tested every step by the
--   servo: the mean of two walls can be on target while each is off), and
--   (2) the sample was quiescent at every check (every check_every steps):
--   unbalanced force ratio < `unbalanced` and kinetic energy < `kinetic` x
--   the elastic energy in the contacts. Returns lateral, axial servos and a
--   report {steps, ended_by, converged, max_wall_error, unbalanced, kinetic_ratio,
--   porosity}: ended_by is the criterion met last ("per-wall stress" or
--   "quiescence"), or "step limit" (an error, or a warning with on_limit = "warn").
--
-- shear{scene, walls, lateral, axial, confining, inertial_number | strain_rate,
--     diameter, density, final_strain = 0.12, ramp_strain = 0, max_speed,
--     speed_factor = 5, stress_tolerance = 0.02, transient_strain = 0,
--     record_every = 500, history, quiet}
--   The lateral servo's speed cap during shear is max_speed, by default
--   speed_factor x eps_dot x W0 (W0 the width at the start of shear; the
--   lateral walls then move up to speed_factor times the speed a dilation
--   rate equal to the axial rate needs), never the consolidation's cap.
--   With ramp_strain > 0 the platen speed rises linearly from 0 to its
--   full value over that axial strain (avoids the jump at an abrupt start).
--   sigma_2 (the lateral servo's mean wall stress) is watched from
--   transient_strain on: if it leaves the confining stress by more than
--   stress_tolerance (relative) the protocol warns once and the report says
--   so. The largest deviation is the servo's own, over every step
--   (servo:max_error), and the rows'; the strain where it happened is from
--   the checks (every 50 steps, 10 during the ramp) and the rows.
--   Returns rows, the strain rate, and a report {confining_held,
--   sigma2_max_deviation, sigma2_max_deviation_strain, inertial_number_median,
--   lateral_max_speed, ramp_strain, steps}.
local options = require("grainlab.options")
local measure = require("grainlab.measure")
local restore = require("grainlab.restore")
local column_meta = require("grainlab.columns")
local biaxial = {}

-- Sample dimensions from the wall positions (walls from scene:box).
function biaxial.dimensions(walls)
    local g = measure.geometry(walls)
    return g.width, g.height
end

-- Wall stresses (force on the walls per loaded length, unit thickness): sigma_yy, sigma_xx.
function biaxial.wall_stresses(walls)
    local w = measure.geometry(walls).walls
    return 0.5 * (w.bottom.sigma + w.top.sigma), 0.5 * (w.left.sigma + w.right.sigma)
end

local function warn(text) io.stderr:write(options.caller() .. text .. "\n") end

local consolidate_spec = {
    scene = {type = "scene", required = true},
    walls = {type = "walls", required = true},
    stress = {type = "table", required = true},
    alpha = {type = "number", default = 0.5, check = options.open(0, 2)},
    max_speed = {type = "number", default = 0.1, check = options.above(0)},
    tolerance = {type = "number", default = 5e-3, check = options.above(0)},
    hold = {type = "integer", default = 2000, check = options.at_least(1)},
    unbalanced = {type = "number", default = 1e-3, check = options.above(0)},
    kinetic = {type = "number", default = 1e-4, check = options.above(0)},
    check_every = {type = "integer", default = 100, check = options.at_least(1)},
    max_steps = {type = "integer", default = 2000000, check = options.at_least(1)},
    on_limit = {type = "string", default = "error", one_of = {"error", "warn"}},
    quiet = {type = "boolean", default = false},
}

-- Isotropic (sx = sy) or anisotropic consolidation: see the header.
function biaxial.consolidate(opts)
    local o = options.check("biaxial.consolidate", opts, consolidate_spec)
    local sx, sy = o.stress[1], o.stress[2] or o.stress[1]
    if type(sx) ~= "number" or type(sy) ~= "number" then
        options.fail("biaxial.consolidate", "stress must be {sigma_x [, sigma_y]} in Pa, got " .. options.describe(sx))
    end
    local scene, walls = o.scene, o.walls
    local law = {alpha = o.alpha, max_speed = o.max_speed, tolerance = o.tolerance, hold = o.hold}
    local lateral = scene:servo{walls = {walls.left, walls.right}, stress = sx, span = {walls.bottom, walls.top},
                                alpha = law.alpha, max_speed = law.max_speed, tolerance = law.tolerance, hold = law.hold}
    local axial = scene:servo{walls = {walls.bottom, walls.top}, stress = sy, span = {walls.left, walls.right},
                              alpha = law.alpha, max_speed = law.max_speed, tolerance = law.tolerance, hold = law.hold}
    local m = measure.tracker{scene = scene, walls = walls}
    -- Quiescence must hold at every check of the window: count the steps since it last failed.
    local quiet_since, stress_since
    local function quiescent(snap)
        local e = scene:elastic_energy()
        return snap.unbalanced < o.unbalanced and e > 0 and snap.kinetic < o.kinetic * e
    end
    local steps = scene:run{steps = o.max_steps, check_every = o.check_every, ["until"] = function()
        local snap = m:now()
        if quiescent(snap) then quiet_since = quiet_since or snap.step else quiet_since = nil end
        local held = lateral:converged() and axial:converged()
        if held then stress_since = stress_since or snap.step else stress_since = nil end
        return held and quiet_since ~= nil and snap.step - quiet_since >= o.hold
    end}
    local snap = m:now()
    local e = scene:elastic_energy()
    local report = {steps = steps, max_wall_error = math.max(lateral:max_wall_error(), axial:max_wall_error()),
                    unbalanced = snap.unbalanced, kinetic_ratio = e > 0 and snap.kinetic / e or math.huge,
                    porosity = snap.porosity, hold = o.hold}
    report.converged = lateral:converged() and axial:converged() and quiet_since ~= nil
                       and snap.step - quiet_since >= o.hold
    if report.converged then
        -- The criterion met last is the one that ended it (the servo's per-wall
        -- count starts hold steps before it is converged).
        local stress_met = (stress_since or snap.step) - o.hold
        report.ended_by = stress_met >= quiet_since and "per-wall stress" or "quiescence"
    else
        report.ended_by = "step limit"
        local text = string.format("biaxial.consolidate: not converged after %d steps (largest wall stress error %.3g, "
                                   .. "tolerance %.3g; unbalanced force ratio %.3g, limit %.3g; kinetic/elastic %.3g, "
                                   .. "limit %.3g)", steps, report.max_wall_error, o.tolerance, report.unbalanced,
                                   o.unbalanced, report.kinetic_ratio, o.kinetic)
        if o.on_limit == "error" then options.fail("biaxial.consolidate", (text:gsub("^biaxial.consolidate: ", ""))) end
        warn("warning: " .. text)
    end
    if not o.quiet then
        print(string.format("consolidated in %d steps, ended by %s: sigma_x %.4g Pa, sigma_y %.4g Pa (targets %.4g, %.4g; "
                            .. "largest wall error %.2g), unbalanced force ratio %.2g, kinetic/elastic %.2g, porosity %.4f",
                            steps, report.ended_by, lateral:stress(), axial:stress(), sx, sy, report.max_wall_error,
                            report.unbalanced, report.kinetic_ratio, report.porosity))
    end
    return lateral, axial, report
end

local prepare_spec = {
    scene = {type = "scene", required = true},
    walls = {type = "walls", required = true},
    material = {type = "material", required = true},
    stress = {type = "table", required = true},
    porosity = {type = "number", required = true, check = options.open(0, 1)},
    friction = {type = "table"},
    tolerance = {type = "number", default = 0.002, check = options.above(0)},
    max_trials = {type = "integer", default = 8, check = options.at_least(2)},
    checkpoint = {type = "string", required = true},
    consolidate = {type = "table"},
    consolidate_with = {type = "function"},
    quiet = {type = "boolean", default = false},
}

-- Preparation to a target porosity after consolidation (SPEC "Sample
-- generation", the second recipe): the generated sample is checkpointed, and
-- copies restored from that checkpoint are consolidated with a reduced
-- inter-particle friction: the sliding and rolling friction both times a
-- factor f, found by a bracketing search (regula falsi, Illinois rule, on the
-- porosity, which grows with f), until the porosity after consolidation is within
-- `tolerance` of `porosity`. The friction is then restored on the chosen copy
-- before shear. Start from a loose generation (e.g. porosity 0.2: no
-- contacts, no overlaps), so that the consolidation makes the packing.
--   local prep = biaxial.prepare{scene =, walls =, material =, stress = {sx, sy}, porosity = 0.15,
--       checkpoint = "out/generated.ckpt.h5", friction = {0, 1} (the bracket of f),
--       tolerance = 0.002, max_trials = 8, consolidate = {options for biaxial.consolidate},
--       consolidate_with = function(c) ... end}
--   consolidate_with: another consolidation in each trial (default biaxial.consolidate), called with
--       the options `consolidate` plus the trial copy's scene and walls, stress and quiet = true;
--       it returns (lateral servo, axial servo, report with .porosity), as biaxial.consolidate.
--       The simple shear test passes simple_shear.consolidate this way.
--   prep.scene, prep.walls, prep.material, prep.lateral, prep.axial: the chosen copy (a new scene:
--       use it, not the original, from here on); prep.porosity, prep.friction (f),
--       prep.consolidation (its report), prep.trials = {{friction =, porosity =}, ...}
-- A target outside the porosities the bracket reaches is an error naming them.
function biaxial.prepare(opts)
    local o = options.check("biaxial.prepare", opts, prepare_spec)
    local full = o.material:get()
    local bracket = o.friction or {0, 1}
    o.scene:checkpoint(o.checkpoint)
    local ids = {}
    for name, w in pairs(o.walls) do ids[name] = w:id() end
    local material_index = o.material:id() + 1
    local trials = {}
    local function trial(mu)
        local scene = grainlab.restore(o.checkpoint)
        local walls, by_id = {}, {}
        for _, w in ipairs(scene:walls()) do by_id[w:id()] = w end
        for name, id in pairs(ids) do walls[name] = by_id[id] end
        local material = scene:materials()[material_index]
        material:set{friction = mu * full.friction, rolling_friction = mu * full.rolling_friction}
        local c = {}
        for k, v in pairs(o.consolidate or {}) do c[k] = v end
        c.scene, c.walls, c.stress, c.quiet = scene, walls, o.stress, true
        local lateral, axial, report = (o.consolidate_with or biaxial.consolidate)(c)
        local t = {scene = scene, walls = walls, material = material, lateral = lateral, axial = axial,
                   consolidation = report, friction = mu, porosity = report.porosity}
        trials[#trials + 1] = {friction = mu, porosity = report.porosity, steps = report.steps}
        if not o.quiet then
            print(string.format("prepare: trial %d: friction x %.4g during consolidation -> porosity %.4f (target %.4f)",
                                #trials, mu, t.porosity, o.porosity))
        end
        return t
    end
    local lo, hi = trial(bracket[1]), trial(bracket[2])
    if (lo.porosity - o.porosity) * (hi.porosity - o.porosity) > 0 then
        local a, b = math.min(lo.porosity, hi.porosity), math.max(lo.porosity, hi.porosity)
        if math.abs(lo.porosity - o.porosity) > o.tolerance and math.abs(hi.porosity - o.porosity) > o.tolerance then
            options.fail("biaxial.prepare", string.format("porosity %.4f is out of reach: consolidating with the friction "
                         .. "x %.4g and x %.4g gives %.4f and %.4f (change the generation porosity or the bracket)",
                         o.porosity, bracket[1], bracket[2], a, b))
        end
    end
    local best = math.abs(lo.porosity - o.porosity) < math.abs(hi.porosity - o.porosity) and lo or hi
    -- Regula falsi with the Illinois rule: when one end is kept twice in a
    -- row its residual is halved, so a curved porosity(f) does not stall at one end.
    local flo, fhi, kept = lo.porosity - o.porosity, hi.porosity - o.porosity, nil
    while math.abs(best.porosity - o.porosity) > o.tolerance and #trials < o.max_trials do
        local f = math.min(0.95, math.max(0.05, flo / (flo - fhi)))
        local t = trial(lo.friction + f * (hi.friction - lo.friction))
        local ft = t.porosity - o.porosity
        if ft * flo > 0 then
            lo, flo = t, ft
            if kept == "hi" then fhi = 0.5 * fhi end
            kept = "hi"
        else
            hi, fhi = t, ft
            if kept == "lo" then flo = 0.5 * flo end
            kept = "lo"
        end
        if math.abs(ft) < math.abs(best.porosity - o.porosity) then best = t end
    end
    if math.abs(best.porosity - o.porosity) > o.tolerance then
        io.stderr:write(string.format("%sbiaxial.prepare: warning: porosity %.4f after %d trials, target %.4f +- %.4f\n",
                                      options.caller(), best.porosity, #trials, o.porosity, o.tolerance))
    end
    -- The friction back for the shear; the sample is at rest, so nothing moves.
    best.material:set{friction = full.friction, rolling_friction = full.rolling_friction}
    best.trials, best.target = trials, o.porosity
    if not o.quiet then
        print(string.format("prepare: consolidated with the friction x %.4g (restored for shear): porosity %.4f "
                            .. "(target %.4f, %d trials)", best.friction, best.porosity, o.porosity, #trials))
    end
    return best
end

local shear_spec = {
    scene = {type = "scene", required = true},
    walls = {type = "walls", required = true},
    lateral = {type = "servo", required = true},
    axial = {type = "servo", required = true},
    confining = {type = "number", required = true, check = options.above(0)},
    inertial_number = {type = "number", check = options.above(0)},
    strain_rate = {type = "number", check = options.above(0)},
    diameter = {type = "number", check = options.above(0)},
    density = {type = "number", check = options.above(0)},
    final_strain = {type = "number", default = 0.12, check = options.open(0, 1)},
    ramp_strain = {type = "number", default = 0, check = options.closed(0, 0.5)},
    max_speed = {type = "number", check = options.above(0)},
    speed_factor = {type = "number", default = 5, check = options.above(0)},
    stress_tolerance = {type = "number", default = 0.02, check = options.above(0)},
    transient_strain = {type = "number", default = 0, check = options.at_least(0)},
    record_every = {type = "integer", default = 500, check = options.at_least(1)},
    history = {type = "string"},
    quiet = {type = "boolean", default = false},
}

-- The history columns the shear records (besides the scene's own).
biaxial.columns = {"eps1", "eps2", "epsv", "q", "p", "s1", "s2", "porosity", "inertial_number", "unbalanced"}

-- Shear: see the header. Rows: {eps1, eps2, epsv, q, p, s1, s2, porosity, inertial_number}.
function biaxial.shear(opts)
    local o = options.check("biaxial.shear", opts, shear_spec)
    local scene, walls, p0 = o.scene, o.walls, o.confining
    local rate = o.strain_rate
    if (rate == nil) == (o.inertial_number == nil) then
        options.fail("biaxial.shear", "give one of inertial_number and strain_rate")
    end
    if not (o.diameter and o.density) then
        options.fail("biaxial.shear", "diameter and density are needed (the inertial number is recorded)")
    end
    local scale = o.diameter * math.sqrt(o.density / p0)   -- I = eps_dot * scale at p = p0
    rate = rate or o.inertial_number / scale
    local m = measure.tracker{scene = scene, walls = walls, derive = function(snap)
        snap.eps1, snap.eps2, snap.epsv = snap.eps_y, snap.eps_x, snap.eps_v
        snap.s1, snap.s2 = snap.sigma_y, snap.sigma_x
        snap.q, snap.p = snap.s1 - snap.s2, 0.5 * (snap.s1 + snap.s2)
        snap.inertial_number = rate * o.diameter * math.sqrt(o.density / math.max(snap.p, 1e-300))
    end}
    local g0 = m.reference
    local w0, h0 = g0.width, g0.height
    local cap = o.max_speed or o.speed_factor * rate * w0
    local report = {confining = p0, confining_held = true, sigma2_max_deviation = 0, sigma2_max_deviation_strain = 0,
                    lateral_max_speed = cap, ramp_strain = o.ramp_strain, stress_tolerance = o.stress_tolerance,
                    strain_rate = rate}
    local rows = {}
    local function platens(speed)
        walls.top:set_velocity(0, -0.5 * speed * h0)
        walls.bottom:set_velocity(0, 0.5 * speed * h0)
    end
    local saved = {servos = {o.lateral, o.axial}, walls = {walls.top, walls.bottom, walls.left, walls.right}}
    restore.protect(saved, function()
        o.axial:enable(false)
        o.lateral:set{stress = p0, max_speed = cap}
        platens(o.ramp_strain > 0 and 0 or rate)
        if o.history then
            local columns = m:columns(biaxial.columns, column_meta.biaxial)
            scene:history{file = o.history, every = o.record_every, columns = columns}
        end
        local expected = math.floor(o.final_strain / rate / scene:dt())
        if not o.quiet then
            print(string.format("shear: strain rate %.4g 1/s (inertial number %.3g), lateral servo cap %.3g m/s "
                                .. "(%s), %sabout %d steps to %.0f%%", rate, rate * scale, cap,
                                o.max_speed and "given" or string.format("%g x eps_dot x W0", o.speed_factor),
                                o.ramp_strain > 0 and string.format("ramp over %.3g%% axial strain, ",
                                                                   100 * o.ramp_strain) or "",
                                expected, 100 * o.final_strain))
        end
        local warned, watching = false, o.transient_strain == 0
        local function watch(snap)
            if not watching then
                if snap.eps1 < o.transient_strain then return end
                -- The servo's largest error is counted from here on.
                o.lateral:set{stress = p0}
                watching = true
            end
            local dev = math.abs(snap.s2 - p0) / p0
            if dev > report.sigma2_max_deviation then
                report.sigma2_max_deviation, report.sigma2_max_deviation_strain = dev, snap.eps1
            end
            if dev > o.stress_tolerance then
                report.confining_held = false
                if not warned then
                    warned = true
                    warn(string.format("biaxial.shear: warning: sigma_2 = %.4g Pa is %.2f%% off the confining stress "
                                       .. "%.4g Pa at eps1 = %.3g%% (tolerance %.3g%%; lateral servo cap %.3g m/s): "
                                       .. "the results are not at constant confinement", snap.s2, 100 * dev, p0,
                                       100 * snap.eps1, 100 * o.stress_tolerance, cap))
                end
            end
        end
        local recorder = scene:every(o.record_every, function() rows[#rows + 1] = m:now() end)
        -- The ramp is linear in time over 2 ramp_strain / rate, so that the
        -- axial strain at its end is ramp_strain.
        local ramping, t0, t_ramp = o.ramp_strain > 0, scene:time(), 2 * o.ramp_strain / rate
        rows[1] = m:now()
        local function progress()
            local snap = m:now()
            return snap.eps1 / o.final_strain, string.format("eps1 %.2f%%  q %.3g MPa", 100 * snap.eps1, snap.q / 1e6)
        end
        local limit = 10 * expected + 1000
        if ramping then
            -- The ramp's speed is set every 10 steps (a staircase 10 steps fine).
            limit = limit - scene:run{steps = limit, check_every = 10, progress = progress, ["until"] = function()
                local snap = m:now()
                local f = math.min(1, (scene:time() - t0) / t_ramp)
                platens(rate * f)
                watch(snap)
                return f >= 1 or snap.eps1 >= o.final_strain
            end}
        end
        -- At full speed the stop test runs every 50 steps; sigma_2 is watched
        -- every step by the servo (below).
        scene:run{steps = limit, check_every = 50, progress = progress, ["until"] = function()
            local snap = m:now()
            watch(snap)
            return snap.eps1 >= o.final_strain
        end}
        rows[#rows + 1] = m:now()
        scene:cancel(recorder)
        -- Between the checks: the servo's own largest error of sigma_2, every
        -- step (the servo measures before the walls' move, the rows after it,
        -- so both count).
        for _, row in ipairs(rows) do if row.eps1 >= o.transient_strain then watch(row) end end
        local exact = o.lateral:max_error()
        if exact > report.sigma2_max_deviation then report.sigma2_max_deviation = exact end
        if exact > o.stress_tolerance and report.confining_held then
            report.confining_held = false
            warn(string.format("biaxial.shear: warning: sigma_2 left the confining stress %.4g Pa by %.2f%% between "
                               .. "checks (tolerance %.3g%%)", p0, 100 * exact, 100 * o.stress_tolerance))
        end
    end)
    platens(0)
    local achieved = {}
    for _, row in ipairs(rows) do achieved[#achieved + 1] = row.inertial_number end
    table.sort(achieved)
    report.inertial_number_median = achieved[(#achieved + 1) // 2]
    report.inertial_number_max = achieved[#achieved]
    if not o.quiet then
        print(string.format("shear: sigma_2 within %.3g%% of %.4g Pa%s (largest deviation %.3g%% at eps1 = %.3g%%)",
                            100 * o.stress_tolerance, p0, report.confining_held and "" or " NOT held",
                            100 * report.sigma2_max_deviation, 100 * report.sigma2_max_deviation_strain))
    end
    return rows, rate, report
end

-- The macro-parameters, with their definitions (printed and stored beside them).
biaxial.definitions = {
    q_max = "peak deviator stress max(sigma_1 - sigma_2) [Pa]",
    q_res = "residual strength: mean q over the last 2% of axial strain [Pa]",
    E = "Young's modulus, secant from the start of shear to q - q_0 = (q_max - q_0)/2, eps1 at that point "
        .. "interpolated linearly between the rows around it: (q_50 - q_0) / (eps1_50 - eps1_0) [Pa]",
    nu = "Poisson's ratio over the same secant: -(eps2_50 - eps2_0) / (eps1_50 - eps1_0), eps2 interpolated as eps1",
    eps_v_max = "peak volumetric contraction max(eps_v), compression positive",
}

function biaxial.results(rows)
    local r = {q_max = -math.huge, eps_v_max = -math.huge}
    local last = rows[#rows].eps1
    local sum, n = 0, 0
    for _, row in ipairs(rows) do
        r.q_max = math.max(r.q_max, row.q)
        r.eps_v_max = math.max(r.eps_v_max, row.epsv)
        if row.eps1 >= last - 0.02 then sum, n = sum + row.q, n + 1 end
    end
    r.q_res = sum / n
    local first = rows[1]
    local q0 = first.q
    local half = 0.5 * (r.q_max - q0)
    for k = 2, #rows do
        local a, b = rows[k - 1], rows[k]
        if b.q - q0 >= half then
            -- Interpolate between the rows around the crossing (a below, b at or above).
            local t = (a.q - q0 >= half or b.q == a.q) and 0 or (q0 + half - a.q) / (b.q - a.q)
            local eps1 = a.eps1 + t * (b.eps1 - a.eps1)
            local eps2 = a.eps2 + t * (b.eps2 - a.eps2)
            r.eps1_50 = eps1
            r.E = half / (eps1 - first.eps1)
            r.nu = -(eps2 - first.eps2) / (eps1 - first.eps1)
            break
        end
    end
    return r
end

function biaxial.print_results(r, label)
    print(string.format("results%s:", label and (" (" .. label .. ")") or ""))
    print(string.format("  q_max     = %10.4g Pa   %s", r.q_max, biaxial.definitions.q_max))
    print(string.format("  q_res     = %10.4g Pa   %s", r.q_res, biaxial.definitions.q_res))
    print(string.format("  E         = %10.4g Pa   %s", r.E or 0 / 0, biaxial.definitions.E))
    print(string.format("  nu        = %10.4g      %s", r.nu or 0 / 0, biaxial.definitions.nu))
    print(string.format("  eps_v,max = %10.4g      %s", r.eps_v_max, biaxial.definitions.eps_v_max))
end

-- What held and what ended each phase, as attributes (numbers and strings) to
-- store beside the results: consolidation_*, shear_* (nil reports are skipped).
biaxial.record_definitions = {
    consolidation_ended_by = "the criterion met last: 'per-wall stress' (every wall within tolerance for hold steps) "
        .. "or 'quiescence' (unbalanced force ratio and kinetic/elastic energy below their limits at every check of "
        .. "the hold window), or 'step limit' (not converged)",
    consolidation_converged = "1 if both criteria held over the hold window",
    shear_confining_held = "1 if sigma_2 stayed within stress_tolerance of the confining stress at every step",
    shear_sigma2_max_deviation = "largest |sigma_2 - confining| / confining over every step of the shear",
    shear_lateral_max_speed = "the lateral servo's speed cap during shear [m/s]",
    shear_inertial_number_median = "median over the rows of eps_dot d sqrt(rho / p), p = (sigma_1 + sigma_2) / 2",
}

function biaxial.record(attributes, consolidation, shear)
    for k, v in pairs(biaxial.record_definitions) do attributes["definition_" .. k] = v end
    for prefix, report in pairs{consolidation = consolidation, shear = shear} do
        for k, v in pairs(report or {}) do
            if type(v) == "boolean" then v = v and 1 or 0 end
            attributes[prefix .. "_" .. k] = v
        end
    end
    return attributes
end

return biaxial

-- The servo (SPEC "Servo control"): v = G (sigma_target - sigma) along the
-- wall's inward normal, G = alpha A / (K_c dt).
--  1. On a rigid body (fixed disks) the stress error must shrink by exactly
--     (1 - alpha) per step, whatever the number of contacts (K_c refreshed);
--     the speed is capped, a wall without contacts moves at the cap, alpha >= 2
--     is refused, a disabled servo leaves the velocity alone.
--  2. A frictional packing held at 1 MPa by four servo walls reaches the target
--     within 0.5% and stays there for several thousand steps, and the lateral
--     wall's velocity oscillation dies out; the same with lateral walls at a
--     tenth of the particles' stiffness (the paper's biaxial walls).
local check = require("check")
local sample = require("grainlab.sample")
local biaxial = require("grainlab.biaxial")

local p = grainlab.params{count = 300, seed = 1, hold_steps = 5000, window = 500}

---------------------------------------------------------------------------
-- 1. The servo law on a rigid body.
---------------------------------------------------------------------------
-- A horizontal top wall of length L (drawn right to left, so that its inward
-- normal points down) pressing on disks of radius r held fixed, with initial
-- overlaps o.overlaps[k]. The contact stiffness is k = kn kw / (kn + kw) (the
-- disk and the wall in series), so sigma = k sum(overlaps) / A exactly, with
-- A the wall's length, or with o.span the distance between two vertical walls.
local function rigid(o)
    local r, L, kn, dt = 1e-3, 0.02, 1e8, 1e-7
    local kw = o.wall_kn or kn
    local scene = grainlab.scene{dt = dt}
    local m = scene:material{kn = kn, ks = 0.5 * kn, friction = 0}
    local mw = scene:material{kn = kw, ks = 0.5 * kw, friction = 0}
    local overlaps = o.overlaps
    for k, d in ipairs(overlaps) do
        -- The wall sits at y = r - overlaps[1]; disk k, centred at y = overlaps[k] - overlaps[1],
        -- overlaps it by overlaps[k].
        local x = -0.006 + 0.004 * (k - 1)
        scene:disk{x = x, y = d - overlaps[1], radius = r, material = m, fix = {x = true, y = true, rotation = true}}
    end
    local y = r - overlaps[1]
    local wall = scene:wall{from = {0.5 * L, y}, to = {-0.5 * L, y}, material = mw}
    local area, span = L, nil
    if o.span then
        -- Two vertical walls 0.03 m apart, clear of the disks.
        span = {scene:wall{from = {-0.015, -0.01}, to = {-0.015, 0.01}, material = mw},
                scene:wall{from = {0.015, 0.01}, to = {0.015, -0.01}, material = mw}}
        area = 0.03
    end
    local total = 0
    for _, d in ipairs(overlaps) do total = total + d end
    local sigma0 = kn * kw / (kn + kw) * total / area
    local servo = scene:servo{walls = {wall}, stress = o.factor * sigma0, alpha = o.alpha, span = span,
                              max_speed = o.max_speed or 1e3}
    return scene, wall, servo, sigma0
end

-- Steps until the servo's error falls to ~1e-7 (below that the ratio is
-- blurred by the round-off of the overlap: 1e-19 m on 1e-6 m, i.e. 1e-13 of
-- the stress); returns the largest |error ratio - (1 - alpha)| over the steps
-- and their number. `each` (optional) runs before every step.
local function error_ratios(scene, servo, alpha, label, each)
    local prev, worst, n = servo:error(), 0, 0
    while math.abs(prev) > 1e-7 do
        if each then each() end
        scene:step(1)
        local e = servo:error()
        worst = math.max(worst, math.abs(e / prev - (1 - alpha)))
        prev, n = e, n + 1
        if n > 200 then error(label .. ": no convergence in 200 steps, error " .. e) end
    end
    return worst, n
end

-- error(n) = (1 - alpha)^n error(0): compare each step's error with the last.
local three = {1e-6, 2e-6, 0.5e-6}
for _, case in ipairs{{alpha = 0.3, overlaps = {1e-6}}, {alpha = 0.5, overlaps = {1e-6}},
                      {alpha = 0.9, overlaps = {1e-6}}, {alpha = 1.5, overlaps = {1e-6}},
                      {alpha = 0.5, overlaps = three}, {alpha = 1.5, overlaps = three},
                      {alpha = 0.5, overlaps = three, wall_kn = 1e7}, {alpha = 0.5, overlaps = three, span = true}} do
    case.factor = 2.0
    local alpha = case.alpha
    local label = string.format("alpha %.1f, %d contacts%s%s", alpha, #case.overlaps,
                                case.wall_kn and ", wall kn / 10" or "", case.span and ", span 0.03 m" or "")
    local scene, _, servo, sigma0 = rigid(case)
    scene:step(1)
    check.near(servo:stress(), sigma0, 1e-12, label .. ": measured stress before the wall moves")
    check.near(servo:error(), -0.5, 1e-12, label .. ": initial stress error (target twice the initial stress)")
    local worst, n = error_ratios(scene, servo, alpha, label)
    -- Round-off: a relative stress error of ~1e-13 over errors >= 1e-7 gives ratios good to ~1e-6.
    if worst > 1e-5 then
        error(string.format("%s: error ratio off 1 - alpha by %.3g", label, worst))
    end
    print(string.format("ok: %s: error ratio = 1 - alpha = %.1f to %.2g over %d steps (tolerance 1e-5)", label,
                        1 - alpha, worst, n))
end

-- alpha = 1 is dead-beat: one step to the target.
do
    local scene, _, servo = rigid{alpha = 1.0, overlaps = {1e-6, 3e-6}, factor = 3.0}
    scene:step(2)
    if math.abs(servo:error()) > 1e-9 then error("alpha = 1: error after one correction " .. servo:error()) end
    print(string.format("ok: alpha 1 reaches the target in one step (error %.2g)", servo:error()))
end

-- mean = true: the mean stress of two walls of different stiffness (a top wall
-- of kn 1e8 and a bottom wall of kn 1e7 on the same three fixed disks) is held,
-- both walls moving at one speed along their inward normals; the mean's error
-- shrinks by exactly (1 - alpha) per step while the two walls' stresses stay
-- apart (their ratio is set by their stiffnesses).
do
    local r, L, kn, dt, o = 1e-3, 0.02, 1e8, 1e-7, 1e-6
    local scene = grainlab.scene{dt = dt}
    local m = scene:material{kn = kn, ks = 0.5 * kn, friction = 0}
    local top_m = scene:material{kn = kn, ks = 0.5 * kn, friction = 0}
    local bottom_m = scene:material{kn = 0.1 * kn, ks = 0.05 * kn, friction = 0}
    for k = 1, 3 do scene:disk{x = -0.006 + 0.004 * (k - 1), y = 0, radius = r, material = m, fix = {x = true, y = true, rotation = true}} end
    local top = scene:wall{from = {0.5 * L, r - o}, to = {-0.5 * L, r - o}, material = top_m}
    local bottom = scene:wall{from = {-0.5 * L, -r + o}, to = {0.5 * L, -r + o}, material = bottom_m}
    local k_top, k_bottom = kn * kn / (kn + kn), kn * 0.1 * kn / (kn + 0.1 * kn)
    local mean0 = 0.5 * (3 * k_top * o + 3 * k_bottom * o) / L
    local alpha = 0.5
    local servo = scene:servo{walls = {top, bottom}, stress = 2 * mean0, alpha = alpha, max_speed = 1e3, mean = true}
    if servo:get().mean ~= true then error("servo:get().mean after scene:servo{mean = true}") end
    scene:step(1)
    check.near(servo:stress(), mean0, 1e-12, "mean law: measured mean stress before the walls move")
    local worst, n = error_ratios(scene, servo, alpha, "mean law", function()
        local _, vt = top:velocity()
        local _, vb = bottom:velocity()
        if math.abs(vt + vb) > 1e-12 * math.abs(vt) or vt >= 0 then
            error(string.format("mean law: wall velocities %g (top) and %g (bottom), want one inward speed", vt, vb))
        end
    end)
    if worst > 1e-5 then error(string.format("mean law: error ratio off 1 - alpha by %.3g", worst)) end
    local st = servo:wall_stresses()
    check.near(st[1] / st[2], k_top / k_bottom, 1e-6, "mean law: the walls' stresses stay apart, ratio k_top / k_bottom")
    print(string.format("ok: mean law: the mean's error ratio = 1 - alpha to %.2g over %d steps, one speed for both walls",
                        worst, n))
end

-- The cap: a large error moves the wall inward at exactly max_speed.
do
    local scene, wall, servo = rigid{alpha = 0.5, overlaps = {1e-6}, factor = 1e4, max_speed = 0.25}
    scene:step(1)
    local vx, vy = wall:velocity()
    if vx ~= 0 or vy ~= -0.25 then error(string.format("capped velocity (%g, %g), want (0, -0.25)", vx, vy)) end
    print("ok: speed capped at max_speed, along the inward normal")
    -- A target below the stress moves the wall out, also capped.
    servo:set_stress(-1e9)
    check.near(servo:target(), -1e9, 0, "set_stress")
    scene:step(1)
    vx, vy = wall:velocity()
    if vy ~= 0.25 then error(string.format("capped outward velocity %g, want 0.25", vy)) end
    print("ok: a target below the stress moves the wall out at the cap")
end

-- No contact (N_c = 0): the wall moves in at the cap, whatever the gain would be.
do
    local scene = grainlab.scene{dt = 1e-6}
    local m = scene:material{}
    local wall = scene:wall{from = {0.01, 0.05}, to = {-0.01, 0.05}, material = m}
    local servo = scene:servo{walls = {wall}, stress = 1e5, max_speed = 0.3}
    scene:step(10)
    local _, vy = wall:velocity()
    local ax, ay, bx, by = wall:ends()
    if vy ~= -0.3 then error("wall without contacts: velocity " .. vy .. ", want -0.3") end
    check.near(ay, 0.05 - 10 * 1e-6 * 0.3, 1e-13, "wall without contacts: position after 10 steps at the cap")
    -- A translation along y: x unchanged, both ends at the same height.
    if ax ~= 0.01 or bx ~= -0.01 or by ~= ay then
        error(string.format("wall:ends() after a translation: (%g, %g) (%g, %g)", ax, ay, bx, by))
    end
    if servo:stress() ~= 0 then error("no contacts: stress " .. servo:stress()) end
end

-- alpha outside (0, 2) is refused; a disabled servo leaves the wall's velocity.
do
    local scene, wall = rigid{alpha = 0.5, overlaps = {1e-6}, factor = 2.0}
    check.fails(function() scene:servo{walls = {wall}, stress = 1, alpha = 2} end, "alpha", "alpha = 2 refused")
    check.fails(function() scene:servo{walls = {wall}, stress = 1, alpha = 0} end, "alpha", "alpha = 0 refused")
    local s2, w2, servo = rigid{alpha = 0.5, overlaps = {1e-6}, factor = 2.0}
    servo:enable(false)
    w2:set_velocity(0, 0)
    s2:step(5)
    local vx, vy = w2:velocity()
    if vx ~= 0 or vy ~= 0 then error(string.format("disabled servo moved the wall: (%g, %g)", vx, vy)) end
    if servo:stress() <= 0 then error("disabled servo stopped measuring: " .. servo:stress()) end
    print("ok: a disabled servo measures (" .. servo:stress() .. " Pa) and leaves the wall at rest")
end

---------------------------------------------------------------------------
-- 2. A packing held at 1 MPa by four servo walls.
---------------------------------------------------------------------------
local target, tolerance, max_speed = 1e6, 5e-3, 0.1
local function packing(lateral_stiffness)
    local t0 = os.clock()
    local width = 0.09 * math.sqrt(p.count / 5792)
    local height = 2 * width
    local scene = grainlab.scene{local_damping = 0.7}
    local grain = scene:material{density = 2650, kn = 5e8, ks = 2.5e8, friction = 0.5}
    local stiff = scene:material{kn = 5e8, ks = 2.5e8, friction = 0}
    local side = scene:material{kn = 5e8 * lateral_stiffness, ks = 2.5e8 * lateral_stiffness, friction = 0}
    local walls = scene:box{xmin = 0, ymin = 0, xmax = width, ymax = height, material = stiff,
                            left_material = side, right_material = side, extend = 0.25}
    sample.generate{scene = scene, material = grain, region = {0, 0, width, height}, count = p.count,
                    radius = {0.75e-3, 1e-3}, porosity = 0.14, seed = p.seed, quiet = true}
    -- Every step: the left wall's normal velocity and both servos' errors.
    local v, errors = {}, {}
    local lateral, axial
    scene:every(1, function()
        v[#v + 1] = walls.left:velocity()
        if lateral then errors[#errors + 1] = math.max(math.abs(lateral:error()), math.abs(axial:error())) end
    end)
    -- biaxial.consolidate creates the servos and runs until both have held
    -- the tolerance for `hold` (200) steps.
    -- (The errors are recorded from the hold on, once `lateral` is set.)
    local start = scene:steps()
    lateral, axial = biaxial.consolidate{scene = scene, walls = walls, stress = {target, target},
                                         tolerance = tolerance, max_speed = max_speed, quiet = true}
    local converged_at = scene:steps() - start
    scene:run{steps = p.hold_steps}
    -- Within the tolerance at every step of the hold.
    local worst = 0
    for k = 1, #errors do worst = math.max(worst, errors[k]) end
    if #errors ~= p.hold_steps then error("recorded " .. #errors .. " steps of the hold, want " .. p.hold_steps) end
    if worst >= tolerance then
        error(string.format("lateral stiffness x%g: stress error reached %.4g (> %.3g) while holding", lateral_stiffness,
                            worst, tolerance))
    end
    local label = string.format("lateral walls x%g", lateral_stiffness)
    print(string.format("ok: %s: converged in %d steps; largest error over the next %d steps %.3g (tolerance %.3g)",
                        label, converged_at, p.hold_steps, worst, tolerance))
    -- Independently of the servo's bookkeeping: the wall forces.
    local syy, sxx = biaxial.wall_stresses(walls)
    check.near(sxx, target, tolerance, label .. ": sigma_xx from the wall forces after the hold")
    check.near(syy, target, tolerance, label .. ": sigma_yy from the wall forces after the hold")
    -- Oscillation: peak-to-peak velocity of the left wall in the first window
    -- after the servo leaves the speed cap (the sample, generated at ~4.7 MPa,
    -- first pushes the walls out at the cap; the window holds the release and
    -- the overshoot that follows) and in the last window of the hold.
    local k0
    for k = 1, #v do
        if math.abs(v[k]) < max_speed then k0 = k break end
    end
    if not k0 or k0 + p.window > #v - p.window then error(label .. ": the wall never left the speed cap") end
    local function swing(a, b)
        local lo, hi = math.huge, -math.huge
        for k = a, b do lo, hi = math.min(lo, v[k]), math.max(hi, v[k]) end
        return hi - lo
    end
    local early = swing(k0, k0 + p.window - 1)
    local late = swing(#v - p.window + 1, #v)
    -- Measured ratios stay below 1e-3 (seeds 1-5, both stiffnesses); isolated
    -- rattler impacts give late bursts up to ~1e-3 m/s. 0.05 says "decayed".
    if not (late < 0.05 * early) then
        error(string.format("%s: velocity swing early %.3g m/s, late %.3g m/s (ratio %.3g >= 0.05)", label, early, late,
                            late / early))
    end
    print(string.format("ok: %s: left wall velocity swing %.3g m/s in steps %d-%d, %.3g m/s in the last %d: ratio %.3g < 0.05 (%.2f s)",
                        label, early, k0, k0 + p.window - 1, late, p.window, late / early, os.clock() - t0))
end

packing(1.0)
packing(0.1)
print("servo: ok")

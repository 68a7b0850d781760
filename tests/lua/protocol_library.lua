-- The protocol library (scripts/grainlab/options, measure, restore) and the
-- core rules it stands on (servo:set, scene:set{dt}):
--  1. options: unknown keys, types, required fields, ranges, defaults, with
--     the caller's file:line (this file's, also from inside sample.generate);
--  2. measure: the box of a rotated rectangle and of a parallelogram against
--     closed forms; a wall's stress from a known contact force; one snapshot
--     per step, shared by every reader;
--  3. restore: a phase that raises leaves the material as it was (sample.generate
--     raising mid-growth keeps the grains' friction);
--  4. servo:set changes the cap and resets convergence; convergence is per
--     wall (the mean of two walls on target is not enough);
--  5. scene:set{dt}: a fixed step from the next step on, and back to automatic.
local check = require("check")
local options = require("grainlab.options")
local measure = require("grainlab.measure")
local restore = require("grainlab.restore")
local sample = require("grainlab.sample")

local this = debug.getinfo(1, "S").short_src
local function line_here() return debug.getinfo(2, "l").currentline end

-- f() must fail with a message that starts with this file and `line`, and contains `text`.
local function fails_at(f, line, text, what)
    local ok, msg = pcall(f)
    if ok then error(what .. ": expected an error", 2) end
    local prefix = this .. ":" .. line .. ": "
    if msg:sub(1, #prefix) ~= prefix then error(string.format("%s: error %q is not at %s", what, msg, prefix), 2) end
    if not msg:find(text, 1, true) then error(string.format("%s: error %q lacks %q", what, msg, text), 2) end
    print("ok: " .. what .. ": " .. msg)
end

---------------------------------------------------------------------------
-- 1. options
---------------------------------------------------------------------------
local spec = {porosity = {type = "number", required = true, check = options.open(0, 1)},
              seed = {type = "integer", default = 7}, mode = {type = "string", one_of = {"a", "b"}, default = "a"}}
local function protocol(o) return options.check("demo.run", o, spec) end
local o = protocol{porosity = 0.2}
if o.seed ~= 7 or o.mode ~= "a" or o.porosity ~= 0.2 then error("defaults not filled in") end
print("ok: options: defaults filled in (seed 7, mode 'a')")
local l = line_here() + 1
fails_at(function() protocol{porosity = "0.14"} end, l,
         "demo.run: porosity must be a number in (0, 1), got '0.14' (a string)", "options: a string for a number")
l = line_here() + 1
fails_at(function() protocol{porosity = 1.5} end, l, "porosity must be a number in (0, 1), got 1.5", "options: range")
l = line_here() + 1
fails_at(function() protocol{porosity = 0.2, sed = 1} end, l, "unknown option 'sed' (known: mode, porosity, seed)",
         "options: unknown key")
l = line_here() + 1
fails_at(function() protocol{} end, l, "missing required option 'porosity'", "options: required")
l = line_here() + 1
fails_at(function() protocol{porosity = 0.2, mode = "c"} end, l, "mode must be a string, one of 'a', 'b', got 'c'",
         "options: one_of")
l = line_here() + 1
fails_at(function() protocol{porosity = 0.2, seed = 1.5} end, l, "seed must be an integer, got 1.5", "options: integer")

-- The same from inside the library: sample.generate reports at its caller.
do
    local scene = grainlab.scene{}
    local m = scene:material{}
    local base = {scene = scene, material = m, region = {0, 0, 0.01, 0.01}, count = 10, radius = {1e-4, 2e-4}}
    local function with(k, v)
        local t = {}
        for key, val in pairs(base) do t[key] = val end
        t[k] = v
        return t
    end
    l = line_here() + 1
    fails_at(function() sample.generate(with("porosity", "0.14")) end, l,
             "sample.generate: porosity must be a number in (0, 1), got '0.14' (a string)", "sample.generate: porosity")
    local t = with("porosity", 0.2)
    t.radisu, t.radius = t.radius, nil
    l = line_here() + 1
    fails_at(function() sample.generate(t) end, l, "sample.generate: unknown option 'radisu'", "sample.generate: typo")
    l = line_here() + 1
    fails_at(function() local b = with("radius", {2e-4, 1e-4}); b.porosity = 0.2; sample.generate(b) end, l,
             "radius must be a range {lo, hi} with 0 < lo <= hi", "sample.generate: radius")
end

---------------------------------------------------------------------------
-- 2. measure
---------------------------------------------------------------------------
-- Four walls on the sides of a W x H rectangle rotated by theta about (cx, cy),
-- counter-clockwise (inward normals), each extended past its corners by `ext`;
-- `shear` tilts the side walls (x shift of the top over the height), making a parallelogram.
local function cell(scene, m, W, H, theta, shear, ext)
    local c, s = math.cos(theta), math.sin(theta)
    local function at(x, y) return {0.3 + c * x - s * y, -0.1 + s * x + c * y} end
    local corners = {{0, 0}, {W, 0}, {W + shear, H}, {shear, H}}
    local walls = {}
    for k, name in ipairs{"bottom", "right", "top", "left"} do
        local p, q = corners[k], corners[k % 4 + 1]
        local dx, dy = q[1] - p[1], q[2] - p[2]
        local len = math.sqrt(dx * dx + dy * dy)
        local a = {p[1] - ext * dx / len, p[2] - ext * dy / len}
        local b = {q[1] + ext * dx / len, q[2] + ext * dy / len}
        walls[name] = scene:wall{from = at(a[1], a[2]), to = at(b[1], b[2]), material = m}
    end
    return walls
end
do
    local scene = grainlab.scene{dt = 1e-7}
    local m = scene:material{kn = 1e8, ks = 5e7, friction = 0}
    local W, H, theta = 0.04, 0.07, 0.37
    local g = measure.geometry(cell(scene, m, W, H, theta, 0, 0.01))
    check.near(g.area, W * H, 1e-12, "measure: area of a rotated rectangle")
    check.near(g.width, W, 1e-12, "measure: width of a rotated rectangle")
    check.near(g.height, H, 1e-12, "measure: height of a rotated rectangle")
    check.near(g.walls.left.length, H, 1e-12, "measure: loaded length of the left wall (not its extended length)")
    local shear = 0.015
    local p = measure.geometry(cell(scene, m, W, H, -0.2, shear, 0.005))
    check.near(p.area, W * H, 1e-12, "measure: area of a parallelogram (base x height)")
    check.near(p.height, H, 1e-12, "measure: height of a parallelogram")
    check.near(p.walls.right.length, math.sqrt(H * H + shear * shear), 1e-12, "measure: a tilted side's length")
end
-- A wall's stress: one fixed disk pressing on the top wall of a rotated box by
-- an overlap delta: F = k delta along the normal, k = kn kw / (kn + kw) (series),
-- sigma = F / W and tau = 0 (no tangential motion).
do
    local scene = grainlab.scene{dt = 1e-7}
    local m = scene:material{kn = 1e8, ks = 5e7, friction = 0}
    local W, H, theta, r, delta = 0.04, 0.07, 0.37, 2e-3, 1e-5
    local walls = cell(scene, m, W, H, theta, 0, 0.01)
    local c, s = math.cos(theta), math.sin(theta)
    local x, y = 0.5 * W, H - r + delta
    scene:disk{x = 0.3 + c * x - s * y, y = -0.1 + s * x + c * y, radius = r, material = m,
               fix = {x = true, y = true, rotation = true}}
    scene:step(1)
    local g = measure.geometry(walls)
    check.near(g.walls.top.sigma, 0.5e8 * delta / W, 1e-9, "measure: top wall stress = k delta / W")
    if math.abs(g.walls.top.tau) > 1e-9 * g.walls.top.sigma then error("measure: shear traction on a frictionless wall") end
    -- One snapshot per step: the same table for every reader at a step, derive() once.
    local derived = 0
    local t = measure.tracker{scene = scene, walls = walls, derive = function(snap)
        derived = derived + 1
        snap.twice = 2 * snap.sigma_y
    end}
    local a, b = t:now(), t:now()
    local cols = t:columns{"sigma_y", "twice", "eps_v"}
    cols.sigma_y()
    cols.twice()
    if not rawequal(a, b) or derived ~= 1 then error("measure: two snapshots at one step") end
    scene:step(1)
    local n = t:now()
    if rawequal(n, a) or derived ~= 2 then error("measure: no new snapshot after a step") end
    check.near(n.twice, 2 * n.sigma_y, 1e-15, "measure: derived field")
    check.near(n.sigma_y, 0.5 * g.walls.top.sigma, 1e-9, "measure: sigma_y = mean of the bottom (0) and top walls")
    if n.eps_v ~= 0 then error("measure: eps_v of a box that did not move: " .. n.eps_v) end
    print("ok: measure: one snapshot per step (derive ran once for three readers)")
end

---------------------------------------------------------------------------
-- 3. restore
---------------------------------------------------------------------------
do
    local scene = grainlab.scene{}
    local m = scene:material{friction = 0.5, rolling_friction = 0.1}
    local ok, msg = pcall(restore.protect, {materials = {m}}, function()
        m:set{friction = 0, rolling_friction = 0}
        error("boom", 0)
    end)
    if ok or msg ~= "boom" then error("restore.protect did not re-raise the same error: " .. tostring(msg)) end
    local got = m:get()
    if got.friction ~= 0.5 or got.rolling_friction ~= 0.1 then error("restore.protect left friction " .. got.friction) end
    print("ok: restore.protect: material restored (friction 0.5, rolling 0.1), error re-raised unchanged")
    -- sample.generate raising mid-growth (grains falling out of the domain
    -- under a huge gravity) leaves the material frictional.
    local s2 = grainlab.scene{gravity = {0, -1e7}, domain = {-0.01, -0.001, 0.02, 0.02}}
    local g = s2:material{friction = 0.5, rolling_friction = 0.1}
    local ok2, msg2 = pcall(sample.generate, {scene = s2, material = g, region = {0, 0, 0.01, 0.01}, count = 40,
                                              radius = {2e-4, 3e-4}, porosity = 0.3, quiet = true})
    if ok2 or not tostring(msg2):find("left the domain", 1, true) then
        error("sample.generate should have failed with 'left the domain', got " .. tostring(msg2))
    end
    got = g:get()
    if got.friction ~= 0.5 or got.rolling_friction ~= 0.1 then
        error("sample.generate raised and left friction " .. got.friction .. ", rolling " .. got.rolling_friction)
    end
    print("ok: sample.generate raised (" .. tostring(msg2):match("[^\n]*") .. ") and the friction is back to 0.5")
end

---------------------------------------------------------------------------
-- 4. servo:set, per-wall convergence
---------------------------------------------------------------------------
do
    -- A wall without contacts moves in at the cap: the cap is what servo:set gave.
    local scene = grainlab.scene{dt = 1e-7}
    local m = scene:material{kn = 1e8, ks = 5e7, friction = 0}
    local wall = scene:wall{from = {0.01, 0}, to = {-0.01, 0}, material = m}
    local servo = scene:servo{walls = {wall}, stress = 1e5, max_speed = 0.2}
    scene:step(1)
    local _, vy = wall:velocity()
    check.near(-vy, 0.2, 1e-15, "servo: a wall without contacts moves at the cap")
    servo:set{max_speed = 0.03, alpha = 0.3}
    scene:step(1)
    _, vy = wall:velocity()
    check.near(-vy, 0.03, 1e-15, "servo:set{max_speed = 0.03}: the new cap")
    local s = servo:get()
    if s.max_speed ~= 0.03 or s.alpha ~= 0.3 or s.stress ~= 1e5 or s.hold ~= 100 or s.enabled ~= true then
        error("servo:get does not return what was set")
    end
    check.fails(function() servo:set{alpha = 2.5} end, "alpha must be in (0, 2)", "servo:set refuses alpha >= 2")
    check.fails(function() servo:set{max_sped = 1} end, "max_sped", "servo:set refuses an unknown key")
end
do
    -- Two walls of one servo on fixed disks: top at 1.1 x target, bottom at
    -- 0.9 x target, the servo measuring only (disabled, so nothing moves).
    -- Their mean is on target: converged by the mean, not per wall.
    local scene = grainlab.scene{dt = 1e-7}
    local m = scene:material{kn = 1e8, ks = 5e7, friction = 0}
    local r, L, k = 1e-3, 0.02, 0.5e8
    local d_top, d_bottom = 1.1e-5, 0.9e-5
    scene:disk{x = 0, y = 0, radius = r, material = m, fix = {x = true, y = true, rotation = true}}
    local top = scene:wall{from = {0.5 * L, r - d_top}, to = {-0.5 * L, r - d_top}, material = m}
    local bottom = scene:wall{from = {-0.5 * L, -r + d_bottom}, to = {0.5 * L, -r + d_bottom}, material = m}
    local target = k * 1e-5 / L
    local servo = scene:servo{walls = {top, bottom}, stress = target, hold = 10, tolerance = 0.05}
    servo:enable(false)
    scene:step(50)
    check.near(servo:stress(), target, 1e-9, "servo: the mean of the two walls is on target")
    local ws = servo:wall_stresses()
    check.near(ws[1], 1.1 * target, 1e-9, "servo:wall_stresses()[1] (top)")
    check.near(servo:max_wall_error(), 0.1, 1e-6, "servo:max_wall_error")
    if servo:converged() then error("servo converged with a wall 10% off target (tolerance 5%)") end
    print("ok: servo: not converged with the mean on target and each wall 10% off (tolerance 5%)")
    servo:set{tolerance = 0.2}
    if servo:converged() then error("servo:set did not reset the convergence count") end
    scene:step(10)
    if not servo:converged() then error("servo: not converged with each wall within 20% for 10 steps") end
    print("ok: servo:set{tolerance = 0.2} resets the count; converged after hold = 10 steps")
end

---------------------------------------------------------------------------
-- 5. scene:set{dt}
---------------------------------------------------------------------------
do
    local scene = grainlab.scene{}
    local m = scene:material{kn = 1e8, ks = 5e7}
    -- Held fixed, so that the bound (masses, stiffnesses, the contact) stays the same.
    local fix = {x = true, y = true, rotation = true}
    scene:disk{x = 0, y = 0, radius = 1e-3, material = m, fix = fix}
    scene:disk{x = 1.9e-3, y = 0, radius = 1e-3, material = m, fix = fix}
    scene:step(1)
    local auto = scene:dt()   -- 0.8 x the bound of this pair of disks
    scene:set{dt = 0.25 * auto}
    local t0 = scene:time()
    scene:step(10)
    check.near(scene:dt(), 0.25 * auto, 1e-15, "scene:set{dt}: the fixed step")
    check.near(scene:time() - t0, 10 * 0.25 * auto, 1e-12, "scene:set{dt}: time advanced by 10 fixed steps")
    scene:set{dt = 0, dt_safety = 0.5}
    scene:step(1)
    -- The bound depends on masses, stiffnesses and the contact, none changed.
    check.near(scene:dt(), 0.5 / 0.8 * auto, 1e-12, "scene:set{dt = 0, dt_safety = 0.5}: automatic again")
    check.fails(function() scene:set{dt = -1} end, "dt must be >= 0", "scene:set refuses dt < 0")
end
print("protocol_library: ok")

-- Strains from the wall positions (compression positive):
--   eps1 = (h0 - h) / h0, eps2 = (w0 - w) / w0, eps_v = 1 - w h / (w0 h0) = eps1 + eps2 - eps1 eps2.
-- 1. Prescribed wall velocities on an empty box, no servo: biaxial.dimensions
--    must give the analytic sizes after N steps to round-off, also when the
--    walls slide along themselves (which must not change the sizes) and when
--    the sample extends.
-- 2. biaxial.shear on an empty box: the top and bottom walls move at the
--    axial strain rate and the lateral servo, with no contacts, drives its
--    walls in at max_speed (SPEC: guard N_c = 0, cap the speed); every
--    recorded row's eps1, eps2, eps_v must be the analytic ones.
local biaxial = require("grainlab.biaxial")

local w0, h0, dt = 0.02, 0.04, 1e-5

-- N steps of dt add N rounded increments to a coordinate of ~0.04 m: the
-- round-off is ~N ulp(0.04) = N 7e-18 m, 1e-13 of h0 at N = 2000. 1e-12 on a
-- strain is then a check to round-off.
local tol = 1e-12
local worst = 0
local function near(got, want, what)
    worst = math.max(worst, math.abs(got - want))
    if not (math.abs(got - want) <= tol) then
        error(string.format("%s: got %.17g, want %.17g (difference %.3g > %.3g)", what, got, want, got - want, tol), 2)
    end
end

local function box()
    local scene = grainlab.scene{dt = dt}
    local m = scene:material{}
    local walls = scene:box{xmin = 0, ymin = 0, xmax = w0, ymax = h0, material = m, extend = 0.25}
    return scene, walls
end

-- 1. Prescribed motions {left vx, right vx, bottom vy, top vy} plus tangential slides.
local cases = {
    {name = "compression", left = {0.3, 0}, right = {-0.1, 0}, bottom = {0.2, 0}, top = {-0.5, 0}},
    {name = "sliding walls", left = {0.3, 0.7}, right = {-0.1, -0.2}, bottom = {0.2, 0.4}, top = {-0.5, -0.9}},
    {name = "extension", left = {-0.2, 0}, right = {0.15, 0}, bottom = {0.1, 0}, top = {-0.4, 0}},
}
for _, c in ipairs(cases) do
    local scene, walls = box()
    -- A wall's velocity as {normal-coordinate speed, sliding speed}.
    walls.left:set_velocity(c.left[1], c.left[2])
    walls.right:set_velocity(c.right[1], c.right[2])
    walls.bottom:set_velocity(c.bottom[2], c.bottom[1])
    walls.top:set_velocity(c.top[2], c.top[1])
    local n = 2000
    scene:step(n)
    local t = n * dt
    near(scene:time(), t, c.name .. ": time")
    local w, h = biaxial.dimensions(walls)
    local w_exact = w0 + (c.right[1] - c.left[1]) * t
    local h_exact = h0 + (c.top[1] - c.bottom[1]) * t
    near(w, w_exact, c.name .. ": width")
    near(h, h_exact, c.name .. ": height")
    local eps1, eps2 = (h0 - h) / h0, (w0 - w) / w0
    local e1 = (c.bottom[1] - c.top[1]) * t / h0
    local e2 = (c.left[1] - c.right[1]) * t / w0
    near(eps1, e1, c.name .. ": eps1")
    near(eps2, e2, c.name .. ": eps2")
    near(eps1 + eps2 - eps1 * eps2, 1 - (w_exact * h_exact) / (w0 * h0), c.name .. ": eps_v")
    print(string.format("ok: %s: eps1 %.15g, eps2 %.15g, eps_v %.15g after %d steps (analytic to %.0e)", c.name, eps1,
                        eps2, eps1 + eps2 - eps1 * eps2, n, tol))
end

-- 2. biaxial.shear's rows.
do
    local scene, walls = box()
    local v_lateral, rate, every = 0.01, 2.0, 250
    local lateral = scene:servo{walls = {walls.left, walls.right}, stress = 1e6, span = {walls.bottom, walls.top}}
    local axial = scene:servo{walls = {walls.bottom, walls.top}, stress = 1e6, span = {walls.left, walls.right}}
    local first = scene:steps()
    local rows = biaxial.shear{scene = scene, walls = walls, lateral = lateral, axial = axial, confining = 1e6,
                               strain_rate = rate, final_strain = 0.01, diameter = 1.75e-3, density = 2650,
                               record_every = every, max_speed = v_lateral, quiet = true}
    local steps = scene:steps() - first
    -- The run stops at the first check (every 50 steps) with eps1 >= 1%, reached
    -- at 0.01 / (rate dt) = 500 steps: the check at 500, or at 550 if the
    -- rounded eps1 falls just short of 0.01 there.
    if steps ~= 500 and steps ~= 550 then error("shear took " .. steps .. " steps, want 500 or 550") end
    -- rows[1] before the first step, then every `every` steps, then the last state.
    if #rows ~= 2 + steps // every then error("recorded " .. #rows .. " rows, want " .. 2 + steps // every) end
    for k, row in ipairs(rows) do
        local n = (k == #rows) and steps or (k - 1) * every
        local t = n * dt
        local e1 = rate * t                     -- each of top and bottom moves at rate h0 / 2
        local e2 = 2 * v_lateral * t / w0       -- both lateral walls in at the cap
        near(row.eps1, e1, "row " .. k .. ": eps1")
        near(row.eps2, e2, "row " .. k .. ": eps2")
        near(row.epsv, e1 + e2 - e1 * e2, "row " .. k .. ": eps_v")
        if row.q ~= 0 or row.p ~= 0 or row.porosity ~= 1 then
            error(string.format("row %d: empty box with q %g, p %g, porosity %g", k, row.q, row.p, row.porosity))
        end
    end
    local last = rows[#rows]
    print(string.format("ok: biaxial.shear rows (%d): eps1 %.15g, eps2 %.15g, eps_v %.15g at the end (analytic to %.0e)",
                        #rows, last.eps1, last.eps2, last.epsv, tol))
    -- After shear the axial walls are stopped.
    local vx, vy = walls.top:velocity()
    if vx ~= 0 or vy ~= 0 then error(string.format("top wall still moving after shear: (%g, %g)", vx, vy)) end
end
print(string.format("strains: ok (largest difference from the analytic values %.2g, tolerance %.0e)", worst, tol))

-- A small biaxial test through the protocol library (grainlab.sample,
-- grainlab.biaxial), as examples/biaxial.lua runs it: 300 disks with
-- rolling resistance, frictionless walls (lateral ones at a tenth of the
-- stiffness), isotropic consolidation to 1 MPa, shear to 12% at I = 1e-4.
--   grainlab biaxial_small.lua exe=GRAINLAB out=DIR     driver: runs the test
--       twice in separate processes (out=DIR/1, DIR/2) and compares them
--   grainlab biaxial_small.lua mode=run out=DIR         one run, with its checks
-- Checks: bit-for-bit repeatability (state hash and results printed with
-- %.17g); the q-eps1 curve starts at q ~ 0, rises to a peak above 1.5 x the
-- confining stress inside the strain range and falls after it; the rows and
-- the HDF5 history carry the expected columns.
local p = grainlab.params{mode = "driver", exe = "", out = "biaxial-small", count = 300, inertial_number = 1e-4}

if p.mode == "driver" then
    if p.exe == "" then error("give exe=path/to/grainlab") end
    local script = debug.getinfo(1, "S").source:gsub("^@", "")
    local function run(k)
        local dir = p.out .. "/" .. k
        local cmd = string.format("%q %q mode=run out=%q count=%d inertial_number=%.17g 2>&1", p.exe, script, dir,
                                  p.count, p.inertial_number)
        local t0 = os.time()
        local pipe = assert(io.popen(cmd))
        local out = pipe:read("a")
        if not pipe:close() then error("run " .. k .. " failed: " .. cmd .. "\n" .. out) end
        io.write(out)
        local lines = {}
        for line in out:gmatch("[^\n]+") do
            if line:match("^state ") or line:match("^result ") then lines[#lines + 1] = line end
        end
        if #lines < 6 then error("run " .. k .. " printed no state/results:\n" .. out) end
        print(string.format("run %d: about %d s", k, os.time() - t0))
        return lines
    end
    local a, b = run(1), run(2)
    if #a ~= #b then error("the two runs printed " .. #a .. " and " .. #b .. " state/result lines") end
    for k = 1, #a do
        if a[k] ~= b[k] then error("the two runs differ:\n  " .. a[k] .. "\n  " .. b[k]) end
    end
    print(string.format("ok: two processes, identical bit for bit (%d lines: state hashes and results with %%.17g)", #a))
    print("biaxial_small: ok")
    return
end

local check = require("check")
local sample = require("grainlab.sample")
local biaxial = require("grainlab.biaxial")

os.execute("mkdir -p " .. string.format("%q", p.out))
local width = 0.09 * math.sqrt(p.count / 5792)
local height = 2 * width
local density, diameter, confining = 2650, 1.75e-3, 1e6
local scene = grainlab.scene{local_damping = 0.7}
local mu_r = grainlab.equivalent_rolling_friction(1.10)
local grain = scene:material{density = density, kn = 5e8, ks = 2.5e8, friction = 0.5, rolling_friction = mu_r,
                             rolling_stiffness = 500}
local stiff = scene:material{kn = 5e8, ks = 2.5e8, friction = 0}
local soft = scene:material{kn = 5e7, ks = 2.5e7, friction = 0}
local walls = scene:box{xmin = 0, ymin = 0, xmax = width, ymax = height, material = stiff,
                        left_material = soft, right_material = soft, extend = 0.25}
sample.generate{scene = scene, material = grain, region = {0, 0, width, height}, count = p.count,
                radius = {0.75e-3, 1.0e-3}, porosity = 0.14, seed = 1, quiet = true}
print("state after generation " .. scene:state_hash())
local lateral, axial = biaxial.consolidate{scene = scene, walls = walls, stress = {confining, confining}, quiet = true}
print("state after consolidation " .. scene:state_hash())
local history = p.out .. "/history.h5"
local rows, rate = biaxial.shear{scene = scene, walls = walls, lateral = lateral, axial = axial, confining = confining,
                                 inertial_number = p.inertial_number, final_strain = 0.12, diameter = diameter,
                                 density = density, history = history, record_every = 250, quiet = true}
print("state after shear " .. scene:state_hash())
scene:close()
local r = biaxial.results(rows)
for _, k in ipairs{"q_max", "q_res", "E", "nu", "eps_v_max"} do print(string.format("result %s %.17g", k, r[k])) end
local last = rows[#rows]
print(string.format("result final eps1 %.17g q %.17g epsv %.17g rows %d steps %d", last.eps1, last.q, last.epsv, #rows,
                    scene:steps()))

-- The curve.
for _, name in ipairs{"eps1", "eps2", "epsv", "q", "p", "porosity", "inertial_number"} do
    if type(rows[1][name]) ~= "number" then error("rows lack the column " .. name) end
end
local peak = 1
for k, row in ipairs(rows) do if row.q > rows[peak].q then peak = k end end
local q0, q_end = rows[1].q, last.q
-- q at the start: both servos held their walls within 0.5% of 1 MPa, so |q0| <= 1% of it.
if not (math.abs(q0) <= 0.01 * confining) then error(string.format("q at the start of shear %.4g Pa, want |q| <= 1e4", q0)) end
print(string.format("ok: q at the start of shear %.4g Pa (|q| <= 1%% of the confining stress)", q0))
-- The loading rate: I = eps_dot d sqrt(rho / p), at the start p = 1 MPa.
check.near(rows[1].inertial_number, p.inertial_number, 0.01, "inertial number at the start of shear")
-- The peak: a dense (porosity ~0.16 after consolidation) frictional (mu 0.5)
-- packing with rolling resistance mobilises a peak friction angle well above
-- 25 deg; in 2D q/sigma_3 = 2 sin(phi) / (1 - sin(phi)) = 1.5 at phi = 25.4 deg.
-- (Measured: ~3.2 here, phi ~ 38 deg, at this rate and size.)
if not (r.q_max > 1.5 * confining) then
    error(string.format("q_max %.4g Pa, want > 1.5 x the confining stress", r.q_max))
end
print(string.format("ok: q_max %.4g Pa = %.2f x the confining stress (> 1.5; friction angle %.1f deg)", r.q_max,
                    r.q_max / confining, math.deg(math.asin(r.q_max / (r.q_max + 2 * confining)))))
-- Rises and peaks inside the range: the peak is neither the first nor the last rows.
local eps_peak = rows[peak].eps1
if not (eps_peak > 0.002 and eps_peak < 0.10) then
    error(string.format("q peaks at eps1 = %.4g, want inside (0.2%%, 10%%)", eps_peak))
end
-- Rising: q passes q_max/2 (the E secant point) before the peak strain.
if not (r.eps1_50 and r.eps1_50 < eps_peak) then error("q reaches q_max/2 only at or after the peak") end
-- Softening after the peak (dense sample): the final q below q_max.
if not (q_end < 0.9 * r.q_max) then
    error(string.format("q at the end %.4g Pa, want < 0.9 q_max = %.4g: no softening", q_end, 0.9 * r.q_max))
end
print(string.format("ok: q rises (q_max/2 at eps1 = %.3g%%), peaks at eps1 = %.3g%%, ends at %.4g Pa = %.2f q_max (< 0.9)",
                    100 * r.eps1_50, 100 * eps_peak, q_end, q_end / r.q_max))

-- The history file: the columns, and the same values as the rows.
local header = assert(io.popen("h5dump -H " .. string.format("%q", history) .. " 2>&1")):read("a")
for _, name in ipairs{"eps1", "eps2", "epsv", "q", "p", "porosity", "inertial_number", "step", "time"} do
    if not header:find('DATASET "' .. name .. '"', 1, true) then
        error("history " .. history .. " lacks the dataset " .. name .. ":\n" .. header)
    end
end
local h5 = require("h5read")
local function column(name) return h5.column(history, name) end
-- The history observer starts with the shear and samples every 250 steps, as
-- the rows do, and once more at close unless the last step was a sampled one
-- (the rows then end with that state twice): the same states, to the bit.
for _, name in ipairs{"eps1", "q", "epsv"} do
    local values = column(name)
    if math.abs(#values - #rows) > 1 then
        error("history has " .. #values .. " rows of " .. name .. ", the shear recorded " .. #rows)
    end
    for k = 1, math.min(#values, #rows) do
        if values[k] ~= rows[k][name] then
            error(string.format("history %s row %d: %.17g, the shear's row: %.17g", name, k, values[k], rows[k][name]))
        end
    end
end
print("ok: history " .. history .. " has eps1, eps2, epsv, q, p, porosity, inertial_number; its eps1, q, epsv equal the "
      .. #rows .. " rows of the shear to the bit")

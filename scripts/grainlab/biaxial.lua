-- The biaxial test as a protocol (SPEC "Biaxial test", "Servo control"):
-- consolidation with all four walls servo-controlled, then shear with the top
-- and bottom walls moving at a constant axial strain rate while the lateral
-- walls hold the confining stress. Compression positive throughout.
--   local biaxial = require("grainlab.biaxial")
--   local box = biaxial.box(scene, walls)          -- geometry and strains from walls
--   biaxial.consolidate{scene =, walls =, stress = {sx, sy}}
--   local rows = biaxial.shear{scene =, walls =, confining =, inertial_number =, ...}
--   local r = biaxial.results(rows)                 -- q_max, q_res, E, nu, eps_v,max
local biaxial = {}

local function check_options(opts, known, where)
    for k in pairs(opts) do
        if not known[k] then error(where .. ": unknown option '" .. tostring(k) .. "'", 3) end
    end
end

local function mid_x(w) local a, b = w:ends() return 0.5 * (a[1] + b[1]) end
local function mid_y(w) local a, b = w:ends() return 0.5 * (a[2] + b[2]) end

-- Sample dimensions from the wall positions (walls from scene:box).
function biaxial.dimensions(walls)
    return mid_x(walls.right) - mid_x(walls.left), mid_y(walls.top) - mid_y(walls.bottom)
end

-- Wall stresses: force on the wall per loaded length (unit thickness).
function biaxial.wall_stresses(walls)
    local w, h = biaxial.dimensions(walls)
    local _, ft = walls.top:force()
    local _, fb = walls.bottom:force()
    local fl = walls.left:force()
    local fr = walls.right:force()
    return 0.5 * (ft - fb) / w, 0.5 * (fr - fl) / h   -- sigma_yy, sigma_xx
end

local function servos(scene, walls, sx, sy, opts)
    local common = {alpha = opts.alpha or 0.5, max_speed = opts.max_speed or 0.1, tolerance = opts.tolerance or 5e-3,
                    hold = opts.hold or 200}
    local x = scene:servo{walls = {walls.left, walls.right}, stress = sx, span = {walls.bottom, walls.top},
                          alpha = common.alpha, max_speed = common.max_speed, tolerance = common.tolerance,
                          hold = common.hold}
    local y = scene:servo{walls = {walls.bottom, walls.top}, stress = sy, span = {walls.left, walls.right},
                          alpha = common.alpha, max_speed = common.max_speed, tolerance = common.tolerance,
                          hold = common.hold}
    return x, y
end

-- Isotropic (sx = sy) or anisotropic consolidation; runs until both servos
-- have converged. Returns the two servos (lateral, axial).
function biaxial.consolidate(opts)
    check_options(opts, {scene = 1, walls = 1, stress = 1, alpha = 1, max_speed = 1, tolerance = 1, hold = 1,
                         max_steps = 1, quiet = 1}, "biaxial.consolidate")
    local scene = opts.scene
    local sx, sy = opts.stress[1], opts.stress[2] or opts.stress[1]
    local lateral, axial = servos(scene, opts.walls, sx, sy, opts)
    local steps = scene:run{steps = opts.max_steps or 2000000, check_every = 100, ["until"] = function()
        return lateral:converged() and axial:converged()
    end}
    if not (lateral:converged() and axial:converged()) then
        error(string.format("biaxial.consolidate: not converged after %d steps (stress errors %.3g, %.3g)", steps,
                            lateral:error(), axial:error()), 2)
    end
    if not opts.quiet then
        print(string.format("consolidated in %d steps: sigma_x %.4g Pa, sigma_y %.4g Pa (targets %.4g, %.4g)", steps,
                            lateral:stress(), axial:stress(), sx, sy))
    end
    return lateral, axial
end

-- Shear: returns the recorded rows {eps1, eps2, epsv, q, p, s1, s2, I, porosity, ...}.
-- Loading rate: inertial_number I = eps_dot d sqrt(rho / p), or strain_rate directly.
function biaxial.shear(opts)
    check_options(opts, {scene = 1, walls = 1, lateral = 1, axial = 1, confining = 1, inertial_number = 1,
                         strain_rate = 1, final_strain = 1, diameter = 1, density = 1, record_every = 1,
                         history = 1, quiet = 1}, "biaxial.shear")
    local scene, walls = opts.scene, opts.walls
    local w0, h0 = biaxial.dimensions(walls)
    local p0 = opts.confining
    local rate = opts.strain_rate
    if not rate then
        rate = opts.inertial_number / (opts.diameter * math.sqrt(opts.density / p0))
    end
    local final = opts.final_strain or 0.12
    opts.axial:enable(false)
    opts.lateral:set_stress(p0)
    -- Top and bottom move together: the axial strain rate of the sample is rate.
    walls.top:set_velocity(0, -0.5 * rate * h0)
    walls.bottom:set_velocity(0, 0.5 * rate * h0)
    local solid = scene:solid_area()
    local rows = {}
    local function state()
        local w, h = biaxial.dimensions(walls)
        local s1, s2 = biaxial.wall_stresses(walls)
        local eps1, eps2 = (h0 - h) / h0, (w0 - w) / w0
        local p = 0.5 * (s1 + s2)
        return {eps1 = eps1, eps2 = eps2, epsv = eps1 + eps2 - eps1 * eps2, q = s1 - s2, p = p, s1 = s1, s2 = s2,
                porosity = 1 - solid / (w * h),
                inertial_number = rate * opts.diameter * math.sqrt(opts.density / math.max(p, 1e-300))}
    end
    if opts.history then
        local columns = {}
        for _, name in ipairs{"eps1", "eps2", "epsv", "q", "p", "s1", "s2", "porosity", "inertial_number"} do
            columns[name] = function() return state()[name] end
        end
        columns.unbalanced = function() return scene:unbalanced_force_ratio() end
        scene:history{file = opts.history, every = opts.record_every or 500, columns = columns}
    end
    local expected = math.floor(final / rate / scene:dt())
    if not opts.quiet then
        print(string.format("shear: strain rate %.4g 1/s (inertial number %.3g), about %d steps to %.0f%%", rate,
                            rate * opts.diameter * math.sqrt(opts.density / p0), expected, 100 * final))
    end
    local recorder = scene:every(opts.record_every or 500, function() rows[#rows + 1] = state() end)
    rows[1] = state()
    scene:run{steps = 10 * expected + 1000, check_every = 50,
              ["until"] = function() return state().eps1 >= final end,
              progress = function()
                  local s = state()
                  return s.eps1 / final, string.format("eps1 %.2f%%  q %.3g MPa", 100 * s.eps1, s.q / 1e6)
              end}
    rows[#rows + 1] = state()
    scene:cancel(recorder)
    walls.top:set_velocity(0, 0)
    walls.bottom:set_velocity(0, 0)
    return rows, rate
end

-- The macro-parameters, with their definitions (printed and stored beside them).
biaxial.definitions = {
    q_max = "peak deviator stress max(sigma_1 - sigma_2) [Pa]",
    q_res = "residual strength: mean q over the last 2% of axial strain [Pa]",
    E = "Young's modulus, secant from the start of shear to q = q_max/2: q_50 / eps1_50 [Pa]",
    nu = "Poisson's ratio over the same secant: -eps2_50 / eps1_50",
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
    local q0 = rows[1].q
    for _, row in ipairs(rows) do
        if row.q - q0 >= 0.5 * (r.q_max - q0) and row.eps1 > 0 then
            r.E = (row.q - q0) / (row.eps1 - rows[1].eps1)
            r.nu = -(row.eps2 - rows[1].eps2) / (row.eps1 - rows[1].eps1)
            r.eps1_50 = row.eps1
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

return biaxial

-- The stress tensor from the contacts (Love-Weber, scene:stress) against the
-- boundary: for a packing in equilibrium the internal contacts cancel and
-- sigma_ij = (1/A) sum over wall contacts of f_i x_j, which for frictionless
-- walls is the wall force over the loaded length (biaxial.wall_stresses).
-- Anisotropic state (sigma_x = 1 MPa, sigma_y = 2 MPa), disks and clumps.
--
-- The off-diagonal part has a boundary value too: on a frictionless wall the
-- moment of the contact forces about its midpoint locates their resultant, so
-- sigma_xy = (1/2A) sum_walls (F_x y_m + F_y x_m + M) (+M for the horizontal
-- walls, -M for the vertical ones), with (x_m, y_m) the midpoint.
local check = require("check")
local sample = require("grainlab.sample")
local biaxial = require("grainlab.biaxial")

local p = grainlab.params{count = 300, seed = 1}
local sx, sy = 1e6, 2e6

local function run(family)
    local t0 = os.clock()
    local width = 0.09 * math.sqrt(p.count / 5792)
    local height = 2 * width
    local scene = grainlab.scene{local_damping = 0.7}
    local grain = scene:material{density = 2650, kn = 5e8, ks = 2.5e8, friction = 0.5}
    local stiff = scene:material{kn = 5e8, ks = 2.5e8, friction = 0}
    local soft = scene:material{kn = 5e7, ks = 2.5e7, friction = 0}
    local walls = scene:box{xmin = 0, ymin = 0, xmax = width, ymax = height, material = stiff,
                            left_material = soft, right_material = soft, extend = 0.25}
    sample.generate{scene = scene, material = grain, region = {0, 0, width, height}, count = p.count,
                    radius = {0.75e-3, 1e-3}, porosity = 0.14, seed = p.seed, quiet = true,
                    template = family == "clumps" and scene:clump_template{delta = 1.10} or nil}
    biaxial.consolidate{scene = scene, walls = walls, stress = {sx, sy}, quiet = true}
    local w, h = biaxial.dimensions(walls)
    local cxx, cyy, cxy = scene:stress(w * h)
    local wyy, wxx = biaxial.wall_stresses(walls)
    local sum = 0
    for name, wall in pairs(walls) do
        local ax, ay, bx, by = wall:ends()
        local xm, ym = 0.5 * (ax + bx), 0.5 * (ay + by)
        local fx, fy = wall:force()
        local m = wall:moment()
        sum = sum + fx * ym + fy * xm + ((name == "top" or name == "bottom") and m or -m)
    end
    local wxy = sum / (2 * w * h)
    local mean = 0.5 * (wxx + wyy)
    print(string.format("%s: unbalanced force ratio %.2g after consolidation (%d steps)", family,
                        scene:unbalanced_force_ratio(), scene:steps()))
    -- 2%: a wall contact's point lies half an overlap beyond the wall (the
    -- middle of the overlap), which lengthens the lever arms by ~(mean wall
    -- overlap)/width: sigma_xx from the contacts comes out high by +0.18%
    -- with stiff lateral walls, +0.5% with these (x0.1), +2.4% at x0.01
    -- (measured, disks); the residual unbalanced forces add ~1e-4.
    -- Measured here: +0.5% (xx, disks), +0.17% (xx, clumps), < 0.1% (yy).
    check.near(cxx, wxx, 0.02, family .. ": sigma_xx from the contacts vs the lateral walls")
    check.near(cyy, wyy, 0.02, family .. ": sigma_yy from the contacts vs the top and bottom walls")
    -- sigma_xy is a few % of the mean stress here; the moments do not see the
    -- half-overlap offset (it lies along the force), only the unbalanced
    -- forces: measured agreement 1e-4 of the mean stress.
    local dxy = math.abs(cxy - wxy) / mean
    if dxy > 2e-3 then
        error(string.format("%s: sigma_xy from the contacts %.6g, from the wall moments %.6g: differ by %.3g of the mean stress (> 2e-3)",
                            family, cxy, wxy, dxy))
    end
    print(string.format("ok: %s: sigma_xy from the contacts %.6g Pa, from the wall moments %.6g Pa: %.2g of the mean stress (tolerance 2e-3) (%.2f s)",
                        family, cxy, wxy, dxy, os.clock() - t0))
end

run("disks")
run("clumps")
print("stress_tensor: ok")

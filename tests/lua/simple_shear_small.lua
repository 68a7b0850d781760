-- A small simple shear test through the protocol (grainlab.simple_shear), as
-- examples/simple_shear.lua runs it: disks with rolling resistance in a square
-- cell with frictional walls, anisotropic consolidation (1.2 / 0.8 MPa), shear
-- at I = 1e-4. Checks, each against a number:
--   1. after consolidation (frictionless walls) and levelling, theta_sigma is
--      90 degrees within 2 (the issue's tolerance): the major stress vertical
--      (sigma_v > sigma_h), not 0 or -90. Without levelling the Love-Weber
--      tensor keeps the packing's residual shear stress, which tilts theta by
--      1-4 degrees from sample to sample (82.5, 88.1, 92.3, 84.1 seen at 300
--      grains; 87.0 and 94.1 at 5148); the levelling leans the side walls by
--      the small strain that removes it (simple_shear.consolidate): the lean
--      must be an elastic shear strain, below 1e-2 (the residual s_xy of a
--      tilt by t is tan(2 t) (sigma_v - sigma_h) / 2 over the packing's shear
--      modulus, ~21 p = 21 MPa measured: 1.7e-3 for 5 degrees, 4.6e-3 for the
--      13 degrees (theta 77) of the sample grown at the block-bound time step;
--      seen: 2.0e-4 and 5.4e-3 in the fma build, 1.5e-3 in the baseline x86-64
--      build, whose round-off grows another sample), and sigma_h, unservoed
--      meanwhile, must stay near its target: it follows the lean, by about
--      0.7% per 1e-3 (0.24%, 1.4% and 3.6% seen at leans 2e-4, 1.5e-3 and
--      5.4e-3), so within 1% + 7 x |lean|;
--   2. sigma_v stays within 1% of its target after the first 1% of shear
--      (the protocol watches it every step). 600 grains: at 300 a force chain
--      collapsing moved it 1.65% in one build's round-off (0.34% in another);
--      at 600, 0.08% and 0.30%;
--   3. under shear theta_sigma rotates from 90 towards 45: below 80 at gamma = 3%
--      and above 40 (it approaches the strain rate's 45 from above);
--   4. the boundary and the inner best-fit strain rates agree: the mean shear
--      rate d_xy over the rows within 25%. They differ because the boundary's
--      is the walls' imposed affine motion while the grains slip along the
--      frictional walls and localise, and the fit sees the bodies' velocity
--      fluctuations (averaged over each record interval);
--   5. a restart mid-shear (checkpoint at gamma = 2%, the protocol's numbers in
--      it) continued to 3% is bit-identical to the uninterrupted run (state hash).
local p = grainlab.params{count = 600, dir = "simple-shear-small"}
local check = require("check")
local simple_shear = require("grainlab.simple_shear")

os.execute("mkdir -p " .. string.format("%q", p.dir))
local s = require("shear_sample").consolidated{count = p.count, seed = 1, delta = 1.10}
local scene, walls, lateral, vertical, c = s.scene, s.walls, s.lateral, s.vertical, s.c
local density, diameter = s.density, s.diameter
local measure = require("grainlab.measure")
local sxx, syy, sxy = scene:stress(measure.geometry(walls).area)
local theta0 = grainlab.principal(sxx, syy, sxy)
if theta0 < 0 then theta0 = theta0 + 180 end   -- 90 is the same line as -90
print(string.format("consolidated (%s, %d steps): Love-Weber (%.4g, %.4g, %.4g) Pa, theta_sigma %.3f deg",
                    c.ended_by, c.steps, sxx, syy, sxy, theta0))
print(string.format("levelling: theta_sigma %.3f -> %.3f deg, lean %.3g in %d steps, s_xx %.4g -> %.4g Pa",
                    c.level_theta_before, c.level_theta_after, c.level_gamma, c.level_steps, c.level_sxx_before,
                    c.level_sxx_after))
if math.abs(theta0 - 90) > 2 then error(string.format("theta_sigma after consolidation %.3f, want 90 +- 2", theta0)) end
if not (math.abs(c.level_gamma) < 1e-2) then error(string.format("levelling lean %.3g, want below 1e-2", c.level_gamma)) end
check.near(sxx, 0.8e6, 0.01 + 7 * math.abs(c.level_gamma), "Love-Weber s_xx after levelling / sigma_h target")
print(string.format("ok: theta_sigma after consolidation and levelling within 2 degrees of 90 (%d grains)", p.count))

local run = simple_shear.start{scene = scene, walls = walls, lateral = lateral, vertical = vertical, cell = c.cell,
                               inertial_number = 1e-4, diameter = diameter, density = density, ramp_gamma = 0.002}
local rows1, r1 = simple_shear.advance(run, {final_gamma = 0.02, quiet = true})
local file = p.dir .. "/mid_shear.h5"
scene:checkpoint(file, simple_shear.state(run))
local rows2, r2 = simple_shear.advance(run, {final_gamma = 0.03, quiet = true})
local hash = scene:state_hash()

print(string.format("sigma_v: largest deviation after gamma = 1%%: %.3f%% (at gamma %.4f)", 100 * r2.max_deviation,
                    r2.max_deviation_gamma))
local worst = math.max(r1.max_deviation, r2.max_deviation)
if not (worst < 0.01) then error(string.format("sigma_v left its target by %.3f%% after gamma = 1%%", 100 * worst)) end
print("ok: sigma_v within 1% after the first 1% of shear")

local last = rows2[#rows2]
print(string.format("theta_sigma at gamma = %.4f: %.2f deg (strain rate %.2f, boundary %.2f)", last.gamma,
                    last.theta_sigma, last.theta_strain_rate, last.theta_strain_rate_boundary))
if not (last.theta_sigma < 80 and last.theta_sigma > 40) then
    error(string.format("theta_sigma %.2f at gamma 3%%: want it rotated from 90 towards 45 (40..80)", last.theta_sigma))
end
print("ok: theta_sigma rotates towards 45 under shear")

local inner, boundary = 0, 0
for _, rows in ipairs{rows1, rows2} do
    for _, row in ipairs(rows) do
        if row.gamma > 0.005 then inner, boundary = inner + row.rate_xy, boundary + row.rate_b_xy end
    end
end
check.near(inner, boundary, 0.25, "inner best-fit shear rate / boundary shear rate (sums over the rows)")

local restored, numbers = grainlab.restore(file)
local again = simple_shear.resume(restored, numbers)
simple_shear.advance(again, {final_gamma = 0.03, quiet = true})
if restored:state_hash() ~= hash then
    error(string.format("restart mid-shear differs: %s vs %s", restored:state_hash(), hash))
end
print(string.format("ok: restart at gamma = 2%% continued to 3%% is bit-identical (hash %s, step %d)", hash,
                    restored:steps()))
print("simple_shear_small: ok")

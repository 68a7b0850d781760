-- The simple shear test's vertical servo at a slow, quasi-static rate: 600
-- disks (mu_r 0.068, the equivalent of delta 0.49), I = 3e-5, to gamma = 10%,
-- where the sample dilates fastest. Checks, against numbers:
--   1. the vertical servo holds the mean of the top and bottom walls' stresses
--      (mean = true) with the cap 10 w H0: the two walls' stresses differ by the
--      vertical load the frictional side walls carry (4% above and 5% below
--      sigma_v seen), and with one law per wall, each chasing its own wall at
--      a gain that depends on its contacts, the mean stayed off its target:
--      by 7.5% with this seed (2.5% and 1.1% with seeds 1 and 3; up to 2.1% in
--      the paper's 5148-grain cell), while the protocol only warned;
--   2. with the mean law, sigma_v stays within 0.25% of its target after the
--      first 1% of shear: 0.049% seen with this seed (0.027% and 0.072% with
--      seeds 1 and 3), against 0.49-1.1% for laws per wall even with a cap 30x
--      larger. The margin (3.5x the largest seen) is for another build's
--      round-off, which grows another sample.
--   grainlab simple_shear_slow.lua [seed=2 count=600]
local p = grainlab.params{count = 600, seed = 2}
local check = require("check")
local simple_shear = require("grainlab.simple_shear")
local measure = require("grainlab.measure")

local s = require("shear_sample").consolidated{count = p.count, seed = p.seed, delta = 0.49}
local scene, walls, lateral, vertical, c = s.scene, s.walls, s.lateral, s.vertical, s.c
local density, diameter, I = s.density, s.diameter, 3e-5
local h0 = measure.geometry(walls).height
local run = simple_shear.start{scene = scene, walls = walls, lateral = lateral, vertical = vertical, cell = c.cell,
                               inertial_number = I, diameter = diameter, density = density, ramp_gamma = 0.002}
-- 1. The law: the mean of the two walls, the cap from the run's own rate; p = (1.2 + 0.8) / 2 MPa.
local w = I / (diameter * math.sqrt(density / 1.0e6))
check.near(run.omega, w, 1e-12, "w at I = 3e-5")
check.near(run.max_speed, 10 * w * h0, 1e-12, "vertical servo cap / 10 w H0")
if vertical:get().mean ~= true then error("the vertical servo does not hold the walls' mean stress (mean = true)") end
print("ok: the vertical servo holds the mean stress of the top and bottom walls")
-- 2. sigma_v held.
local _, report = simple_shear.advance(run, {final_gamma = 0.10, quiet = true})
print(string.format("sigma_v: largest deviation after gamma = 1%%: %.3f%% (at gamma %.4f), %d steps",
                    100 * report.max_deviation, report.max_deviation_gamma, report.steps))
if not (report.held and report.max_deviation < 0.0025) then
    error(string.format("sigma_v left its target by %.3f%% after gamma = 1%% (want below 0.25%%)", 100 * report.max_deviation))
end
print("ok: sigma_v within 0.25% of its target at I = 3e-5")
print("simple_shear_slow: ok")

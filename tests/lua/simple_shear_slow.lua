-- The simple shear test's vertical servo at a slow, quasi-static rate: 600
-- disks (mu_r 0.068, the equivalent of delta 0.49), I = 3e-5, to gamma = 10%,
-- where the sample dilates fastest. Checks, against numbers:
--   1. the default speed cap of the vertical servo is speed_factor x w x H0
--      at the rate of cap_inertial_number (1e-3), not at the run's own (slower)
--      rate: the sample's stress fluctuations (buckling force chains) do not
--      slow down with the shear rate, and a cap that fell with w let sigma_v
--      stray 7.5% from its target here (2.5% with seed 1; 4.6% in the
--      paper's 5148-grain cell) while the protocol only warned;
--   2. with it, sigma_v stays within 1.5% of its target after the first 1% of
--      shear: 0.49% seen with this seed (the cap of I = 1e-4 gave 1.6%). Not
--      the protocol's 1%: at 600 grains a force chain collapsing moves sigma_v
--      by up to 1.1% whatever the cap (seed 3: 1.08% with the caps of I = 1e-3
--      and 1e-2; seed 1: 0.62%), and another build's round-off grows another
--      sample.
--   grainlab simple_shear_slow.lua [seed=2 count=600]
local p = grainlab.params{count = 600, seed = 2}
local check = require("check")
local sample = require("grainlab.sample")
local simple_shear = require("grainlab.simple_shear")
local measure = require("grainlab.measure")

local side = 0.12 * math.sqrt(p.count / 5148)
local density, diameter, I = 2650, 1.75e-3, 3e-5
local scene = grainlab.scene{local_damping = 0.7}
local grain = scene:material{density = density, kn = 5e8, ks = 2.5e8, friction = 0.5,
                             rolling_friction = grainlab.equivalent_rolling_friction(0.49), rolling_stiffness = 500}
local wall = scene:material{kn = 5e8, ks = 2.5e8, friction = 0.5}
local walls = scene:box{xmin = 0, ymin = 0, xmax = side, ymax = side, material = wall, extend = 0.25}
sample.generate{scene = scene, material = grain, region = {0, 0, side, side}, count = p.count,
                radius = {0.75e-3, 1.0e-3}, porosity = 0.14, seed = p.seed, quiet = true}
local lateral, vertical, c = simple_shear.consolidate{scene = scene, walls = walls, wall_material = wall, quiet = true}
local h0 = measure.geometry(walls).height
local run = simple_shear.start{scene = scene, walls = walls, lateral = lateral, vertical = vertical, cell = c.cell,
                               inertial_number = I, diameter = diameter, density = density, ramp_gamma = 0.002}
-- 1. The cap: the mean stress p is the servos' (1.2 + 0.8) / 2 MPa.
local w_cap = 1e-3 / (diameter * math.sqrt(density / 1.0e6))
check.near(run.omega, I / (diameter * math.sqrt(density / 1.0e6)), 1e-12, "w at I = 3e-5")
check.near(run.max_speed, 10 * w_cap * h0, 1e-12, "vertical servo cap / 10 w(I = 1e-3) H0")
-- 2. sigma_v held.
local _, report = simple_shear.advance(run, {final_gamma = 0.10, quiet = true})
print(string.format("sigma_v: largest deviation after gamma = 1%%: %.3f%% (at gamma %.4f), %d steps",
                    100 * report.max_deviation, report.max_deviation_gamma, report.steps))
if not (report.max_deviation < 0.015) then
    error(string.format("sigma_v left its target by %.3f%% after gamma = 1%% (want below 1.5%%)", 100 * report.max_deviation))
end
print("ok: sigma_v within 1.5% of its target at I = 3e-5")
print("simple_shear_slow: ok")

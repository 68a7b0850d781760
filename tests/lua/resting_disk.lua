-- A disk resting on a wall under gravity: overlap m g / k (k = series of disk and wall kn).
local check = require("check")
local scene = grainlab.scene{gravity = {0, -9.81}, track_energy = true}
local disk_mat = scene:material{kn = 4e8, ks = 2e8, friction = 0.5, damping_ratio = 0.5}
local wall_mat = scene:material{kn = 1e9, ks = 5e8, friction = 0.5, damping_ratio = 0.5}
local r = 1e-3
scene:wall{from = {-0.01, 0}, to = {0.01, 0}, material = wall_mat}
local d = scene:disk{x = 0, y = r, radius = r, material = disk_mat}
scene:run{steps = 200000, ["until"] = function() return scene:kinetic_energy() < 1e-20 end}
local _, y = d:position()
local k = 4e8 * 1e9 / (4e8 + 1e9)
-- 0.5%: the issue's tolerance; a settled linear spring has no discretisation error in its rest state.
check.near(r - y, d:mass() * 9.81 / k, 5e-3, "overlap of a resting disk")

-- The simple shear tests' sample: disks with rolling resistance (the
-- equivalent mu_r of `delta`, k_r 500 N m) generated at porosity 0.14 in a
-- square cell of the paper's density (120 x 120 mm at 5148 grains) with
-- frictional walls, consolidated anisotropically (1.2 / 0.8 MPa) by the
-- protocol, as examples/simple_shear.lua prepares it.
--   local s = require("shear_sample").consolidated{count = 600, seed = 1, delta = 1.10}
--   -> s.scene, s.walls, s.lateral, s.vertical, s.c (the consolidation report), s.side, s.density, s.diameter
local sample = require("grainlab.sample")
local simple_shear = require("grainlab.simple_shear")
local M = {}

function M.consolidated(o)
    local side = 0.12 * math.sqrt(o.count / 5148)
    local density, diameter = 2650, 1.75e-3
    local scene = grainlab.scene{local_damping = 0.7}
    local grain = scene:material{density = density, kn = 5e8, ks = 2.5e8, friction = 0.5,
                                 rolling_friction = grainlab.equivalent_rolling_friction(o.delta),
                                 rolling_stiffness = 500}
    local wall = scene:material{kn = 5e8, ks = 2.5e8, friction = 0.5}
    local walls = scene:box{xmin = 0, ymin = 0, xmax = side, ymax = side, material = wall, extend = 0.25}
    sample.generate{scene = scene, material = grain, region = {0, 0, side, side}, count = o.count,
                    radius = {0.75e-3, 1.0e-3}, porosity = 0.14, seed = o.seed, quiet = true}
    local lateral, vertical, c = simple_shear.consolidate{scene = scene, walls = walls, wall_material = wall,
                                                          quiet = true}
    return {scene = scene, walls = walls, lateral = lateral, vertical = vertical, c = c, side = side,
            density = density, diameter = diameter}
end

return M

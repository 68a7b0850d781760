-- Binary clumps (delta = 1.10, equal-area radius 0.75-1.0 mm) poured into a
-- box and settled under gravity; the VTK frames colour by clump_id, and the
-- clumps part gives oriented centroids for glyphs.
--   grainlab examples/clumps.lua [count=600] [delta=1.10] [out=out/clumps]
local p = grainlab.params{count = 600, delta = 1.10, seed = 1, out = "out/clumps", width = 0.04, height = 0.08,
                          damping_ratio = 0.3, max_steps = 300000}
local scene = grainlab.scene{gravity = {0, -9.81}, track_energy = true}
local grain = scene:material{density = 2650, kn = 5e8, ks = 2.5e8, friction = 0.5, damping_ratio = p.damping_ratio}
scene:box{xmin = 0, ymin = 0, xmax = p.width, ymax = p.height, material = grain}
local shape = scene:clump_template{delta = p.delta}
local n = scene:fill{region = {0, 0, p.width, p.height}, count = p.count, radius = {0.75e-3, 1.0e-3},
                     seed = p.seed, material = grain, template = shape}
local props = shape:properties()
print(string.format("clumps: %d binary clumps, delta %.2f (area %.4f R2^2 = pi R2^2 by construction), dt = %.3g s",
                    n, p.delta, props.area, scene:dt()))
scene:vtk{dir = p.out, name = "clumps", every = 5000}
scene:history{file = p.out .. "/history.h5", every = 200}
local weight = 0
for _, c in ipairs(scene:clumps()) do weight = weight + c:mass() * 9.81 end
local fall = math.floor(math.sqrt(2 * p.height / 9.81) / scene:dt())
local steps = scene:run{steps = p.max_steps, check_every = 500, ["until"] = function()
    return scene:steps() > fall and scene:kinetic_energy() < 1e-4 * weight * 1.75e-3
end}
local e = scene:energy()
print(string.format("settled after %d steps (%.3f s): kinetic %.3g J, coordination %.2f, energy imbalance %.2g%% of dissipated",
                    steps, scene:time(), scene:kinetic_energy(), scene:coordination(), 100 * e.imbalance / e.dissipated))
scene:close()
require("grainlab.render").print_command(p.out .. "/clumps.pvd")

-- Disks with rolling resistance (the paper's RL set) poured into a box and
-- settled under gravity. mu_r is the equivalent of a binary clump of spacing
-- delta (exact equal-area formula), or given directly with mu_r=.
--   grainlab examples/rolling.lua [count=1000] [delta=1.10] [mu_r=-1] [kr=500] [out=out/rolling]
local p = grainlab.params{count = 1000, delta = 1.10, mu_r = -1, kr = 500, seed = 1, out = "out/rolling",
                          width = 0.05, height = 0.1, damping_ratio = 0.3, max_steps = 300000}
local mu_r, source = p.mu_r, "given"
if mu_r < 0 then
    mu_r = grainlab.equivalent_rolling_friction(p.delta)
    source = string.format("equivalent to delta = %.2f (exact equal-area formula)", p.delta)
end
local scene = grainlab.scene{gravity = {0, -9.81}, track_energy = true}
local grain = scene:material{density = 2650, kn = 5e8, ks = 2.5e8, friction = 0.5, damping_ratio = p.damping_ratio,
                             rolling_friction = mu_r, rolling_stiffness = p.kr}
-- Walls without a rolling stiffness count as rigid in rolling: contacts use the grain's k_r.
scene:box{xmin = 0, ymin = 0, xmax = p.width, ymax = p.height, material = grain}
local n = scene:fill{region = {0, 0, p.width, p.height}, count = p.count, radius = {0.75e-3, 1.0e-3},
                     seed = p.seed, material = grain}
print(string.format("rolling: %d disks, mu_r = %.4f (%s), k_r = %g N m per disk, dt = %.3g s (critical bound %.3g s)",
                    n, mu_r, source, p.kr, scene:dt(), scene:critical_dt()))
scene:vtk{dir = p.out, name = "rolling", every = 5000}
scene:history{file = p.out .. "/history.h5", every = 200}
local weight = 0
for _, d in ipairs(scene:bodies()) do weight = weight + d:mass() * 9.81 end
local fall = math.floor(math.sqrt(2 * p.height / 9.81) / scene:dt())
local steps = scene:run{steps = p.max_steps, check_every = 500, ["until"] = function()
    return scene:steps() > fall and scene:kinetic_energy() < 1e-4 * weight * 1.75e-3
end}
local e = scene:energy()
print(string.format("settled after %d steps (%.3f s): coordination %.2f; dissipated %.3g J (friction %.3g, rolling %.3g, viscous %.3g), imbalance %.2g%%",
                    steps, scene:time(), scene:coordination(), e.dissipated, e.friction, e.rolling, e.viscous_damping,
                    100 * e.imbalance / e.dissipated))
scene:close()
require("grainlab.render").print_command(p.out .. "/rolling.pvd")

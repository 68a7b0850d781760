-- The default experiment: about 2000 disks of radius 0.75-1.0 mm poured into
-- a box and left to settle under gravity until they are at rest.
--   grainlab examples/settle.lua [count=2000] [seed=1] [out=out/settle]
-- Writes VTK frames (open out/settle/settle.pvd in ParaView) and an HDF5
-- history (out/settle/history.h5).

local p = grainlab.params{
    count = 2000,       -- number of disks
    seed = 1,           -- random placement
    width = 0.06,       -- box width [m]
    height = 0.16,      -- box height [m]; the disks start spread over it
    -- Viscous contact damping (fraction of critical) brings the bed to rest
    -- with the walls carrying its whole weight. Local damping acts on absolute
    -- velocities: at PFC's 0.7 a falling column brakes in every collision, and
    -- at rest part of the weight stays on the damping forces (try damping=0.7).
    damping_ratio = 0.3,
    damping = 0.0,      -- local damping coefficient
    out = "out/settle", -- output folder
    frames = 40,        -- VTK frames: the start, frames - 2 over the fall, the bed at rest
    rest = 1e-4,        -- stop when the kinetic energy per disk is below this fraction of m g d
    max_steps = 400000,
}

local scene = grainlab.scene{
    gravity = {0, -9.81},
    local_damping = p.damping,
    track_energy = true,
}
local grain = scene:material{density = 2650, kn = 5e8, ks = 2.5e8, friction = 0.5,
                              damping_ratio = p.damping_ratio}
local walls = scene:box{xmin = 0, ymin = 0, xmax = p.width, ymax = p.height, material = grain}
local placed = scene:fill{region = {0, 0, p.width, p.height}, count = p.count,
                          radius = {0.75e-3, 1.0e-3}, seed = p.seed, material = grain}

-- Rest: the kinetic energy per disk, against the potential energy of a fall of one diameter.
local mean_mass = 2650 * math.pi * (0.875e-3) ^ 2
local rest_energy = p.rest * mean_mass * 9.81 * 1.75e-3 * placed

local dt = scene:dt()
local fall_steps = math.floor(math.sqrt(2 * p.height / 9.81) / dt)
-- The run's length is known only when the bed comes to rest, so frames are
-- spread over the fall (callbacks) and the last one is the bed at rest (close).
if p.frames < 2 then error("settle: frames must be >= 2 (the start and the bed at rest), got " .. p.frames) end
scene:vtk{dir = p.out, name = "settle", every = 0}     -- frame 0 now, the others on request
local frame_every = math.max(1, fall_steps // (p.frames - 1))
local fall_frames = 0
scene:every(frame_every, function()
    if fall_frames < p.frames - 2 then
        scene:frame()
        fall_frames = fall_frames + 1
    end
end)
scene:history{file = p.out .. "/history.h5", every = 200}

print(string.format("settle: %d disks in a %.0f x %.0f mm box, dt = %.3g s", placed,
                    p.width * 1e3, p.height * 1e3, dt))
local steps = scene:run{
    steps = p.max_steps,
    ["until"] = function()
        return scene:steps() > fall_steps and scene:kinetic_energy() < rest_energy
    end,
    check_every = 500,
}

local top = 0
for _, d in ipairs(scene:bodies()) do
    local _, y = d:position()
    top = math.max(top, y + d:radius())
end
local e = scene:energy()
print(string.format("settled after %d steps (%.3f s simulated): kinetic %.3g J, coordination %.2f, bed height %.1f mm",
                    steps, scene:time(), scene:kinetic_energy(), scene:coordination(), top * 1e3))
print(string.format("energy: dissipated %.4g J (friction %.3g, viscous %.3g, local %.3g), imbalance %.2g J (%.2g%%)",
                    e.dissipated, e.friction, e.viscous_damping, e.local_damping, e.imbalance,
                    100 * e.imbalance / e.dissipated))
local weight = 0
for _, d in ipairs(scene:bodies()) do weight = weight + d:mass() * 9.81 end
local _, bottom = walls.bottom:force()
local _, left = walls.left:force()
local _, right = walls.right:force()
print(string.format("weight %.4g N carried by the bottom wall %.4g N and by friction on the side walls %.4g N",
                    weight, -bottom, -(left + right)))
scene:close()
require("grainlab.render").print_command(p.out .. "/settle.pvd")

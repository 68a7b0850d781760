-- Runs until interrupted, with an autosave and a history (for interrupt.lua).
local p = grainlab.params{dir = "."}
local scene = grainlab.scene{gravity = {0, -9.81}}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.03, ymax = 0.06}
scene:fill{region = {0, 0, 0.03, 0.06}, count = 200, radius = {0.75e-3, 1e-3}}
scene:history{file = p.dir .. "/interrupt-history.h5", every = 10}
scene:autosave{file = p.dir .. "/interrupt-checkpoint.h5", every = 1000000000}
-- Says "running <pid>" once it has stepped, for interrupt.lua to signal it.
local pid = assert(io.open("/proc/self/stat")):read("l"):match("^(%d+)")
scene:every(100, function()
    if scene:steps() == 100 then
        print("running " .. pid)
        io.stdout:flush()
    end
end)
scene:step(1000000000)

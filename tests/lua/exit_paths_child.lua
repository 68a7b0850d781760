-- A scene with a history and a VTK series that ends in one of several ways
-- (for exit_paths.lua): 100 steps, a history row every 10, a frame every 50.
local p = grainlab.params{dir = ".", ending = "eof"}
local scene = grainlab.scene{gravity = {0, -9.81}}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.02}
scene:fill{region = {0, 0, 0.02, 0.02}, count = 50, radius = {0.75e-3, 1e-3}}
scene:history{file = p.dir .. "/history.h5", every = 10}
scene:vtk{dir = p.dir, name = "frames", every = 50}
if p.ending == "exit_in_callback" then
    scene:every(100, function() os.exit(3) end)
    scene:step(1000)
end
scene:step(100)
if p.ending == "exit" then os.exit(4) end
if p.ending == "exit_true" then os.exit(true) end
if p.ending == "exit_false" then os.exit(false) end
if p.ending == "error" then error("the script fails here") end
if p.ending == "return" then return end

-- Above the critical step a packing blows up: the run must stop with a
-- message naming the body and the step (here: leaving the domain), exit non-zero.
local scene = grainlab.scene{dt = 2e-5, domain = {-0.1, -0.1, 0.2, 0.2}}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.02}
scene:fill{region = {0, 0, 0.02, 0.02}, count = 60, radius = {0.75e-3, 1e-3}}
scene:scale_radii(1.3)
scene:step(100000)
print("not stopped")

-- A recorded reference state: a fixed scene must give this exact state hash.
-- It changes when the physics or the summation order changes on purpose (then
-- record the new value here) or when the build targets another CPU
-- (-march=native changes floating-point contraction).
local reference = "0f2e1ca83e4d1ead"
local scene = grainlab.scene{gravity = {0, -9.81}, local_damping = 0.7}
scene:material{friction = 0.5, rolling_friction = 0.1}
scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.03}
scene:fill{region = {0, 0, 0.02, 0.03}, count = 100, radius = {0.75e-3, 1e-3}, seed = 11}
local t = scene:clump_template{delta = 1.1}
scene:fill{region = {0, 0, 0.02, 0.03}, count = 20, radius = {0.75e-3, 1e-3}, template = t, seed = 12}
scene:step(5000)
local hash = scene:state_hash()
if reference == "REFERENCE" then print(hash) return end
if hash ~= reference then error("state hash " .. hash .. " differs from the reference " .. reference) end
print("reference hash: ok " .. hash)

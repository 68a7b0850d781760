-- The same script gives a bit-identical state, on one thread or two; a
-- changed seed does not.
local p = grainlab.params{seed = 7, print_hash = false}
local function settle(seed, threads)
    local scene = grainlab.scene{gravity = {0, -9.81}, local_damping = 0.3, threads = threads or 1}
    scene:material{friction = 0.5}
    scene:box{xmin = 0, ymin = 0, xmax = 0.03, ymax = 0.04}
    scene:fill{region = {0, 0, 0.03, 0.04}, count = 150, radius = {0.75e-3, 1e-3}, seed = seed}
    scene:step(4000)
    return scene:state_hash()
end
local a, b, c = settle(p.seed), settle(p.seed), settle(p.seed + 1)
local two = settle(p.seed, 2)
if p.print_hash then print("hash " .. a) return end
if a ~= b then error("same script, different hashes: " .. a .. " " .. b) end
if a ~= two then error("one thread and two threads, different hashes: " .. a .. " " .. two) end
if a == c then error("different seeds gave the same hash " .. a) end
print("determinism: ok " .. a)

-- A recorded reference state: a fixed scene must give this exact state hash.
-- It changes when the physics or the summation order changes on purpose (then
-- record the new values here: `grainlab reference_hash.lua fp=fma record=true`
-- in the Release build, `fp=plain` in the portable one) and with the
-- floating-point class of the build: a target with fused multiply-add
-- (-march=native on x86-64-v3 and later CPUs, the Release and sanitizer
-- builds) lets the compiler contract a*b+c, baseline x86-64 (the portable
-- build, `tools/test.sh portable`) does not.
-- tests/lua/CMakeLists.txt detects the class and passes it as fp=.
local p = grainlab.params{fp = "fma", record = false}
local references = {fma = "8afb4590db108ce5", plain = "7adb4c4d0f11a5f3"}
local reference = references[p.fp] or error("fp must be fma or plain, got " .. p.fp)
local scene = grainlab.scene{gravity = {0, -9.81}, local_damping = 0.7}
scene:material{friction = 0.5, rolling_friction = 0.1}
scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.03}
scene:fill{region = {0, 0, 0.02, 0.03}, count = 100, radius = {0.75e-3, 1e-3}, seed = 11}
local t = scene:clump_template{delta = 1.1}
scene:fill{region = {0, 0, 0.02, 0.03}, count = 20, radius = {0.75e-3, 1e-3}, template = t, seed = 12}
-- 100,000 steps: the grains have landed and formed a pile (about 140 contacts).
-- After the 5000 steps of before only one contact had formed, so the hash did
-- not see the contact laws: the rolling torque's new order (7e0ed51) kept it.
scene:step(100000)
local hash = scene:state_hash()
if p.record then print(hash) return end
if hash ~= reference then
    error("state hash " .. hash .. " differs from the " .. p.fp .. " reference " .. reference)
end
print("reference hash (" .. p.fp .. "): ok " .. hash)

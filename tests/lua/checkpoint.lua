-- Checkpoint and restart: continuing from a checkpoint is bit-identical to the
-- uninterrupted run, for disks, clumps and rolling resistance, mid-servo;
-- protocol values come back; a truncated or foreign file is refused.
local check = require("check")
local p = grainlab.params{dir = "."}
local file = p.dir .. "/checkpoint-test.h5"

local function build()
    local scene = grainlab.scene{gravity = {0, -9.81}, local_damping = 0.3, track_energy = true}
    scene:material{friction = 0.5, rolling_friction = 0.1, rolling_stiffness = 50, damping_ratio = 0.1}
    local w = scene:box{xmin = 0, ymin = 0, xmax = 0.03, ymax = 0.04}
    scene:fill{region = {0, 0, 0.03, 0.04}, count = 80, radius = {0.75e-3, 1e-3}}
    local t = scene:clump_template{delta = 1.1}
    scene:fill{region = {0, 0, 0.03, 0.04}, count = 40, radius = {0.75e-3, 1e-3}, template = t, seed = 3}
    scene:servo{walls = {w.top}, stress = 2e4, span = {w.left, w.right}}
    return scene
end

local a = build()
a:step(3000)
a:checkpoint(file, {phase = "shear", h0 = 0.125})
a:step(3000)
local b, data = grainlab.restore(file)
b:step(3000)
if a:state_hash() ~= b:state_hash() then
    error("restart differs: " .. a:state_hash() .. " vs " .. b:state_hash())
end
assert(data.phase == "shear" and data.h0 == 0.125, "protocol values lost")
local ea, eb = a:energy(), b:energy()
if ea.imbalance ~= eb.imbalance then error("energy ledger differs after restart") end
print("checkpoint: restart bit-identical, hash " .. a:state_hash())

-- A truncated copy and a foreign HDF5 file are refused with the reason.
local whole = assert(io.open(file, "rb")):read("a")
local cut = assert(io.open(file .. ".cut", "wb"))
cut:write(whole:sub(1, #whole // 2))
cut:close()
check.fails(function() grainlab.restore(file .. ".cut") end, "truncated", "truncated checkpoint")
local s = grainlab.scene{}
s:material{}
s:disk{x = 0, y = 0, radius = 1e-3}
s:history{file = p.dir .. "/not-a-checkpoint.h5", every = 1}
s:step(2)
s:close()
check.fails(function() grainlab.restore(p.dir .. "/not-a-checkpoint.h5") end, "not a grainlab checkpoint",
            "foreign file")
check.fails(function() grainlab.restore(p.dir .. "/missing.h5") end, "no such file", "missing file")

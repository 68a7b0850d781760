-- Handles and tokens that cannot alias, and operations that fail as a whole.
local check = require("check")

local scene = grainlab.scene{}
local m = scene:material{}
scene:disk{x = 0, y = 0, radius = 1e-3}

-- Callback tokens count up per scene. They were registry references, which
-- Lua recycles: the second callback got the cancelled one's number, and the
-- stale token cancelled it.
local calls = {a = 0, b = 0}
local ta = scene:every(1, function() calls.a = calls.a + 1 end)
scene:cancel(ta)
local tb = scene:every(1, function() calls.b = calls.b + 1 end)
assert(ta ~= tb, "a new callback has the token of a cancelled one: " .. tostring(ta))
check.fails(function() scene:cancel(ta) end, "no callback with token " .. ta, "stale token")
scene:step(3)
assert(calls.a == 0 and calls.b == 3, string.format("callbacks ran a %d, b %d times; want 0 and 3", calls.a, calls.b))
print("ok: a stale token cancels nothing; the newer callback ran 3 times")

-- Every handle argument must belong to the scene: a material of another
-- scene, whose index is valid here too, was accepted as a box's side material.
local other = grainlab.scene{}
local foreign = other:material{}
for _, side in ipairs{"bottom_material", "right_material", "top_material", "left_material"} do
    check.fails(function() scene:box{xmin = 0, ymin = 0, xmax = 1, ymax = 1, [side] = foreign} end,
                "scene:box: " .. side .. " belongs to another scene", "box " .. side)
end
check.fails(function() scene:box{xmin = 0, ymin = 0, xmax = 1, ymax = 1, material = foreign} end,
            "scene:box: material belongs to another scene", "box material")
check.fails(function() scene:disk{x = 1, y = 1, radius = 1e-3, material = foreign} end,
            "scene:disk: material belongs to another scene", "disk material")
local fw = other:wall{from = {0, 0}, to = {1, 0}}
check.fails(function() scene:servo{walls = {fw}, stress = 1} end, "scene:servo: walls[1] belongs to another scene",
            "servo wall")
assert(#scene:walls() == 0, "a refused box added walls: " .. #scene:walls())
scene:box{xmin = -0.01, ymin = -0.01, xmax = 0.01, ymax = 0.01, left_material = m}
assert(#scene:walls() == 4, "a box of own materials has 4 walls, got " .. #scene:walls())

-- A fill that cannot place every body adds none (it kept those placed).
local before = scene:count()
check.fails(function() scene:fill{region = {-0.005, -0.005, 0.005, 0.005}, count = 1000, radius = 1e-3} end,
            "(none added)", "overfull fill")
assert(scene:count() == before, string.format("a failed fill left %d bodies, want %d", scene:count(), before))
print("ok: a failed fill left the scene's " .. before .. " body")
print("handles: all passed")

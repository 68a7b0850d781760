-- Frames come as asked: examples/settle.lua with frames=N writes N frames
-- (the start, N - 2 over the fall, the bed at rest); scene:vtk{every = 0}
-- writes a frame at the start, at each scene:frame() and at close, each step
-- once; a phase function labels every part of every frame.
local p = grainlab.params{exe = "", examples = "", dir = "out-frames"}

local function datasets(pvd)
    local text = assert(io.open(pvd), "no " .. pvd):read("a")
    return select(2, text:gsub("<DataSet", ""))
end

-- 1. The example, small and quick.
os.execute("rm -rf " .. p.dir)
local command = string.format("%q %q count=100 width=0.02 height=0.04 frames=7 out=%s > /dev/null",
                              p.exe, p.examples .. "/settle.lua", p.dir .. "/settle")
assert(os.execute(command), "failed: " .. command)
local n = datasets(p.dir .. "/settle/settle.pvd")
if n ~= 7 * 3 then error("settle.lua frames=7 wrote " .. n // 3 .. " frames (" .. n .. " datasets)") end
print("ok: settle.lua frames=7 wrote 7 frames")

-- 2. Frames on request, with a phase.
local scene = grainlab.scene{gravity = {0, -9.81}}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.01, ymax = 0.01}
scene:fill{region = {0, 0, 0.01, 0.01}, count = 10, radius = {0.75e-3, 1e-3}}
local phase = "consolidation"
scene:vtk{dir = p.dir .. "/on-request", name = "r", every = 0, phase = function() return phase end}  -- frame 0
scene:step(10)
scene:frame()                                       -- frame 1
scene:frame()                                       -- the same step: no second frame
phase = "shear"
scene:step(10)
scene:frame()                                       -- frame 2
scene:step(10)
scene:close()                                       -- frame 3, the last state
n = datasets(p.dir .. "/on-request/r.pvd")
if n ~= 4 * 3 then error("expected 4 frames on request, got " .. n // 3) end
print("ok: every = 0 gives the start, two requested frames (one asked twice) and the close")
-- The array's header is plain text; its value (compressed) is checked by
-- tests/io (IoTest.PhaseLabelsEveryPartOfAFrame).
for frame = 0, 3 do
    for _, part in ipairs{"particles", "walls", "contacts"} do
        local file = string.format("%s/on-request/r_%s_%06d.vtp", p.dir, part, frame)
        local text = assert(io.open(file), "no " .. file):read("a")
        assert(text:find('Name="phase"', 1, true), file .. " has no phase array")
    end
end
print("ok: every part of every frame carries a phase array")
print("frames: ok")

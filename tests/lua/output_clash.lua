-- Two outputs of one run writing one file are refused when the second is
-- declared; another process writing into the same outputs is refused with
-- the id of the process that has them.
local check = require("check")
local p = grainlab.params{exe = "", dir = "."}
os.execute(string.format("rm -rf %q && mkdir -p %q", p.dir, p.dir))
local function new_scene()
    local scene = grainlab.scene{}
    scene:material{}
    scene:disk{x = 0, y = 0, radius = 1e-3}
    return scene
end

local scene = new_scene()
local history = p.dir .. "/run.h5"
scene:history{file = history, every = 1}
-- (a) the same file as history and autosave, however it is spelt
check.fails(function() scene:autosave{file = history} end, "is already the history file of this run",
            "autosave onto the history")
check.fails(function() scene:autosave{file = p.dir .. "/./run.h5"} end, "is already the history file of this run",
            "autosave onto the history, spelt with ./")
check.fails(function() scene:checkpoint(history) end, "is the history file of this run", "checkpoint onto the history")
scene:autosave{file = p.dir .. "/auto.h5", every = 10}
check.fails(function() scene:history{file = p.dir .. "/auto.h5"} end, "is already the autosave file of this run",
            "history onto the autosave")
scene:checkpoint(p.dir .. "/auto.h5")   -- the autosave's own file takes a checkpoint
-- (b) two VTK series of one name in one folder; another name is fine
scene:vtk{dir = p.dir, name = "frames", every = 5}
check.fails(function() scene:vtk{dir = p.dir, name = "frames"} end, "is already the VTK series of this run",
            "second VTK series of the same name")
check.fails(function() new_scene():vtk{dir = p.dir .. "/", name = "frames"} end,
            "is already the VTK series of this run", "VTK series of another scene, same name")
scene:vtk{dir = p.dir, name = "other", every = 5}
scene:step(20)

-- (c) a second process
local stat = assert(io.open("/proc/self/stat")):read("l")
local pid = stat:match("^(%d+)")
local child = arg[0]:gsub("output_clash%.lua$", "output_clash_child.lua")
for _, case in ipairs{{"history", history}, {"vtk", p.dir}, {"autosave", p.dir .. "/auto.h5"}} do
    local cmd = string.format("%q %q output=%s path=%q 2>&1", p.exe, child, case[1], case[2])
    local pipe = assert(io.popen(cmd))
    local out = pipe:read("a")
    local _, how, code = pipe:close()
    if how ~= "exit" or code ~= 1 then error(case[1] .. ": the second process was not refused:\n" .. out) end
    if not out:find("is already in use by process " .. pid, 1, true) then
        error(case[1] .. ": the refusal does not name process " .. pid .. ":\n" .. out)
    end
    print("ok: a second process's " .. case[1] .. ": " .. out:match("[^\n]*"))
end
scene:step(20)
scene:close()
-- The history survived the second processes: steps 0..40, one row each.
local dump = assert(io.popen("h5dump -d /history/step " .. history .. " 2>&1")):read("a")
local rows = tonumber(dump:match("DATASPACE%s+SIMPLE%s+{%s+%(%s*(%d+)%s*%)"))
if rows ~= 41 then error("the history has " .. tostring(rows) .. " rows, want 41:\n" .. dump) end
print("ok: the first process's history has its 41 rows")

-- Closed outputs free their files, and a lock file left by a killed process is taken over.
local again = new_scene()
again:history{file = history}
local stale = assert(io.open(p.dir .. "/stale.h5.lock", "w"))
stale:write("999999999\n")
stale:close()
again:history{file = p.dir .. "/stale.h5"}
again:close()
print("ok: files are free again after close, a stale lock file is taken over")

-- Outputs on a full disk: a path whose temporary file (or the file itself) is
-- a link to /dev/full, where every write fails with ENOSPC. Run by expect.lua,
-- which checks the exit code and the messages:
--   mode=checkpoint  scene:checkpoint fails under pcall; the previous checkpoint
--                    is kept, no .tmp is left, and the script ends normally (rc 0)
--   mode=autosave    the autosave of a run fails: the run's error, rc 1
--   mode=history     the history's file is full: one line naming it, rc 1
local p = grainlab.params{mode = "checkpoint", dir = "."}
local f = io.open("/dev/full", "r")
if not f then
    print("disk_full: skipped, this system has no /dev/full")
    return
end
f:close()
local function exists(path)
    local h = io.open(path, "r")
    if h then h:close() end
    return h ~= nil
end
local function full(path)
    os.remove(path)
    assert(os.execute(string.format("ln -s /dev/full %q", path)), "cannot link " .. path .. " to /dev/full")
end

local scene = grainlab.scene{gravity = {0, -9.81}}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.02}
scene:fill{region = {0, 0, 0.02, 0.02}, count = 50, radius = {0.75e-3, 1e-3}}
local file = p.dir .. "/disk-full-" .. p.mode .. ".h5"
os.remove(file)
os.remove(file .. ".tmp")

if p.mode == "checkpoint" then
    scene:checkpoint(file)
    scene:step(10)
    full(file .. ".tmp")
    local ok, err = pcall(scene.checkpoint, scene, file)
    if ok then error("the checkpoint onto /dev/full succeeded") end
    if not tostring(err):find("No space left on device", 1, true) then error("unexpected error: " .. tostring(err)) end
    if exists(file .. ".tmp") then error(file .. ".tmp was left behind") end
    local kept = grainlab.restore(file)
    if kept:steps() ~= 0 then error("the previous checkpoint was replaced: it holds step " .. kept:steps()) end
    print("disk_full checkpoint: ok: " .. tostring(err))
elseif p.mode == "autosave" then
    scene:autosave{file = file, every = 5}
    full(file .. ".tmp")
    scene:step(10)
elseif p.mode == "history" then
    full(file)
    scene:history{file = file, every = 1}
    scene:step(200)
    scene:close()
end

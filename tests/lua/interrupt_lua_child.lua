-- Lua code that never returns, in one of several places, with a history (for
-- interrupt_lua.lua). Prints "ready <pid>" when the endless part starts.
local p = grainlab.params{dir = ".", where = "top"}
local pid = assert(io.open("/proc/self/stat")):read("l"):match("^(%d+)")
local scene = grainlab.scene{gravity = {0, -9.81}}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.02}
scene:fill{region = {0, 0, 0.02, 0.02}, count = 50, radius = {0.75e-3, 1e-3}}
local function forever()
    print("ready " .. pid)
    io.stdout:flush()
    local n = 0
    while true do n = n + 1 end
end
local columns = {}
if p.where == "column" then
    columns.late = function()
        if scene:steps() >= 50 then forever() end
        return 0
    end
end
scene:history{file = p.dir .. "/history-" .. p.where .. ".h5", every = 10, columns = columns}
if p.where == "top" then
    scene:step(50)
    forever()
elseif p.where == "callback" then
    scene:every(50, forever)
    scene:step(1000)
elseif p.where == "until" then
    scene:run{["until"] = forever, check_every = 50}
elseif p.where == "column" then
    scene:step(1000)
elseif p.where == "pcall" then
    -- A script that catches errors does not catch the interrupt.
    scene:step(50)
    while true do pcall(forever) end
elseif p.where == "fill" then
    print("ready " .. pid)
    io.stdout:flush()
    scene:fill{region = {0, 0, 1e6, 1e6}, count = 20000000, radius = 1e-3}
    print("the fill ended")
end

-- A checkpoint that cannot be renamed into place leaves no temporary file; a
-- truncated checkpoint (a copy cut short, a .tmp of a full disk) is refused
-- with "truncated", naming the file.
local check = require("check")
local p = grainlab.params{dir = "."}
local dir = p.dir .. "/checkpoint-faults"
os.execute(string.format("rm -rf %q && mkdir -p %q", dir, dir))
local function exists(path)
    local h = io.open(path, "r")
    if h then h:close() end
    return h ~= nil
end
local scene = grainlab.scene{gravity = {0, -9.81}}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.02}
scene:fill{region = {0, 0, 0.02, 0.02}, count = 50, radius = {0.75e-3, 1e-3}}
scene:step(10)

-- The rename fails: a folder is in the way.
local blocked = dir .. "/blocked.h5"
os.execute(string.format("mkdir -p %q/inside", blocked))
check.fails(function() scene:checkpoint(blocked) end, "cannot rename a temporary file onto '" .. blocked .. "'",
            "rename onto a folder")
if exists(blocked .. ".tmp") then error(blocked .. ".tmp was left behind") end

-- Truncated copies of a good checkpoint.
local good = dir .. "/good.h5"
scene:checkpoint(good)
local bytes = assert(io.open(good, "rb")):read("a")
for _, keep in ipairs{0, 100, #bytes // 2, #bytes - 1} do
    local cut = dir .. "/cut.h5.tmp"
    local f = assert(io.open(cut, "wb"))
    f:write(bytes:sub(1, keep))
    f:close()
    check.fails(function() grainlab.restore(cut) end, "checkpoint '" .. cut .. "': truncated",
                string.format("checkpoint cut to %d of %d bytes", keep, #bytes))
end
if grainlab.restore(good):steps() ~= 10 then error("the good checkpoint does not hold step 10") end
print("checkpoint_faults: all passed")

-- Reading an HDF5 file back in the Lua tests, through h5dump (full precision).
--   local h5 = require("h5read")
--   h5.column(file, "q")          -> {values of /history/q}
--   h5.attribute(file, "q_max")   -> a number or a string (a root attribute)
local h5 = {}

function h5.column(file, name)
    -- -A 0: the data alone (the column's units and description would follow it).
    local cmd = string.format("h5dump -A 0 -m %%.17g -d /history/%s %q 2>&1", name, file)
    local dump = assert(io.popen(cmd)):read("a")
    local values = {}
    for line in (dump:match("DATA%s*{(.*)}") or ""):gmatch("%(%d+%):%s*([^\n]+)") do
        for x in line:gmatch("[-%d%.eE+]+") do values[#values + 1] = tonumber(x) end
    end
    if #values == 0 then error("no values in " .. cmd .. ":\n" .. dump, 2) end
    return values
end

function h5.attribute(file, name)
    local dump = assert(io.popen(string.format("h5dump -m %%.17g -a /%s %q 2>&1", name, file))):read("a")
    local text = dump:match('%(0%):%s*"([^"]*)"')
    if text then return text end
    local number = dump:match("%(0%):%s*([-%d%.eE+]+)")
    if not number then error("no attribute " .. name .. " in " .. file .. ":\n" .. dump, 2) end
    return tonumber(number)
end

return h5

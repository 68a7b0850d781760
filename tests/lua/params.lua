-- key=value arguments override declared parameters, keeping the default's type.
local p = grainlab.params{count = 10, name = "a", flag = false, want_count = 10, want_name = "a"}
assert(math.type(p.count) ~= nil, "count must stay a number")
if p.count ~= p.want_count then error("count " .. p.count .. " ~= " .. p.want_count) end
if p.name ~= p.want_name then error("name " .. p.name .. " ~= " .. p.want_name) end
print("params: ok", p.count, p.name, p.flag)

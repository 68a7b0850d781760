-- Option checking for protocol functions, as the bindings check theirs:
-- unknown keys, types, required fields, ranges and defaults, with errors at
-- the caller's file:line (the first stack frame outside scripts/grainlab/,
-- however deep inside the library the check runs).
--   local options = require("grainlab.options")
--   local o = options.check("sample.generate", opts, {
--       scene = {type = "scene", required = true},
--       porosity = {type = "number", required = true, check = options.open(0, 1)},
--       seed = {type = "integer", default = 1},
--       radius = {type = "range"},                 -- {lo, hi}, 0 < lo <= hi
--       mode = {type = "string", one_of = {"a", "b"}, default = "a"},
--   })
-- returns a new table: the caller's values, defaults filled in (the caller's
-- table is not changed). A failure raises, e.g.
--   "examples/x.lua:12: sample.generate: porosity must be a number in (0, 1), got '0.14' (a string)"
--   "examples/x.lua:12: sample.generate: unknown option 'radisu' (known: count, material, ...)"
-- Types: number, integer, string, boolean, table, function, range ({lo, hi}),
-- region ({x0, y0, x1, y1}), walls (a box: left, right, bottom, top), and
-- the grainlab handles scene, material, wall, servo, template, shear_cell. A field's
-- `check` is a predicate with a `must` text (options.open, options.above,
-- options.at_least build the common ones); `one_of` lists the allowed values.
-- options.fail(where, message) raises any other error at the caller.
local options = {}

local library = debug.getinfo(1, "S").source:match("^@(.*/)[^/]*$") or ""

-- The first Lua frame outside this library: "file:line: ", or "" if none.
function options.caller()
    for level = 2, 100 do
        local info = debug.getinfo(level, "Sl")
        if not info then return "" end
        local file = info.source:match("^@(.*)$")
        if info.what ~= "C" and file and file:sub(1, #library) ~= library and info.currentline > 0 then
            return info.short_src .. ":" .. info.currentline .. ": "
        end
    end
    return ""
end

function options.fail(where, message)
    error(options.caller() .. where .. ": " .. message, 0)
end

local function describe(v)
    if type(v) == "string" then return string.format("'%s' (a string)", v) end
    if type(v) == "number" then return string.format("%.10g", v) end
    if type(v) == "userdata" then
        local mt = getmetatable(v)
        return string.format("a %s", type(mt) == "table" and mt.__name or "userdata")
    end
    if type(v) == "table" then
        local parts = {}
        for k = 1, math.min(#v, 6) do parts[k] = type(v[k]) == "number" and string.format("%.6g", v[k]) or type(v[k]) end
        return "{" .. table.concat(parts, ", ") .. (#v > 6 and ", ...}" or "}") .. " (a table)"
    end
    return tostring(v) .. " (a " .. type(v) .. ")"
end
options.describe = describe

local handles = {scene = "grainlab.Scene", material = "grainlab.Material", wall = "grainlab.Wall",
                 servo = "grainlab.Servo", template = "grainlab.ClumpTemplate",
                 shear_cell = "grainlab.ShearCell"}

local function handle_of(v, name)
    local mt = type(v) == "userdata" and getmetatable(v)
    return type(mt) == "table" and mt.__name == name
end

local function finite(x) return type(x) == "number" and x == x and x ~= math.huge and x ~= -math.huge end

-- type name -> {test, noun}
local types = {
    number = {finite, "a number"},
    integer = {function(v) return math.type(v) == "integer" or (finite(v) and v == math.floor(v)) end,
               "an integer"},
    string = {function(v) return type(v) == "string" end, "a string"},
    boolean = {function(v) return type(v) == "boolean" end, "a boolean"},
    table = {function(v) return type(v) == "table" end, "a table"},
    ["function"] = {function(v) return type(v) == "function" end, "a function"},
    range = {function(v)
        return type(v) == "table" and finite(v[1]) and finite(v[2]) and v[1] > 0 and v[1] <= v[2]
    end, "a range {lo, hi} with 0 < lo <= hi"},
    region = {function(v)
        return type(v) == "table" and finite(v[1]) and finite(v[2]) and finite(v[3]) and finite(v[4])
               and v[3] > v[1] and v[4] > v[2]
    end, "a rectangle {x0, y0, x1, y1} with x1 > x0, y1 > y0"},
    walls = {function(v)
        if type(v) ~= "table" then return false end
        for _, k in ipairs{"left", "right", "bottom", "top"} do
            if not handle_of(v[k], handles.wall) then return false end
        end
        return true
    end, "a box of walls {left =, right =, bottom =, top =} (scene:box)"},
}
for name, mt in pairs(handles) do
    types[name] = {function(v) return handle_of(v, mt) end, "a " .. name .. " (" .. mt .. ")"}
end

-- Predicates with their text.
function options.open(lo, hi)
    return {function(v) return v > lo and v < hi end, string.format("in (%g, %g)", lo, hi)}
end
function options.above(lo) return {function(v) return v > lo end, string.format("> %g", lo)} end
function options.at_least(lo) return {function(v) return v >= lo end, string.format(">= %g", lo)} end
function options.closed(lo, hi)
    return {function(v) return v >= lo and v <= hi end, string.format("in [%g, %g]", lo, hi)}
end

local function sorted_keys(t)
    local keys = {}
    for k in pairs(t) do keys[#keys + 1] = tostring(k) end
    table.sort(keys)
    return keys
end

function options.check(where, opts, spec)
    if type(opts) ~= "table" then options.fail(where, "expects a table of options, got " .. describe(opts)) end
    for k in pairs(opts) do
        if spec[k] == nil then
            options.fail(where, string.format("unknown option '%s' (known: %s)", tostring(k),
                                              table.concat(sorted_keys(spec), ", ")))
        end
    end
    local out = {}
    for _, name in ipairs(sorted_keys(spec)) do   -- a fixed order: the same error every run
        local field = spec[name]
        local v = opts[name]
        if v == nil then
            if field.required then
                options.fail(where, string.format("missing required option '%s' (%s)", name, types[field.type][2]))
            end
            v = field.default
        else
            local t = types[field.type] or error("options.check: unknown type " .. tostring(field.type))
            local must = t[2]
            if field.check then must = must .. " " .. field.check[2] end
            if field.one_of then must = must .. ", one of '" .. table.concat(field.one_of, "', '") .. "'" end
            local ok = t[1](v)
            if ok and field.check then ok = field.check[1](v) end
            if ok and field.one_of then
                ok = false
                for _, allowed in ipairs(field.one_of) do ok = ok or v == allowed end
            end
            if not ok then options.fail(where, string.format("%s must be %s, got %s", name, must, describe(v))) end
        end
        out[name] = v
    end
    return out
end

return options

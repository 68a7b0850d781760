-- Every history a user gets says what made it and what its columns are:
-- examples/settle.lua, biaxial.lua and simple_shear.lua run small, and
-- `h5dump -A` of each history must show the provenance (root attributes)
-- and a units and a description attribute on every column. A results file
-- of its own written by grainlab.write_attributes gets the same provenance.
--   grainlab history_metadata.lua exe=GRAINLAB examples=DIR dir=OUT
local p = grainlab.params{exe = "", examples = "", dir = "out-history-metadata"}
if p.exe == "" or p.examples == "" then error("give exe= and examples=") end
os.execute(string.format("rm -rf %q && mkdir -p %q", p.dir, p.dir))

local function run(command)
    local pipe = assert(io.popen(command .. " 2>&1"))
    local text = pipe:read("a")
    if not pipe:close() then error("failed: " .. command .. "\n" .. text, 2) end
    return text
end

-- The root group's attribute block and each dataset's, from h5dump -A.
local function parse(dump)
    local first = dump:find('DATASET "', 1, true) or #dump + 1
    local datasets = {}
    for name, body in dump:gmatch('DATASET "([^"]+)"%s*(%b{})') do datasets[name] = body end
    return dump:sub(1, first - 1), datasets
end
local function attribute(block, name)
    local at = block:find('ATTRIBUTE "' .. name .. '" {', 1, true)
    if not at then return nil end
    local value = block:match("%(0%): ([^\n]*)", at)
    return value:match('^"(.*)"$') or tonumber(value)
end

local provenance = {"grainlab_version", "grainlab_commit", "script", "script_sha256", "started_at", "ended_at",
                    "wall_seconds"}
local function check_root(root, file, script, seed)
    for _, name in ipairs(provenance) do
        if attribute(root, name) == nil then error(file .. ": no root attribute " .. name .. "\n" .. root) end
    end
    if script and not attribute(root, "script"):find(script, 1, true) then
        error(file .. ": script is " .. attribute(root, "script") .. ", not " .. script)
    end
    if seed and attribute(root, "param.seed") ~= seed then
        error(file .. ": param.seed " .. tostring(attribute(root, "param.seed")) .. ", want " .. seed)
    end
end

local function check_history(file, script, must_have)
    local root, datasets = parse(run("h5dump -A " .. file))
    check_root(root, file, script, 1)
    local n = 0
    for name, body in pairs(datasets) do
        local units, description = attribute(body, "units"), attribute(body, "description")
        if type(units) ~= "string" or units == "" then error(file .. ": column " .. name .. " has no units") end
        if type(description) ~= "string" or #description < 5 then
            error(file .. ": column " .. name .. " has no description")
        end
        n = n + 1
    end
    for _, name in ipairs(must_have) do
        if not datasets[name] then error(file .. ": no column " .. name) end
    end
    print(string.format("ok: %s: provenance and %d columns, each with units and a description (%s: %s, '%s')", file,
                        n, must_have[#must_have], attribute(datasets[must_have[#must_have]], "units"),
                        attribute(datasets[must_have[#must_have]], "description")))
end

local ex = p.examples .. "/"
run(string.format("%q %q count=40 width=0.02 height=0.03 frames=2 seed=1 out=%q", p.exe, ex .. "settle.lua",
                  p.dir .. "/settle"))
check_history(p.dir .. "/settle/history.h5", "settle.lua", {"step", "time", "kinetic", "wall0_fx"})
run(string.format("%q %q count=120 inertial_number=1e-3 final_strain=0.005 frames=1 seed=1 out=%q", p.exe,
                  ex .. "biaxial.lua", p.dir .. "/biaxial"))
check_history(p.dir .. "/biaxial/history.h5", "biaxial.lua", {"step", "eps1", "porosity", "q"})
run(string.format("%q %q count=120 inertial_number=1e-3 final_gamma=0.005 ramp=0 frames=1 seed=1 out=%q", p.exe,
                  ex .. "simple_shear.lua", p.dir .. "/simple_shear"))
check_history(p.dir .. "/simple_shear/history.h5", "simple_shear.lua", {"step", "gamma", "sxy", "theta_sigma"})

-- A results file of its own: created, with this run's provenance.
local results = p.dir .. "/results.h5"
grainlab.write_attributes(results, {q_max = 2.5e6})
local root = parse(run("h5dump -A " .. results))
check_root(root, results, "history_metadata.lua")
if attribute(root, "q_max") ~= 2.5e6 then error(results .. ": q_max " .. tostring(attribute(root, "q_max"))) end
print("ok: a separate results file carries q_max and the run's provenance")
-- Written into a history, the history's own provenance stays (the example's script, not this one).
grainlab.write_attributes(p.dir .. "/settle/history.h5", {note = "checked"})
check_root(parse(run("h5dump -A " .. p.dir .. "/settle/history.h5")), "settle history", "settle.lua", 1)
print("ok: attributes written into a history keep the history's provenance")
print("history_metadata: ok")

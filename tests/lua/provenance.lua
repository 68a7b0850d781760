-- A history says what made it: grainlab's version and commit, the script and
-- its SHA-256 (against sha256sum), every parameter, start and end times and
-- the wall seconds (against the clock around the run), and per column its
-- units and description (built-in and a script's own); the step is an integer.
-- Read back with h5dump -A, as a user would.
local p = grainlab.params{dir = "out-provenance", seed = 3, label = "two words", flag = true}
local t0 = grainlab.clock()
local scene = grainlab.scene{gravity = {0, -9.81}}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.01, ymax = 0.01}
scene:fill{region = {0, 0, 0.01, 0.01}, count = 10, radius = {0.75e-3, 1e-3}, seed = p.seed}
os.execute("mkdir -p " .. p.dir)
local file = p.dir .. "/h.h5"
scene:history{file = file, every = 10, columns = {
    height = {value = function() return 0.01 end, units = "m", description = "bed height"},
    bare = function() return 1 end}}
scene:step(50)
scene:close()
local t1 = grainlab.clock()

local function run(command)
    local pipe = assert(io.popen(command))
    local text = pipe:read("a")
    pipe:close()
    return text
end
local dump = run("h5dump -A " .. file)

-- The value of attribute `name` in the block of h5dump text `text` (string or number).
local function attribute(text, name)
    local at = text:find('ATTRIBUTE "' .. name .. '" {', 1, true)
    if not at then error("attribute " .. name .. " missing in\n" .. text, 2) end
    local value = text:match("%(0%): ([^\n]*)", at)
    return value:match('^"(.*)"$') or tonumber(value)
end
local function expect(got, want, what)
    if got ~= want then error(string.format("%s: got %s, want %s", what, tostring(got), tostring(want)), 2) end
    print(string.format("ok: %s = %s", what, tostring(got)))
end

expect(attribute(dump, "grainlab_version"), grainlab.version, "grainlab_version")
local commit = attribute(dump, "grainlab_commit")
local hash = commit:match("^(%x+)$") or commit:match("^(%x+)%-dirty$")
assert(hash and #hash == 40, "grainlab_commit must be 40 hex digits (+ -dirty), got " .. commit)
local script = arg[0]
local source = script:match("^(.*)/tests/lua/[^/]*$") or "."
assert(os.execute("git -C " .. source .. " cat-file -e " .. hash .. " 2>/dev/null"),
       "grainlab_commit " .. hash .. " is not a commit of " .. source)
print("ok: grainlab_commit " .. commit .. " is a commit of the source tree")
expect(attribute(dump, "script"), run("realpath -s " .. script):gsub("\n$", ""), "script")
expect(attribute(dump, "script_sha256"), run("sha256sum " .. script):match("^(%x+)"), "script_sha256")
expect(attribute(dump, "param.seed"), 3, "param.seed")
expect(attribute(dump, "param.label"), "two words", "param.label")
expect(attribute(dump, "param.flag"), "true", "param.flag")
expect(attribute(dump, "param.dir"), p.dir, "param.dir")
local iso = "^%d%d%d%d%-%d%d%-%d%dT%d%d:%d%d:%d%dZ$"
assert(attribute(dump, "started_at"):match(iso), "started_at not ISO 8601 UTC")
assert(attribute(dump, "ended_at"):match(iso), "ended_at not ISO 8601 UTC")
assert(attribute(dump, "ended_at") >= attribute(dump, "started_at"), "ended before it started")
-- From the process start (before t0: the script's loading) to the close (before t1).
local wall = attribute(dump, "wall_seconds")
assert(wall >= 0 and wall <= t1 - t0 + 1.0, string.format("wall_seconds %g outside [0, %g]", wall, t1 - t0 + 1))
print(string.format("ok: wall_seconds %.3g s, the script's own clock saw %.3g s", wall, t1 - t0))

-- Per column (h5dump -A -d prints the dataset's attributes).
local function column(name) return run("h5dump -A -d /history/" .. name .. " " .. file) end
expect(attribute(column("time"), "units"), "s", "time units")
expect(attribute(column("wall0_fx"), "units"), "N", "wall0_fx units")
expect(attribute(column("height"), "units"), "m", "script column units")
expect(attribute(column("height"), "description"), "bed height", "script column description")
assert(#attribute(column("kinetic"), "description") > 10, "kinetic has no description")
assert(not column("bare"):find("ATTRIBUTE", 1, true), "a bare function column has no units to write")
local step = column("step")
assert(step:find("H5T_STD_I64LE", 1, true), "step is not stored as int64:\n" .. step)
print("ok: step stored as H5T_STD_I64LE")
print("provenance: ok")

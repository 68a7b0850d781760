-- A seeded random driver of the whole Lua API: thousands of calls, valid and
-- invalid, each under pcall. Bad input must come back as a Lua error; a crash,
-- a hang or a sanitizer report is the failure this test looks for. It also
-- checks a few promises of the API as it goes (stepping from a callback is
-- refused, a removed disk's handle raises "was removed", ...) and fails at the
-- end, listing them, if one was broken.
--
--   grainlab tests/fuzz/fuzz_api.lua seed=1 calls=3000 dir=/tmp/fuzz
--
-- `dir` receives the VTK frames, HDF5 histories and checkpoints; run it from
-- a scratch directory too, since calls with default paths ("out",
-- "history.h5", "checkpoint.h5") write into the working directory.
-- verbose=true prints the actions taken, show_errors=true every distinct
-- error message, trace=true each action on stderr (and a Lua traceback when
-- one takes more than 3 s: how to find where a new crash or hang starts).
--
-- What keeps thousands of calls fast: at most 6 scenes and 50 bodies per
-- scene, steps in batches of at most 20, runs without a step limit only with
-- an `until` that says stop after a few checks, and a cap on the outputs that
-- can really be written (the others go to paths that cannot be).
local p = grainlab.params{seed = 1, calls = 3000, dir = "fuzz-out", verbose = false, trace = false, show_errors = false}
local seed = math.tointeger(p.seed) or error("fuzz: seed must be an integer")
local budget = math.tointeger(p.calls) or error("fuzz: calls must be an integer")
local dir = p.dir

-- ---------------------------------------------------------------------------
-- Random numbers: our own 64-bit LCG (Knuth's MMIX multiplier); Lua integer
-- arithmetic wraps around, and >> is a logical shift.
local lcg = seed * 0x9E3779B97F4A7C15 + 0x2545F4914F6CDD1D
local function bits31()
    lcg = lcg * 6364136223846793005 + 1442695040888963407
    return (lcg >> 33) & 0x7fffffff
end
local function rand(n) return bits31() % n + 1 end        -- 1..n
local function chance(n) return bits31() % n == 0 end     -- probability 1/n
local function uniform(a, b) return a + (b - a) * (bits31() / 0x80000000) end
local function pick(t) if #t == 0 then return nil end return t[rand(#t)] end
for _ = 1, 10 do bits31() end

-- ---------------------------------------------------------------------------
-- Book-keeping: every API call goes through call().
local stats = {calls = 0, errors = 0, actions = 0}
local per_action = {}
local odd = {}          -- error texts that look like a leaked C++ exception
local odd_order = {}
local violations = {}
local function violation(text)
    if #violations < 50 then violations[#violations + 1] = text end
end
local SUSPICIOUS = {"std::", "vector::", "_M_", "basic_string", "bad_alloc", "unreachable", "length_error",
                    "out_of_range", "max_size"}
local seen_errors = {}
local function note_error(e)
    if type(e) ~= "string" then return end
    if p.show_errors then
        local text = e:gsub("^[^:]*:%d+: ", ""):gsub("%-?%d[%d%.e+-]*", "N"):sub(1, 120)
        if not seen_errors[text] then
            seen_errors[text] = true
            print("error: " .. text)
        end
    end
    for _, s in ipairs(SUSPICIOUS) do
        if e:find(s, 1, true) then
            local key = e:sub(1, 200)
            if not odd[key] then odd_order[#odd_order + 1] = key end
            if p.trace then io.stderr:write(debug.traceback("odd error: " .. key, 3), "\n") end
            odd[key] = (odd[key] or 0) + 1
            return
        end
    end
end
local function call(f, ...)
    stats.calls = stats.calls + 1
    local r = table.pack(pcall(f, ...))
    if not r[1] then
        stats.errors = stats.errors + 1
        note_error(r[2])
    end
    return table.unpack(r, 1, r.n)
end

-- ---------------------------------------------------------------------------
-- What the fuzzer holds: scenes, each with the handles made in it.
local scenes = {}
local MAX_SCENES, MAX_BODIES = 6, 50
local function add(list, v, max)
    if #list >= max then table.remove(list, rand(#list)) end
    list[#list + 1] = v
end
local function add_scene(s)
    local r = {s = s, mats = {}, disks = {}, walls = {}, tmpls = {}, clumps = {}, servos = {}, removed = {},
               tokens = {}, vtk = 0, hist = 0, cbs = 0, autosave = 0}
    add(scenes, r, MAX_SCENES)
    return r
end
local function rec() return #scenes > 0 and pick(scenes) or nil end
local KINDS = {"mats", "disks", "walls", "tmpls", "clumps", "servos", "removed"}
local function any_handle()
    local r = rec()
    if not r then return nil end
    local l = r[pick(KINDS)]
    if #l == 0 then return r.s end
    return pick(l)
end
-- Mostly a handle of this scene, sometimes another scene's, nil or junk.
local junk
local function from(r, kind)
    local k = rand(12)
    if k <= 8 then return #r[kind] > 0 and pick(r[kind]) or nil end
    if k == 9 then return nil end
    if k == 10 then
        local o = rec()
        return o and #o[kind] > 0 and pick(o[kind]) or nil
    end
    return junk()
end

-- ---------------------------------------------------------------------------
-- Junk: every type Lua has, awkward numbers, and "tricky" tables whose
-- __index answers any key (so they pass as option tables) and may call back
-- into the API while a C function is reading its options.
local NAN, INF, MAXD = 0 / 0, 1 / 0, 1.7976931348623157e308
local depth = 0          -- nesting of actions run from callbacks and metamethods
local nested             -- forward: run a random action from inside a call
local tricky
local SMALL_KEYS = {steps = true, count = true, check_every = true, hold = true}
local function safe_small()
    local k = rand(6)
    if k == 1 then return -1 elseif k == 2 then return 1.5 elseif k == 3 then return "x" end
    return rand(10)
end
local JUNK = {
    function() return nil end, function() return true end, function() return false end,
    function() return 0 end, function() return -1 end, function() return 1 end, function() return 0.5 end,
    function() return -0.0 end, function() return 1e300 end, function() return -MAXD end,
    function() return MAXD end, function() return 1e-320 end, function() return math.maxinteger end,
    function() return math.mininteger end, function() return NAN end, function() return INF end,
    function() return -INF end, function() return 2 ^ 53 end, function() return 2 ^ 32 + 1 end,
    function() return 3 end, function() return 1e-3 end,
    function() return "" end, function() return "x" end, function() return "12" end, function() return "0x10" end,
    function() return string.rep("z", 300) end,
    function() return {} end, function() return {1, 2} end, function() return {x = 1e-3, y = 2e-3} end,
    function() return {junk = 1} end, function() return {NAN, INF} end, function() return {[1.5] = 1, [true] = 2} end,
    function() return {1e-3, "a"} end,
    function() return function() end end, function() return function() error("junk boom") end end,
    function() return function() error({}) end end, function() return function() return 1 end end,
    function() return any_handle() end, function() return any_handle() end, function() return any_handle() end,
    function() return (rec() or {}).s end,
    function() return coroutine.create(function() end) end,
    function() return io.stdout end,
    function() return grainlab end,
    function() return tricky() end, function() return tricky() end,
    function() return setmetatable({}, {__index = function() error("index boom") end}) end,
}
junk = function() return pick(JUNK)() end
tricky = function()
    return setmetatable({}, {
        __index = function(_, key)
            if depth < 2 and chance(4) then nested() end
            if SMALL_KEYS[key] then return safe_small() end
            if chance(3) then return junk() end
            return uniform(5e-4, 3e-3)
        end,
        __len = function() return rand(5) - 1 end,
    })
end
-- A number in [a, b], or now and then anything at all.
local function num(a, b)
    if chance(12) then return junk() end
    return uniform(a, b)
end
local function vec(a)
    if chance(15) then return junk() end
    if chance(4) then return {x = uniform(-a, a), y = uniform(-a, a)} end
    return {uniform(-a, a), uniform(-a, a)}
end
-- Damage an option table: a junk value, a missing key, an unknown key, or
-- the whole table replaced.
local function mutate(o, keys)
    if chance(6) then o[pick(keys)] = junk() end
    if chance(20) then o[pick(keys)] = nil end
    if chance(20) then o[pick{"bogus", "radious", 1, 2.5}] = true end
    if chance(40) then return tricky() end
    if chance(60) then return junk() end
    return o
end

-- ---------------------------------------------------------------------------
-- The method tables of every userdata type, taken from a scratch scene.
local METHODS, ALL_METHODS, SCENE_MT = {}, {}, nil
do
    local s = grainlab.scene{}
    SCENE_MT = getmetatable(s)
    local m = s:material{}
    local d = s:disk{x = 0, y = 0, radius = 1e-3}
    local w = s:wall{from = {-1, -1}, to = {1, -1}}
    local t = s:clump_template{delta = 1.1}
    local c = s:clump{template = t, x = 0.1, y = 0, radius = 1e-3}
    local sv = s:servo{walls = {w}, stress = 1}
    for name, h in pairs{scene = s, material = m, disk = d, wall = w, template = t, clump = c, servo = sv} do
        METHODS[name] = {}
        for k in pairs(getmetatable(h).__index) do METHODS[name][#METHODS[name] + 1] = k end
        table.sort(METHODS[name])   -- pairs() order is not reproducible
    end
    for _, type_name in ipairs{"scene", "material", "disk", "wall", "template", "clump", "servo"} do
        local h = ({scene = s, material = m, disk = d, wall = w, template = t, clump = c, servo = sv})[type_name]
        for _, k in ipairs(METHODS[type_name]) do
            ALL_METHODS[#ALL_METHODS + 1] = {type = type_name, name = k, fn = getmetatable(h).__index[k]}
        end
    end
end

-- Output paths: good ones under `dir`, and some that cannot be written.
grainlab.scene{}:vtk{dir = dir, name = "marker", every = 1}   -- creates dir and dir/marker.pvd (a file)
local function bad_dir()
    return pick{"/proc/grainlab-fuzz/vtk", dir .. "/marker.pvd/sub", "/dev/null/x", "", string.rep("d", 300)}
end
local function bad_file()
    return pick{"/proc/grainlab-fuzz/h.h5", dir .. "/marker.pvd/h.h5", "/dev/null/h.h5", "", dir,
                dir .. "/" .. string.rep("f", 300) .. ".h5"}
end

-- ---------------------------------------------------------------------------
-- Callbacks (scene:every, run's until and progress, history columns). `running`
-- says whether the scene is known to be inside run() when it is called.
local function make_callback(r, what, running)
    local k = rand(12)
    if k == 1 then
        return function() end
    elseif k == 2 then
        return function() error("callback boom") end
    elseif k == 3 then
        return function()
            local ok = call(r.s.step, r.s, 1)
            if ok then violation(what .. ": scene:step from inside a callback was not refused") end
            return 1
        end
    elseif k == 4 then
        return function()
            local ok = call(r.s.run, r.s, {steps = 1})
            if ok then violation(what .. ": scene:run from inside a callback was not refused") end
            return 2
        end
    elseif k == 5 then
        return function()
            local d = r.disks[1]
            if d and running then
                local ok = call(d.remove, d)
                if ok then violation(what .. ": disk:remove while running was not refused") end
            end
            return 3
        end
    elseif k == 6 then
        return function()
            if depth < 2 then nested() end
            return 4
        end
    elseif k == 7 then
        return function() call(r.s.close, r.s) return 5 end
    elseif k == 8 then
        return function() coroutine.yield() end
    elseif k == 9 then
        return function()
            collectgarbage("step")
            local token = pick(r.tokens)
            if token and running then
                local ok = call(r.s.cancel, r.s, token)
                if ok then violation(what .. ": scene:cancel while running was not refused") end
            end
            return 6
        end
    elseif k == 10 then
        return function()
            -- outputs from inside a callback (refused in a history column); a
            -- scene gets only a few that can be written, or runs slow down
            local good = r.vtk < 2
            if call(r.s.vtk, r.s, {dir = good and dir .. "/vtk-cb" or bad_dir(), every = 1000}) then
                r.vtk = r.vtk + 1
            end
            good = r.hist < 3
            if call(r.s.history, r.s, {file = good and dir .. "/cb" .. rand(3) .. ".h5" or bad_file(), every = 1000}) then
                r.hist = r.hist + 1
            end
            return 7
        end
    else
        return function() return junk(), junk() end
    end
end
local function make_column(r)
    if chance(2) then return function() return 1.5 end end
    return make_callback(r, "history column", false)
end

-- ---------------------------------------------------------------------------
-- Actions. Each makes one or a few API calls.
local A = {}

function A.scene()
    local o
    if chance(15) then
        o = junk()
    else
        o = {}
        if chance(2) then o.gravity = chance(8) and junk() or {uniform(-1, 1), uniform(-10, 0)} end
        if chance(3) then o.local_damping = chance(8) and junk() or uniform(0, 0.9) end
        if chance(4) then o.dt = chance(8) and junk() or (chance(2) and 0 or uniform(1e-7, 1e-5)) end
        if chance(4) then o.dt_safety = chance(8) and junk() or uniform(0.1, 1) end
        if chance(4) then o.skin = chance(8) and junk() or uniform(-1, 1e-3) end
        if chance(3) then o.track_energy = chance(8) and junk() or chance(2) end
        if chance(5) then o.domain = chance(4) and junk() or {-0.2, -0.2, 0.2, 0.2} end
        if chance(15) then o[pick{"gravty", "bogus", 1, true}] = 1 end
        if chance(40) then o = tricky() end
    end
    local ok, s = call(grainlab.scene, o)
    if ok and type(s) == "userdata" then
        local r = add_scene(s)
        if not chance(5) then
            local okm, m = call(s.material, s, {})
            if okm then add(r.mats, m, 8) end
        end
    end
end

local function material_opts(with_name)
    if chance(15) then return junk() end
    local o = {}
    local function f(k, a, b) if chance(2) then o[k] = num(a, b) end end
    f("density", 500, 5000); f("kn", 1e5, 1e8); f("ks", 0, 1e8); f("friction", 0, 1)
    f("damping_ratio", 0, 0.9); f("rolling_friction", 0, 0.3); f("rolling_stiffness", 0, 1e3)
    if with_name and chance(10) then o.name = chance(3) and junk() or "m" .. rand(100) end
    if chance(20) then o.bogus = 1 end
    if chance(40) then o = tricky() end
    return o
end

function A.material(r)
    local ok, m = call(r.s.material, r.s, material_opts(true))
    if ok then add(r.mats, m, 8) end
end

local function room(r)
    local ok, n = call(r.s.count, r.s)
    return ok and math.type(n) == "integer" and MAX_BODIES - n or 0
end
local function fix_opts()
    if chance(6) then return junk() end
    return {x = chance(2), y = chance(2), rotation = chance(3)}
end

function A.disk(r)
    if room(r) <= 0 then return end
    local o = {x = uniform(-0.02, 0.02), y = uniform(-0.02, 0.02), radius = uniform(5e-4, 2e-3)}
    if chance(3) then o.vx, o.vy = num(-0.1, 0.1), num(-0.1, 0.1) end
    if chance(4) then o.omega = num(-10, 10) end
    o.material = from(r, "mats")
    if chance(5) then o.fix = fix_opts() end
    o = mutate(o, {"x", "y", "radius", "vx", "vy", "omega", "material", "fix"})
    local ok, d = call(r.s.disk, r.s, o)
    if ok then add(r.disks, d, 40) end
end

function A.wall(r)
    local o = {from = vec(0.03), to = vec(0.03), material = from(r, "mats")}
    if chance(4) then o.velocity = vec(0.05) end
    if chance(5) then o.omega = num(-1, 1) end
    if chance(5) then o.pivot = vec(0.03) end
    o = mutate(o, {"from", "to", "velocity", "omega", "pivot", "material"})
    local ok, w = call(r.s.wall, r.s, o)
    if ok then add(r.walls, w, 16) end
end

function A.box(r)
    local x0, y0 = uniform(-0.03, 0.03), uniform(-0.03, 0.03)
    local o = {xmin = x0, ymin = y0, xmax = x0 + uniform(-0.01, 0.06), ymax = y0 + uniform(-0.01, 0.06),
               material = from(r, "mats")}
    if chance(4) then o[pick{"bottom_material", "right_material", "top_material", "left_material"}] = from(r, "mats") end
    if chance(4) then o.extend = num(-0.1, 0.2) end
    o = mutate(o, {"xmin", "ymin", "xmax", "ymax", "material", "extend", "top_material"})
    local ok, b = call(r.s.box, r.s, o)
    if ok and type(b) == "table" then
        for _, side in ipairs{"left", "right", "bottom", "top"} do add(r.walls, b[side], 16) end
    end
end

function A.template(r)
    local o
    if chance(2) then
        o = {delta = num(0, 2.2)}
    else
        local members = {}
        for k = 1, rand(5) - (chance(10) and 1 or 0) do
            members[k] = {x = uniform(-1, 1), y = uniform(-1, 1), radius = uniform(0.2, 1)}
            if chance(10) then members[k] = mutate(members[k], {"x", "y", "radius"}) end
        end
        if chance(10) and members[1] then members[#members + 1] = members[1] end   -- a member twice
        o = {members = chance(15) and junk() or members}
    end
    if chance(8) then o.name = chance(3) and junk() or "t" end
    if chance(20) then o.bogus = true end
    if chance(25) then o = junk() end
    local ok, t = call(r.s.clump_template, r.s, o)
    if ok then add(r.tmpls, t, 6) end
end

function A.clump(r)
    if room(r) <= 0 then return end
    local o = {template = from(r, "tmpls"), x = uniform(-0.02, 0.02), y = uniform(-0.02, 0.02),
               radius = uniform(5e-4, 2e-3), material = from(r, "mats")}
    if chance(2) then o.angle = num(-4, 4) end
    if chance(3) then o.vx, o.vy, o.omega = num(-0.1, 0.1), num(-0.1, 0.1), num(-5, 5) end
    if chance(6) then o.fix = fix_opts() end
    o = mutate(o, {"template", "x", "y", "radius", "angle", "vx", "material", "fix"})
    local ok, c = call(r.s.clump, r.s, o)
    if ok then add(r.clumps, c, 30) end
end

function A.fill(r)
    local space = room(r)
    if space <= 0 then return end
    local rmax = uniform(5e-4, 1.5e-3)
    local rmin = rmax * uniform(0.5, 1)
    local count = rand(math.min(space, 20))
    local w = rmax * 2 * math.sqrt(count) * uniform(2, 4)     -- roomy
    if chance(10) then w = rmax * uniform(2.1, 6) end           -- crowded: fails after its attempts
    local x0, y0 = uniform(-0.02, 0.02), uniform(-0.02, 0.02)
    local o = {region = {x0, y0, x0 + w, y0 + w}, count = count, radius = chance(5) and rmax or {rmin, rmax},
               material = from(r, "mats")}
    if chance(3) then o.seed = chance(6) and junk() or rand(1000) end
    if chance(3) then o.template = from(r, "tmpls") end
    if chance(25) then   -- absurd counts into a small region
        o.count = pick{2 ^ 40, math.maxinteger, 2 ^ 31, 1e9}
        o.region = {x0, y0, x0 + rmax * 5, y0 + rmax * 5}
    end
    if chance(15) then o.region = pick{{x0, y0, x0 + w}, {x0, y0, NAN, w}, {x0, y0, INF, INF}, {-INF, y0, INF, w},
                                       {"a", 1, 2, 3}, {x0 + w, y0, x0, y0 + w}} end
    o = mutate(o, {"region", "count", "radius", "seed", "material", "template"})
    call(r.s.fill, r.s, o)
end

function A.servo(r)
    local walls = {}
    for k = 1, rand(3) do walls[k] = from(r, "walls") end
    local o = {walls = chance(12) and junk() or walls, stress = num(-1e5, 1e6)}
    if chance(2) then o.alpha = num(0, 2.5) end
    if chance(3) then o.max_speed = num(-0.1, 1) end
    if chance(4) then o.tolerance = num(-1e-3, 1e-2) end
    if chance(4) then o.hold = chance(4) and junk() or rand(200) - 2 end
    if chance(3) then o.span = chance(6) and junk() or {from(r, "walls"), from(r, "walls")} end
    o = mutate(o, {"walls", "stress", "alpha", "max_speed", "tolerance", "hold", "span"})
    local ok, sv = call(r.s.servo, r.s, o)
    if ok then add(r.servos, sv, 6) end
end

function A.step(r)
    local n
    local k = rand(10)
    if k <= 7 then n = rand(20) elseif k == 8 then n = 0 elseif k == 9 then n = nil
    else n = pick{-1, 1.5, "3", "x", NAN, {}, true, -math.maxinteger} end
    call(r.s.step, r.s, n)
end

function A.run(r)
    local o = {steps = rand(20)}
    local bounded = true
    if chance(3) then
        -- until stops the run after a few checks, so the step limit may be absent or huge
        local limit, seen = rand(4), 0
        local inner = chance(3) and make_callback(r, "until", true) or nil
        o["until"] = function()
            seen = seen + 1
            if inner then inner() end
            return seen >= limit
        end
        o.check_every = rand(5)
        if chance(2) then
            local k = rand(3)
            o.steps = k == 1 and 10 ^ 6 or k == 2 and math.maxinteger or nil
            bounded = false
        end
    end
    if chance(4) then
        local inner = make_callback(r, "progress", true)
        o.progress = chance(6) and junk() or function() inner() return 0.5, "fuzz" end
    end
    if bounded then
        -- never steps = 0 here: with an until that never says stop, that run is endless by design
        if chance(5) then o.check_every = chance(2) and junk() or rand(10) end
        if chance(8) then o.steps = pick{-1, 1.5, "x", false, -math.maxinteger} end
        if chance(8) then o["until"] = junk() end
        if chance(15) then o.bogus = 1 end
        if chance(30) then o = tricky() end
    end
    if chance(15) then o = pick{5, "x", true, {}} end
    if p.trace and type(o) == "table" then
        local okm, mt = pcall(getmetatable, o)
        io.stderr:write(string.format("run: steps %s check_every %s until %s progress %s tricky %s\n",
            tostring(rawget(o, "steps")), tostring(rawget(o, "check_every")), tostring(rawget(o, "until")),
            tostring(rawget(o, "progress")), tostring(okm and mt ~= nil)))
    end
    call(r.s.run, r.s, o)
end

function A.every(r)
    if r.cbs >= 4 then return end
    local n = chance(8) and junk() or rand(10)
    local f = chance(10) and junk() or make_callback(r, "every", true)
    local ok, token = call(r.s.every, r.s, n, f)
    if ok then
        r.cbs = r.cbs + 1
        add(r.tokens, token, 8)
    end
end

function A.vtk(r)
    local o = {every = chance(8) and junk() or pick{5, 10, 20, 50}}
    if r.vtk < 1 and chance(2) then o.dir = dir .. "/vtk" .. rand(4) else o.dir = bad_dir() end
    if chance(2) then o.name = chance(4) and pick{"", "a/b", "x", junk()} or "f" .. rand(3) end
    o = mutate(o, {"dir", "name", "every"})
    if call(r.s.vtk, r.s, o) then r.vtk = r.vtk + 1 end
end

function A.history(r)
    local o = {every = chance(8) and junk() or rand(10)}
    if r.hist < 2 and chance(2) then o.file = dir .. "/h" .. rand(6) .. ".h5" else o.file = bad_file() end
    if chance(2) then
        local cols = {}
        for k = 1, rand(3) do cols["c" .. k] = make_column(r) end
        if chance(10) then cols.step = function() return 1 end end   -- a built-in name
        if chance(10) then cols[1] = function() return 1 end end     -- not a name
        if chance(10) then cols.bad = 5 end                          -- not a function
        if chance(10) then cols["a/b"] = function() return 1 end end -- not an HDF5 name
        o.columns = chance(10) and junk() or cols
    end
    o = mutate(o, {"file", "every", "columns"})
    if call(r.s.history, r.s, o) then r.hist = r.hist + 1 end
end

local function load_opts()
    if chance(8) then return junk() end
    local o = {}
    if chance(2) then o.fx = num(-1, 1) end
    if chance(2) then o.fy = num(-1, 1) end
    if chance(2) then o.torque = num(-1e-3, 1e-3) end
    if chance(20) then o.bogus = 0 end
    return o
end

-- The methods of each handle type, called on a handle of that type with
-- plausible (or not) arguments.
function A.disk_method(r)
    local d = pick(r.disks)
    if not d then return A.disk(r) end
    local m = pick(METHODS.disk)
    if m == "set_velocity" then call(d.set_velocity, d, num(-0.1, 0.1), num(-0.1, 0.1))
    elseif m == "set_omega" then call(d.set_omega, d, num(-10, 10))
    elseif m == "set_position" then call(d.set_position, d, num(-0.03, 0.03), num(-0.03, 0.03))
    elseif m == "fix" then call(d.fix, d, fix_opts())
    elseif m == "apply" then call(d.apply, d, load_opts())
    elseif m == "remove" then call(tostring, d)
    else call(d[m], d, chance(5) and junk() or nil) end
end

function A.wall_method(r)
    local w = pick(r.walls)
    if not w then return A.wall(r) end
    local m = pick(METHODS.wall)
    if m == "set_velocity" then call(w.set_velocity, w, num(-0.05, 0.05), num(-0.05, 0.05))
    elseif m == "set_omega" then call(w.set_omega, w, num(-1, 1), chance(2) and vec(0.03) or nil)
    else call(w[m], w) end
    if chance(4) then call(tostring, w) end
end

function A.clump_method(r)
    local c = pick(r.clumps)
    if not c then return A.clump(r) end
    local m = pick(METHODS.clump)
    if m == "set_velocity" then call(c.set_velocity, c, num(-0.1, 0.1), num(-0.1, 0.1), chance(2) and num(-5, 5) or nil)
    elseif m == "apply" then call(c.apply, c, load_opts())
    else call(c[m], c) end
    if chance(4) then call(tostring, c) end
end

function A.other_method(r)
    local k = rand(3)
    if k == 1 then
        local t = pick(r.tmpls)
        if t then call(t.properties, t) end
    elseif k == 2 then
        local sv = pick(r.servos)
        if not sv then return end
        local m = pick(METHODS.servo)
        if m == "set_stress" then call(sv.set_stress, sv, num(-1e5, 1e6))
        elseif m == "enable" then call(sv.enable, sv, chance(5) and junk() or chance(2))
        else call(sv[m], sv) end
    else
        local m = pick(r.mats)
        if not m then return end
        local name = pick(METHODS.material)
        if name == "set" then call(m.set, m, material_opts(false)) else call(m[name], m) end
    end
end

function A.remove(r)
    if #r.disks == 0 then return end
    local k = rand(#r.disks)
    local d = r.disks[k]
    local ok = call(d.remove, d)
    if ok then
        table.remove(r.disks, k)
        add(r.removed, d, 20)
        local okp, e = call(d.position, d)
        if okp or not tostring(e):find("was removed", 1, true) then
            violation("removed disk: position() gave " .. tostring(e))
        end
        local oke, exists = call(d.exists, d)
        if not oke or exists ~= false then violation("removed disk: exists() gave " .. tostring(exists)) end
    end
end

local STALE_OK = {id = true, exists = true}
function A.stale(r)
    local d = pick(r.removed)
    if not d then return A.remove(r) end
    local m = pick(METHODS.disk)
    local ok = call(d[m], d, num(-1, 1), num(-1, 1))
    if ok and not STALE_OK[m] then violation("removed disk accepted disk:" .. m .. "()") end
end

-- Any method of any type, on any value, with any arguments.
local NOT_GENERIC = {vtk = true, history = true, autosave = true}   -- outputs are capped in their actions
function A.wrong()
    local m = pick(ALL_METHODS)
    local self_ = chance(4) and junk() or any_handle()
    local args = {}
    for k = 1, rand(4) - 1 do args[k] = junk() end
    if m.type == "scene" and (m.name == "step" or m.name == "run") then
        args = {chance(2) and safe_small() or tricky()}
    end
    if m.type == "scene" and NOT_GENERIC[m.name] and getmetatable(self_) == SCENE_MT then
        self_ = junk()
    end
    call(m.fn, self_, args[1], args[2], args[3])
end

function A.globals()
    local k = rand(6)
    if k == 1 then
        call(grainlab.equivalent_rolling_friction, num(-0.5, 2.5))
    elseif k == 2 then
        local attrs = chance(3) and junk() or {a = num(0, 1), b = "text", [chance(4) and 1 or "c"] = 2}
        call(grainlab.write_attributes, pick{dir .. "/h1.h5", dir .. "/h2.h5", dir .. "/none.h5",
                                             dir .. "/marker.pvd", dir, junk()}, attrs)
    elseif k == 3 then
        call(grainlab.scene, junk())
    elseif k == 4 then
        call(grainlab.params, junk())
    elseif k == 5 then
        call(grainlab.write_attributes, junk(), junk())
    else
        call(grainlab.equivalent_rolling_friction, junk(), junk())
    end
end

function A.scale(r)
    call(r.s.scale_radii, r.s, chance(6) and junk() or uniform(0.8, 1.25))
end

function A.apply(r)
    local h = chance(2) and pick(r.disks) or pick(r.clumps)
    if h then call(h.apply, h, load_opts()) end
end

local QUERIES = {"state_hash", "count", "time", "steps", "dt", "critical_dt", "kinetic_energy", "energy",
                 "contact_count", "coordination", "profile", "solid_area", "unbalanced_force_ratio", "bodies",
                 "clumps"}
function A.query(r)
    local m = pick(QUERIES)
    call(r.s[m], r.s)
    if m == "state_hash" then
        local ok1, h1 = call(r.s.state_hash, r.s)
        local ok2, h2 = call(r.s.state_hash, r.s)
        if ok1 and ok2 and h1 ~= h2 then violation("state_hash changed without a step") end
    end
    if chance(4) then call(r.s.stress, r.s, num(1e-4, 1)) end
    if chance(4) then call(r.s.body, r.s, chance(4) and junk() or rand(60) - 2) end
end

function A.set(r)
    local o = {}
    if chance(2) then o.gravity = vec(10) end
    if chance(2) then o.local_damping = num(0, 1) end
    if chance(2) then o.track_energy = chance(8) and junk() or chance(2) end
    o = mutate(o, {"gravity", "local_damping", "track_energy"})
    call(r.s.set, r.s, o)
end

function A.close(r)
    call(r.s.close, r.s)
end

-- Objects whose finalizers use handles: Lua finalizes in the reverse order of
-- creation, so an object made before a scene is finalized after it.
local holders = {}
local function new_holder()
    local salt = rand(#ALL_METHODS)
    return setmetatable({handles = {}}, {__gc = function(o)
        for k, h in ipairs(o.handles) do
            local m = ALL_METHODS[(salt + 7 * k) % #ALL_METHODS + 1]
            pcall(m.fn, h)
            pcall(tostring, h)
        end
    end})
end
local sentinel = new_holder()   -- older than every scene: finalized last, at lua_close

function A.gc()
    local k = rand(6)
    if k == 1 then
        collectgarbage()
    elseif k == 2 then
        collectgarbage("step", 10)
    elseif k == 3 and #scenes > 1 then
        table.remove(scenes, rand(#scenes))   -- the scene and its handles become garbage
    elseif k == 4 then
        add(holders, new_holder(), 4)
    else
        local hold = chance(3) and sentinel or pick(holders)
        if hold and #hold.handles < 30 then
            hold.handles[#hold.handles + 1] = any_handle()
        end
        if chance(4) and #holders > 0 then table.remove(holders, rand(#holders)) end
    end
end

function A.coro(r)
    local k = rand(3)
    local co
    if k == 1 then
        co = coroutine.create(function() nested() end)
    elseif k == 2 then
        co = coroutine.create(function()
            call(r.s.run, r.s, {steps = 3, ["until"] = function() coroutine.yield() end, check_every = 1})
        end)
    else
        co = coroutine.create(function()
            call(r.s.disk, r.s, setmetatable({}, {__index = function() coroutine.yield() end}))
        end)
    end
    depth = depth + 1
    local ok, e = coroutine.resume(co)
    depth = depth - 1
    if not ok and not tostring(e):find("nested boom", 1, true) then
        violation("coroutine: fuzzer error " .. tostring(e))
    end
end

-- Checkpoints: written from scenes in any state, read back (or not: foreign,
-- truncated, missing files), restored scenes join the pool.
local CHECKPOINTS = {}
for k = 1, 4 do CHECKPOINTS[k] = dir .. "/cp" .. k .. ".h5" end
function A.checkpoint(r)
    local file = chance(5) and pick{bad_file(), junk()} or pick(CHECKPOINTS)
    local data = nil
    if chance(2) then data = chance(4) and junk() or {phase = "fuzz", n = rand(100), [chance(6) and 1 or "x"] = 2} end
    call(r.s.checkpoint, r.s, file, data)
    if chance(6) then   -- a truncated copy
        local f = io.open(pick(CHECKPOINTS), "rb")
        if f then
            local bytes = f:read("a")
            f:close()
            local out = io.open(dir .. "/truncated.h5", "wb")
            out:write(bytes:sub(1, rand(#bytes)))
            out:close()
        end
    end
end

function A.restore()
    local file = pick{CHECKPOINTS[1], CHECKPOINTS[2], CHECKPOINTS[3], dir .. "/truncated.h5", dir .. "/h1.h5",
                      dir .. "/marker.pvd", dir .. "/none.h5", dir, junk()}
    local ok, s, data = call(grainlab.restore, file)
    if ok and type(s) == "userdata" then
        stats.restored = (stats.restored or 0) + 1
        local r = add_scene(s)
        if type(data) ~= "table" then violation("restore: no data table") end
        local okm, m = call(s.material, s, {})
        if okm then add(r.mats, m, 8) end
        local okb, bodies = call(s.bodies, s)
        if okb then for _, d in ipairs(bodies) do add(r.disks, d, 40) end end
        local okw, walls = call(s.walls, s)
        if okw then for _, w in ipairs(walls) do add(r.walls, w, 16) end end
        local okc, clumps = call(s.clumps, s)
        if okc then for _, c in ipairs(clumps) do add(r.clumps, c, 30) end end
        local oks, servos = call(s.servos, s)
        if oks then for _, sv in ipairs(servos) do add(r.servos, sv, 6) end end
    end
end

function A.autosave(r)
    local o = {every = chance(8) and junk() or rand(20)}
    if r.autosave < 1 and chance(2) then o.file = pick(CHECKPOINTS) else o.file = bad_file() end
    o = mutate(o, {"file", "every"})
    if call(r.s.autosave, r.s, o) then r.autosave = r.autosave + 1 end
end

function A.cancel(r)
    local token = chance(5) and junk() or pick(r.tokens)
    if call(r.s.cancel, r.s, token) then r.cbs = r.cbs - 1 end
end

-- Handles handed out by the scene's own lists.
function A.lists(r)
    local kind = pick{"bodies", "walls", "clumps", "servos"}
    local ok, list = call(r.s[kind], r.s)
    if ok and type(list) == "table" and #list > 0 then
        local h = pick(list)
        local into = ({bodies = "disks", walls = "walls", clumps = "clumps", servos = "servos"})[kind]
        local found = false
        for _, x in ipairs(r[into]) do if rawequal(x, h) then found = true end end
        if not found then add(r[into], h, 40) end
    end
end

-- Weighted choice of the next action.
local WEIGHTS = {scene = 3, material = 4, disk = 8, wall = 4, box = 2, template = 3, clump = 5, fill = 4,
                 servo = 3, step = 10, run = 5, every = 3, vtk = 2, history = 2, disk_method = 8,
                 wall_method = 4, clump_method = 4, other_method = 4, remove = 3, stale = 3, wrong = 10,
                 globals = 2, scale = 2, apply = 3, query = 6, set = 2, close = 1, gc = 3, coro = 1,
                 checkpoint = 2, restore = 2, autosave = 1, cancel = 1, lists = 2}
local ORDER, TOTAL = {}, 0
for name in pairs(WEIGHTS) do ORDER[#ORDER + 1] = name end
table.sort(ORDER)
for _, name in ipairs(ORDER) do TOTAL = TOTAL + WEIGHTS[name] end

local function run_action()
    if #scenes == 0 then A.scene() end
    local x = rand(TOTAL)
    local name
    for _, n in ipairs(ORDER) do
        x = x - WEIGHTS[n]
        if x <= 0 then name = n break end
    end
    per_action[name] = (per_action[name] or 0) + 1
    if p.trace then io.stderr:write(string.format("[%d] %s depth %d\n", stats.calls, name, depth)) end
    stats.actions = stats.actions + 1
    local r = rec()
    local t0 = os.clock()
    if p.trace and depth == 0 then
        debug.sethook(function()
            if os.clock() - t0 > 3 then
                debug.sethook()
                io.stderr:write(debug.traceback("stuck in " .. name, 2), "\n")
                os.exit(3)
            end
        end, "", 100000)
    end
    if r then A[name](r) end
    if p.trace and depth == 0 then debug.sethook() end
    if p.trace and os.clock() - t0 > 0.5 then
        io.stderr:write(string.format("slow: %s took %.1f s (depth %d)\n", name, os.clock() - t0, depth))
    end
end

-- From inside a callback or a metamethod: one more action, and now and then
-- an error that unwinds through the C++ frames of the outer call.
nested = function()
    depth = depth + 1
    local ok, e = pcall(run_action)
    depth = depth - 1
    if not ok then violation("nested action: fuzzer error " .. tostring(e)) end
    if chance(6) then error("nested boom") end
end

-- ---------------------------------------------------------------------------
local clock0 = os.clock()
while stats.calls < budget do
    run_action()
end
local fuzz_calls, fuzz_errors = stats.calls, stats.errors
if p.trace then io.stderr:write("fuzz loop done; final checks\n") end

-- ---------------------------------------------------------------------------
-- Probes: the crashes this fuzzer found, each once on purpose, so that they
-- stay covered whatever path the random calls take.
local function expect_error(what, text, f, ...)
    local ok, e = call(f, ...)
    if ok or not tostring(e):find(text, 1, true) then
        violation(string.format("probe %s: expected an error with '%s', got %s", what, text, tostring(e)))
    end
end
local function expect_ok(what, f, ...)
    local ok, e = call(f, ...)
    if not ok then violation(string.format("probe %s: %s", what, tostring(e))) end
end
local function probe_scene()
    local s = grainlab.scene{}
    s:material{}
    return s, s:disk{x = 0, y = 0, radius = 1e-3}
end
do
    -- A history column that adds or closes outputs, or steps: the observer
    -- loop it runs in must not change under it (was a use after free).
    local s = probe_scene()
    local tried = 0
    s:history{file = dir .. "/probe.h5", every = 1, columns = {c = function()
        tried = tried + 1
        expect_error("vtk from a column", "history column", s.vtk, s, {dir = dir .. "/probe-vtk"})
        expect_error("history from a column", "history column", s.history, s, {file = dir .. "/probe2.h5"})
        expect_error("close from a column", "history column", s.close, s)
        expect_error("step from a column", "already running", s.step, s, 1)
        return tried
    end}}
    expect_ok("stepping with that column", s.step, s, 3)
    expect_ok("closing with that column", s.close, s)   -- its last row calls the column, not running
    if tried < 4 then violation("probe: the history column ran " .. tried .. " times") end

    -- A load applied to a disk, then clumps added: every clump has a load row
    -- (was a null dereference in the clump integrator).
    local s2, d2 = probe_scene()
    d2:apply{fx = 1e-3}
    local t = s2:clump_template{delta = 1.1}
    for k = 1, 3 do s2:clump{template = t, x = 0.01 * k, y = 0, radius = 1e-3} end
    expect_ok("applied load, then clumps", s2.step, s2, 3)

    -- wall:set_omega's pivot read by an __index that adds walls (the wall
    -- reference was taken before, and the walls moved).
    local w = s2:wall{from = {-1, -1}, to = {1, -1}}
    local pivot = setmetatable({}, {__index = function()
        for k = 1, 40 do s2:wall{from = {-1, k}, to = {1, k}} end
        return 0.5
    end})
    expect_ok("set_omega with a pivot that adds walls", w.set_omega, w, 0.1, pivot)

    -- Fills with absurd counts or regions (bad_alloc / ASan abort; signed
    -- overflow in the occupancy grid).
    -- 2^40 disks cannot fit in memory: refused before placing any.
    expect_error("fill count 2^40", "needs at least", s2.fill, s2, {region = {0, 0, 5e-3, 5e-3}, count = 2 ^ 40,
                                                                      radius = 1e-3})
    expect_error("fill count 2^20 in a small region", "placed only", s2.fill, s2,
                 {region = {0, 0, 5e-3, 5e-3}, count = 2 ^ 20, radius = 1e-3})
    expect_error("fill infinite region", "region", s2.fill, s2, {region = {-INF, 0, INF, 1}, count = 3,
                                                                   radius = 1e-3})
    expect_error("fill 1e300 region", "region", s2.fill, s2, {region = {-1e300, 0, 1e300, 1}, count = 3,
                                                                radius = 1e-3})

    -- Bodies farther apart than any double, and one flung far along a line
    -- (a NaN cell count and a signed overflow; a grid of 1e16 cells).
    local s3 = probe_scene()
    s3:disk{x = MAXD, y = MAXD, radius = 1e-3}
    s3:disk{x = -MAXD, y = -MAXD, radius = 1e-3}
    expect_error("bodies at +-1.8e308", "farther apart", s3.step, s3, 1)
    local s4, d4 = probe_scene()
    for k = 1, 5 do s4:disk{x = 0.003 * k, y = 0, radius = 1e-3} end
    d4:set_position(1e16, 0)
    call(s4.step, s4, 1)   -- stops on the default domain, or steps: either way no huge grid

    -- A finalizer older than a scene uses a handle after the scene's own
    -- finalizer deleted its state (was a use after free).
    local result
    local holder = setmetatable({}, {__gc = function(o) result = table.pack(pcall(o.d.position, o.d)) end})
    do
        local s5 = grainlab.scene{}
        s5:material{}
        holder.d = s5:disk{x = 0, y = 0, radius = 1e-3}
    end
    holder = nil
    collectgarbage()
    collectgarbage()
    if not result or result[1] or not tostring(result[2]):find("scene was closed", 1, true) then
        violation("probe finalizer order: " .. (result and tostring(result[2]) or "finalizer did not run"))
    end

    -- A scene and a history made inside a coroutine that is collected first:
    -- their registry references are released through the main thread (was a
    -- use of the dead coroutine's state).
    local co = coroutine.create(function()
        local s6 = grainlab.scene{}
        s6:material{}
        s6:every(5, function() end)
        s6:history{file = dir .. "/probe-co.h5", columns = {a = function() return 1 end}}
        s6:step(2)
    end)
    local ok, e = coroutine.resume(co)
    if not ok then violation("probe coroutine: " .. tostring(e)) end
    co = nil
    collectgarbage()
    collectgarbage()
end

-- ---------------------------------------------------------------------------
-- After the fuzz: memory stays bounded over many cheap calls, successful or
-- not (a reference or a stack slot kept per call would show here), and a
-- long run through every kind of callback keeps the stack balanced.
do
    local s = grainlab.scene{gravity = {0, -9.81}}
    local m = s:material{}
    local d = s:disk{x = 0, y = 0.002, radius = 1e-3}
    local w = s:wall{from = {-0.01, 0}, to = {0.01, 0}}
    local f = function() return 1 end
    local function registry_size()
        local n = 0
        for _ in pairs(debug.getregistry()) do n = n + 1 end
        return n
    end
    local function round()
        -- a scene with Lua history columns, dropped before it records a row
        local t = grainlab.scene{}
        t:material{}
        t:history{file = dir .. "/dropped.h5", columns = {a = f}}
        t = nil
        collectgarbage()
        for _ = 1, 200 do
            d:position(); d:velocity(); w:force(); m:get(); s:count(); s:state_hash()
            pcall(s.disk, s, {x = 0, y = 0, radius = 1e-3, radious = 1})     -- unknown key
            pcall(d.position, w)                                             -- wrong handle type
            pcall(s.every, s, 0, f)                                          -- bad count
            pcall(s.run, s, {steps = 1, ["until"] = f, bogus = 1})           -- refs taken, then an error
            pcall(s.history, s, {file = "/proc/grainlab-fuzz/x.h5", columns = {a = f}})   -- cannot create
            pcall(s.history, s, {columns = {a = f}, bogus = 1})              -- unknown key after columns
            pcall(s.history, s, {columns = {a = f, step = f}})               -- a built-in name
            pcall(s.run, s, {steps = 1, ["until"] = f, progress = 5})        -- bad progress after until
        end
    end
    round()
    collectgarbage()
    collectgarbage()
    local before, refs_before = collectgarbage("count"), registry_size()
    for _ = 1, 10 do round() end
    collectgarbage()
    collectgarbage()
    local growth, refs = collectgarbage("count") - before, registry_size() - refs_before
    if growth > 64 or refs > 0 then
        violation(string.format("memory grew by %.0f KiB and the registry by %d entries over 2000 rounds of "
                                .. "cheap calls", growth, refs))
    end

    -- Callbacks every step, a history row with a Lua column every step, an
    -- until check every step: 2000 returns from Lua into the run loop.
    local calls = 0
    s:every(1, function() calls = calls + 1; d:position() end)
    s:history{file = dir .. "/balance.h5", every = 1, columns = {z = function() return calls end}}
    local taken = s:run{steps = 2000, ["until"] = function() return false end, check_every = 1,
                        progress = function() return 0.5, "x" end}
    if taken ~= 2000 or calls ~= 2000 then
        violation(string.format("balance run: %s steps, %d callbacks (want 2000)", tostring(taken), calls))
    end
    s:close()
end

-- Finalizers now (and the rest at lua_close, after this script returns).
scenes = {}
holders = {}
collectgarbage()
collectgarbage()

local kinds = {}
for _, name in ipairs(ORDER) do kinds[#kinds + 1] = string.format("%s %d", name, per_action[name] or 0) end
print(string.format("fuzz_api: seed %d: %d calls, %d errors (%.0f%%), %d actions, %.1f s CPU", seed, fuzz_calls,
                    fuzz_errors, 100 * fuzz_errors / math.max(fuzz_calls, 1), stats.actions, os.clock() - clock0))
if p.verbose then
    print("actions: " .. table.concat(kinds, ", "))
    print("restored scenes: " .. (stats.restored or 0))
end
for _, key in ipairs(odd_order) do
    print(string.format("note: %d x error that names no function or field: %s", odd[key], key))
end
if #violations > 0 then
    error("fuzz_api: " .. #violations .. " broken promise(s):\n  " .. table.concat(violations, "\n  "), 0)
end
print("fuzz_api: ok")

-- Calls every binding of the module once, with valid arguments. In debug and
-- sanitizer builds (GRAINLAB_STACK_CHECK) every binding checks that it left
-- the Lua stack as it found it plus its results (lua-bindings/lua_util.hpp,
-- guarded<F>), so a leak fails here. In every build this test fails when a
-- binding has no call below: a new binding must be added to it.
local p = grainlab.params{dir = "."}   -- itself a binding: checked here, and called again below
os.execute("mkdir -p '" .. p.dir .. "'")
local function path(name) return p.dir .. "/stack-balance-" .. name end

local scene = grainlab.scene{gravity = {0, -9.81}, track_energy = true}
local mat = scene:material{friction = 0.5}
local walls = scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.02}
scene:fill{region = {0, 0, 0.02, 0.01}, count = 20, radius = {0.75e-3, 1e-3}}
local tmpl = scene:clump_template{delta = 1.1}
local clump = scene:clump{template = tmpl, x = 0.01, y = 0.015, radius = 1e-3}
local disk = scene:disk{x = 0.005, y = 0.015, radius = 1e-3}
local servo = scene:servo{walls = {walls.top}, stress = 1e3}
local cell = scene:shear_cell{bottom = walls.bottom, right = walls.right, top = walls.top, left = walls.left,
                              omega = 0.0}
local region = {{0, 0}, {0.02, 0}, {0.02, 0.02}, {0, 0.02}}
local token

-- One call per binding, by metatable name ("grainlab" for the module table).
local calls = {
    grainlab = {
        scene = function() return grainlab.scene{} end,
        clock = function() return grainlab.clock() end,
        restore = function()
            local s = grainlab.scene{}
            s:material{}
            s:checkpoint(path("restore.h5"))
            return grainlab.restore(path("restore.h5"))
        end,
        params = function() return grainlab.params{dir = "."} end,
        equivalent_rolling_friction = function() return grainlab.equivalent_rolling_friction(1.1) end,
        write_attributes = function()
            local s = grainlab.scene{}
            s:history{file = path("attributes.h5"), every = 1000000}
            s:close()
            return grainlab.write_attributes(path("attributes.h5"), {answer = 42, name = "x"})
        end,
        principal = function() return grainlab.principal(1, 2, 0.5) end,
        inset = function() return grainlab.inset(region, 1e-3) end,
    },
    ["grainlab.Scene"] = {
        material = function(s) return s:material{} end,
        disk = function(s) return s:disk{x = 0.015, y = 0.018, radius = 5e-4} end,
        wall = function(s) return s:wall{from = {0, 0.03}, to = {0.02, 0.03}} end,
        box = function(s) return s:box{xmin = -1, ymin = -1, xmax = 1, ymax = 1} end,
        clump_template = function(s) return s:clump_template{delta = 1.2} end,
        clump = function(s) return s:clump{template = s == scene and tmpl or s:clump_template{delta = 1.1}, x = 0.004,
                                           y = 0.018, radius = 5e-4} end,
        clumps = function(s) return s:clumps() end,
        servo = function(s) return s:servo{walls = {s:walls()[1]}, stress = 1e3} end,
        checkpoint = function(s) return s:checkpoint(path("checkpoint.h5"), {a = 1, b = "x"}) end,
        autosave = function(s) return s:autosave{file = path("autosave.h5"), every = 1000000} end,
        walls = function(s) return s:walls() end,
        servos = function(s) return s:servos() end,
        materials = function(s) return s:materials() end,
        scale_radii = function(s) return s:scale_radii(1.0) end,
        solid_area = function(s) return s:solid_area() end,
        stress = function(s) return s:stress(4e-4) end,
        unbalanced_force_ratio = function(s) return s:unbalanced_force_ratio() end,
        overlaps = function(s) return s:overlaps() end,
        elastic_energy = function(s) return s:elastic_energy() end,
        fill = function(s) return s:fill{region = {0.5, 0.5, 0.6, 0.6}, count = 2, radius = 1e-3} end,
        step = function(s) return s:step(2) end,
        run = function(s) return s:run{steps = 2, ["until"] = function() return false end, check_every = 1,
                                       progress = function() return 0.5, "x" end} end,
        every = function(s) token = s:every(1, function() end) return token end,
        cancel = function(s) return s:cancel(token) end,
        vtk = function(s) return s:vtk{dir = path("vtk"), name = "run", every = 0,
                                       phase = function() return "p" end} end,
        frame = function(s) return s:frame() end,
        history = function(s) return s:history{file = path("history.h5"), every = 1,
                                               columns = {x = function() return 1 end}} end,
        body = function(s) return s:body(0) end,
        bodies = function(s) return s:bodies() end,
        count = function(s) return s:count() end,
        time = function(s) return s:time() end,
        steps = function(s) return s:steps() end,
        dt = function(s) return s:dt() end,
        critical_dt = function(s) return s:critical_dt() end,
        kinetic_energy = function(s) return s:kinetic_energy() end,
        energy = function(s) return s:energy() end,
        contact_count = function(s) return s:contact_count() end,
        contacts = function(s) return s:contacts() end,
        coordination = function(s) return s:coordination() end,
        state_hash = function(s) return s:state_hash() end,
        set = function(s) return s:set{gravity = {0, -9.81}, local_damping = 0.1, track_energy = true, threads = 1,
                                       dt = 0, dt_safety = 0.8} end,
        profile = function(s) return s:profile() end,
        shear_cell = function(s)
            local w = s:box{xmin = -2, ymin = -2, xmax = 2, ymax = 2}
            return s:shear_cell{bottom = w.bottom, right = w.right, top = w.top, left = w.left, omega = 0.0}
        end,
        shear_cells = function(s) return s:shear_cells() end,
        velocity_gradient = function(s) return s:velocity_gradient(region) end,
        region_stress = function(s) return s:region_stress(region) end,
        close = function(s) return s:close() end,
    },
    ["grainlab.Disk"] = {
        id = function(d) return d:id() end,
        position = function(d) return d:position() end,
        velocity = function(d) return d:velocity() end,
        omega = function(d) return d:omega() end,
        radius = function(d) return d:radius() end,
        mass = function(d) return d:mass() end,
        angle = function(d) return d:angle() end,
        set_velocity = function(d) return d:set_velocity(0, 0) end,
        set_omega = function(d) return d:set_omega(0) end,
        set_position = function(d) return d:set_position(0.005, 0.015) end,
        fix = function(d) return d:fix{x = false} end,
        apply = function(d) return d:apply{fx = 0, fy = 0, torque = 0} end,
        exists = function(d) return d:exists() end,
        remove = function(d) return d:remove() end,
        __tostring = function(d) return tostring(d) end,
    },
    ["grainlab.Wall"] = {
        id = function(w) return w:id() end,
        ends = function(w) return w:ends() end,
        force = function(w) return w:force() end,
        moment = function(w) return w:moment() end,
        velocity = function(w) return w:velocity() end,
        set_velocity = function(w) return w:set_velocity(0, 0) end,
        set_omega = function(w) return w:set_omega(0, {0.01, 0.0}) end,
        __tostring = function(w) return tostring(w) end,
    },
    ["grainlab.Material"] = {
        id = function(x) return x:id() end,
        get = function(x) return x:get() end,
        set = function(x) return x:set{friction = 0.5} end,
    },
    ["grainlab.Clump"] = {
        id = function(c) return c:id() end,
        position = function(c) return c:position() end,
        velocity = function(c) return c:velocity() end,
        omega = function(c) return c:omega() end,
        angle = function(c) return c:angle() end,
        mass = function(c) return c:mass() end,
        inertia = function(c) return c:inertia() end,
        members = function(c) return c:members() end,
        set_velocity = function(c) return c:set_velocity(0, 0, 0) end,
        apply = function(c) return c:apply{fx = 0} end,
        __tostring = function(c) return tostring(c) end,
    },
    ["grainlab.ClumpTemplate"] = {
        properties = function(t) return t:properties() end,
    },
    ["grainlab.Servo"] = {
        stress = function(x) return x:stress() end,
        target = function(x) return x:target() end,
        set_stress = function(x) return x:set_stress(1e3) end,
        converged = function(x) return x:converged() end,
        error = function(x) return x:error() end,
        enable = function(x) return x:enable(true) end,
        set = function(x) return x:set{stress = 1e3, alpha = 0.5, max_speed = 1, tolerance = 5e-3, hold = 10,
                                       enabled = false} end,
        get = function(x) return x:get() end,
        wall_stresses = function(x) return x:wall_stresses() end,
        max_wall_error = function(x) return x:max_wall_error() end,
        max_error = function(x) return x:max_error() end,
    },
    ["grainlab.ShearCell"] = {
        gamma = function(c) return c:gamma() end,
        phase = function(c) return c:phase() end,
        elapsed = function(c) return c:elapsed() end,
        omega = function(c) return c:omega() end,
        set_omega = function(c) return c:set_omega(0.0) end,
        restart = function(c) return c:restart{omega = 0.0, ramp_time = 0} end,
        hold = function(c) return c:hold(true) end,
        geometry = function(c) return c:geometry() end,
        boundary_gradient = function(c) return c:boundary_gradient() end,
    },
}

-- Every binding, from the metatables themselves: a binding without a call
-- above is an error, not a silent gap.
local registry = debug.getregistry()
local function bindings(name)
    local out = {}
    if name == "grainlab" then
        for k, v in pairs(grainlab) do if type(v) == "function" then out[#out + 1] = k end end
    else
        local mt = assert(registry[name], "no metatable " .. name)
        for k, v in pairs(mt.__index) do if type(v) == "function" then out[#out + 1] = k end end
        if mt.__tostring then out[#out + 1] = "__tostring" end
    end
    table.sort(out)
    return out
end

-- Run order within a type: the calls that end an object last.
local last = {remove = true, close = true, cancel = true}
local subjects = {
    grainlab = function() return nil end,
    ["grainlab.Scene"] = function() return scene end,
    ["grainlab.Disk"] = function() return disk end,
    ["grainlab.Wall"] = function() return walls.bottom end,
    ["grainlab.Material"] = function() return mat end,
    ["grainlab.Clump"] = function() return clump end,
    ["grainlab.ClumpTemplate"] = function() return tmpl end,
    ["grainlab.Servo"] = function() return servo end,
    ["grainlab.ShearCell"] = function() return cell end,
}
local types = {"grainlab.Material", "grainlab.ClumpTemplate", "grainlab.Wall", "grainlab.Clump", "grainlab.Servo",
               "grainlab.ShearCell", "grainlab.Disk", "grainlab.Scene", "grainlab"}
local called, missing, failed = 0, {}, {}
for _, t in ipairs(types) do
    local names = bindings(t)
    local order = {}
    for _, n in ipairs(names) do if not last[n] then order[#order + 1] = n end end
    for _, n in ipairs{"cancel", "remove", "close"} do
        for _, m in ipairs(names) do if m == n then order[#order + 1] = n end end
    end
    if t == "grainlab.Scene" then   -- every before cancel
        table.sort(order, function(a, b)
            local rank = {every = 1, cancel = 2, close = 3}
            return (rank[a] or 0) < (rank[b] or 0) or ((rank[a] or 0) == (rank[b] or 0) and a < b)
        end)
    end
    for _, n in ipairs(order) do
        local f = calls[t][n]
        if not f then
            missing[#missing + 1] = t .. "." .. n
        else
            local ok, err = pcall(f, subjects[t]())
            if not ok then failed[#failed + 1] = string.format("%s.%s: %s", t, n, tostring(err)) end
            called = called + 1
        end
    end
end
if #failed > 0 then error(#failed .. " bindings failed:\n" .. table.concat(failed, "\n")) end
if #missing > 0 then error("bindings without a call in stack_balance.lua: " .. table.concat(missing, ", ")) end
print(string.format("stack_balance: %d bindings called; all passed", called))

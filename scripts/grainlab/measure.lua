-- Measurements a protocol reads from a box of four walls of any orientation
-- (walls = {left =, right =, bottom =, top =}, as scene:box returns them, or
-- rotated/translated walls of a shear cell). Compression positive throughout.
--
--   local measure = require("grainlab.measure")
--   local g = measure.geometry(walls)       -- the box now (no caching)
--     g.corners      {{x, y} x 4}: bottom-right, top-right, top-left, bottom-left,
--                    the intersections of the neighbouring walls' lines
--     g.area         polygon area of the corners (shoelace)
--     g.height       distance of the top wall's line from the bottom's, along the bottom's normal
--     g.width        g.area / g.height (the side walls' distance for a rectangle;
--                    the horizontal extent of a parallelogram of rotated sides)
--     g.walls[name]  {length =, normal = {nx, ny} (inward), tangent = {tx, ty} (from -> to),
--                     mid = {x, y}, fx =, fy =, sigma =, tau =}
--                    length: between the wall's two corners (the loaded length, what a
--                    servo's span gives for a rectangle); sigma = -F.n_in / length
--                    (normal stress, compression positive); tau = F.t / length (the
--                    shear traction of the bodies on the wall along its tangent)
--
--   local m = measure.tracker{scene = s, walls = box, derive = function(snap) ... end}
--   local snap = m:now()    -- one snapshot per step: every caller at the same step gets the same table
--     snap.step, snap.geometry (as above), snap.sigma_x = mean of left/right sigma,
--     snap.sigma_y = mean of bottom/top sigma, snap.eps_x = (w0 - w)/w0,
--     snap.eps_y = (h0 - h)/h0, snap.eps_v = 1 - A/A0 (strains from the reference,
--     see m:set_reference), snap.porosity = 1 - solid/A;
--     computed on first use and then kept for the step: snap.unbalanced
--     (scene:unbalanced_force_ratio), snap.kinetic (scene:kinetic_energy),
--     snap.coordination, snap.stress = {xx =, yy =, xy =} (Love-Weber over A).
--     derive(snap) adds a protocol's own fields (e.g. q, p) once per snapshot.
--   m:set_reference()       -- strains are measured from the box now (called by tracker())
--   m:refresh_solid()       -- after bodies are added, removed or scaled: re-read the solid area
--   m:columns({"eps_y", "q", ...} [, meta]) -> {name = function}: history columns reading the
--                           snapshot; with meta ({name = {units =, description =}}, see
--                           grainlab.columns) each column is {value =, units =, description =}
--                           and a name meta lacks is an error
local measure = {}

local options = require("grainlab.options")

local order = {"bottom", "right", "top", "left"}   -- counter-clockwise

local function wall_line(w)
    local ax, ay, bx, by = w:ends()
    local dx, dy = bx - ax, by - ay
    local len = math.sqrt(dx * dx + dy * dy)
    -- The inward normal is the tangent turned a quarter counter-clockwise (the servo's convention).
    return {a = {ax, ay}, tangent = {dx / len, dy / len}, normal = {-dy / len, dx / len}}
end

-- Intersection of two lines (point p, direction t); nil if parallel.
local function intersect(p, t, q, u)
    local den = t[1] * u[2] - t[2] * u[1]
    if math.abs(den) < 1e-14 then return nil end
    local s = ((q[1] - p[1]) * u[2] - (q[2] - p[2]) * u[1]) / den
    return {p[1] + s * t[1], p[2] + s * t[2]}
end

function measure.geometry(walls)
    local lines = {}
    for _, name in ipairs(order) do lines[name] = wall_line(walls[name]) end
    -- Corner k joins wall k and wall k+1 (counter-clockwise): bottom-right, top-right, top-left, bottom-left.
    local corners = {}
    for k, name in ipairs(order) do
        local nxt = order[k % 4 + 1]
        local c = intersect(lines[name].a, lines[name].tangent, lines[nxt].a, lines[nxt].tangent)
        if not c then options.fail("measure.geometry", "walls " .. name .. " and " .. nxt .. " are parallel") end
        corners[k] = c
    end
    local area = 0
    for k = 1, 4 do
        local p, q = corners[k], corners[k % 4 + 1]
        area = area + 0.5 * (p[1] * q[2] - q[1] * p[2])
    end
    local g = {corners = corners, area = area, walls = {}}
    for k, name in ipairs(order) do
        local from, to = corners[(k + 2) % 4 + 1], corners[k]   -- the corner before and after the wall
        local len = math.sqrt((to[1] - from[1]) ^ 2 + (to[2] - from[2]) ^ 2)
        local l = lines[name]
        local fx, fy = walls[name]:force()
        g.walls[name] = {length = len, normal = l.normal, tangent = l.tangent,
                         mid = {0.5 * (from[1] + to[1]), 0.5 * (from[2] + to[2])}, fx = fx, fy = fy,
                         sigma = -(fx * l.normal[1] + fy * l.normal[2]) / len,
                         tau = (fx * l.tangent[1] + fy * l.tangent[2]) / len}
    end
    local b, t = lines.bottom, g.walls.top
    g.height = (t.mid[1] - b.a[1]) * b.normal[1] + (t.mid[2] - b.a[2]) * b.normal[2]
    g.width = area / g.height
    return g
end

local Tracker = {}
Tracker.__index = Tracker

-- Fields computed on first use, then kept in the snapshot.
local lazy = {
    unbalanced = function(m) return m.scene:unbalanced_force_ratio() end,
    kinetic = function(m) return m.scene:kinetic_energy() end,
    coordination = function(m) return m.scene:coordination() end,
    stress = function(m, snap)
        local xx, yy, xy = m.scene:stress(snap.geometry.area)
        return {xx = xx, yy = yy, xy = xy}
    end,
}

function measure.tracker(opts)
    local o = options.check("measure.tracker", opts, {
        scene = {type = "scene", required = true},
        walls = {type = "walls", required = true},
        derive = {type = "function"},
    })
    local m = setmetatable({scene = o.scene, walls = o.walls, derive = o.derive}, Tracker)
    m:refresh_solid()
    m:set_reference()
    return m
end

function Tracker:refresh_solid()
    self.solid = self.scene:solid_area()
    self.cached = nil
end

function Tracker:set_reference()
    self.reference = measure.geometry(self.walls)
    self.cached = nil
end

function Tracker:now()
    local step = self.scene:steps()
    if self.cached and self.cached.step == step then return self.cached end
    local g = measure.geometry(self.walls)
    local r = self.reference
    local w = g.walls
    local snap = {step = step, geometry = g,
                  sigma_x = 0.5 * (w.left.sigma + w.right.sigma), sigma_y = 0.5 * (w.bottom.sigma + w.top.sigma),
                  eps_x = (r.width - g.width) / r.width, eps_y = (r.height - g.height) / r.height,
                  eps_v = 1 - g.area / r.area, porosity = 1 - self.solid / g.area}
    setmetatable(snap, {__index = function(t, k)
        local f = lazy[k]
        if not f then return nil end
        local v = f(self, t)
        rawset(t, k, v)
        return v
    end})
    self.cached = snap
    if self.derive then self.derive(snap) end
    return snap
end

function Tracker:columns(names, meta)
    local columns = {}
    for _, name in ipairs(names) do
        local function value()
            local v = self:now()[name]
            if type(v) ~= "number" then options.fail("measure columns", "no number '" .. name .. "' in the snapshot") end
            return v
        end
        if meta then
            local m = meta[name]
            if not m then options.fail("measure columns", "no units and description for column '" .. name .. "'") end
            columns[name] = {value = value, units = m.units, description = m.description}
        else
            columns[name] = value
        end
    end
    return columns
end

return measure

-- Restore-on-error: a protocol that changes a scene's materials, servos or
-- wall velocities for a phase puts them back if anything in the phase raises,
-- so a caught error (pcall) leaves the scene as the caller had it, not, say,
-- with frictionless grains.
--   local restore = require("grainlab.restore")
--   local saved = restore.save{materials = {m, ...}, servos = {s, ...}, walls = {w, ...}}
--   saved:restore()                   -- put back what was saved (material:set, servo:set, wall:set_velocity)
--   local a, b = restore.protect({materials = {m}, servos = {...}}, function() ... return a, b end)
--                                     -- runs the function; if it raises, restores, then re-raises
--                                     -- the same error (message and location unchanged)
-- What is saved: every material property (material:get), every servo setting
-- (servo:get: target, alpha, max_speed, tolerance, hold, enabled), each wall's
-- velocity. Positions are the physics' and are not touched.
local restore = {}

local options = require("grainlab.options")

local Saved = {}
Saved.__index = Saved

local spec = {materials = {type = "table"}, servos = {type = "table"}, walls = {type = "table"}}

function restore.save(things)
    local o = options.check("restore.save", things, spec)
    local saved = setmetatable({materials = {}, servos = {}, walls = {}}, Saved)
    for _, m in ipairs(o.materials or {}) do saved.materials[#saved.materials + 1] = {m, m:get()} end
    for _, s in ipairs(o.servos or {}) do saved.servos[#saved.servos + 1] = {s, s:get()} end
    for _, w in ipairs(o.walls or {}) do saved.walls[#saved.walls + 1] = {w, {w:velocity()}} end
    return saved
end

function Saved:restore()
    for _, e in ipairs(self.materials) do e[1]:set(e[2]) end
    for _, e in ipairs(self.servos) do e[1]:set(e[2]) end
    for _, e in ipairs(self.walls) do e[1]:set_velocity(e[2][1], e[2][2]) end
end

function restore.protect(things, fn)
    local saved = restore.save(things)
    local result = table.pack(pcall(fn))
    if not result[1] then
        -- Restoring must not hide the error that brought us here.
        local ok, why = pcall(saved.restore, saved)
        local err = result[2]
        if not ok then err = tostring(err) .. "\n(and restoring the scene failed: " .. tostring(why) .. ")" end
        error(err, 0)
    end
    return table.unpack(result, 2, result.n)
end

return restore

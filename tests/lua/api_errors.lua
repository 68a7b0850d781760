-- Bad input from Lua is an error naming the function, field and value.
local check = require("check")
local scene = grainlab.scene{}
local m = scene:material{}

check.fails(function() scene:disk{x = 0, y = 0, radius = -1e-3} end, "radius must be > 0", "negative radius")
check.fails(function() scene:disk{x = 0, y = 0, radius = 1e-3, radious = 2} end, "unknown option 'radious'", "typo")
check.fails(function() scene:disk{x = 0, radius = 1e-3} end, "missing required option 'y'", "missing key")
check.fails(function() scene:disk{x = "a", y = 0, radius = 1e-3} end, "x must be a number, got string", "type")
check.fails(function() scene:material{kn = 0} end, "kn must be > 0", "zero stiffness")
check.fails(function() scene:material{friction = -0.1} end, "friction must be >= 0", "negative friction")
check.fails(function() scene:material{density = -1} end, "density must be > 0", "negative density")
check.fails(function() scene:wall{from = {0, 0}, to = {0, 0}} end, "length must be > 0", "zero-length wall")
check.fails(function() grainlab.scene{local_damping = 1.5} end, "local_damping must be in [0, 1)", "damping")
check.fails(function() grainlab.scene{gravty = {0, -9.81}} end, "unknown option 'gravty'", "scene typo")
check.fails(function() scene:fill{region = {0, 0, 1e-3, 1e-3}, count = 10, radius = {1e-3, 2e-3}} end,
            "region width", "fill too small")
check.fails(function() return undefined_variable + 1 end, "undefined global 'undefined_variable'", "strict globals")

local d = scene:disk{x = 0, y = 0, radius = 1e-3}
d:remove()
check.fails(function() d:position() end, "was removed", "stale handle")
check.fails(function() scene:body(12345) end, "no body with id 12345", "unknown id")
check.fails(function() scene:run{} end, "give steps, until, or both", "run without limit")

-- A callback may not restart the run it is called from.
scene:disk{x = 0, y = 0, radius = 1e-3}
scene:every(1, function() scene:step(1) end)
check.fails(function() scene:step(2) end, "already running", "reentrant run")
print("api_errors: all passed")

-- The Lua side of the shear cell and of the region measurements
-- (lua-bindings/lua_shear.cpp), each against closed form:
--   a shear cell over an empty box reaches gamma = sin(w t) and its corners
--   lean by gamma; the boundary gradient is -gamma_dot; grainlab.principal of
--   known tensors; scene:velocity_gradient of disks given an affine velocity
--   field; scene:region_stress over a region that holds every body equals
--   scene:stress; grainlab.inset of a square.
local check = require("check")

local scene = grainlab.scene{dt = 1e-5}
local m = scene:material{kn = 5e8, ks = 2.5e8, friction = 0.5}
local W, H = 0.1, 0.1
local walls = scene:box{xmin = 0, ymin = 0, xmax = W, ymax = H, material = m, extend = 0.25}
local w = 1.0
local cell = scene:shear_cell{bottom = walls.bottom, right = walls.right, top = walls.top, left = walls.left,
                              omega = w}
scene:step(20000)
local t = 20000 * 1e-5
-- Phase and gamma integrate dt exactly (no ramp): round-off only.
check.near(cell:gamma(), math.sin(w * t), 1e-12, "cell gamma = sin(w t)")
local g = cell:geometry()
check.near(g.gamma, math.sin(w * t), 1e-9, "side walls' lean")
-- Counter-clockwise: the top-left corner moved to -x by gamma H / 2.
check.near(g.corners[4][1], -math.sin(w * t) * H / 2, 1e-9, "top-left corner x")
check.near(g.area, W * H, 1e-12, "cell area (simple shear keeps it)")
local _, lxy, _, lyy = cell:boundary_gradient()
-- The last step's rate against the derivative at its end: O(w dt) relative.
check.near(lxy, -w * math.cos(w * t), 1e-4, "boundary L_xy = -gamma_dot")
if lyy ~= 0 then error("boundary L_yy: walls not moving vertically, got " .. lyy) end
check.near(cell:omega(), w, 1e-15, "cell omega")
cell:hold(true)
scene:step(100)
check.near(cell:gamma(), math.sin(w * t), 1e-12, "held cell keeps gamma")
if scene:shear_cells()[1]:gamma() ~= cell:gamma() then error("scene:shear_cells()[1] is not the cell") end
check.fails(function() scene:shear_cell{bottom = walls.bottom, right = walls.right, top = walls.top} end,
            "left", "shear_cell without a left wall")

-- Principal directions (degrees, compression positive: the major is the larger value).
local theta, major, minor = grainlab.principal(0.8e6, 1.2e6, 0)
check.near(theta, 90, 1e-14, "consolidated sample: theta = 90")
check.near(major, 1.2e6, 1e-14, "major")
check.near(minor, 0.8e6, 1e-14, "minor")
check.near(grainlab.principal(1, 1, 0.5), 45, 1e-14, "pure shear + isotropic: 45")
-- Uniaxial p along 120 degrees = -60: sxx = p cos^2, syy = p sin^2, sxy = p cos sin.
local a = math.rad(120)
check.near(grainlab.principal(math.cos(a) ^ 2, math.sin(a) ^ 2, math.cos(a) * math.sin(a)), -60, 1e-12,
           "rotated uniaxial at 120 = -60 degrees")

-- Velocity gradient of disks moving in an affine field (no step: the velocities as set).
local s2 = grainlab.scene{}
local m2 = s2:material{kn = 5e8}
local L = {xx = 0.1, xy = -0.5, yx = 0.2, yy = -0.05}
for i = 0, 9 do
    for j = 0, 9 do
        local x, y = 0.01 * i, 0.01 * j + 0.003 * (i % 3)
        local d = s2:disk{x = x, y = y, radius = 0.0055, material = m2}
        d:set_velocity(1 + L.xx * x + L.xy * y, -2 + L.yx * x + L.yy * y)
    end
end
local region = {{-0.001, -0.001}, {0.2, -0.001}, {0.2, 0.2}, {-0.001, 0.2}}
local gxx, gxy, gyx, gyy, n, rms = s2:velocity_gradient(region)
check.near(gxx, L.xx, 1e-12, "fit L_xx")
check.near(gxy, L.xy, 1e-12, "fit L_xy")
check.near(gyx, L.yx, 1e-12, "fit L_yx")
check.near(gyy, L.yy, 1e-12, "fit L_yy")
if n ~= 100 or rms > 1e-12 then error(string.format("fit over %d bodies, rms %.3g", n, rms)) end
-- Overlapping disks: a region holding all of them gives the sample's stress over its area.
s2:step(1)
local area = 0.201 * 0.201
local sxx, syy, sxy = s2:stress(area)
local rxx, ryy, rxy = s2:region_stress(region)
if not (sxx > 0) then error("no compressed contacts, sxx = " .. sxx) end
check.near(rxx, sxx, 1e-12, "region stress xx")
check.near(ryy, syy, 1e-12, "region stress yy")
if math.abs(rxy - sxy) > 1e-12 * math.abs(sxx) then error("region stress xy differs") end

local inner = grainlab.inset({{0, 0}, {1, 0}, {1, 1}, {0, 1}}, 0.1)
check.near(inner[1][1], 0.1, 1e-15, "inset corner x")
check.near(inner[3][2], 0.9, 1e-15, "inset corner y")
check.fails(function() grainlab.inset({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, 0.1) end, "counter-clockwise",
            "clockwise region")
print("shear_cell: ok")

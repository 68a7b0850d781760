-- A fixed step: warned about at the first step when it is above the rigorous
-- stability bound (for expect.lua). Two disks in contact, kn = 1e6 N/m.
local p = grainlab.params{dt = 1e-6}
local scene = grainlab.scene{dt = p.dt}
scene:material{kn = 1e6, ks = 5e5}
scene:disk{x = 0, y = 0, radius = 1e-3}
scene:disk{x = 1.99e-3, y = 0, radius = 1e-3}
print(string.format("critical dt %g", scene:critical_dt()))
scene:step(2)
print("dt_warning: stepped")

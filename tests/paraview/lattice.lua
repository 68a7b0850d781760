-- A scene whose picture is known: a lattice of disks of four radii, in pairs
-- that overlap by a hair (so each pair is a contact), inside a box. Writes
-- two frames (the pair list, hence the contacts, exists from the first step
-- on; the disks are held so the contacts stay) and, for check_png.py, the
-- disks' total area and perimeter and the box.
local p = grainlab.params{out = "out-render"}
local scene = grainlab.scene{}
local m = scene:material{density = 2650, kn = 1e8, ks = 5e7, friction = 0.5}
local pitch, columns, rows = 0.004, 3, 4
local width, height = 2 * pitch * columns, pitch * rows
scene:box{xmin = 0, ymin = 0, xmax = width, ymax = height, material = m}
local radii = {0.6e-3, 0.8e-3, 0.9e-3, 1.0e-3}
local held = {x = true, y = true, rotation = true}
local area, perimeter, k = 0, 0, 0
for j = 0, rows - 1 do
    for i = 0, columns - 1 do
        k = k + 1
        local r = radii[k % #radii + 1]
        local cx, cy = (2 * i + 1) * pitch, (j + 0.5) * pitch
        -- Centres 2r(1 - 1e-3) apart: a contact whose lens (~1e-5 of the
        -- disks' area) changes no pixel count.
        local half = r * (1 - 1e-3)
        scene:disk{x = cx - half, y = cy, radius = r, material = m, fix = held}
        scene:disk{x = cx + half, y = cy, radius = r, material = m, fix = held}
        area = area + 2 * math.pi * r * r
        perimeter = perimeter + 4 * math.pi * r
    end
end
scene:vtk{dir = p.out, name = "lattice", every = 1}
scene:step(1)
scene:close()
assert(scene:contact_count() == k, "expected one contact per pair, got " .. scene:contact_count())
local f = assert(io.open(p.out .. "/expect.txt", "w"))
f:write(string.format("%.17g %.17g %.17g %.17g\n", area, perimeter, width, height))
f:close()
print(string.format("lattice: %d disks, area %.6g m^2, %d contacts", scene:count(), area, k))

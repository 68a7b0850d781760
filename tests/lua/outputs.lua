-- A run leaves a .pvd with particle, wall and contact frames, and an HDF5
-- history whose step column h5dump reads back with the expected rows.
local p = grainlab.params{dir = "out-test"}
local scene = grainlab.scene{gravity = {0, -9.81}, track_energy = true}
scene:material{}
scene:box{xmin = 0, ymin = 0, xmax = 0.01, ymax = 0.01}
scene:fill{region = {0, 0, 0.01, 0.01}, count = 20, radius = {0.75e-3, 1e-3}}
scene:vtk{dir = p.dir, name = "t", every = 100}
scene:history{file = p.dir .. "/h.h5", every = 50, columns = {mean_speed = function() return 1.5 end}}
scene:step(300)
scene:close()
local pvd = assert(io.open(p.dir .. "/t.pvd")):read("a")
local frames = select(2, pvd:gsub("<DataSet", ""))
-- frames at steps 0, 100, 200, 300: four, each with three parts
if frames ~= 12 then error("expected 12 datasets in the pvd, got " .. frames) end
for _, part in ipairs{"particles", "walls", "contacts"} do
    assert(io.open(p.dir .. "/t_" .. part .. "_000003.vtp"), "missing " .. part .. " frame 3")
end
local dump = assert(io.popen("h5dump -d /history/step " .. p.dir .. "/h.h5")):read("a")
local rows = dump:match("DATASPACE%s+SIMPLE%s+{%s+%(%s*(%d+)%s*%)")
if tonumber(rows) ~= 7 then error("expected 7 history rows (steps 0..300 every 50), got " .. tostring(rows) .. "\n" .. dump) end
local extra = assert(io.popen("h5dump -d /history/mean_speed " .. p.dir .. "/h.h5")):read("a")
assert(extra:find("1.5"), "user column missing")
print("outputs: ok")

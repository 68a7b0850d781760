-- The command that draws a run's VTK series with ParaView
-- (scripts/paraview/render.py), for scripts to print after a run:
--   require("grainlab.render").print_command(p.out .. "/settle.pvd")
local render = {}

-- This file's folder, scripts/grainlab/, finds the others (source tree or install).
local function scripts_dir()
    local here = assert(package.searchpath("grainlab.render", package.path), "grainlab.render: not on package.path")
    return here:match("^(.*)/grainlab/render%.lua$") or "."
end

local function exists(path)
    local f = io.open(path)
    if f then f:close() end
    return f ~= nil
end

function render.command(pvd)
    local scripts = scripts_dir()
    -- tools/pvpython finds Debian's pvpython (unpacked by install.sh) and a display.
    local root = scripts:match("^(.*)/scripts$") or (scripts .. "/..")
    local pvpython = root .. "/tools/pvpython"
    if not exists(pvpython) then pvpython = "pvpython" end
    return string.format("%s %s/paraview/render.py %s", pvpython, scripts, pvd)
end

function render.print_command(pvd)
    print("picture (PNG beside the .pvd; --all for every frame, --state for the GUI): " .. render.command(pvd))
end

return render

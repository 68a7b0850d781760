-- The command that draws a run's VTK series with ParaView
-- (scripts/paraview/render.py), for scripts to print after a run:
--   require("grainlab.render").print_command(p.out .. "/settle.pvd")
local render = {}

local function exists(path)
    local f = io.open(path)
    if f then f:close() end
    return f ~= nil
end

function render.command(pvd)
    -- grainlab.scripts_dir is the source tree's scripts/ or <prefix>/share/grainlab/scripts;
    -- tools/ sits beside it in both.
    local scripts = grainlab.scripts_dir
    local root = scripts:match("^(.*)/scripts$") or (scripts .. "/..")
    -- tools/pvpython finds Debian's pvpython (unpacked by install.sh) and a display.
    local pvpython = root .. "/tools/pvpython"
    if not exists(pvpython) then pvpython = "pvpython" end
    return string.format("%s %s/paraview/render.py %s", pvpython, scripts, pvd)
end

function render.print_command(pvd)
    print("picture (PNG beside the .pvd; --all for every frame, --state for the GUI): " .. render.command(pvd))
end

return render

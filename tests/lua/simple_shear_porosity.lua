-- examples/simple_shear.lua recipe=consolidation as a user runs it (300 clumps,
-- 0.5% of shear): the sample reaches a target porosity after consolidation by
-- biaxial.prepare's reduced-friction search with the simple shear test's own
-- consolidation (frictionless walls, 1.2 / 0.8 MPa, levelling). Checks:
--   1. the porosity at the start of shear (the history's first row) is the
--      target within the search's tolerance, 0.002, and the consolidation
--      converged;
--   2. the friction was reduced to get there: a factor in (0, 1) (the loose
--      generation consolidates to above the target at full friction, below it
--      at none: 0.165 and 0.123 seen at 600 clumps); biaxial_protocol's
--      part=porosity checks that the search restores it for shear;
--   3. sigma_v is held within its tolerance in the shear that follows.
--   grainlab simple_shear_porosity.lua exe=GRAINLAB example=examples/simple_shear.lua out=DIR
local p = grainlab.params{exe = "", example = "", out = "simple-shear-porosity"}
if p.exe == "" or p.example == "" then error("give exe= and example=") end
local target = 0.16
local cmd = string.format("%q %q family=clumps count=300 recipe=consolidation porosity=%g final_gamma=0.005 "
                          .. "inertial_number=1e-3 frames=0 plot=false out=%q 2>&1", p.exe, p.example, target, p.out)
local pipe = assert(io.popen(cmd))
local output = pipe:read("a")
if not pipe:close() then error("the example failed: " .. cmd .. "\n" .. output) end
local file = p.out .. "/history.h5"
local h5 = require("h5read")
local function attribute(name) return h5.attribute(file, name) end
local function want(cond, text) if not cond then error(text, 2) end print("ok: " .. text) end

local n0, recorded = h5.column(file, "porosity")[1], attribute("porosity_shear_start")
want(math.abs(recorded - n0) < 1e-6 and math.abs(n0 - target) <= 0.002 and attribute("porosity_target") == target
     and attribute("recipe") == "consolidation",
     string.format("porosity at the start of shear %.4f (recorded; the history's first row %.4f), "
                   .. "target %.3f +- 0.002", recorded, n0, target))
want(attribute("consolidation_converged") == 1,
     "consolidation converged, ended by " .. attribute("consolidation_ended_by"))
local f = attribute("consolidation_friction_factor")
want(f > 0 and f < 1, string.format("the grains' friction was reduced while consolidating: factor %.4f", f))
want(attribute("sigma_v_held") == 1, string.format("sigma_v held within %.2f%%",
                                                   100 * attribute("sigma_v_max_deviation")))
print("simple_shear_porosity: ok")

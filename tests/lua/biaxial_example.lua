-- examples/biaxial.lua as a user runs it (small and short): the results file
-- records whether the assumptions held, and the records agree with the
-- history they summarise.
--   grainlab biaxial_example.lua exe=GRAINLAB example=examples/biaxial.lua out=DIR
local p = grainlab.params{exe = "", example = "", out = "biaxial-example"}
if p.exe == "" or p.example == "" then error("give exe= and example=") end
local cmd = string.format("%q %q count=300 inertial_number=1e-3 final_strain=0.03 frames=2 out=%q 2>&1", p.exe,
                          p.example, p.out)
local pipe = assert(io.popen(cmd))
local output = pipe:read("a")
if not pipe:close() then error("the example failed: " .. cmd .. "\n" .. output) end
local file = p.out .. "/history.h5"

local h5 = require("h5read")
local function attribute(name) return h5.attribute(file, name) end
local function column(name) return h5.column(file, name) end
local function want(cond, text) if not cond then error(text, 2) end print("ok: " .. text) end

local confining = attribute("confining")
local worst = 0
for _, s2 in ipairs(column("s2")) do worst = math.max(worst, math.abs(s2 - confining) / confining) end
local recorded, tolerance = attribute("shear_sigma2_max_deviation"), attribute("shear_stress_tolerance")
-- The recorded maximum is over every step, the history's over its rows: never smaller.
want(recorded >= worst - 1e-15 and recorded < tolerance and attribute("shear_confining_held") == 1,
     string.format("sigma_2 deviation recorded %.4g >= the history's %.4g, below the tolerance %.3g: held", recorded,
                   worst, tolerance))
want(attribute("consolidation_converged") == 1 and attribute("consolidation_ended_by") ~= "step limit",
     "consolidation converged, ended by " .. attribute("consolidation_ended_by"))
local n0 = column("porosity")[1]
want(attribute("porosity_shear_start") == n0 and math.abs(attribute("porosity_generation") - 0.14) < 1e-9,
     string.format("porosity at generation %.4f (recipe %s), at the start of shear %.4f = the history's first row",
                   attribute("porosity_generation"), attribute("recipe"), n0))
local I = attribute("shear_inertial_number_median")
local achieved = column("inertial_number")
table.sort(achieved)
want(I == achieved[(#achieved + 1) // 2] or math.abs(I / achieved[(#achieved + 1) // 2] - 1) < 0.05,
     string.format("achieved inertial number recorded (median %.3g, history's median %.3g)", I,
                   achieved[(#achieved + 1) // 2]))
want(attribute("kr") == 500 and attribute("porosity_target") == 0.14,
     string.format("k_r %g N m and the target porosity %g recorded", attribute("kr"), attribute("porosity_target")))
want(type(attribute("generation_relax_ended_by")) == "string" and type(attribute("definition_shear_confining_held"))
     == "string", "the generation's relaxation criterion and the records' definitions are stored")
-- The VTK series starts at consolidation: the frames before the shear's first
-- history row are the start, one per 500 consolidation steps (the example's
-- consolidation_frames_every) and the consolidated state.
local pvd = assert(io.open(p.out .. "/biaxial.pvd")):read("a")
local shear_t0, before, seen = column("time")[1], 0, {}
for t in pvd:gmatch('timestep="([^"]+)"') do
    if not seen[t] then
        seen[t] = true
        if tonumber(t) <= shear_t0 then before = before + 1 end
    end
end
local consolidation_steps = attribute("consolidation_steps")
want(before >= 2 and math.abs(before - (consolidation_steps // 500 + 2)) <= 1,
     string.format("%d frames up to the start of shear for %d consolidation steps (every 500, the start and the end)",
                   before, consolidation_steps))
print("biaxial_example: ok")

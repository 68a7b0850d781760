-- The accuracy study end to end, reduced: examples/accuracy_study.lua for the
-- biaxial test of disks (mu_r 0.136) at 300 grains, the rate knob (I = 1e-3 and
-- 3e-4) and the skin knob (0.2 and 0.5 r, at I = 1e-3), 2 seeds, through GNU
-- parallel and scripts/collect_accuracy.py. Checks the collector's numbers
-- against the runs' own results, read back independently from each history.h5:
--   1. a knob's change: mean over the seeds of (value - reference) over the
--      reference's seed mean (paired by seed), skin 0.5 against 0.2, on q_max;
--   2. the I -> 0 extrapolation of q_max: linear in I through the two rates,
--      q(0) = q(I1) - (q(I2) - q(I1)) I1 / (I2 - I1) with the paired means;
-- and that accuracy.md has the rate's and the other knobs' recommendation
-- tables, no NaN in them, a column of the runs that held their conditions
-- (and the list of those that did not), and the error-against-cost figure.
--   grainlab accuracy_small.lua exe=GRAINLAB examples=EXAMPLES_DIR out=DIR
local p = grainlab.params{exe = "", examples = "", out = "accuracy-small"}
if p.exe == "" or p.examples == "" then error("give exe= and examples=") end
local h5 = require("h5read")
local function want(cond, text) if not cond then error(text, 2) end print("ok: " .. text) end

os.execute(string.format("rm -rf %q", p.out))
local cmd = string.format("%q %q/accuracy_study.lua out=%q tests=biaxial families=disks knobs=rate,skin "
                          .. "rates=1e-3,3e-4 rate_seeds=2 base_rate=1e-3 knob_seeds=2 skins=0.2,0.5 "
                          .. "biaxial_count=300 jobs=2 2>&1", p.exe, p.examples, p.out)
local pipe = assert(io.popen(cmd))
local output = pipe:read("a")
if not pipe:close() then error("the accuracy study failed: " .. cmd .. "\n" .. output) end
want(output:match("6 runs: 6 done, 0 running, 0 stopped"), "6 runs (2 rates + 1 more skin, 2 seeds) done")

-- The runs' own results, by knob, value and seed.
local result, not_held_runs = {}, {}
for line in io.lines(p.out .. "/experiments.tsv") do
    local f = {}
    for x in (line .. "\t"):gmatch("([^\t]*)\t") do f[#f + 1] = x end
    if f[1] ~= "name" then
        local knob, value, seed, dir = f[4], f[5], tonumber(f[8]), f[9]
        result[knob .. " " .. value] = result[knob .. " " .. value] or {}
        result[knob .. " " .. value][seed] = h5.attribute(dir .. "/history.h5", "q_max")
        -- Whether the run held its confining stress and converged (the 300-grain
        -- sample may not, depending on the build's floating-point class).
        local held = h5.attribute(dir .. "/history.h5", "shear_confining_held") == 1
                     and h5.attribute(dir .. "/history.h5", "consolidation_converged") == 1
        not_held_runs[knob .. " " .. value] = (not_held_runs[knob .. " " .. value] or 0) + (held and 0 or 1)
    end
end
local function paired_change(v, r)   -- mean of (v - r) over the mean of r, seeds 1 and 2
    return ((v[1] - r[1]) + (v[2] - r[2])) / 2 / math.abs((r[1] + r[2]) / 2)
end
local function attribute(path, name)
    local dump = assert(io.popen(string.format("h5dump -m %%.17g -a %s/%s %q 2>&1", path, name,
                                               p.out .. "/accuracy.h5"))):read("a")
    return tonumber(dump:match("%(0%):%s*([-%d%.eE+]+)")) or error("no attribute " .. path .. "/" .. name .. ":\n" .. dump)
end

local skin = paired_change(result["skin 0.5"], result["skin 0.2"])
local got = attribute("/biaxial/disks/skin/0.5/q_max", "change")
want(math.abs(got - skin) <= 1e-12 * math.max(1, math.abs(skin)),
     string.format("skin 0.5 against 0.2: q_max change %.6g = the runs' paired change %.6g", got, skin))

local i1, i2 = 3e-4, 1e-3
local r, f = result["rate 0.0003"], result["rate 0.001"]
local q1 = (r[1] + r[2]) / 2
local q0 = q1 * (1 - paired_change(f, r) * i1 / (i2 - i1))
got = attribute("/biaxial/disks/rate", "extrapolated_q_max")
want(math.abs(got - q0) <= 1e-12 * math.abs(q0),
     string.format("q_max at I -> 0: %.6g Pa = the runs' linear extrapolation %.6g Pa", got, q0))

local md = assert(io.open(p.out .. "/accuracy.md")):read("a")
local rate_table = md:match("## Recommended inertial number.-\n\n.-\n\n(.-)\n\n")
local knob_table = md:match("## The other knobs.-\n\n.-\n\n(.-)\n\n")
want(rate_table and rate_table:match("| biaxial | RL |") and not rate_table:lower():match("nan"),
     "accuracy.md: the recommended inertial number for 1/3/10%, no NaN")
-- Whether each value's runs held their conditions, in the h5 and the tables; a
-- recommendation rests only on values whose runs all held (the reference's too).
for _, v in ipairs{"0.2", "0.5"} do
    local got_not_held = attribute("/biaxial/disks/skin/" .. v, "not_held")
    want(got_not_held == not_held_runs["skin " .. v],
         string.format("accuracy.h5: skin %s, %d runs not held = the runs' own flags", v, got_not_held))
end
want(md:match("| value | seeds | held | CPU %[s%] |"), "accuracy.md: a held column per knob table")
if not_held_runs["skin 0.2"] == 0 and not_held_runs["skin 0.5"] == 0 then
    want(knob_table and knob_table:match("| biaxial | RL | skin |") and not knob_table:lower():match("nan"),
         "accuracy.md: the cheapest skin within 1/3/10%, no NaN")
else
    want(md:match("%*%*Not held") and not (knob_table and knob_table:match("| biaxial | RL | skin |")),
         "accuracy.md: skin runs not held are listed, and no skin recommendation rests on them")
end
local png = assert(io.open(p.out .. "/figures/error_vs_wall_biaxial.png", "rb"))
local head, size = png:read(8), png:seek("end")
png:close()
want(head == "\137PNG\r\n\26\n" and size > 10000, string.format("figure error_vs_wall_biaxial.png (%d bytes)", size))
print("accuracy_small: ok")

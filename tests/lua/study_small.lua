-- The study driver end to end, reduced: examples/study.lua with 2 experiments
-- (the biaxial test of clumps and disks, delta 1.10) x 2 seeds at 600 grains
-- and a short strain (long enough, ~5 s a run, that the status printed every
-- second sees runs running on a fast idle machine: at 200 grains they took
-- ~0.3 s and the check below failed there), through GNU parallel and the collector. Checks that the
-- table and the figures are made with finite values, that each table entry is
-- the mean and sample standard deviation of the runs' own results (read back
-- independently from each history.h5), and that a rerun skips the done runs
-- and reruns only the one whose `done` marker is gone (a killed run), and
-- that the status printed while the runs go on shows them running.
--   grainlab study_small.lua exe=GRAINLAB examples=EXAMPLES_DIR out=DIR
local p = grainlab.params{exe = "", examples = "", out = "study-small"}
if p.exe == "" or p.examples == "" then error("give exe= and examples=") end
local h5 = require("h5read")
local function want(cond, text) if not cond then error(text, 2) end print("ok: " .. text) end
local function finite(x) return type(x) == "number" and x == x and x ~= math.huge and x ~= -math.huge end
local function run(args)
    local cmd = string.format("%q %q/study.lua out=%q %s 2>&1", p.exe, p.examples, p.out, args)
    local pipe = assert(io.popen(cmd))
    local output = pipe:read("a")
    if not pipe:close() then error("the study failed: " .. cmd .. "\n" .. output) end
    return output
end
local function mtime(path)
    local pipe = assert(io.popen("stat -c %Y.%y " .. string.format("%q", path)))
    local t = pipe:read("a")
    pipe:close()
    return t
end
-- A dataset of results.h5 (h5dump, full precision).
local function dataset(file, path)
    local dump = assert(io.popen(string.format("h5dump -m %%.17g -d %s %q 2>&1", path, file))):read("a")
    local values = {}
    for x in (dump:match("DATA%s*{(.*)}") or ""):gsub("%(%d+%):", ""):gmatch("[-%w%.+]+") do
        values[#values + 1] = tonumber(x) or (x:lower():match("nan") and 0 / 0) or x
    end
    if #values == 0 then error("no values in " .. path .. " of " .. file .. ":\n" .. dump, 2) end
    return values
end

os.execute(string.format("rm -rf %q", p.out))
local args = "tests=biaxial families=clumps,disks deltas=1.10 seeds=2 biaxial_count=600 inertial_number=1e-4 "
             .. "biaxial_extra=final_strain=0.02 jobs=2"
local first = run(args .. " every=1")
want(first:match("4 runs: 4 done, 0 running, 0 stopped"), "4 runs (2 experiments x 2 seeds) done by GNU parallel")
-- The status while they ran (every second): runs seen running, each with its log's last line.
want(first:match("runs: [0-3] done, [12] running") and first:match("\n  running  biaxial%-"),
     "the status while the runs went on: done / running / pending and each running run")
want(io.open(p.out .. "/study.sbatch") and io.open(p.out .. "/joblog.txt"), "the Slurm array script and parallel's joblog")

-- Each table entry against the runs' own attributes.
local runs = {}
for line in io.lines(p.out .. "/experiments.tsv") do
    local name, _, _, _, _, family, _, seed, dir = line:match("^([^\t]*)\t([^\t]*)\t([^\t]*)\t([^\t]*)\t([^\t]*)\t"
                                                              .. "([^\t]*)\t([^\t]*)\t([^\t]*)\t([^\t]*)$")
    if name ~= "name" then runs[#runs + 1] = {family = family, seed = seed, dir = dir} end
end
want(#runs == 4, "experiments.tsv lists the 4 runs")
local results = p.out .. "/results.h5"
for _, family in ipairs{"clumps", "disks"} do
    for _, key in ipairs{"q_max", "q_res", "E", "nu", "eps_v_max"} do
        local v = {}
        for _, r in ipairs(runs) do
            if r.family == family then v[#v + 1] = h5.attribute(r.dir .. "/history.h5", key) end
        end
        local mean = (v[1] + v[2]) / 2
        local sd = math.abs(v[1] - v[2]) / math.sqrt(2)   -- sample standard deviation (n - 1) of two values
        local m = dataset(results, "/biaxial/" .. family .. "/" .. key .. "/mean")[1]
        local s = dataset(results, "/biaxial/" .. family .. "/" .. key .. "/spread")[1]
        local n = dataset(results, "/biaxial/" .. family .. "/" .. key .. "/seeds")[1]
        -- Both are doubles from the same numbers: only the summation order differs (round-off).
        want(finite(m) and finite(s) and n == 2 and math.abs(m - mean) <= 1e-12 * math.abs(mean)
             and math.abs(s - sd) <= 1e-9 * math.abs(mean),
             string.format("%s %s: %.6g +- %.3g over 2 seeds = the runs' mean and spread", family, key, m, s))
    end
end
local md = assert(io.open(p.out .. "/results.md")):read("a")
want(md:match("q_max %[MPa%]") and md:match("RL") and md:match("CP") and not md:lower():match("nan")
     and not md:match("PARTIAL"), "results.md: the table with both families, no NaN, not partial")
want(md:match("Conditions the results assume") and md:match("| CP | 2/2; ") and md:match("| RL | 2/2; ")
     and md:match("Every run held them"), "results.md: every run's confining stress held and consolidation converged")
for _, f in ipairs{"biaxial_clumps.png", "biaxial_disks.png"} do
    local png = assert(io.open(p.out .. "/figures/" .. f, "rb"))
    local head = png:read(8)
    local size = png:seek("end")
    png:close()
    want(head == "\137PNG\r\n\26\n" and size > 10000, string.format("figure %s (%d bytes)", f, size))
end

-- A rerun skips the done runs; a run without `done` (killed) is run again.
local kept, redo = runs[1].dir .. "/history.h5", runs[4].dir
local kept_time = mtime(kept)
os.remove(redo .. "/done")
local second = run(args)
want(second:match("4 runs: 3 done, 0 running, 1 stopped"), "the rerun sees 3 done and 1 stopped run")
want(second:match("4 runs: 4 done") and mtime(kept) == kept_time and io.open(redo .. "/done"),
     "the rerun ran only the stopped run: the others' histories untouched, all 4 done")
print("study_small: ok")

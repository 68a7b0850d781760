-- The paper's study in one command: 5 clump spacings (CP) and their 5
-- equivalent rolling frictions (RL, mu_r from delta by the exact equal-area
-- formula), each in the biaxial and the simple shear test, several seeds,
-- full size, as separate grainlab runs under GNU parallel; then the
-- collector's table and figures (scripts/collect_study.py).
--   grainlab examples/study.lua                                 everything, out/study, all cores
--   grainlab examples/study.lua out=/work/runs/study jobs=2 nice=5
--   grainlab examples/study.lua action=status                   done / running / stopped / pending, ETA
--   grainlab examples/study.lua action=list                     only the job list and the sbatch script
--   grainlab examples/study.lua action=collect                  only the table and figures (what is done)
-- A rerun skips every run whose folder has `done`; a killed study resumes
-- where it was (the runs that were running start again). The job list,
-- out/jobs.txt, runs as well under `parallel < out/jobs.txt` or as a Slurm
-- job array: `sbatch out/study.sbatch`, then action=collect.
local study = require("grainlab.study")

local p = grainlab.params{
    out = "out/study",
    runs = "",                  -- the run folders (default <out>/runs); studies sharing it share runs
    action = "run",             -- "run", "list", "status" or "collect"
    tests = "biaxial,simple_shear",
    families = "clumps,disks",  -- clumps: CP; disks: RL with the equivalent mu_r of each delta
    deltas = "0.49,0.79,1.10,1.45,1.76",
    seeds = 3,                  -- seeds 1..seeds
    biaxial_count = 5792,
    shear_count = 5148,
    inertial_number = 3e-5,      -- the rate for 3% on the peak strength (docs/study.md)
    biaxial_extra = "",         -- further key=value for every biaxial run, e.g. "final_strain=0.03"
    shear_extra = "",           -- further key=value for every simple shear run, e.g. "final_gamma=0.05"
    jobs = 0,                   -- runs at once (0: the core count)
    nice = 0,                   -- niceness of the runs
    every = 60,                 -- seconds between two status prints while the runs go on
}

local list = study.list

-- "k=v k2=v2" into a table (numbers stay strings: the example parses them).
local function pairs_of(text)
    local t = {}
    for k, v in text:gmatch("([%w_]+)=(%S+)") do t[k] = tonumber(v) or v end
    return t
end

local plan = study.plan{out = p.out, runs = p.runs ~= "" and p.runs or nil, examples = study.folder_of(arg[0])}
local example_of = {biaxial = "biaxial", simple_shear = "simple_shear"}
for _, test in ipairs(list(p.tests)) do
    if not example_of[test] then error("tests: unknown test '" .. test .. "' (biaxial, simple_shear)") end
    local extra = pairs_of(test == "biaxial" and p.biaxial_extra or p.shear_extra)
    -- Seeds outermost: a study stopped early has every experiment at the first seeds.
    for seed = 1, p.seeds do
        for _, family in ipairs(list(p.families)) do
            if family ~= "clumps" and family ~= "disks" then error("families: unknown family '" .. family .. "'") end
            for _, delta in ipairs(list(p.deltas)) do
                local params = {family = family, delta = tonumber(delta), seed = seed,
                                count = test == "biaxial" and p.biaxial_count or p.shear_count,
                                inertial_number = p.inertial_number}
                for k, v in pairs(extra) do params[k] = v end
                plan:add{example = example_of[test], params = params, group = "paper"}
            end
        end
    end
end
plan:main{action = p.action, jobs = p.jobs, nice = p.nice, every = p.every, collector = "collect_study.py"}

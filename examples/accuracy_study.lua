-- What accuracy costs in time: the biaxial and simple shear tests of delta
-- 1.10 (CP) and its equivalent mu_r (RL, exact formula: 0.136), one knob at
-- a time against its most accurate setting, the others at the study's
-- setting, as separate grainlab runs under GNU parallel (grainlab.study);
-- then scripts/collect_accuracy.py (error against wall time, recommended settings).
--   grainlab examples/accuracy_study.lua out=out/accuracy runs=out/study/runs   share the study's runs
--   grainlab examples/accuracy_study.lua knobs=rate tests=biaxial               one knob, one test
--   grainlab examples/accuracy_study.lua action=status | list | collect
-- Knobs (values; the reference, i.e. most accurate, first in `reference`):
--   rate       inertial number (rates=, reference the smallest)      seeds: rate_seeds
--   dt_safety  time step safety factor (dt_safeties=, reference the smallest)
--   damping    local damping during shear (dampings=; "0+v" = none, with viscous normal
--              damping `viscous` of critical during shear), reference the study's 0.7;
--              generation and consolidation keep 0.7 and no viscous damping, so every
--              value shears the same sample (without local damping the consolidation's
--              servos do not settle to their 0.5% in 2e6 steps, and with viscous damping
--              on top of it the clumps' did not either: 1.1% after 2e6 steps)
--   skin       neighbour-list skin over the mean radius (skins=), reference 0.2
--   kr         rolling stiffness, disks only: 500 N m per body, or 0 = k_s R_r^2 per contact
--   size       grains (sizes= for the biaxial test, shear_sizes= for simple shear), reference the largest
--   every knob but rate: seeds 1..knob_seeds, inertial number base_rate.
local study = require("grainlab.study")

local p = grainlab.params{
    out = "out/accuracy",
    runs = "",                  -- the run folders (default <out>/runs); give the study's to share its runs
    action = "run",             -- "run", "list", "status" or "collect"
    tests = "biaxial,simple_shear",
    families = "clumps,disks",
    delta = 1.10,
    knobs = "rate,dt_safety,damping,skin,kr,size",
    rates = "1e-3,3e-4,1e-4,3e-5",
    rate_seeds = 3,
    base_rate = 1e-4,           -- the inertial number of every other knob's runs
    knob_seeds = 3,             -- several: a knob that grows another sample is judged against the seeds' scatter
    dt_safeties = "0.4,0.8,0.95",
    dampings = "0.7,0.3,0+v",
    viscous = 0.1,              -- the viscous normal damping ratio of "0+v"
    skins = "0.1,0.2,0.5",
    krs = "500,0",
    sizes = "1500,5792,12000",
    shear_sizes = "1500,5148",
    knob_tests = "biaxial,simple_shear",  -- the tests the knobs other than rate run in
    biaxial_count = 5792,
    shear_count = 5148,
    jobs = 0,
    nice = 0,
    every = 60,                 -- seconds between two status prints while the runs go on
}

local list = study.list
local function numbers(text)
    local out = {}
    for _, item in ipairs(list(text)) do out[#out + 1] = tonumber(item) or error("not a number: '" .. item .. "'") end
    return out
end
local function has(items, x)
    for _, v in ipairs(items) do if v == x then return true end end
    return false
end

local mean_radius = 0.875e-3
local plan = study.plan{out = p.out, runs = p.runs ~= "" and p.runs or nil, examples = study.folder_of(arg[0])}
local tests, knobs, knob_tests = list(p.tests), list(p.knobs), list(p.knob_tests)

local function add(test, family, seed, knob, value, changes, rate)
    local params = {family = family, delta = p.delta, seed = seed, inertial_number = rate or p.base_rate,
                    count = test == "biaxial" and p.biaxial_count or p.shear_count}
    for k, v in pairs(changes) do params[k] = v end
    plan:add{example = test, params = params, group = "accuracy", knob = knob, value = value}
end

-- The rate first (it matters most), all seeds; then the other knobs.
for _, test in ipairs(tests) do
    for _, family in ipairs(list(p.families)) do
        if has(knobs, "rate") then
            for seed = 1, p.rate_seeds do
                for _, I in ipairs(numbers(p.rates)) do add(test, family, seed, "rate", string.format("%g", I), {}, I) end
            end
        end
        if has(knob_tests, test) then
            for seed = 1, p.knob_seeds do
                if has(knobs, "dt_safety") then
                    for _, f in ipairs(numbers(p.dt_safeties)) do
                        add(test, family, seed, "dt_safety", string.format("%g", f), {dt_safety = f ~= 0.8 and f or nil})
                    end
                end
                if has(knobs, "damping") then
                    for _, d in ipairs(list(p.dampings)) do
                        local changes = d == "0+v" and {shear_damping = 0, shear_viscous = p.viscous}
                                        or {shear_damping = tonumber(d) ~= 0.7 and tonumber(d) or nil}
                        add(test, family, seed, "damping", d, changes)
                    end
                end
                if has(knobs, "skin") then
                    for _, s in ipairs(numbers(p.skins)) do
                        add(test, family, seed, "skin", string.format("%g", s),
                            {skin = s ~= 0.2 and s * mean_radius or nil})
                    end
                end
                if has(knobs, "kr") and family == "disks" then
                    for _, kr in ipairs(numbers(p.krs)) do
                        add(test, family, seed, "kr", string.format("%g", kr), {kr = kr ~= 500 and kr or nil})
                    end
                end
                if has(knobs, "size") then
                    for _, n in ipairs(numbers(test == "biaxial" and p.sizes or p.shear_sizes)) do
                        add(test, family, seed, "size", string.format("%d", n), {count = math.tointeger(n) or n})
                    end
                end
            end
        end
    end
end
plan:main{action = p.action, jobs = p.jobs, nice = p.nice, every = p.every, collector = "collect_accuracy.py"}

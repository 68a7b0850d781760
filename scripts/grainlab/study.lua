-- A study as a job list: one command line per run of an example script,
-- each writing its own folder (history.h5 with its parameters and results as
-- attributes, and the run's log), run by GNU parallel on one machine or as a
-- Slurm job array. Nothing else is home-made.
--   local study = require("grainlab.study")
--   local plan = study.plan{out = "out/study", runs = "out/study/runs"}   -- runs: where the run folders go
--   plan:add{example = "biaxial", params = {family = "clumps", delta = 1.1, seed = 1, count = 5792}, group = "paper"}
--   plan:write()            -- out/jobs.txt, out/experiments.tsv, out/study.sbatch
--   plan:status()           -- per run and overall: done / running / pending / stopped, ETA
--   plan:run{jobs = 2, nice = 5, every = 60}   -- GNU parallel over jobs.txt, the status every 60 s;
--                                              -- returns the number of failed runs
--   plan:main{action = "run" | "list" | "status" | "collect", jobs =, nice =, collector = "collect_study.py"}
--       what a study script does last: write, then status / run / collect (scripts/<collector> OUT)
-- A run's folder is named from its parameters (the same parameters give the
-- same folder, so two studies sharing `runs` share their runs). The job line
-- skips a run whose folder has `done`, which is written (touch, after the
-- example exited with 0, i.e. after its HDF5 was closed with the results)
-- and nothing else: a killed run has no `done` and is run again from the
-- start; a rerun of the study runs only what has no `done`.
local options = require("grainlab.options")
local study = {}

local function shell_output(cmd)
    local pipe = assert(io.popen(cmd))
    local text = pipe:read("a")
    pipe:close()
    return (text:gsub("%s+$", ""))
end

-- Absolute path (the folder need not exist yet).
local function absolute(path)
    if path:sub(1, 1) == "/" then return path end
    return shell_output("pwd") .. "/" .. path
end
study.absolute = absolute

-- "a,b, c" -> {"a", "b", "c"} (a list parameter of a study script).
function study.list(text)
    local out = {}
    for item in text:gmatch("[^,%s]+") do out[#out + 1] = item end
    return out
end

-- The absolute folder of a file (a study script's own: study.folder_of(arg[0])).
function study.folder_of(path)
    return absolute(path):match("^(.*)/[^/]*$")
end

-- The grainlab executable running this script (the shell's parent process).
function study.executable()
    return shell_output("readlink -f /proc/$PPID/exe")
end

-- Folder name from the parameters: the example, then the keys in a fixed order.
local key_order = {"family", "delta", "mu_r", "inertial_number", "count", "dt_safety", "damping", "shear_damping",
                   "viscous", "shear_viscous", "skin", "kr", "seed"}
local key_tag = {family = "", delta = "d", mu_r = "mur", inertial_number = "I", count = "n", dt_safety = "dts",
                 damping = "ld", shear_damping = "sld", viscous = "vd", shear_viscous = "svd", skin = "skin", kr = "kr",
                 seed = "s"}

local function format_value(v)
    if type(v) == "number" then return string.format("%.6g", v) end
    return tostring(v)
end

function study.name(example, params)
    local parts, known = {example}, {}
    for _, k in ipairs(key_order) do
        known[k] = true
        if params[k] ~= nil then parts[#parts + 1] = key_tag[k] .. format_value(params[k]) end
    end
    local rest = {}
    for k in pairs(params) do if not known[k] then rest[#rest + 1] = k end end
    table.sort(rest)
    for _, k in ipairs(rest) do parts[#parts + 1] = k .. format_value(params[k]) end
    return (table.concat(parts, "-"):gsub("[^%w%.%-_+]", "_"))
end

local Plan = {}
Plan.__index = Plan

function study.plan(opts)
    local o = options.check("study.plan", opts, {
        out = {type = "string", required = true},
        runs = {type = "string"},
        grainlab = {type = "string"},
        examples = {type = "string"},
        fixed = {type = "table"},   -- key=value given to every run (e.g. {frames = 0, plot = false})
    })
    local out = absolute(o.out)
    local plan = setmetatable({out = out, runs = absolute(o.runs or (out .. "/runs")),
                               grainlab = o.grainlab or study.executable(),
                               examples = absolute(o.examples or (grainlab.scripts_dir .. "/../examples")),
                               fixed = o.fixed or {frames = 0, plot = false}, runs_list = {}, by_name = {}}, Plan)
    return plan
end

-- A run of examples/<example>.lua with these key=value parameters; group and
-- tags (a table of strings/numbers) go into experiments.tsv for the collector.
function Plan:add(opts)
    local o = options.check("plan:add", opts, {
        example = {type = "string", required = true},
        params = {type = "table", required = true},
        group = {type = "string", default = ""},
        knob = {type = "string", default = ""},
        value = {type = "string", default = ""},
    })
    local name = study.name(o.example, o.params)
    local run = {name = name, example = o.example, params = o.params, group = o.group, knob = o.knob, value = o.value,
                 dir = self.runs .. "/" .. name}
    -- A run already listed (by another group) is listed once more for that group's rows but run once.
    if not self.by_name[name] then
        self.by_name[name] = run
        self.runs_list[#self.runs_list + 1] = run
    end
    self.rows = self.rows or {}
    self.rows[#self.rows + 1] = run
    return run
end

local function quote(s) return "'" .. tostring(s):gsub("'", "'\\''") .. "'" end

function Plan:command(run)
    local args = {}
    local keys = {}
    for k in pairs(run.params) do keys[#keys + 1] = k end
    table.sort(keys)
    for _, k in ipairs(keys) do args[#args + 1] = quote(k .. "=" .. format_value(run.params[k])) end
    local fixed = {}
    for k in pairs(self.fixed) do fixed[#fixed + 1] = k end
    table.sort(fixed)
    for _, k in ipairs(fixed) do
        if run.params[k] == nil then args[#args + 1] = quote(k .. "=" .. format_value(self.fixed[k])) end
    end
    -- flock (util-linux) holds <dir>/lock while the run lives (released when it dies, however it
    -- dies): the status tells a running run from a killed one, and a second runner of the same
    -- run fails at once instead of writing into the same folder.
    return string.format('D=%s; test -e "$D/done" || { mkdir -p "$D" && flock -n "$D/lock" %s %s %s out="$D" '
                         .. '> "$D/log" 2>&1 && touch "$D/done"; }', quote(run.dir), quote(self.grainlab),
                         quote(self.examples .. "/" .. run.example .. ".lua"), table.concat(args, " "))
end

-- Written beside and renamed over: a runner reading the old file (GNU parallel
-- reads jobs.txt as it goes) keeps reading the old one.
local function write_file(path, text)
    local f = assert(io.open(path .. ".new", "w"))
    f:write(text)
    f:close()
    assert(os.rename(path .. ".new", path))
end

function Plan:write()
    os.execute("mkdir -p " .. quote(self.out) .. " " .. quote(self.runs))
    local lines = {}
    for _, run in ipairs(self.runs_list) do lines[#lines + 1] = self:command(run) end
    write_file(self.out .. "/jobs.txt", table.concat(lines, "\n") .. "\n")
    local tsv = {"name\texample\tgroup\tknob\tvalue\tfamily\tdelta\tseed\tdir"}
    for _, run in ipairs(self.rows) do
        tsv[#tsv + 1] = table.concat({run.name, run.example, run.group, run.knob, run.value,
                                      tostring(run.params.family or ""), format_value(run.params.delta or ""),
                                      format_value(run.params.seed or ""), run.dir}, "\t")
    end
    write_file(self.out .. "/experiments.tsv", table.concat(tsv, "\n") .. "\n")
    write_file(self.out .. "/study.sbatch", table.concat({
        "#!/bin/bash",
        "# Generated by grainlab's study driver (scripts/grainlab/study.lua): one Slurm array task per line of",
        "# jobs.txt, each a separate grainlab run that skips itself when its folder has `done`.",
        "#   sbatch " .. self.out .. "/study.sbatch",
        "#SBATCH --job-name=grainlab-study",
        string.format("#SBATCH --array=1-%d", #lines),
        "#SBATCH --ntasks=1",
        "#SBATCH --cpus-per-task=1",
        "#SBATCH --output=" .. self.out .. "/slurm-%A_%a.out",
        'eval "$(sed -n "${SLURM_ARRAY_TASK_ID}p" ' .. quote(self.out .. "/jobs.txt") .. ')"',
        ""}, "\n"))
    return #lines
end

local function exists(path)
    local f = io.open(path, "r")
    if f then f:close() return true end
    return false
end

local function read_all(path)
    local f = io.open(path, "r")
    if not f then return nil end
    local text = f:read("a")
    f:close()
    return text
end

-- A run's state: "done", "running" (its history's lock is held), "stopped"
-- (started, not done, not running: killed or failed; the log says which), or
-- "pending"; with the log's last line (the run's progress) and the wall time of a done run.
function Plan:state(run)
    if exists(run.dir .. "/done") then
        local log = read_all(run.dir .. "/log") or ""
        return "done", nil, tonumber(log:match("([%d%.]+) s wall in all"))
    end
    local log = read_all(run.dir .. "/log")
    if not log then return "pending" end
    local last = ""
    for line in log:gmatch("[^\r\n]+") do last = line end
    local lock = run.dir .. "/lock"
    if exists(lock) and not os.execute("flock -n " .. quote(lock) .. " true") then return "running", last end
    return "stopped", last
end

-- Prints each run that is not pending and the totals; returns the counts.
function Plan:status(opts)
    local o = options.check("plan:status", opts or {}, {jobs = {type = "integer", default = 1},
                                                          quiet = {type = "boolean", default = false}})
    local count = {done = 0, running = 0, stopped = 0, pending = 0}
    local wall, n_wall = 0, 0
    for _, run in ipairs(self.runs_list) do
        local state, last, seconds = self:state(run)
        count[state] = count[state] + 1
        if seconds then wall, n_wall = wall + seconds, n_wall + 1 end
        if not o.quiet and state ~= "pending" and state ~= "done" then
            print(string.format("  %-8s %s  %s", state, run.name, last or ""))
        end
    end
    local left = count.running + count.stopped + count.pending
    local eta = n_wall > 0 and left * (wall / n_wall) / o.jobs or nil
    print(string.format("study %s: %d runs: %d done, %d running, %d stopped (killed or failed), %d pending%s",
                        self.out, #self.runs_list, count.done, count.running, count.stopped, count.pending,
                        eta and string.format("; mean wall time of a done run %.0f s, ETA about %.0f min at %d jobs",
                                              wall / n_wall, eta / 60, o.jobs) or ""))
    count.wall_mean = n_wall > 0 and wall / n_wall or nil
    return count
end

-- GNU parallel over jobs.txt: up to `jobs` runs at once (0: the core count),
-- each at `nice`; its joblog has every run's exit status and time. While it
-- runs, the status (each running run's last progress line, the totals and the
-- ETA) is printed every `every` seconds. Returns the number of failed runs.
function Plan:run(opts)
    local o = options.check("plan:run", opts or {}, {
        jobs = {type = "integer", default = 0, check = options.at_least(0)},
        nice = {type = "integer", default = 0, check = options.closed(0, 19)},
        every = {type = "integer", default = 60, check = options.at_least(1)},
    })
    local jobs = o.jobs > 0 and o.jobs or tonumber(shell_output("nproc"))
    local rc_file = self.out .. "/parallel.rc"
    os.remove(rc_file)
    local cmd = string.format("nice -n %d parallel --will-cite --jobs %d --joblog %s < %s", o.nice, jobs,
                              quote(self.out .. "/joblog.txt"), quote(self.out .. "/jobs.txt"))
    print("study: " .. cmd)
    local t0 = grainlab.clock()
    local last = t0
    os.execute(string.format("(%s; echo $? > %s) &", cmd, quote(rc_file)))
    while not exists(rc_file) do
        os.execute("sleep " .. math.min(o.every, 5))
        if not exists(rc_file) and grainlab.clock() - last >= o.every then
            last = grainlab.clock()
            print(string.format("study: %.0f s", last - t0))
            self:status{jobs = jobs}
            io.stdout:flush()
        end
    end
    local code = tonumber(read_all(rc_file)) or 1
    print(string.format("study: GNU parallel ended after %.1f s wall (%s)", grainlab.clock() - t0,
                        code == 0 and "every run succeeded" or string.format("%d run(s) failed: see their log", code)))
    return code
end

function Plan:main(opts)
    local o = options.check("plan:main", opts, {
        action = {type = "string", default = "run", one_of = {"run", "list", "status", "collect"}},
        jobs = {type = "integer", default = 0, check = options.at_least(0)},
        nice = {type = "integer", default = 0, check = options.closed(0, 19)},
        collector = {type = "string", required = true},
        every = {type = "integer", default = 60, check = options.at_least(1)},
    })
    local jobs = o.jobs > 0 and o.jobs or tonumber(shell_output("nproc"))
    if o.action == "status" then   -- reads only: a study running in the same folder is left as it is
        self:status{jobs = jobs}
        return 0
    end
    local n = self:write()
    print(string.format("study: %d runs; job list %s/jobs.txt, Slurm array %s/study.sbatch, experiments %s",
                        n, self.out, self.out, "experiments.tsv"))
    if o.action == "list" then return 0 end
    local failed = 0
    if o.action == "run" then
        self:status{jobs = jobs, quiet = true}
        failed = self:run{jobs = jobs, nice = o.nice, every = o.every}
        self:status{jobs = jobs}
    end
    local collect = string.format("/usr/bin/python3 %s %s", quote(grainlab.scripts_dir .. "/" .. o.collector),
                                  quote(self.out))
    print("study: " .. collect)
    if not os.execute(collect) then options.fail("plan:main", "the collector failed: " .. collect) end
    if failed > 0 then os.exit(1) end
    return 0
end

return study

-- Whole-run benchmark: what do the usual outputs cost?
-- Claim checked: "VTK frames every 1% of a run and HDF5 history every 100
-- steps cost <= 5% of the run".
--   build/grainlab bench/output_overhead.lua [steps=20000] [repeats=3] [variants=none,all,vtk,hdf5]
--   bench/output_overhead.sh                 (writes bench/results/output.csv)
--
-- A dense frictional packing (5792 disks, radius 0.75-1.0 mm, kn 5e8, ks 2.5e8,
-- mu 0.5, local damping 0.7, 90 x 180 mm, radius expansion to porosity 0.14)
-- is made once and slowly compressed by the top wall; the compressing state is
-- checkpointed, and every measurement restores that checkpoint (bit-identical
-- start) and runs the same number of steps with one output variant:
--   none   no output
--   all    VTK frames every steps/frames steps (particles, walls, contacts)
--          + HDF5 history every history_every steps (built-in columns and
--          wall stresses, Love-Weber stress, porosity, strain, unbalanced ratio)
--   vtk    the VTK frames only
--   hdf5   the history only
-- and, to take the history apart (not in the default list):
--   hdf5_builtin  the history with its built-in columns only (no Lua columns)
--   batch         no output, but a no-op Lua callback every history_every
--                 steps: the cost of running in batches of that many steps
-- Variants alternate inside each repeat (none, all, none, all, ...) and the
-- medians are compared, as the machine is shared and noisy. Only the run is
-- timed: observer set-up, scene:run and scene:close (flush, last frame).
-- The end states must hash the same in every variant (outputs change nothing).
--
-- Outputs go to <out>/<variant>/ (the last repeat's files are kept); the
-- benchmark deletes only directories it made itself (marked by a
-- .grainlab-bench file) and its own start checkpoint.
local sample = require("grainlab.sample")
local biaxial = require("grainlab.biaxial")

local p = grainlab.params{
    count = 5792,            -- disks
    porosity = 0.14,         -- radius-expansion target (the full-size bench packing is at 0.134)
    seed = 1,
    steps = 100000,          -- steps per measured run (the full-size biaxial shear is 121k)
    repeats = 3,             -- measurements per variant (medians)
    frames = 100,            -- VTK frames per run (every steps/frames steps)
    history_every = 100,     -- HDF5 history row every N steps
    strain_rate = 0.5,       -- top wall compression [1/s], as in bench/dense_packing.cpp
    warmup = 2000,           -- steps of compression before the checkpoint
    variants = "none,all,vtk,hdf5",   -- comma-separated, from none, all, vtk, hdf5, hdf5_builtin, batch
    compress = "lz4",        -- VTK array compression: lz4, zlib, none
    out = "out/bench-output",
    csv = "",                -- also write the CSV rows here (default <out>/output.csv)
}
local csv_path = p.csv ~= "" and p.csv or (p.out .. "/output.csv")

-- Wall clock from grainlab.clock (os.clock, printed beside it, is the CPU time
-- of every thread, VTK's pool included).
local wall_clock = grainlab.clock

local function sh(cmd)
    local f = assert(io.popen(cmd))
    local s = f:read("a")
    f:close()
    return s
end

local function exists(path)
    local f = io.open(path, "r")
    if f then f:close() return true end
    return false
end

local marker = ".grainlab-bench"
local function fresh_dir(dir)
    if exists(dir) then
        if not exists(dir .. "/" .. marker) then
            error(dir .. " exists and was not made by this benchmark (no " .. marker .. "); choose another out=")
        end
        assert(os.execute(string.format("rm -rf %q", dir)))
    end
    assert(os.execute(string.format("mkdir -p %q", dir)))
    assert(io.open(dir .. "/" .. marker, "w")):close()
end

local known = {none = true, all = true, vtk = true, hdf5 = true, hdf5_builtin = true, batch = true}
local variants = {}
for v in p.variants:gmatch("[^,%s]+") do
    if not known[v] then error("variants: unknown variant '" .. v .. "' (none, all, vtk, hdf5, hdf5_builtin, batch)") end
    variants[#variants + 1] = v
end
assert(#variants > 0, "variants: give at least one")
if p.repeats < 1 or p.steps < 1 or p.frames < 1 or p.history_every < 1 then
    error("steps, repeats, frames and history_every must be >= 1")
end
local vtk_every = math.max(1, p.steps // p.frames)

-- The starting state, made once ------------------------------------------------
os.execute(string.format("mkdir -p %q", p.out))
local start_file = p.out .. "/start.ckpt.h5"
local width = 0.09 * math.sqrt(p.count / 5792)
local height = 2 * width
do
    local t0 = wall_clock()
    local scene = grainlab.scene{local_damping = 0.7}
    local grain = scene:material{density = 2650, kn = 5e8, ks = 2.5e8, friction = 0.5}
    local walls = scene:box{xmin = 0, ymin = 0, xmax = width, ymax = height, material = grain}
    sample.generate{scene = scene, material = grain, region = {0, 0, width, height}, count = p.count,
                    radius = {0.75e-3, 1.0e-3}, porosity = p.porosity, seed = p.seed}
    walls.top:set_velocity(0, -p.strain_rate * height)
    scene:step(p.warmup)
    scene:checkpoint(start_file, {top = walls.top:id(), bottom = walls.bottom:id(), left = walls.left:id(),
                                  right = walls.right:id()})
    print(string.format("packing: %d disks in %.1f x %.1f mm, dt %.3g s, coordination %.2f, %d contacts; "
                        .. "%d steps of compression at %g 1/s before the checkpoint (%.1f s to make)",
                        scene:count(), width * 1e3, height * 1e3, scene:dt(), scene:coordination(),
                        scene:contact_count(), p.warmup, p.strain_rate, wall_clock() - t0))
end

-- One measurement ----------------------------------------------------------------
local function find_walls(scene, ids)
    local w = {}
    for _, wall in ipairs(scene:walls()) do
        for name, id in pairs(ids) do
            if wall:id() == math.tointeger(id) then w[name] = wall end
        end
    end
    return w
end

local function history_columns(scene, walls, solid)
    -- One evaluation per row, shared by the columns (a column is a function each).
    local at, s = -1, nil
    local function state()
        if scene:steps() ~= at then
            at = scene:steps()
            local w, h = biaxial.dimensions(walls)
            local syy, sxx = biaxial.wall_stresses(walls)
            local txx, tyy, txy = scene:stress(w * h)
            s = {wall_sxx = sxx, wall_syy = syy, sxx = txx, syy = tyy, sxy = txy, width = w, height = h,
                 porosity = 1 - solid / (w * h), eps_axial = (height - h) / height,
                 unbalanced = scene:unbalanced_force_ratio()}
        end
        return s
    end
    local columns = {}
    for _, name in ipairs{"wall_sxx", "wall_syy", "sxx", "syy", "sxy", "width", "height", "porosity", "eps_axial",
                          "unbalanced"} do
        columns[name] = function() return state()[name] end
    end
    return columns
end

local function measure(variant)
    local dir = p.out .. "/" .. variant
    fresh_dir(dir)
    os.execute("sync")   -- flush the previous run's frames now, not during this one
    local scene, data = grainlab.restore(start_file)
    local walls = find_walls(scene, data)
    local solid = scene:solid_area()
    collectgarbage()
    collectgarbage("stop")   -- no Lua GC pause lands in one run and not another

    local w0, c0 = wall_clock(), os.clock()
    if variant == "all" or variant == "vtk" then
        scene:vtk{dir = dir, name = "frames", every = vtk_every, compress = p.compress}
    end
    if variant == "all" or variant == "hdf5" then
        scene:history{file = dir .. "/history.h5", every = p.history_every,
                      columns = history_columns(scene, walls, solid)}
    end
    if variant == "hdf5_builtin" then
        scene:history{file = dir .. "/history.h5", every = p.history_every}
    end
    if variant == "batch" then scene:every(p.history_every, function() end) end
    local taken = scene:run{steps = p.steps}
    scene:close()
    local c1, w1 = os.clock(), wall_clock()

    collectgarbage("restart")
    assert(taken == p.steps, "run stopped early")
    local frames = tonumber(sh(string.format("find %q -name 'frames_particles_*.vtp' | wc -l", dir)))
    local rows = 0
    if exists(dir .. "/history.h5") then
        local header = sh(string.format("h5dump -H -d /history/step %q", dir .. "/history.h5"))
        rows = tonumber(header:match("DATASPACE%s+SIMPLE%s+{%s+%(%s*(%d+)%s*%)")) or -1
    end
    local bytes = 0
    for size in sh(string.format("find %q -type f ! -name %q -printf '%%s\\n'", dir, marker)):gmatch("%d+") do
        bytes = bytes + tonumber(size)
    end
    return {variant = variant, wall = w1 - w0, cpu = c1 - c0, frames = frames, rows = rows, bytes = bytes,
            hash = scene:state_hash(), disks = scene:count(), contacts = scene:contact_count()}
end

-- Measurements, alternating variants ---------------------------------------------
local header = "variant,run,steps,disks,wall_s,cpu_s,vtk_frames,history_rows,bytes,overhead_pct"
local lines = {header}
print(header)
local results = {}
for _, v in ipairs(variants) do results[v] = {} end
local hash
for run = 1, p.repeats do
    -- Each round starts one variant further on: on a shared machine a slow
    -- spell then hits different variants in different rounds.
    for i = 1, #variants do
        local v = variants[(i + run - 2) % #variants + 1]
        local r = measure(v)
        table.insert(results[v], r)
        hash = hash or r.hash
        if r.hash ~= hash then
            error(string.format("variant %s ended in state %s, not %s: outputs changed the run", v, r.hash, hash))
        end
        local line = string.format("%s,%d,%d,%d,%.3f,%.3f,%d,%d,%d,", v, run, p.steps, r.disks, r.wall, r.cpu,
                                   r.frames, r.rows, r.bytes)
        lines[#lines + 1] = line
        print(line)
    end
end

local function median(list, key)
    local xs = {}
    for _, r in ipairs(list) do xs[#xs + 1] = r[key] end
    table.sort(xs)
    local n = #xs
    return n % 2 == 1 and xs[(n + 1) // 2] or 0.5 * (xs[n // 2] + xs[n // 2 + 1])
end
local function minimum(list, key)
    local m = math.huge
    for _, r in ipairs(list) do m = math.min(m, r[key]) end
    return m
end

-- Rows "median" (the figure quoted) and "min" (least disturbed run) per variant;
-- overhead_pct against the same statistic of "none", from wall-clock time.
print(string.format("summary: %d steps, %d disks (%d contacts at the end), %d runs per variant, end state %s",
                    p.steps, results[variants[1]][1].disks, results[variants[1]][1].contacts, p.repeats, hash))
for _, stat in ipairs{{"median", median}, {"min", minimum}} do
    local name, f = stat[1], stat[2]
    local base_wall = results.none and f(results.none, "wall")
    local base_cpu = results.none and f(results.none, "cpu")
    for _, v in ipairs(variants) do
        local list = results[v]
        local wall, cpu = f(list, "wall"), f(list, "cpu")
        local last = list[#list]
        local over = base_wall and 100 * (wall - base_wall) / base_wall
        local line = string.format("%s,%s,%d,%d,%.3f,%.3f,%d,%d,%d,%s", v, name, p.steps, last.disks, wall, cpu,
                                   last.frames, last.rows, last.bytes, over and string.format("%.2f", over) or "")
        lines[#lines + 1] = line
        print(line)
        print(string.format("  %-6s %-12s wall %7.3f s  cpu %7.3f s%s  %3d VTK frames  %4d history rows  %7.1f MB",
                            name, v, wall, cpu,
                            base_wall and string.format("  overhead wall %+7.2f%%  cpu %+7.2f%%", over,
                                                        100 * (cpu - base_cpu) / base_cpu) or "",
                            last.frames, last.rows, last.bytes / 1e6))
    end
end
if results.none and results.all then
    -- Judged on the fastest round of each: a shared host's slow spells (runs
    -- of the same work take 12.5 s or 17 s) only ever add time, so the
    -- minimum is the estimate of the cost; the medians are printed beside.
    local function fastest(list)
        local m = math.huge
        for _, r in ipairs(list) do m = math.min(m, r.wall) end
        return m
    end
    local over = 100 * (fastest(results.all) - fastest(results.none)) / fastest(results.none)
    local over_median = 100 * (median(results.all, "wall") - median(results.none, "wall")) / median(results.none, "wall")
    print(string.format("claim 'VTK every 1%% + HDF5 every %d steps cost <= 5%% of the run': %s "
                        .. "(%.2f%% fastest against fastest, %.2f%% median against median)",
                        p.history_every, over <= 5 and "holds" or "FAILS", over, over_median))
end

-- Cost per output event, from the medians (wall, and CPU time, which a shared
-- machine disturbs less): what the claim scales with.
if results.none then
    local function cost(list, events)
        return string.format("%.3f ms (cpu %.3f)", 1e3 * (median(list, "wall") - median(results.none, "wall")) / events,
                             1e3 * (median(list, "cpu") - median(results.none, "cpu")) / events)
    end
    local per = {}
    if results.vtk then
        local r = results.vtk[#results.vtk]
        per[#per + 1] = string.format("vtk %s per frame of %.2f MB", cost(results.vtk, r.frames), r.bytes / r.frames / 1e6)
    end
    for _, v in ipairs{"hdf5", "hdf5_builtin"} do
        if results[v] then per[#per + 1] = string.format("%s %s per row", v, cost(results[v], results[v][1].rows)) end
    end
    if results.batch then
        per[#per + 1] = string.format("batch %s per batch", cost(results.batch, p.steps // p.history_every))
    end
    print(string.format("per event, against %.3f ms per step without output: %s", 1e3 * median(results.none, "wall") /
                        p.steps, table.concat(per, "; ")))
end

local f = assert(io.open(csv_path, "w"))
f:write(table.concat(lines, "\n"), "\n")
f:close()
os.remove(start_file)
print("wrote " .. csv_path)

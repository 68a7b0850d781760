-- The first SIGINT stops Lua code that never returns to the run loop (at the
-- top level, in a callback, in `until`, in a history column, under pcall) and
-- a long fill, within a second, with the clean shutdown of an interrupted run:
-- exit code 130, the history closed and readable with its rows.
local p = grainlab.params{exe = "", dir = "."}
local child = arg[0]:gsub("interrupt_lua%.lua$", "interrupt_lua_child.lua")
os.execute(string.format("mkdir -p %q", p.dir))
-- where -> history rows (every 10 steps up to the step where the endless code starts)
local cases = {{"top", 6}, {"callback", 6}, {"until", 6}, {"column", 5}, {"pcall", 6}, {"fill", 1}}
for _, case in ipairs(cases) do
    local where, want_rows = case[1], case[2]
    local file = p.dir .. "/history-" .. where .. ".h5"
    os.remove(file)
    -- SIGINT once the child is in its endless part; a child still alive 30 s
    -- after its start is sent SIGTERM, and killed 2 s later (exit 137).
    local cmd = string.format("exec timeout -k 2 30 %q %q dir=%q where=%s 2>&1", p.exe, child, p.dir, where)
    local pipe = assert(io.popen(cmd))
    local first = pipe:read("l") or ""
    local pid = first:match("^ready (%d+)")
    if not pid then error(where .. ": the child never got to its endless part:\n" .. first .. (pipe:read("a") or "")) end
    local t0 = grainlab.clock()
    os.execute("kill -INT " .. pid)
    local out = pipe:read("a")
    local _, how, code = pipe:close()
    local elapsed = grainlab.clock() - t0
    if how ~= "exit" or code ~= 130 then
        error(string.format("%s: exit %s %s after %.1f s, want 130 (stopped by the first SIGINT):\n%s", where, how,
                            code, elapsed, out))
    end
    -- Within a second, plus the second a history column gets at the shutdown,
    -- plus two for a loaded machine.
    local limit = where == "column" and 4 or 3
    if elapsed > limit then error(string.format("%s: stopped %.1f s after the signal, more than %d s", where, elapsed, limit)) end
    if not out:find("signal 2", 1, true) then error(where .. ": no word of the signal:\n" .. out) end
    local dump = assert(io.popen("h5dump -d /history/step " .. file .. " 2>&1")):read("a")
    local rows = tonumber(dump:match("DATASPACE%s+SIMPLE%s+{%s+%(%s*(%d+)%s*%)"))
    if rows ~= want_rows then
        error(string.format("%s: the history has %s rows, want %d:\n%s\n%s", where, tostring(rows), want_rows, dump, out))
    end
    print(string.format("ok: %s: stopped by the first SIGINT (exit 130, %.1f s), history closed with %d rows", where,
                        elapsed, rows))
end

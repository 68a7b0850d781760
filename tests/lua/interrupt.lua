-- Ctrl-C (SIGINT) during a run: the program exits non-zero after flushing the
-- history and writing a checkpoint, both of which read back.
local p = grainlab.params{exe = "", dir = "."}
local child = arg[0]:gsub("interrupt%.lua$", "interrupt_child.lua")
os.remove(p.dir .. "/interrupt-checkpoint.h5")
-- The child says when it runs (a fixed delay fails on a loaded machine); a
-- child still alive 60 s after its start is stopped by timeout (exit 124 or 137).
local cmd = string.format("exec timeout -k 2 60 %q %q dir=%q 2>&1", p.exe, child, p.dir)
local pipe = assert(io.popen(cmd))
local first = pipe:read("l") or ""
local pid = first:match("^running (%d+)")
if not pid then error("the child did not start running:\n" .. first .. (pipe:read("a") or "")) end
os.execute("kill -INT " .. pid)
local out = pipe:read("a")
local _, how, code = pipe:close()
if how ~= "exit" or code ~= 130 then error("expected the child to stop with 130 after SIGINT, got " .. tostring(code) .. "\n" .. out) end
if not out:find("interrupted by signal 2", 1, true) then error("no interruption message:\n" .. out) end
local scene = grainlab.restore(p.dir .. "/interrupt-checkpoint.h5")
if scene:steps() == 0 then error("the checkpoint holds step 0") end
local dump = assert(io.popen("h5dump -d /history/step " .. p.dir .. "/interrupt-history.h5 2>&1")):read("a")
local rows = tonumber(dump:match("DATASPACE%s+SIMPLE%s+{%s+%(%s*(%d+)%s*%)"))
if not rows or rows < 2 then error("history not readable after the interrupt:\n" .. dump) end
print(string.format("interrupt: checkpoint at step %d, history %d rows", scene:steps(), rows))

-- Runs grainlab on another script and checks its exit status and output:
--   grainlab expect.lua exe=PATH script=PATH [args="k=v ..."] status=fail|ok|N pattern=LUA_PATTERN
--        [absent=LUA_PATTERN] [lines=N]
-- status=N asks for exit code N exactly (fail takes any failure, a crash too).
local p = grainlab.params{exe = "", script = "", args = "", status = "ok", pattern = "", absent = "", lines = 0}
local cmd = string.format("%q %q %s 2>&1", p.exe, p.script, p.args)
local pipe = assert(io.popen(cmd))
local out = pipe:read("a")
local ok, how, code = pipe:close()
local want_code = tonumber(p.status)
if want_code and (how ~= "exit" or code ~= want_code) then
    error(string.format("expected exit code %d from %s, got %s %s; output:\n%s", want_code, cmd, how, code, out))
elseif not want_code and (p.status == "ok") ~= (ok == true) then
    error(string.format("expected status %s from %s, got %s; output:\n%s", p.status, cmd, tostring(ok), out))
end
if p.pattern ~= "" and not out:find(p.pattern) then
    error(string.format("output of %s does not match %q:\n%s", cmd, p.pattern, out))
end
if p.absent ~= "" and out:find(p.absent) then
    error(string.format("output of %s matches %q, which it must not:\n%s", cmd, p.absent, out))
end
local _, lines = out:gsub("\n", "")
if p.lines > 0 and lines > p.lines then
    error(string.format("output of %s has %d lines, more than %d:\n%s", cmd, lines, p.lines, out))
end
print("ok: " .. cmd)

-- Runs grainlab on another script and checks its exit status and output:
--   grainlab expect.lua exe=PATH script=PATH [args="k=v ..."] status=fail|ok pattern=LUA_PATTERN
local p = grainlab.params{exe = "", script = "", args = "", status = "ok", pattern = ""}
local cmd = string.format("%q %q %s 2>&1", p.exe, p.script, p.args)
local pipe = assert(io.popen(cmd))
local out = pipe:read("a")
local ok = pipe:close()
if (p.status == "ok") ~= (ok == true) then
    error(string.format("expected status %s from %s, got %s; output:\n%s", p.status, cmd, tostring(ok), out))
end
if p.pattern ~= "" and not out:find(p.pattern) then
    error(string.format("output of %s does not match %q:\n%s", cmd, p.pattern, out))
end
print("ok: " .. cmd)

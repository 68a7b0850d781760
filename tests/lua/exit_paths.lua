-- However a script ends (end of file, return, error, os.exit with any
-- argument, os.exit inside a callback), every open scene's history is
-- flushed and closed and its VTK writer has written every frame before the
-- process exits, and the exit code is the one asked for.
local p = grainlab.params{exe = "", dir = "."}
local child = arg[0]:gsub("exit_paths%.lua$", "exit_paths_child.lua")

local function rows(file)
    local dump = assert(io.popen("h5dump -d /history/step " .. file .. " 2>&1")):read("a")
    return tonumber(dump:match("DATASPACE%s+SIMPLE%s+{%s+%(%s*(%d+)%s*%)")), dump
end

-- Every file the .pvd lists, complete; returns how many.
local function frames(dir)
    local pvd = io.open(dir .. "/frames.pvd")
    if not pvd then return 0 end
    local text = pvd:read("a")
    pvd:close()
    local n = 0
    for file in text:gmatch('file="([^"]+)"') do
        local f = io.open(dir .. "/" .. file)
        if not f then error("the .pvd lists " .. file .. ", which does not exist") end
        local body = f:read("a")
        f:close()
        if not body:find("</VTKFile>", 1, true) then error(file .. " is incomplete") end
        n = n + 1
    end
    return n
end

-- ending -> exit code, history rows (steps 0, 10, ..., 100), frames per part (steps 0, 50, 100)
local cases = {
    {"eof", 0}, {"return", 0}, {"error", 1}, {"exit", 4}, {"exit_true", 0}, {"exit_false", 1},
    {"exit_in_callback", 3},
}
for _, case in ipairs(cases) do
    local ending, want = case[1], case[2]
    local dir = p.dir .. "/exit-" .. ending
    os.execute(string.format("rm -rf %q && mkdir -p %q", dir, dir))
    local cmd = string.format("%q %q dir=%q ending=%s 2>&1", p.exe, child, dir, ending)
    local pipe = assert(io.popen(cmd))
    local out = pipe:read("a")
    local _, how, code = pipe:close()
    if how ~= "exit" or code ~= want then
        error(string.format("%s: exit %s %s, want exit code %d; output:\n%s", ending, how, code, want, out))
    end
    local n, dump = rows(dir .. "/history.h5")
    if n ~= 11 then error(string.format("%s: %s history rows, want 11:\n%s", ending, tostring(n), dump)) end
    -- Three frames, each of particles, walls and contacts.
    local f = frames(dir)
    if f ~= 9 then error(string.format("%s: %d frame files, want 9", ending, f)) end
    print(string.format("ok: %s: exit code %d, 11 history rows, 9 frame files", ending, code))
end

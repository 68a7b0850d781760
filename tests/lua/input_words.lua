-- Input that used to be accepted silently, or refused with a message that
-- did not say what was wrong: each is an error naming the value or the key.
local check = require("check")
local p = grainlab.params{dir = "."}
local scene = grainlab.scene{}
scene:material{}
scene:disk{x = 0, y = 0, radius = 1e-3}   -- body 0

-- Ids are integers in [0, 2^32 - 1]: none may wrap onto body 0.
check.fails(function() scene:body(2 ^ 32) end, "got 4294967296", "id 2^32")
check.fails(function() scene:body(2 ^ 53) end, "got 9007199254740992", "id 2^53")
check.fails(function() scene:body(-1) end, "got -1", "id -1")
check.fails(function() scene:body(1.5) end, "got 1.5", "id 1.5")
check.fails(function() scene:body("zero") end, "got 'zero'", "id as a word")
if scene:body(0):position() ~= 0 then error("scene:body(0) is not body 0") end

-- A fill whose disks cannot fit in memory, refused before allocating.
check.fails(function() scene:fill{region = {0, 0, 1e6, 1e6}, count = 1e12, radius = 1e-3} end,
            "fill: count 1000000000000 needs at least 300000 GB", "fill beyond memory")

-- A misspelt key is named when the key it stands for is missing.
check.fails(function() scene:disk{x = 0, y = 0, radisu = 1e-3} end, "'radisu'", "misspelt required key")
-- The keys an option table knows include those only looked for.
check.fails(function() scene:set{gravty = {0, 0}} end, "gravity, local_damping",
            "scene:set lists its keys")

-- A history column returning NaN.
local s2 = grainlab.scene{}
s2:material{}
s2:disk{x = 0, y = 0, radius = 1e-3}
s2:history{file = p.dir .. "/nan-history/h.h5", columns = {ratio = function() return 0 / 0 end}}
check.fails(function() s2:step(1) end, "history column 'ratio': the function returned NaN", "NaN column")

-- A history creates its folder, like a VTK series; an unusable one is one line naming the path.
local s3 = grainlab.scene{}
s3:material{}
s3:disk{x = 0, y = 0, radius = 1e-3}
os.execute(string.format("rm -rf %q", p.dir .. "/new-folder"))
s3:history{file = p.dir .. "/new-folder/a/b/h.h5", every = 1}
check.fails(function() s3:history{file = "/proc/grainlab-no-such-dir/h.h5"} end,
            "history file '/proc/grainlab-no-such-dir/h.h5': cannot create the folder", "unusable history folder")
-- Stepping after close.
s3:step(2)
s3:close()
check.fails(function() s3:step(1) end, "the scene was closed", "step after close")
check.fails(function() s3:run{steps = 1} end, "the scene was closed", "run after close")
local dump = assert(io.popen("h5dump -d /history/step " .. p.dir .. "/new-folder/a/b/h.h5 2>&1")):read("a")
if not dump:find("%(%s*3%s*%)") then error("the history in the new folder does not have 3 rows:\n" .. dump) end
print("input_words: all passed")

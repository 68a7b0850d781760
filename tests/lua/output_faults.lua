-- An unwritable output folder is reported at the point of failure with the path.
local check = require("check")
local scene = grainlab.scene{}
scene:material{}
scene:disk{x = 0, y = 0, radius = 1e-3}
check.fails(function() scene:vtk{dir = "/proc/grainlab-no-such-dir", name = "x"} end, "/proc/grainlab-no-such-dir",
            "unwritable VTK folder")
check.fails(function() scene:history{file = "/proc/grainlab-no-such-dir/h.h5"} end, "/proc/grainlab-no-such-dir",
            "unwritable history")
check.fails(function() scene:checkpoint("/proc/grainlab-no-such-dir/c.h5") end, "/proc/grainlab-no-such-dir",
            "unwritable checkpoint")
-- The autosave's folder is checked when it is declared, not at the first autosave hours later.
check.fails(function() scene:autosave{file = "/proc/grainlab-no-such-dir/c.h5", every = 1000000} end,
            "autosave file '/proc/grainlab-no-such-dir/c.h5': cannot create the folder", "unwritable autosave")

-- Declares one output onto a path another process has (for output_clash.lua).
local p = grainlab.params{output = "history", path = ""}
local scene = grainlab.scene{}
scene:material{}
if p.output == "history" then scene:history{file = p.path} end
if p.output == "vtk" then scene:vtk{dir = p.path, name = "frames"} end
if p.output == "autosave" then scene:autosave{file = p.path} end
print("the output was taken")

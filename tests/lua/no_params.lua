-- Declares no parameters: key=value arguments to it are an error, raised when
-- the first scene is made (not after the whole script has run).
print("no parameters")
local scene = grainlab.scene{}
print("the script went on past grainlab.scene")
scene:material{}

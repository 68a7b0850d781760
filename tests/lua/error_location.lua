-- A script error must report this file and line (3), through grainlab's traceback.
local scene = grainlab.scene{}
scene:disk{x = 0, y = 0, radius = -1, material = scene:material{}}

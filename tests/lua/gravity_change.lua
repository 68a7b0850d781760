-- Gravity changed mid-run is booked by the energy ledger (as boundary work,
-- the work of whoever changes it). In free flight the leapfrog ledger is
-- exact, so the imbalance must stay at round-off through three changes of
-- gravity; unbooked, it would be minus the booked work.
local scene = grainlab.scene{gravity = {0, -9.81}, dt = 5e-6, track_energy = true}
local m = scene:material{density = 2650}
scene:disk{x = 0, y = 0, radius = 1e-3, vx = 0.3, vy = 0.2, material = m}
scene:clump{template = scene:clump_template{delta = 1.10}, x = 0.05, y = 0, radius = 1e-3, angle = 0.4,
            material = m}
local gravities = {{2, -4}, {-3, 0.5}, {0, 0}}
scene:step(200)
for _, g in ipairs(gravities) do
    scene:set{gravity = g}
    scene:step(200)
end
local e = scene:energy()
-- Round-off of sums of ~1e-4 J terms over 800 steps: well under 1e-12 J.
local scale = math.abs(e.boundary_work) + math.abs(e.kinetic) + math.abs(e.gravity_potential)
print(string.format("booked %.6g J for the changes of gravity; imbalance %.3g J (%.2g of the energies)",
                    e.boundary_work, e.imbalance, math.abs(e.imbalance) / scale))
assert(math.abs(e.boundary_work) > 1e-6, "no work booked for the changes of gravity")
if math.abs(e.imbalance) > 1e-12 * scale then
    error(string.format("imbalance %.3g J after changes of gravity (booked %.3g J)", e.imbalance, e.boundary_work))
end
print("gravity_change: ok")

-- The paper's grains (SPEC "Material and sample", Table 2) for the examples:
-- one material for disks with rolling resistance (RL) or binary clumps (CP).
--   local paper = require("grainlab.paper")
--   local grain, mu_r, label = paper.grain_material(scene, {family = "disks" | "clumps", delta = 1.10,
--                                                           mu_r = -1, kr = 500, damping_ratio = 0})
-- For disks mu_r < 0 means the equivalent of delta (exact equal-area formula);
-- the rolling stiffness kr is per body [N m] (0: k_s R_r^2 per contact).
-- Clumps get no rolling resistance. damping_ratio: viscous normal damping of
-- the grains' contacts, a fraction of critical (0: none).
local options = require("grainlab.options")
local paper = {density = 2650, kn = 5e8, ks = 2.5e8, friction = 0.5, radius = {0.75e-3, 1.0e-3}, diameter = 1.75e-3}

function paper.grain_material(scene, opts)
    local o = options.check("paper.grain_material", opts, {
        family = {type = "string", required = true, one_of = {"disks", "clumps"}},
        delta = {type = "number", default = 1.10, check = options.above(0)},
        mu_r = {type = "number", default = -1},
        kr = {type = "number", default = 500, check = options.at_least(0)},
        damping_ratio = {type = "number", default = 0, check = options.at_least(0)},
    })
    local mu_r, label = 0, string.format("clumps, delta = %.2f", o.delta)
    if o.family == "disks" then
        mu_r = o.mu_r >= 0 and o.mu_r or grainlab.equivalent_rolling_friction(o.delta)
        label = string.format("disks, mu_r = %.4f%s, k_r = %g N m", mu_r,
                              o.mu_r >= 0 and "" or string.format(" (equivalent of delta = %.2f)", o.delta), o.kr)
    end
    local grain = scene:material{density = paper.density, kn = paper.kn, ks = paper.ks, friction = paper.friction,
                                 rolling_friction = mu_r, rolling_stiffness = o.family == "disks" and o.kr or 0,
                                 damping_ratio = o.damping_ratio}
    return grain, mu_r, label
end

return paper

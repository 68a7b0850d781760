-- Sample generation by radius expansion (SPEC "Sample generation"): grains
-- placed at reduced size without overlap, grown to the target porosity with
-- friction (and rolling resistance) switched off, then relaxed.
--   local sample = require("grainlab.sample")
--   local reached = sample.generate{scene = s, material = m, region = {0, 0, w, h},
--       count = 5792, radius = {0.75e-3, 1e-3}, porosity = 0.14, template = nil, seed = 1}
local sample = {}

local function check_options(opts, known, where)
    for k in pairs(opts) do
        if not known[k] then error(where .. ": unknown option '" .. tostring(k) .. "'", 3) end
    end
end

-- Porosity of a rectangle {x0, y0, x1, y1}: 1 - (area of the grains) / (area of the rectangle).
function sample.porosity(scene, region)
    local area = (region[3] - region[1]) * (region[4] - region[2])
    return 1 - scene:solid_area() / area
end

function sample.generate(opts)
    check_options(opts, {scene = 1, material = 1, region = 1, count = 1, radius = 1, porosity = 1, template = 1,
                         seed = 1, start_fraction = 1, increments = 1, steps_per_increment = 1, relax_steps = 1,
                         quiet = 1}, "sample.generate")
    local scene, region, porosity = opts.scene, opts.region, opts.porosity
    if not (porosity and porosity > 0 and porosity < 1) then
        error("sample.generate: porosity must be in (0, 1), got " .. tostring(porosity), 2)
    end
    local rmin, rmax = opts.radius[1], opts.radius[2]
    local area = (region[3] - region[1]) * (region[4] - region[2])
    local mean_area = math.pi * (rmin * rmin + rmin * rmax + rmax * rmax) / 3
    -- Random sequential placement jams near a solid fraction of 0.5: start well below.
    local start = opts.start_fraction or 0.35
    local shrink = math.sqrt(start * area / (opts.count * mean_area))
    if shrink > 1 then shrink = 1 end
    scene:fill{region = region, count = opts.count, radius = {rmin * shrink, rmax * shrink}, seed = opts.seed or 1,
               material = opts.material, template = opts.template}

    local saved = opts.material:get()
    opts.material:set{friction = 0, rolling_friction = 0}
    -- Grow to the exact target solid area in geometric increments.
    local target_solid = (1 - porosity) * area
    local increments = opts.increments or 40
    local factor = (target_solid / scene:solid_area()) ^ (1 / (2 * increments))
    for _ = 1, increments do
        scene:scale_radii(factor)
        scene:step(opts.steps_per_increment or 200)
    end
    scene:run{steps = opts.relax_steps or 20000, check_every = 200,
              ["until"] = function() return scene:unbalanced_force_ratio() < 1e-3 end}
    opts.material:set{friction = saved.friction, rolling_friction = saved.rolling_friction}
    local reached = sample.porosity(scene, region)
    if not opts.quiet then
        print(string.format("sample: %d grains, porosity %.4f (target %.4f), unbalanced force ratio %.2g",
                            scene:count(), reached, porosity, scene:unbalanced_force_ratio()))
    end
    return reached
end

return sample

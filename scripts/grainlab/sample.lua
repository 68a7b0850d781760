-- Sample generation by radius expansion (SPEC "Sample generation"): grains
-- placed at reduced size without overlap, grown to the target porosity with
-- friction (and rolling resistance) switched off, then relaxed.
--   local sample = require("grainlab.sample")
--   local reached, report = sample.generate{scene = s, material = m, region = {0, 0, w, h},
--       count = 5792, radius = {0.75e-3, 1e-3}, porosity = 0.14, template = nil, seed = 1}
-- reached: the porosity of the region; report: {porosity =, relax_steps =,
-- relax_ended_by = "unbalanced" | "released" | "no contacts" | "step limit", unbalanced =,
-- kinetic_ratio = kinetic / elastic energy at the end of growth, coordination =,
-- overlap_max =, overlap_mean =, overlap_warning = bool}.
--
-- Relaxation ends at the first check (every 200 steps) where either
--   "unbalanced": the unbalanced force ratio is below relax_tolerance (1e-3):
--       a jammed packing in equilibrium; or
--   "released": the elastic energy in the contacts is below relax_release
--       (1e-6) of its value at the end of growth: the growth's stress is
--       gone. This is the criterion an unjammed sample meets: frictionless
--       binary clumps at porosity 0.14 are below their jamming density, lose
--       nearly every contact (coordination -> 0.01-0.05) and their unbalanced
--       force ratio, a ratio of two near-zero forces, never settles (it
--       stayed at 0.1-0.36 after 20,000 steps); nor does their kinetic
--       energy, as grains without contacts are not damped (it is reported,
--       as a fraction of the growth's elastic energy; the consolidation's
--       quiescence test is where motion must have died out);
-- or "no contacts" (a loose target: grown without touching, nothing to relax);
-- or after relax_steps (200000), "step limit", which warns. The report says
-- which ended it, and the coordination number at the end.
--
-- Overlaps: a frictionless sample grown far past jamming reaches its porosity
-- by squeezing the grains (porosity 0.01 "reached" with overlaps of 34% of the
-- smaller radius). Above overlap_warning (default 0.05 = 5% of the smaller
-- radius, where a linear contact is far outside its small-strain range:
-- the packing is not a packing of grains) it warns and reports it.
-- The material's friction and rolling friction are restored, also when
-- anything raises (grainlab.restore).
local options = require("grainlab.options")
local restore = require("grainlab.restore")
local sample = {}

-- Porosity of a rectangle {x0, y0, x1, y1}: 1 - (area of the grains) / (area of the rectangle).
function sample.porosity(scene, region)
    local area = (region[3] - region[1]) * (region[4] - region[2])
    return 1 - scene:solid_area() / area
end

local spec = {
    scene = {type = "scene", required = true},
    material = {type = "material", required = true},
    region = {type = "region", required = true},
    count = {type = "integer", required = true, check = options.at_least(1)},
    radius = {type = "range", required = true},
    porosity = {type = "number", required = true, check = options.open(0, 1)},
    template = {type = "template"},
    seed = {type = "integer", default = 1},
    start_fraction = {type = "number", default = 0.35, check = options.open(0, 1)},
    increments = {type = "integer", default = 40, check = options.at_least(1)},
    steps_per_increment = {type = "integer", default = 200, check = options.at_least(0)},
    relax_steps = {type = "integer", default = 200000, check = options.at_least(0)},
    relax_tolerance = {type = "number", default = 1e-3, check = options.above(0)},
    relax_release = {type = "number", default = 1e-6, check = options.above(0)},
    overlap_warning = {type = "number", default = 0.1, check = options.above(0)},
    quiet = {type = "boolean", default = false},
}

function sample.generate(opts)
    local o = options.check("sample.generate", opts, spec)
    local scene, region, porosity = o.scene, o.region, o.porosity
    local rmin, rmax = o.radius[1], o.radius[2]
    local area = (region[3] - region[1]) * (region[4] - region[2])
    local mean_area = math.pi * (rmin * rmin + rmin * rmax + rmax * rmax) / 3
    -- Random sequential placement jams near a solid fraction of 0.5: start well below.
    local shrink = math.sqrt(o.start_fraction * area / (o.count * mean_area))
    if shrink > 1 then shrink = 1 end
    scene:fill{region = region, count = o.count, radius = {rmin * shrink, rmax * shrink}, seed = o.seed,
               material = o.material, template = o.template}

    local report = restore.protect({materials = {o.material}}, function()
        local saved = o.material:get()
        o.material:set{friction = 0, rolling_friction = 0}
        -- Grow to the exact target solid area in geometric increments.
        local target_solid = (1 - porosity) * area
        local factor = (target_solid / scene:solid_area()) ^ (1 / (2 * o.increments))
        for _ = 1, o.increments do
            scene:scale_radii(factor)
            scene:step(o.steps_per_increment)
        end
        local e0 = scene:elastic_energy()
        local ended = "step limit"
        -- Grown without ever touching (a loose target): nothing to relax.
        local steps = scene:contact_count() == 0 and 0 or scene:run{steps = o.relax_steps, check_every = 200, ["until"] = function()
            if scene:contact_count() > 0 and scene:unbalanced_force_ratio() < o.relax_tolerance then
                ended = "unbalanced"
                return true
            end
            if scene:elastic_energy() < o.relax_release * e0 then
                ended = "released"
                return true
            end
            return false
        end}
        if steps == 0 then ended = "no contacts" end
        o.material:set{friction = saved.friction, rolling_friction = saved.rolling_friction}
        local ov = scene:overlaps()
        return {relax_steps = steps, relax_ended_by = ended, unbalanced = scene:unbalanced_force_ratio(),
                kinetic_ratio = e0 > 0 and scene:kinetic_energy() / e0 or 0, coordination = scene:coordination(),
                overlap_max = ov.max, overlap_mean = ov.mean, overlap_warning = ov.max > o.overlap_warning}
    end)
    report.porosity = sample.porosity(scene, region)
    if not o.quiet then
        print(string.format("sample: %d grains, porosity %.4f (target %.4f); relaxed %d steps, ended by %s "
                            .. "(unbalanced force ratio %.2g, kinetic %.2g of the growth's elastic energy, "
                            .. "coordination %.2f); overlaps max %.3g, mean %.3g "
                            .. "of the smaller radius", scene:count(), report.porosity, porosity, report.relax_steps,
                            report.relax_ended_by, report.unbalanced, report.kinetic_ratio, report.coordination,
                            report.overlap_max,
                            report.overlap_mean))
    end
    if report.overlap_warning then
        io.stderr:write(string.format("%ssample.generate: warning: overlaps up to %.3g (mean %.3g) of the smaller "
                                      .. "radius, above %.3g: porosity %.4f is reached by squeezing the grains, not "
                                      .. "by packing them\n", options.caller(), report.overlap_max, report.overlap_mean,
                                      o.overlap_warning, report.porosity))
    end
    if report.relax_ended_by == "step limit" then
        io.stderr:write(string.format("%ssample.generate: warning: relaxation not converged after %d steps "
                                      .. "(unbalanced force ratio %.2g > %.2g)\n", options.caller(), report.relax_steps,
                                      report.unbalanced, o.relax_tolerance))
    end
    return report.porosity, report
end

return sample

-- Sample generation by radius expansion (SPEC "Sample generation"):
-- sample.generate must reach the requested porosity (before consolidation),
-- for disks and for binary clumps, measured here from the grains themselves:
-- 1 - (sum of grain areas) / (box area), pi r^2 from d:radius() for disks,
-- c:mass() / density for clumps. Also: the grains stay in the box, the
-- radius distribution keeps its spread (uniform in [0.75, 1] x a common
-- scale), clumps are randomly oriented, and the material's friction is back
-- to its value after the frictionless growth and relaxation.
local check = require("check")
local sample = require("grainlab.sample")

local p = grainlab.params{count = 300, seed = 3}
local density = 2650
local rmin, rmax = 0.75e-3, 1e-3

local function generate(family, porosity)
    local t0 = os.clock()
    local width = 0.09 * math.sqrt(p.count / 5792)
    local height = 2 * width
    local scene = grainlab.scene{local_damping = 0.7}
    local grain = scene:material{density = density, kn = 5e8, ks = 2.5e8, friction = 0.5, rolling_friction = 0.1,
                                 rolling_stiffness = 500}
    scene:box{xmin = 0, ymin = 0, xmax = width, ymax = height,
              material = scene:material{kn = 5e8, ks = 2.5e8, friction = 0}}
    local template = family == "clumps" and scene:clump_template{delta = 1.10} or nil
    local reached = sample.generate{scene = scene, material = grain, region = {0, 0, width, height}, count = p.count,
                                    radius = {rmin, rmax}, porosity = porosity, seed = p.seed, template = template,
                                    quiet = true}
    local label = string.format("%s, porosity %.2f", family, porosity)
    if scene:count() ~= p.count then error(label .. ": " .. scene:count() .. " grains, want " .. p.count) end
    -- Independent area and radius range; every centre inside the box.
    local solid, lo, hi, outside = 0, math.huge, 0, 0
    local c2, s2 = 0, 0
    local grains = template and scene:clumps() or scene:bodies()
    for _, g in ipairs(grains) do
        local area, r
        if template then
            area = g:mass() / density
            r = math.sqrt(area / math.pi)   -- the template has equal-area radius 1
            c2, s2 = c2 + math.cos(2 * g:angle()), s2 + math.sin(2 * g:angle())
        else
            r = g:radius()
            area = math.pi * r * r
        end
        solid = solid + area
        lo, hi = math.min(lo, r), math.max(hi, r)
        local x, y = g:position()
        if x < 0 or x > width or y < 0 or y > height then outside = outside + 1 end
    end
    if outside > 0 then error(label .. ": " .. outside .. " grains outside the box") end
    local measured = 1 - solid / (width * height)
    -- 0.005 is the spec's tolerance; the expansion targets the solid area
    -- exactly, so both agree with the request to round-off (~1e-14).
    if not (math.abs(measured - porosity) <= 0.005) then
        error(string.format("%s: porosity measured from the grains %.6f, requested %.2f (|difference| > 0.005)", label,
                            measured, porosity))
    end
    print(string.format("ok: %s: porosity measured from the grains %.15f (difference %.2g, tolerance 0.005)", label,
                        measured, measured - porosity))
    check.near(reached, measured, 1e-12, label .. ": porosity reported by sample.generate")
    -- All radii scale together from a uniform draw in [rmin, rmax]: the
    -- spread rmin/rmax is kept. The extremes of 300 uniform draws sit within
    -- ~1% of the range from its ends (expected gap 0.25/301 of rmax).
    local spread = lo / hi
    if spread < 0.75 - 1e-12 or spread > 0.76 then
        error(string.format("%s: radius range [%.4g, %.4g], ratio %.4f, want in [0.75, 0.76]", label, lo, hi, spread))
    end
    -- Random orientations: |mean exp(2 i theta)| ~ 1/sqrt(N) = 0.06 for N = 300; 0.2 is 3.5 sigma.
    local order = template and math.sqrt(c2 * c2 + s2 * s2) / #grains or 0
    if order > 0.2 then error(string.format("%s: orientation order %.3g > 0.2: not random", label, order)) end
    local m = grain:get()
    if m.friction ~= 0.5 or m.rolling_friction ~= 0.1 then
        error(string.format("%s: friction %g, rolling friction %g after generation, want 0.5, 0.1", label, m.friction,
                            m.rolling_friction))
    end
    print(string.format("ok: %s: radii [%.4g, %.4g] mm (x %.4f of the request), orientation order %.3g, friction restored (%.2f s)",
                        label, 1e3 * lo, 1e3 * hi, hi / rmax, order, os.clock() - t0))
end

-- The binary template's area from Green's theorem over its arcs against the
-- two-circle union formula that sets R1 (equal-area radius 1: area pi).
do
    local scene = grainlab.scene{}
    local props = scene:clump_template{delta = 1.10}:properties()
    check.near(props.area, math.pi * props.equal_area_radius ^ 2, 1e-12, "binary clump template area = pi R_eq^2")
end

for _, family in ipairs{"disks", "clumps"} do
    for _, porosity in ipairs{0.14, 0.18} do generate(family, porosity) end
end
print("generation: ok")

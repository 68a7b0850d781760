-- scene:contacts() against the built-in measurements and against physics:
-- 1. Love-Weber from the iterated contacts equals scene:stress() (frictional
--    walls, disks and clumps, rolling resistance): the same terms summed in
--    the same order, so they agree to round-off;
-- 2. a disk-disk overlap equals r_a + r_b - |x_b - x_a| from the positions,
--    and fn = k_n overlap with the series stiffness at the positions of the
--    last contact stage (the forces are those the step applied);
-- 3. a disk sliding on a frictional floor: sliding, fs = -mu fn;
--    the same disk at rest: not sliding, fs = 0;
-- 4. a spinning disk under rolling resistance: rolling = -sign(w) mu_r R fn;
-- 5. c:members(): the template's shape at the clump's position and angle.
local check = require("check")

local function packing()
    local scene = grainlab.scene{gravity = {0, -9.81}, local_damping = 0.7}
    local grain = scene:material{density = 2650, kn = 1e8, ks = 5e7, friction = 0.5,
                                 rolling_friction = 0.1}
    scene:box{xmin = 0, ymin = 0, xmax = 0.02, ymax = 0.03, material = grain}   -- frictional walls
    scene:fill{region = {0, 0, 0.02, 0.015}, count = 40, radius = {0.75e-3, 1e-3}, seed = 4, material = grain}
    scene:fill{region = {0, 0.015, 0.02, 0.03}, count = 15, radius = {0.75e-3, 1e-3}, seed = 5,
               template = scene:clump_template{delta = 1.10}, material = grain}
    scene:run{steps = 60000, ["until"] = function() return scene:kinetic_energy() < 1e-9 end, check_every = 1000}
    return scene
end

local scene = packing()
local contacts = scene:contacts()
if #contacts ~= scene:contact_count() or #contacts < 50 then
    error(string.format("%d contacts listed, contact_count says %d", #contacts, scene:contact_count()))
end
local walls, sliding, rolling = 0, 0, 0
for _, c in ipairs(contacts) do
    if c.wall then walls = walls + 1 end
    if c.sliding then sliding = sliding + 1 end
    if c.rolling ~= 0 then rolling = rolling + 1 end
end
print(string.format("%d contacts (%d on walls, %d sliding, %d with a rolling torque)", #contacts, walls,
                    sliding, rolling))
assert(walls > 10 and rolling > 0, "expected wall contacts and rolling torques")

-- 1. Love-Weber: sigma = -(1/A) sum f (x) (x_c - x_body) over both bodies; f on a = -fn n + fs t, t = perp(n).
local area = 0.02 * 0.03
local sxx, syy, sxy, syx = 0, 0, 0, 0
local function add(fx, fy, ax, ay)
    sxx, sxy, syx, syy = sxx - fx * ax, sxy - fx * ay, syx - fy * ax, syy - fy * ay
end
for _, c in ipairs(contacts) do
    local fx, fy = -c.fn * c.nx - c.fs * c.ny, -c.fn * c.ny + c.fs * c.nx
    local ax, ay = scene:body(c.a):position()
    add(fx, fy, c.x - ax, c.y - ay)
    if c.b then
        local bx, by = scene:body(c.b):position()
        add(-fx, -fy, c.x - bx, c.y - by)
    end
end
sxx, syy, sxy = sxx / area, syy / area, 0.5 * (sxy + syx) / area
local bxx, byy, bxy = scene:stress(area)
-- The same products and sums in the same order: equal but for the last bits
-- of the final scaling; 1e-12 of the largest component.
local scale = math.max(math.abs(bxx), math.abs(byy))
for _, pair in ipairs{{sxx, bxx, "xx"}, {syy, byy, "yy"}, {sxy, bxy, "xy"}} do
    local diff = math.abs(pair[1] - pair[2]) / scale
    if diff > 1e-12 then
        error(string.format("sigma_%s from the contacts %.17g, scene:stress %.17g (%.3g of the scale)",
                            pair[3], pair[1], pair[2], diff))
    end
    print(string.format("ok: sigma_%s = %.10g Pa from the contacts, %.10g from scene:stress (difference %.2g of |sigma|)",
                        pair[3], pair[1], pair[2], diff))
end

-- 2. Overlap and normal force of free disk pairs (members sit off their clump's centroid).
local is_clump = {}
for _, clump in ipairs(scene:clumps()) do is_clump[clump:id()] = true end
local function overlap_now(c)
    local a, b = scene:body(c.a), scene:body(c.b)
    local ax, ay = a:position()
    local bx, by = b:position()
    return a:radius() + b:radius() - math.sqrt((bx - ax) ^ 2 + (by - ay) ^ 2)
end
local free_pairs = {}
for _, c in ipairs(contacts) do
    if c.b and not is_clump[c.a] and not is_clump[c.b] and #free_pairs < 3 then
        free_pairs[#free_pairs + 1] = {a = c.a, b = c.b, before = overlap_now(c)}
        -- The difference of two ~1e-3 m numbers: ~1e-19 m of round-off on
        -- overlaps of ~1e-9 m, so 1e-9 relative is far above it.
        check.near(c.overlap, overlap_now(c), 1e-9, "overlap of disks " .. c.a .. "-" .. c.b)
    end
end
assert(#free_pairs == 3, "no free disk pairs to check")
-- One more step: its contact stage ran at the positions read above.
scene:step(1)
local checked = 0
for _, c in ipairs(scene:contacts()) do
    for _, p in ipairs(free_pairs) do
        if c.a == p.a and c.b == p.b then
            -- Two equal kn in series; the overlap's round-off as above.
            check.near(c.fn, 0.5e8 * p.before, 1e-9, "fn = (kn/2) overlap at the last contact stage")
            checked = checked + 1
        end
    end
end
assert(checked == 3, "the checked pairs must still touch after one step")

-- 3. and 4.: one disk on a frictional floor, resting at its static overlap
-- (so fn stays m g) and moving or spinning.
local function on_floor(vx, omega, rolling_friction)
    local s = grainlab.scene{gravity = {0, -9.81}}
    local m = s:material{density = 2650, kn = 1e8, ks = 5e7, friction = 0.4, rolling_friction = rolling_friction}
    s:wall{from = {-1, 0}, to = {1, 0}, material = m}
    local r = 1e-3
    local weight = 2650 * math.pi * r * r * 9.81
    -- kn of disk and wall (1e8 each) in series: 5e7.
    local d = s:disk{x = 0, y = r - weight / 5e7, radius = r, vx = vx, omega = omega, material = m}
    s:step(100)
    local list = s:contacts()
    assert(#list == 1 and list[1].wall, "expected one wall contact, got " .. #list)
    return list[1], weight, d
end
-- The overlap (~1.6e-9 m) is r - y of numbers ~1e-3 m: ~1.4e-10 relative
-- round-off, under the 1e-9 asked of fn, fs and the rolling torque.
local slide, weight = on_floor(0.5, 0, 0)
check.near(slide.fn, weight, 1e-9, "resting disk: fn = m g")
-- n points down, t = perp(n) = +x: friction on the disk moving to +x is -x.
check.near(-slide.fs, 0.4 * slide.fn, 1e-9, "sliding to +x: fs = -mu fn")
assert(slide.sliding, "a disk sliding on the floor must be flagged sliding")
local rest = on_floor(0, 0, 0)
assert(not rest.sliding and rest.fs == 0, "a disk at rest must not slide, fs " .. rest.fs)
print("ok: sliding flag true while sliding, false at rest")
local spin = on_floor(0, 20, 0.1)
-- mu_r R_r fn against a wall: R_r = R.
check.near(-spin.rolling, 0.1 * 1e-3 * spin.fn, 1e-9, "spinning disk: rolling torque = -mu_r R fn")

-- 5. Members of a clump of two disks, radii 1 and 0.8 at distance 1.2 in the template.
local s = grainlab.scene{}
local m = s:material{}
local t = s:clump_template{members = {{x = 0, y = 0, radius = 1}, {x = 1.2, y = 0, radius = 0.8}}}
local c = s:clump{template = t, x = 0.01, y = 0.02, radius = 1e-3, angle = 0.7, material = m}
local members = c:members()
assert(#members == 2, "a binary clump has 2 members, got " .. #members)
local m1, m2 = members[1], members[2]
check.near(m2.radius / m1.radius, 0.8, 1e-14, "member radius ratio")
local dx, dy = m2.x - m1.x, m2.y - m1.y
local distance = math.sqrt(dx * dx + dy * dy)
check.near(distance / (m1.radius + m2.radius), 1.2 / 1.8, 1e-14, "member distance over the radii sum")
check.near(math.atan(dy, dx), 0.7, 1e-12, "member axis angle = clump angle")
print("contacts: ok")

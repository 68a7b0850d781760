-- The equivalent rolling friction of a disk standing in for a binary clump
-- (SPEC "Equivalent rolling friction"), by the exact equal-area formula, next
-- to the paper's printed values.
--   grainlab examples/rolling_friction_table.lua
local paper = {[0.49] = 0.07, [0.79] = 0.11, [1.10] = 0.14, [1.45] = 0.18, [1.76] = 0.20}
print("mu_r = delta R1 / (2 pi R2), R1/R2 from equal area of the two-disk union")
print(string.format("%6s  %8s  %12s  %11s  %10s", "delta", "R1/R2", "mu_r exact", "mu_r paper", "difference"))
for _, delta in ipairs{0.49, 0.79, 1.10, 1.45, 1.76} do
    local mu, ratio = grainlab.equivalent_rolling_friction(delta)
    print(string.format("%6.2f  %8.5f  %12.4f  %11.2f  %+10.4f", delta, ratio, mu, paper[delta], paper[delta] - mu))
end

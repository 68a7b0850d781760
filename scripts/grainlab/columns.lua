-- Units (SI, "1" for a pure number) and one-line descriptions of the
-- protocols' history columns, written as each column's HDF5 attributes
-- (measure.tracker's m:columns(names, meta)). Compression positive throughout;
-- stresses are forces per unit length of a 1 m thick sample, in Pa.
--   local columns = require("grainlab.columns")
--   columns.biaxial.q       -> {units = "Pa", description = "..."}
--   columns.simple_shear.gamma
local columns = {}

local function c(units, description) return {units = units, description = description} end

columns.biaxial = {
    eps1 = c("1", "axial strain (h0 - h)/h0 from the start of shear"),
    eps2 = c("1", "lateral strain (w0 - w)/w0 from the start of shear"),
    epsv = c("1", "volumetric strain 1 - A/A0 from the start of shear"),
    q = c("Pa", "deviator stress s1 - s2"),
    p = c("Pa", "mean stress (s1 + s2)/2"),
    s1 = c("Pa", "axial stress: mean of the top and bottom walls' normal stresses"),
    s2 = c("Pa", "lateral stress: mean of the left and right walls' normal stresses"),
    porosity = c("1", "1 - solid area / sample area"),
    inertial_number = c("1", "inertial number eps_dot d sqrt(rho / p) with p the walls' mean stress"),
    unbalanced = c("1", "unbalanced force ratio: mean net force / mean contact force"),
}

local shear = {
    gamma = c("1", "shear strain of the cell, tan(phi) = -(top offset over the bottom)/H"),
    sigma_v = c("Pa", "vertical stress: mean of the top and bottom walls' normal stresses"),
    sigma_h = c("Pa", "horizontal stress: mean of the side walls' normal stresses"),
    tau_xy = c("Pa", "shear stress: Love-Weber s_xy over the cell"),
    stress_ratio = c("1", "s_xy / s_yy (Love-Weber over the cell)"),
    gamma_rate = c("1/s", "shear strain rate w cos(phase) imposed by the cell"),
    inertial_number = c("1", "inertial number gamma_rate d sqrt(rho / p) with p the Love-Weber mean stress"),
    spin = c("1/s", "spin (L_yx - L_xy)/2 of the inner best-fit velocity gradient"),
    theta_sigma = c("deg", "inclination in [0, 180) of the major principal stress, Love-Weber over the cell"),
    theta_sigma_inner = c("deg", "inclination in [0, 180) of the major principal stress over the inner region"),
    theta_strain_rate = c("deg", "inclination in [0, 180) of the major principal strain rate, inner best fit"),
    theta_strain_rate_boundary = c("deg", "inclination in [0, 180) of the major principal strain rate of the walls"),
    noncoaxiality = c("deg", "theta_sigma - theta_strain_rate, folded into (-90, 90]"),
    noncoaxiality_boundary = c("deg", "theta_sigma - theta_strain_rate_boundary, folded into (-90, 90]"),
    eps_v = c("1", "volumetric strain 1 - A/A0 from the start of shear"),
    porosity = c("1", "1 - solid area / cell area"),
    unbalanced = c("1", "unbalanced force ratio: mean net force / mean contact force"),
    coordination = c("1", "mean contacts per body"),
}
for _, k in ipairs{"xx", "yy", "xy"} do
    shear["s" .. k] = c("Pa", "Love-Weber stress s_" .. k .. " over the cell")
    shear["inner_s" .. k] = c("Pa", "Love-Weber stress s_" .. k .. " over the inner region (the cell less a band)")
    shear["rate_" .. k] = c("1/s", "strain rate d_" .. k .. " = -(L + L^T)/2 of the inner best-fit velocity gradient")
    shear["rate_b_" .. k] = c("1/s", "strain rate d_" .. k .. " from the walls' motion")
end
for _, w in ipairs{"bottom", "right", "top", "left"} do
    shear["wall_" .. w .. "_normal"] = c("N", "the bodies' normal force on the " .. w .. " wall, compression positive")
    shear["wall_" .. w .. "_shear"] = c("N", "the bodies' force on the " .. w .. " wall along its tangent")
end
columns.simple_shear = shear

return columns

#!/usr/bin/python3
"""Simple shear histories (HDF5) overlaid in one PNG: theta_sigma and
theta_strain_rate, tau/sigma_v and eps_v against gamma.

    /usr/bin/python3 scripts/plot_simple_shear.py out.png run1/history.h5 [run2/history.h5 ...]

Debian's interpreter, which has python3-h5py and python3-matplotlib."""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def label_of(path, attrs):
    family = attrs.get("family", path)
    if isinstance(family, bytes):
        family = family.decode()
    if family == "disks":
        text = f"RL mu_r {attrs.get('mu_r', float('nan')):.3f}"
    elif family == "clumps":
        text = f"CP delta {attrs.get('delta', float('nan')):.2f}"
    else:
        text = str(family)
    if "inertial_number" in attrs:
        text += f", I {attrs['inertial_number']:.0e}, {int(attrs.get('grains', 0))} grains"
    return text


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    png, files = argv[1], argv[2:]
    fig, (ax_t, ax_r, ax_v) = plt.subplots(3, 1, sharex=True, figsize=(6.5, 9))
    for k, path in enumerate(files):
        color = f"C{k}"
        with h5py.File(path, "r") as f:
            h = f["history"]
            g = h["gamma"][:] * 100
            label = label_of(path, f.attrs)
            ax_t.plot(g, h["theta_sigma"][:], color=color, label=label + ": theta_sigma")
            # Before the shear starts (w ramped from 0) the strain rate has no direction.
            shearing = h["gamma_rate"][:] > 0
            ax_t.plot(g[shearing], h["theta_strain_rate"][:][shearing], color=color, ls="--", lw=0.8,
                      label=label + ": theta_strain_rate")
            ax_r.plot(g, h["stress_ratio"][:], color=color, label=label)
            ax_v.plot(g, h["eps_v"][:] * 100, color=color)
    ax_t.set_ylabel("inclination to horizontal [deg]")
    ax_t.set_ylim(0, 135)
    ax_t.set_title("major principal directions (solid: stress, dashed: strain rate)", fontsize=9)
    ax_r.set_ylabel("tau_xy / sigma_yy")
    ax_v.set_ylabel("eps_v [%] (compression +)")
    ax_v.set_xlabel("gamma [%]")
    ax_t.legend(fontsize=7)
    for ax in (ax_t, ax_r, ax_v):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

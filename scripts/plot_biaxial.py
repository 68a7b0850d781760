#!/usr/bin/python3
"""q, eps_v and sigma_2 against eps_1 from biaxial histories (HDF5) into a PNG.

    /usr/bin/python3 scripts/plot_biaxial.py out/biaxial-disks/history.h5 out.png [more.h5 ...]

Debian's interpreter, which has python3-h5py and python3-matplotlib."""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(argv):
    if len(argv) < 3:
        print(__doc__)
        return 2
    files, png = [argv[1]] + argv[3:], argv[2]
    fig, (ax_q, ax_v, ax_s) = plt.subplots(3, 1, sharex=True, figsize=(6, 9),
                                           gridspec_kw={"height_ratios": [3, 2, 1.5]})
    for path in files:
        with h5py.File(path, "r") as f:
            h = f["history"]
            eps1, q, epsv = h["eps1"][:] * 100, h["q"][:] / 1e6, h["epsv"][:] * 100
            s2 = h["s2"][:] / 1e6
            run = os.path.basename(os.path.dirname(os.path.abspath(path)))
            label = f"{run}: {f.attrs.get('family', path)}"
            if "q_max" in f.attrs:
                label += f", q_max {f.attrs['q_max'] / 1e6:.3f} MPa, I {f.attrs['inertial_number']:.0e}"
        ax_q.plot(eps1, q, label=label)
        ax_v.plot(eps1, epsv)
        ax_s.plot(eps1, s2)
    ax_q.set_ylabel("q = sigma_1 - sigma_2 [MPa]")
    ax_v.set_ylabel("eps_v [%] (compression +)")
    ax_s.set_ylabel("sigma_2 [MPa]")
    ax_s.set_xlabel("eps_1 [%]")
    ax_q.legend(fontsize=8)
    for ax in (ax_q, ax_v, ax_s):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/python3
"""The paper study's results (examples/study.lua) as the paper's macro-parameter
table and figures.

    /usr/bin/python3 scripts/collect_study.py OUT

Reads OUT/experiments.tsv and every done run's history.h5; writes
OUT/results.md (Markdown), OUT/results.h5 (the same numbers) and
OUT/figures/: biaxial_clumps.png, biaxial_disks.png (q and eps_v against
eps_1, seed-mean curves with the seeds' min-max band), simple_shear_clumps.png,
simple_shear_disks.png (theta_sigma and theta_strain_rate against gamma).
Each entry is the seed mean +- the sample standard deviation over the seeds
(n - 1) with the number of seeds; the table says "PARTIAL" when runs are not done."""
import math
import os
import sys
import warnings

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_runs  # noqa: E402

FAMILY = {"clumps": "CP (binary clumps)", "disks": "RL (disks with rolling resistance)"}
# (attribute, label, scale): the paper's rows, then what the comparison needs.
BIAXIAL_ROWS = [("q_max", "q_max [MPa]", 1e-6), ("q_res", "q_res [MPa]", 1e-6), ("E", "E [MPa]", 1e-6),
                ("nu", "nu", 1), ("eps_v_max", "eps_v,max [%]", 100),
                ("porosity_shear_start", "porosity at the start of shear", 1), ("wall", "wall time [s]", 1),
                ("cpu", "CPU time [s]", 1)]
SHEAR_ROWS = [("stress_ratio_max", "peak tau/sigma_v", 1), ("noncoaxiality_5", "non-coaxiality at gamma 5% [deg]", 1),
              ("noncoaxiality_10", "non-coaxiality at gamma 10% [deg]", 1),
              ("noncoaxiality_25", "non-coaxiality at gamma 25% [deg]", 1),
              ("theta_sigma_25", "theta_sigma at gamma 25% [deg]", 1),
              ("eps_v_max", "eps_v,max [%]", 100), ("dilatancy", "dilatancy -d eps_v/d gamma (last 5%)", 1),
              ("porosity_shear_start", "porosity at the start of shear", 1), ("wall", "wall time [s]", 1),
                ("cpu", "CPU time [s]", 1)]


CONDITIONS = study_runs.CONDITIONS


def conditions(rows, example, deltas, h5):
    """Per family and delta: how many runs held the confining stress within its tolerance through the
    shear and converged in consolidation, the largest deviation, the achieved inertial number; then the
    runs that did not hold, by name (their entries in the table are not to be trusted)."""
    held_key, dev_key, tol_key, conv_key, rate_key = CONDITIONS[example]
    if not any(r["done"] and r["example"] == example for r in rows):
        return []
    lines = ["Conditions the results assume (per entry: runs that held the confining stress within its "
             "tolerance through the shear / runs; largest deviation; consolidation converged / runs; "
             "median achieved inertial number):", "",
             "| | " + " | ".join(f"δ {d:.2f}" for d in deltas) + " |", "|---" * (len(deltas) + 1) + "|"]
    failed = []
    g = h5.require_group(f"{example}/conditions")
    for family in ("clumps", "disks"):
        fam = [r for r in rows if r["done"] and r["example"] == example and r["family"] == family]
        if not fam:
            continue
        cells, held_n = [], []
        for d in deltas:
            runs = [r for r in fam if abs(r["delta"] - d) < 1e-9]
            if not runs:
                cells.append("—")
                held_n.append(0)
                continue
            held = sum(value(r, held_key) == 1 for r in runs)
            conv = sum(value(r, conv_key) == 1 for r in runs)
            dev = max(value(r, dev_key) for r in runs)
            tol = value(runs[0], tol_key)
            rate = float(np.median([value(r, rate_key) for r in runs]))
            cells.append(f"{held}/{len(runs)}; {dev * 100:.2f}% (tol. {tol * 100:.3g}%); {conv}/{len(runs)}; "
                         f"I {rate:.2g}")
            held_n.append(held)
            failed += [r["name"] for r in runs if value(r, held_key) != 1 or value(r, conv_key) != 1]
        lines.append(f"| {FAMILY[family].split(' ')[0]} | " + " | ".join(cells) + " |")
        g[f"{family}_held"] = np.array(held_n)
    g.attrs["not_held"] = len(failed)
    lines += [""] + ([f"**Not held ({len(failed)} run{'s' if len(failed) > 1 else ''}; the entries over them are not to be trusted):** "
                      + ", ".join(failed), ""] if failed else ["Every run held them.", ""])
    return lines


def value(row, key):
    if key in ("wall", "cpu"):
        return row[key]
    v = row["attrs"].get(key)
    return float(v) if v is not None and not isinstance(v, str) else math.nan


def mu_r_of(rows, delta):
    """The runs' mu_r; without a done disk run, the exact equal-area formula (SPEC) the examples use."""
    for r in rows:
        if r["done"] and r["family"] == "disks" and abs(r["delta"] - delta) < 1e-9:
            return float(r["attrs"]["mu_r"])
    area = 2 * math.pi - 2 * math.acos(delta / 2) + delta * math.sqrt(1 - delta * delta / 4)
    return delta * math.sqrt(math.pi / area) / (2 * math.pi)


def fmt(m, s, n, scale):
    if n == 0:
        return "—"
    digits = 3 if abs(m * scale) < 10 else 1
    return f"{m * scale:.{digits}f} ± {s * scale:.{digits}f} ({n})"


def table(rows, example, spec, deltas, h5):
    lines = []
    head = "| | " + " | ".join(f"δ {d:.2f} (μr {mu_r_of(rows, d):.3f})" for d in deltas) + " |"
    lines += [head, "|---" * (len(deltas) + 1) + "|"]
    g = h5.require_group(example)
    g["delta"] = np.array(deltas)
    g["mu_r"] = np.array([mu_r_of(rows, d) for d in deltas])
    for family in ("clumps", "disks"):
        fam = [r for r in rows if r["done"] and r["example"] == example and r["family"] == family]
        if not fam:
            continue
        lines.append(f"| **{FAMILY[family]}** |" + " |" * len(deltas))
        gf = g.require_group(family)
        for key, label, scale in spec:
            cells, means, spreads, ns = [], [], [], []
            for d in deltas:
                m, s, n = study_runs.mean_spread([value(r, key) for r in fam if abs(r["delta"] - d) < 1e-9])
                cells.append(fmt(m, s, n, scale))
                means.append(m)
                spreads.append(s)
                ns.append(n)
            lines.append(f"| {label} | " + " | ".join(cells) + " |")
            d = gf.require_group(key)
            d["mean"], d["spread"], d["seeds"] = np.array(means), np.array(spreads), np.array(ns)
            d.attrs["label"] = label
    return lines


def figure(rows, example, family, deltas, path):
    fam = [r for r in rows if r["done"] and r["example"] == example and r["family"] == family]
    if not fam:
        return False
    if example == "biaxial":
        columns, xscale, xlabel = ("eps1", "q", "epsv"), 100, "eps_1 [%]"
        panels = [("q", 1e-6, "q = sigma_1 - sigma_2 [MPa]"), ("epsv", 100, "eps_v [%] (compression +)")]
    else:
        columns, xscale, xlabel = ("gamma", "theta_sigma", "theta_strain_rate"), 100, "gamma [%]"
        panels = [("theta_sigma", 1, "theta_sigma [deg]"), ("theta_strain_rate", 1, "theta_strain_rate [deg]")]
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(6.5, 7.5))
    for k, d in enumerate(deltas):
        runs = [r for r in fam if abs(r["delta"] - d) < 1e-9]
        if not runs:
            continue
        data = [dict(zip(columns, study_runs.history(r, columns))) for r in runs]
        top = min(h[columns[0]].max() for h in data)   # the range every seed covers: the mean is over all of them
        grid = np.linspace(0, top, 400)
        label = f"δ {d:.2f}" if family == "clumps" else f"μr {float(runs[0]['attrs']['mu_r']):.3f} (δ {d:.2f})"
        for ax, (col, scale, ylabel) in zip(axes, panels):
            curves = []
            for h in data:
                x, y = h[columns[0]], h[col]
                if example == "simple_shear" and col == "theta_strain_rate":
                    keep = x > 0.002   # before the ramp ends the strain rate has hardly a direction
                    x, y = x[keep], y[keep]
                curves.append((x, y))
            mean, lo, hi = study_runs.band(curves, grid)
            ax.plot(grid * xscale, mean * scale, color=f"C{k}", label=f"{label}, {len(runs)} seeds")
            ax.fill_between(grid * xscale, lo * scale, hi * scale, color=f"C{k}", alpha=0.2, lw=0)
            ax.set_ylabel(ylabel)
    axes[0].set_title(f"{example.replace('_', ' ')}: {FAMILY[family]}; seed mean, band = seeds' min-max", fontsize=9)
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel(xlabel)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    out = argv[1]
    rows = [r for r in study_runs.read_experiments(out) if r["group"] == "paper"]
    done = sum(r["done"] for r in rows)
    partial = done < len(rows)
    deltas = sorted({r["delta"] for r in rows})
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    md = [f"# Study results{' (PARTIAL)' if partial else ''}", "",
          f"{done} of {len(rows)} runs done{': the entries are over the seeds done so far' if partial else ''}. "
          "Each entry: seed mean ± sample standard deviation over the seeds (n - 1), (number of seeds). "
          "μr is the equivalent of δ by the exact equal-area formula.", ""]
    with h5py.File(os.path.join(out, "results.h5"), "w") as h5:
        h5.attrs["partial"] = int(partial)
        h5.attrs["runs_done"], h5.attrs["runs"] = done, len(rows)
        h5.attrs["entries"] = "mean, spread = sample standard deviation over seeds (n - 1), seeds"
        for example, spec, title in (("biaxial", BIAXIAL_ROWS, "Biaxial test (the paper's macro-parameter table)"),
                                     ("simple_shear", SHEAR_ROWS, "Simple shear test")):
            ex = [r for r in rows if r["example"] == example]
            if not ex:
                continue
            md += [f"## {title}", ""] + table(rows, example, spec, deltas, h5) + [""]
            md += conditions(rows, example, deltas, h5)
            first = next((r for r in ex if r["done"]), None)
            if first:
                defs = {k[len("definition_"):]: v for k, v in first["attrs"].items() if k.startswith("definition_")}
                keys = [k for k, _, _ in spec if k in defs] + [k for k in sorted(defs) if k.startswith("noncoax")]
                md += ["Definitions (as stored with the results):", ""]
                md += [f"- `{k}`: {defs[k]}" for k in dict.fromkeys(keys)] + [""]
            for family in ("clumps", "disks"):
                name = f"{example}_{family}.png"
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)
                    if figure(rows, example, family, deltas, os.path.join(out, "figures", name)):
                        md += [f"![{example} {family}](figures/{name})", ""]
    with open(os.path.join(out, "results.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"collect_study: {done}/{len(rows)} runs done{' (PARTIAL)' if partial else ''}: "
          f"{os.path.join(out, 'results.md')}, results.h5, figures/")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

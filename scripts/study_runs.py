"""Reading a study's runs (scripts/grainlab/study.lua wrote <out>/experiments.tsv):
shared by scripts/collect_study.py and scripts/collect_accuracy.py."""
import math
import os
import re

import h5py
import numpy as np


def text(v):
    return v.decode() if isinstance(v, bytes) else v


def read_experiments(out):
    """The rows of experiments.tsv, each with `done` (the run's folder has `done`)
    and, for a done run, `attrs` (the history's root attributes) and `wall`
    (the run's wall time in seconds, grainlab's wall_seconds) and `cpu` (its CPU
    time, from the example's last line in the log: "... s CPU, ... s wall in all";
    a single-threaded run's CPU time is its wall time on an idle machine, and
    what a machine shared with other work does not inflate)."""
    rows = []
    with open(os.path.join(out, "experiments.tsv")) as f:
        header = f.readline().rstrip("\n").split("\t")
        for line in f:
            row = dict(zip(header, line.rstrip("\n").split("\t")))
            row["delta"] = float(row["delta"]) if row["delta"] else math.nan
            row["seed"] = int(row["seed"]) if row["seed"] else 0
            row["done"] = os.path.exists(os.path.join(row["dir"], "done"))
            if row["done"]:
                with h5py.File(os.path.join(row["dir"], "history.h5"), "r") as h:
                    row["attrs"] = {k: text(v) for k, v in h.attrs.items()}
                row["wall"] = float(row["attrs"].get("wall_seconds", math.nan))
                with open(os.path.join(row["dir"], "log"), errors="replace") as log:
                    found = re.findall(r"([0-9.]+) s CPU, [0-9.]+ s wall in all", log.read())
                row["cpu"] = float(found[-1]) if found else math.nan
            rows.append(row)
    return rows


# Whether the conditions a run's results assume held (the attributes each example records):
# (held flag, largest deviation, its tolerance, consolidation converged, achieved inertial number).
CONDITIONS = {"biaxial": ("shear_confining_held", "shear_sigma2_max_deviation", "shear_stress_tolerance",
                          "consolidation_converged", "shear_inertial_number_median"),
              "simple_shear": ("sigma_v_held", "sigma_v_max_deviation", "sigma_v_tolerance",
                               "consolidation_converged", "inertial_number_median")}


def held(row):
    """A done run held the confining stress within its tolerance through the shear and its
    consolidation converged (CONDITIONS)."""
    held_key, _, _, conv_key, _ = CONDITIONS[row["example"]]
    flag = lambda key: str(row["attrs"].get(key)) in ("1", "1.0", "True", "true")
    return flag(held_key) and flag(conv_key)


def history(row, columns):
    """Columns of a done run's history table, as arrays."""
    with h5py.File(os.path.join(row["dir"], "history.h5"), "r") as h:
        return [h["history"][c][:] for c in columns]


def mean_spread(values):
    """Seed mean, spread (sample standard deviation, n - 1; 0 for one seed) and n of the finite values."""
    v = np.array([x for x in values if x is not None and np.isfinite(x)], dtype=float)
    if len(v) == 0:
        return math.nan, math.nan, 0
    return float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else 0.0, len(v)


def band(curves, grid):
    """Seed mean, min and max of curves [(x, y), ...] interpolated on grid (NaN beyond a curve's end)."""
    ys = []
    for x, y in curves:
        order = np.argsort(x, kind="stable")
        x, y = x[order], y[order]
        yi = np.interp(grid, x, y)
        yi[grid > x[-1]] = np.nan
        ys.append(yi)
    ys = np.array(ys)
    with np.errstate(all="ignore"):
        return np.nanmean(ys, axis=0), np.nanmin(ys, axis=0), np.nanmax(ys, axis=0)

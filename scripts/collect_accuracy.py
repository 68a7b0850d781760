#!/usr/bin/python3
"""What accuracy costs in time (examples/accuracy_study.lua): each knob's
change of the results against its most accurate setting, with wall times.

    /usr/bin/python3 scripts/collect_accuracy.py OUT

Reads OUT/experiments.tsv and every done run's history.h5; writes
OUT/accuracy.md (per knob: wall time, seed means, relative change against the
reference, the seed spread; the I -> 0 extrapolation; recommended settings for
1%, 3% and 10%), OUT/accuracy.h5 (the same numbers) and
OUT/figures/error_vs_wall_<test>.png (|change| against wall time, one panel per knob)."""
import math
import os
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import study_runs  # noqa: E402

METRICS = {"biaxial": ["q_max", "q_res", "E", "nu", "eps_v_max"],
           "simple_shear": ["stress_ratio_max", "eps_v_max", "dilatancy", "theta_sigma_25"]}
# The metrics the recommendations are judged on (eps_v,max and dilatancy are
# small numbers whose relative change is large: they are shown, not judged).
JUDGED = {"biaxial": ["q_max", "q_res", "E", "nu"], "simple_shear": ["stress_ratio_max", "theta_sigma_25"]}
# The peak strength alone (the study's rate is chosen on it).
PEAK = {"biaxial": ["q_max"], "simple_shear": ["stress_ratio_max"]}
KNOBS = ["rate", "dt_safety", "damping", "skin", "kr", "size"]
FAMILY = {"clumps": "CP", "disks": "RL"}


def reference_of(knob, values):
    """The most accurate setting of a knob among the values run."""
    if knob == "rate" or knob == "dt_safety":
        return min(values, key=float)
    if knob == "size":
        return max(values, key=float)
    study_default = {"damping": "0.7", "skin": "0.2", "kr": "500"}[knob]
    return study_default if study_default in values else values[0]


def metric(row, key):
    v = row["attrs"].get(key)
    return float(v) if v is not None and not isinstance(v, str) else math.nan


def summarise(rows, example, family, knob):
    """{value: {metric: (mean, spread, n), "wall": (mean, spread, n)}} in the order listed."""
    sel = [r for r in rows if r["example"] == example and r["family"] == family and r["knob"] == knob]
    values = list(dict.fromkeys(r["value"] for r in sel))
    out = {}
    for v in values:
        runs = [r for r in sel if r["value"] == v and r["done"]]
        if not runs:
            continue
        s = {m: study_runs.mean_spread([metric(r, m) for r in runs]) for m in METRICS[example]}
        s["wall"] = study_runs.mean_spread([r["cpu"] for r in runs])
        # Runs whose confining stress was not held (or consolidation not converged): their
        # change is not the knob's effect.
        s["not_held"] = [r["name"] for r in runs if not study_runs.held(r)]
        s["by_seed"] = {m: {r["seed"]: metric(r, m) for r in runs} for m in METRICS[example]}
        out[v] = s
    return out


def offset_at_zero(summary, m):
    """I -> 0 as an offset from the smallest rate I1 (relative; for theta_sigma_25 in degrees / 45):
    q(I) linear in I through I1 and the next rate I2, paired by seed, so q(0) = q(I1) - (q(I2) - q(I1))
    I1 / (I2 - I1). (q(I) is convex over 1e-4..1e-3: a line through more rates would be pulled by the
    fastest.)"""
    rates = sorted((float(v), v) for v, s in summary.items() if s[m][2] > 0)
    if len(rates) < 2:
        return math.nan
    (i1, v1), (i2, v2) = rates[0], rates[1]
    return -change(summary[v2], summary[v1], m) * i1 / (i2 - i1)


def error_at_zero(s, ref, m, e0):
    """A value's change from the I -> 0 extrapolation (e0 from offset_at_zero, ref the smallest rate)."""
    c = change(s, ref, m)
    return c - e0 if m == "theta_sigma_25" else (1 + c) / (1 + e0) - 1


def change(s, ref, m):
    """Paired by seed: the mean over the seeds both have of (value - reference), over the reference's
    mean on those seeds. A seed is the same generated and consolidated sample whatever the knob
    (for the rate and the shear damping exactly, bit for bit), so pairing takes the sample-to-sample
    scatter out of the change."""
    seeds = sorted(set(s["by_seed"][m]) & set(ref["by_seed"][m]))
    if not seeds:
        return math.nan
    d = np.mean([s["by_seed"][m][k] - ref["by_seed"][m][k] for k in seeds])
    r = np.mean([ref["by_seed"][m][k] for k in seeds])
    if m == "theta_sigma_25":       # an angle: its change in degrees, over 45 (the critical-state inclination)
        return d / 45.0
    return d / abs(r) if r else math.nan


def change_error(s, ref, m):
    """The standard error of change(): the sample standard deviation over the paired seeds of each
    seed's (value - reference) / |reference's mean|, over sqrt(seeds); nan with fewer than 2 seeds.
    For a knob that changes the sample (the time step, the skin, k_r, the size grow another packing),
    this is the seed-to-seed scatter the change cannot be told from."""
    seeds = sorted(set(s["by_seed"][m]) & set(ref["by_seed"][m]))
    if len(seeds) < 2:
        return math.nan
    r = abs(np.mean([ref["by_seed"][m][k] for k in seeds]))
    scale = 45.0 if m == "theta_sigma_25" else r
    d = [(s["by_seed"][m][k] - ref["by_seed"][m][k]) / scale for k in seeds]
    return float(np.std(d, ddof=1) / math.sqrt(len(seeds)))


def knob_recommendations(choices):
    """Markdown: per test, family and knob, the cheapest value run whose judged changes are all within
    1%, 3%, 10% of the knob's most accurate setting (the reference itself qualifies)."""
    md = ["## The other knobs: the cheapest setting within each target", "",
          "Per knob (the others at the study's settings, I = the knobs' base rate): the value run with the least "
          "CPU time whose judged results all changed by no more than the target against the knob's reference, "
          "with that CPU time, its largest judged |change| and the standard error of that change over the paired "
          "seeds. Where the standard error is as large as the target, the choice is not resolved by the seeds run.",
          "", "| test | family | knob | 1% | 3% | 10% |", "|---|---|---|---|---|---|"]
    for (example, family, knob), values in choices.items():
        cells = []
        for tol in (0.01, 0.03, 0.10):
            ok = [c for c in values if c[2] <= tol]
            if not ok:
                cells.append("none run")
                continue
            v, cpu, worst, se, is_reference = min(ok, key=lambda c: c[1])
            if is_reference:
                others = [c for c in values if not c[4]]
                one_seed = others and all(c[3] != c[3] for c in others)
                cells.append(f"{v} (the reference, {cpu:.3g} s{'; the others one seed: not resolved' if one_seed else ''})")
                continue
            unresolved = " (one seed: not resolved)" if se != se else (" (not resolved)" if se >= tol else "")
            cells.append(f"{v} ({cpu:.3g} s, {worst * 100:.1f}% ± {se * 100:.1f}%){unresolved}")
        md.append(f"| {example} | {FAMILY[family]} | {knob} | " + " | ".join(cells) + " |")
    return md + [""]


def main(argv):
    if len(argv) != 2:
        print(__doc__)
        return 2
    out = argv[1]
    rows = [r for r in study_runs.read_experiments(out) if r["group"] == "accuracy"]
    done = sum(r["done"] for r in rows)
    os.makedirs(os.path.join(out, "figures"), exist_ok=True)
    md = [f"# Accuracy against cost{' (PARTIAL)' if done < len(rows) else ''}", "",
          f"{done} of {len(rows)} runs done. Changes are relative to the knob's most accurate setting run "
          "(marked ref), paired by seed: mean over the seeds both were run with of (value - reference) / |reference's mean on those seeds|; theta_sigma_25 in degrees / 45. "
          "Spread: sample standard deviation over the seeds, relative to the mean. Cost: CPU time of one run, whole "
          "script (generation, consolidation, shear), single thread (= its wall time on an idle machine; the "
          "machine was shared, which inflates wall times), seed mean.", ""]
    recommend = {}
    # (example, family, knob) -> [(value, cpu, largest judged |change|, its standard error, is the reference)]
    choices = {}
    with h5py.File(os.path.join(out, "accuracy.h5"), "w") as h5:
        for example in ("biaxial", "simple_shear"):
            ex_rows = [r for r in rows if r["example"] == example]
            if not ex_rows:
                continue
            knobs = [k for k in KNOBS if any(r["knob"] == k for r in ex_rows)]
            ncols = min(3, len(knobs))
            nrows = (len(knobs) + ncols - 1) // ncols
            fig, grid = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.6 * nrows), squeeze=False, sharey=True)
            axes = [list(grid.flat)]
            for ax in axes[0][len(knobs):]:
                ax.set_visible(False)
            md += [f"## {example.replace('_', ' ')}", ""]
            for ax, knob in zip(axes[0], knobs):
                for fi, family in enumerate(("clumps", "disks")):
                    s = summarise(rows, example, family, knob)
                    if not s:
                        continue
                    ref_v = reference_of(knob, list(s))
                    ref = s[ref_v]
                    g = h5.require_group(f"{example}/{family}/{knob}")
                    g.attrs["reference"] = ref_v
                    md += [f"### {knob}: {FAMILY[family]} ({family}), reference {ref_v}", ""]
                    head = "| value | seeds | held | CPU [s] | " + " | ".join(
                        f"{m} | Δ{m}" for m in METRICS[example]) + " |"
                    md += [head, "|---" * (4 + 2 * len(METRICS[example])) + "|"]
                    for v, sv in s.items():
                        n = sv["wall"][2]
                        cells = [v + (" (ref)" if v == ref_v else ""), str(n), f"{n - len(sv['not_held'])}/{n}",
                                 f"{sv['wall'][0]:.0f}"]
                        for m in METRICS[example]:
                            mean, spread, n = sv[m]
                            cells += [f"{mean:.4g} ± {abs(spread / mean) * 100 if mean else math.nan:.1f}%",
                                      f"{change(sv, ref, m) * 100:+.1f}%"]
                        md.append("| " + " | ".join(cells) + " |")
                        gv = g.require_group(v)
                        gv.attrs["not_held"] = len(sv["not_held"])
                        gv["wall"] = np.array(sv["wall"])
                        for m in METRICS[example]:
                            gv[m] = np.array(sv[m])
                            gv[m].attrs["change"] = change(sv, ref, m)
                    failed = [name for sv in s.values() for name in sv["not_held"]]
                    if failed:
                        md += ["", f"**Not held ({len(failed)} run{'s' if len(failed) > 1 else ''}: the confining "
                               "stress outside its tolerance in shear, or the consolidation not converged; their "
                               "changes are not this knob's effect, and no recommendation rests on them):** "
                               + ", ".join(failed)]
                    if knob != "rate":
                        for v, sv in s.items():
                            if sv["not_held"] or ref["not_held"]:
                                continue
                            judged = [(abs(change(sv, ref, m)), change_error(sv, ref, m)) for m in JUDGED[example]]
                            worst, se = max(judged, key=lambda c: c[0]) if v != ref_v else (0.0, 0.0)
                            # The shear's damping (local, or none with viscous) keeps the sample bit for bit (it
                            # acts after the consolidation): one seed is a paired comparison, not resolved by the
                            # seeds' scatter.
                            if knob == "damping" and se != se:
                                se = 0.0
                            choices.setdefault((example, family, knob), []).append(
                                (v, sv["wall"][0], worst, se, v == ref_v))
                    if knob == "rate":
                        md += ["", "Extrapolated to I -> 0 (linear in I through the two smallest rates, paired by "
                               "seed), and each rate's change from it:", ""]
                        e0 = {m: offset_at_zero(s, m) for m in METRICS[example]}
                        for m in METRICS[example]:
                            r0 = ref[m][0] * (1 + e0[m]) if m != "theta_sigma_25" else ref[m][0] + 45 * e0[m]
                            g.attrs[f"extrapolated_{m}"] = r0
                            moves = ", ".join(f"I = {v}: {error_at_zero(sv, ref, m, e0[m]) * 100:+.1f}%"
                                              for v, sv in s.items())
                            md.append(f"- {m}: I -> 0: {r0:.4g} ({moves})")
                        # The recommendation: the largest rate whose judged changes from I -> 0 are within tol
                        # (all the judged results; the peak strength alone).
                        for judged, key in ((JUDGED, "all"), (PEAK, "peak")):
                            for tol in (0.01, 0.03, 0.10):
                                ok = []
                                for v, sv in s.items():
                                    errs = [abs(error_at_zero(sv, ref, m, e0[m])) for m in judged[example]]
                                    if max(errs) <= tol:
                                        ok.append((float(v), sv["wall"][0], max(errs)))
                                best = max(ok) if ok else None
                                recommend.setdefault((example, family, key), {})[tol] = best
                    md.append("")
                    for m in METRICS[example]:
                        xs = [sv["wall"][0] for sv in s.values()]
                        ys = [abs(change(sv, ref, m)) * 100 for sv in s.values()]
                        ax.plot(xs, ys, "o-" if family == "clumps" else "s--",
                                color=f"C{METRICS[example].index(m)}", ms=4, lw=1,
                                label=f"{m} {FAMILY[family]}")
                        for v, x, y in zip(s, xs, ys):
                            if m == METRICS[example][0]:
                                ax.annotate(v, (x, y), fontsize=6, alpha=0.7)
                    # The floor: the seed spread of the first metric at the value run with the most seeds.
                    most = max(s.values(), key=lambda sv: sv[METRICS[example][0]][2])[METRICS[example][0]]
                    floor = abs(most[1] / most[0]) * 100
                    if most[2] > 1:
                        ax.axhline(floor, color="k", ls=":" if family == "clumps" else "-.", lw=0.8,
                                   label=f"{METRICS[example][0]} seed spread {FAMILY[family]}")
                ax.set_title(knob, fontsize=9)
                ax.set_xlabel("CPU time per run [s] (1 thread)")
                ax.set_yscale("symlog", linthresh=0.1)
                ax.grid(alpha=0.3)
            for row in grid:
                row[0].set_ylabel("|change| against the reference [%]")
            axes[0][0].legend(fontsize=6, loc="upper right", ncol=2)
            fig.suptitle(f"{example.replace('_', ' ')}: accuracy against cost (o-: CP, s--: RL)", fontsize=10)
            fig.tight_layout()
            name = f"error_vs_wall_{example}.png"
            fig.savefig(os.path.join(out, "figures", name), dpi=110)
            plt.close(fig)
            md += [f"![{example}](figures/{name})", ""]
    if recommend:
        md += ["## Recommended inertial number for a target error", "",
               "The largest inertial number run whose judged results (biaxial: q_max, q_res, E, nu; simple shear: "
               "peak tau/sigma_v, theta_sigma at 25%) are all within the target of the I -> 0 extrapolation, "
               "with the CPU time of one run there (single thread: its wall time on an idle machine). The other knobs at the study's settings (dt_safety 0.8, "
               "local damping 0.7, skin 0.2 r, k_r 500 N m per body, full size).", "",
               "| test | family | judged on | 1% | 3% | 10% |", "|---|---|---|---|---|---|"]
        for (example, family, key), by_tol in recommend.items():
            cells = []
            for tol in (0.01, 0.03, 0.10):
                b = by_tol.get(tol)
                cells.append(f"I = {b[0]:g} ({b[1]:.0f} s, {b[2] * 100:.1f}%)" if b else "none run")
            on = ", ".join(JUDGED[example] if key == "all" else PEAK[example])
            md.append(f"| {example} | {FAMILY[family]} | {on} | " + " | ".join(cells) + " |")
        md.append("")
    if choices:
        md += knob_recommendations(choices)
    with open(os.path.join(out, "accuracy.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"collect_accuracy: {done}/{len(rows)} runs done: {os.path.join(out, 'accuracy.md')}, accuracy.h5, figures/")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

"""Benchmark regression check: compares the repetitions of a benchmark run (Google Benchmark
JSON files, as ci/bench writes them) with a stored baseline. Every time is first divided by
the median time of the calibration benchmark of its own run, so that a slower or busier
machine does not read as a regression. A benchmark is slower only when its normalised median
grew by more than --threshold and a one-sided Mann-Whitney U test over the repetitions says
the growth is significant (p < --alpha); faster likewise; else the same.

Usage: /usr/bin/python3 reports/benchmark_regression.py BASELINE CURRENT [--out DIR]
           [--threshold 0.10] [--alpha 0.05]
BASELINE and CURRENT are folders of (or single) JSON files. Writes DIR/regression.csv,
DIR/regression.md and DIR/regression.png (default DIR: CURRENT's folder). Exit status: 0 no
benchmark slower; 1 one or more slower; 2 bad input (no files, no calibration benchmark).
"""
import argparse
import glob
import json
import os
import sys

import pandas as pd
from scipy.stats import mannwhitneyu

CALIBRATION = "calibration"
UNIT_SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
COLUMNS = ["benchmark", "baseline", "current", "ratio", "p_slower", "p_faster", "reps",
           "verdict"]


class BadInput(ValueError):
    pass


def is_calibration(names):
    """The calibration benchmark's rows ('calibration', 'calibration/real_time')."""
    return (names == CALIBRATION) | names.str.startswith(CALIBRATION + "/")


def json_files(path):
    files = sorted(glob.glob(os.path.join(path, "*.json"))) if os.path.isdir(path) else [path]
    if not files or not all(os.path.isfile(f) for f in files):
        raise BadInput(f"no benchmark JSON files at {path}")
    return files


def load_run(path):
    """One row per repetition: benchmark (its run name), seconds, and the run's commit."""
    rows = []
    for f in json_files(path):
        try:
            with open(f, encoding="utf-8") as fh:
                data = json.load(fh)
        except (OSError, ValueError) as e:
            raise BadInput(f"cannot read {f}: {e}") from e
        commit = data.get("context", {}).get("commit", "unknown")
        for b in data.get("benchmarks", []):
            if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
                continue
            rows.append({"benchmark": b.get("run_name", b["name"]),
                         "seconds": b["real_time"] * UNIT_SECONDS[b.get("time_unit", "ns")],
                         "commit": commit})
    frame = pd.DataFrame(rows, columns=["benchmark", "seconds", "commit"])
    calib = frame.loc[is_calibration(frame["benchmark"]), "seconds"]
    if calib.empty:
        raise BadInput(f"{path}: no '{CALIBRATION}' benchmark to normalise by "
                       "(ci/bench runs bench_calibration first)")
    frame["normalised"] = frame["seconds"] / calib.median()
    return frame


def compare(baseline, current, threshold=0.10, alpha=0.05):
    """The comparison table, one row per benchmark of either run (calibration excluded)."""
    rows = []
    both = pd.concat([baseline["benchmark"], current["benchmark"]])
    for name in sorted(set(both[~is_calibration(both)])):
        a = baseline.loc[baseline["benchmark"] == name, "normalised"].to_numpy()
        b = current.loc[current["benchmark"] == name, "normalised"].to_numpy()
        row = {"benchmark": name, "baseline": None, "current": None, "ratio": None,
               "p_slower": None, "p_faster": None, "reps": f"{len(a)}/{len(b)}"}
        if len(a) == 0 or len(b) == 0:
            row["verdict"] = "new" if len(a) == 0 else "missing"
            rows.append(row)
            continue
        ma, mb = float(pd.Series(a).median()), float(pd.Series(b).median())
        ratio = mb / ma
        p_slower = mannwhitneyu(b, a, alternative="greater").pvalue
        p_faster = mannwhitneyu(b, a, alternative="less").pvalue
        if ratio > 1 + threshold and p_slower < alpha:
            verdict = "slower"
        elif ratio < 1 - threshold and p_faster < alpha:
            verdict = "faster"
        else:
            verdict = "same"
        row.update(baseline=ma, current=mb, ratio=ratio, p_slower=p_slower, p_faster=p_faster,
                   verdict=verdict)
        rows.append(row)
    return pd.DataFrame(rows, columns=COLUMNS)


def chart(table, threshold, path):
    """Bars of current/baseline per benchmark, the threshold band shaded."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = table.dropna(subset=["ratio"])
    colours = {"slower": "#D55E00", "faster": "#009E73", "same": "#0072B2"}
    fig, ax = plt.subplots(figsize=(8, 0.3 * len(t) + 1.5))
    ax.barh(t["benchmark"], t["ratio"] - 1, left=1,
            color=[colours[v] for v in t["verdict"]])
    ax.axvspan(1 - threshold, 1 + threshold, color="0.9", zorder=0)
    ax.axvline(1, color="0.3", lw=0.8)
    ax.invert_yaxis()
    ax.set_xlabel("normalised time, current / baseline (bands: the threshold)")
    ax.set_title("Benchmarks against the baseline (orange: slower, green: faster)")
    fig.savefig(path, bbox_inches="tight", dpi=110)
    plt.close(fig)


def to_markdown(table):
    def fmt(x, spec):
        return "-" if x is None or pd.isna(x) else format(x, spec)

    out = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for _, r in table.iterrows():
        out.append(f"| {r['benchmark']} | {fmt(r['baseline'], '.4g')} | "
                   f"{fmt(r['current'], '.4g')} | {fmt(r['ratio'], '.3f')} | "
                   f"{fmt(r['p_slower'], '.3g')} | {fmt(r['p_faster'], '.3g')} | {r['reps']} | "
                   f"{r['verdict']} |")
    return "\n".join(out) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("baseline", metavar="BASELINE")
    p.add_argument("current", metavar="CURRENT")
    p.add_argument("--out", metavar="DIR")
    p.add_argument("--threshold", type=float, default=0.10,
                   help="relative growth of the normalised median that counts (default 0.10)")
    p.add_argument("--alpha", type=float, default=0.05,
                   help="significance level of the one-sided Mann-Whitney U test")
    args = p.parse_args(argv)
    try:
        table = compare(load_run(args.baseline), load_run(args.current), args.threshold,
                        args.alpha)
    except BadInput as e:
        print(f"benchmark_regression: error: {e}", file=sys.stderr)
        return 2
    out = args.out or (args.current if os.path.isdir(args.current)
                       else os.path.dirname(os.path.abspath(args.current)))
    os.makedirs(out, exist_ok=True)
    table.to_csv(os.path.join(out, "regression.csv"), index=False)
    with open(os.path.join(out, "regression.md"), "w", encoding="utf-8") as f:
        f.write(to_markdown(table))
    chart(table, args.threshold, os.path.join(out, "regression.png"))
    sys.stdout.write(to_markdown(table))
    slower = table[table["verdict"] == "slower"]
    print(f"{len(slower)} of {len(table)} benchmarks slower than the baseline "
          f"(threshold {args.threshold:.0%}, alpha {args.alpha}); {out}/regression.csv")
    return 1 if len(slower) else 0


if __name__ == "__main__":
    sys.exit(main())

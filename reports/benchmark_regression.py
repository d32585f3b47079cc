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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import charts  # noqa: E402
from tables import Table, fixed, g4  # noqa: E402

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


def display_table(raw):
    """The comparison as the report shows it (also regression.md): rounded figures and the
    report's verdict words, the change (slower/same/faster/new/missing) beside them."""
    frame = pd.DataFrame({
        "benchmark": raw["benchmark"],
        "baseline (norm.)": raw["baseline"].map(g4),
        "current (norm.)": raw["current"].map(g4),
        "current / baseline": raw["ratio"].map(lambda x: fixed(x, 3)),
        "p (slower)": raw["p_slower"].map(g4),
        "p (faster)": raw["p_faster"].map(g4),
        "repetitions": raw["reps"],
        "verdict": raw["verdict"].map({"slower": "FAIL", "same": "pass", "faster": "pass",
                                       "new": "recorded", "missing": "MISSING"}),
        "change": raw["verdict"],
    })
    return Table("benchmark_regression", "Benchmarks against the baseline", frame, raw=raw,
                 numeric_columns=("baseline (norm.)", "current (norm.)", "current / baseline",
                                  "p (slower)", "p (faster)"))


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
    markdown = display_table(table).to_markdown()
    with open(os.path.join(out, "regression.md"), "w", encoding="utf-8") as f:
        f.write(markdown)
    with open(os.path.join(out, "regression.png"), "wb") as f:
        f.write(charts.benchmark_ratios(table, args.threshold))
    sys.stdout.write(markdown)
    slower = table[table["verdict"] == "slower"]
    print(f"{len(slower)} of {len(table)} benchmarks slower than the baseline "
          f"(threshold {args.threshold:.0%}, alpha {args.alpha}); {out}/regression.csv")
    return 1 if len(slower) else 0


if __name__ == "__main__":
    sys.exit(main())

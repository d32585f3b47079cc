"""Trends over the nightly reports under ROOT: every subfolder holding a metrics.jsonl (the
copy each report keeps) is one run, ordered by its newest record time.

Key figures: each case's own orders (observed_order*), every judged error metric at the
finest resolution of each variant group (as in the newest run), and each case's wall time.
Charts show value / tolerance ("share of the tolerance used", <= 1 passes; for a `>=` check
it is tolerance / value) so that all figures of a case share one axis.

Usage: /usr/bin/python3 reports/history.py ROOT [--last N] [--out DIR]
Prints the table; with --out also writes DIR/index.html with tables/ and charts/.
Exit status: 0 ok (also when there are no runs yet), 2 ROOT is not a folder or DIR cannot be
written.
"""
import argparse
import math
import re
import os
import sys
from datetime import datetime, timezone

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import charts  # noqa: E402
import metric_kinds  # noqa: E402
from html_report import Html, Image, Section, esc  # noqa: E402
from metric_records import latest, read_records, sweep_cases, verdict  # noqa: E402
from series import run_rows  # noqa: E402
from tables import Table, g4, slug  # noqa: E402
from variants import split_resolution  # noqa: E402

LAST = 14
TABLE_RUNS = 4      # runs shown as columns of the table (the charts show all)
_NAME = re.compile(r"^(\d{4})-(\d\d-\d\d)_([0-9a-zA-Z]+)$")


def short_label(name):
    """'2026-12-09_1111aaaa2222' -> '12-09 1111aaa'; other names up to 16 characters."""
    m = _NAME.match(name)
    return f"{m.group(2)} {m.group(3)[:7]}" if m else name[:16]


def find_runs(root):
    """[(label, newest record time, latest records)] in time order; folders whose
    metrics.jsonl is empty or unreadable are skipped with a warning on stderr."""
    runs = []
    for name in sorted(os.listdir(root)):
        path = os.path.join(root, name, "metrics.jsonl")
        if not os.path.isfile(path):
            continue
        try:
            df = latest(read_records(path))
        except (OSError, ValueError) as e:
            print(f"history: skipping {path}: {e}", file=sys.stderr)
            continue
        if df.empty:
            continue
        t = pd.to_datetime(df["time"], utc=True).max()
        runs.append((name, t, df))
    runs.sort(key=lambda r: (r[1], r[0]))
    return runs


def _usage(value, tol, comparison):
    if value is None or tol is None or pd.isna(value) or pd.isna(tol) or tol == 0:
        return None
    if comparison == ">=":
        return tol / value if value > 0 else math.inf
    return value / tol


def key_figures(df):
    """The (suite, case, variant, metric) keys to follow, from one run's latest records."""
    keys = []
    d = df[df["tolerance"].notna()]
    for _, r in d.iterrows():
        if metric_kinds.kind(r["metric"]) == "order":
            keys.append((r["suite"], r["case"], r["variant"], r["metric"]))
    err = d[[metric_kinds.is_error(m, t, c) for m, t, c in
             zip(d["metric"], d["tolerance"], d["comparison"])]]
    if not err.empty:
        err = err.assign(_g=[split_resolution(v).group for v in err["variant"]],
                         _dx=pd.to_numeric(err["dx"], errors="coerce"))
        for (suite, case, _, metric), g in err.groupby(["suite", "case", "_g", "metric"],
                                                       sort=False):
            finest = g.sort_values("_dx", kind="stable").iloc[0]
            keys.append((suite, case, finest["variant"], metric))
    return keys


def trends(runs, last=LAST):
    """(labels, figures, walls): figures is a DataFrame with one row per key figure and per
    run (label, suite, case, variant, metric, value, tolerance, comparison, usage,
    verdict); walls {case: [wall time per run]}."""
    runs = runs[-last:]
    labels = [r[0] for r in runs]
    if not runs:
        return labels, pd.DataFrame(), {}
    keys = key_figures(runs[-1][2])
    rows = []
    for label, _, df in runs:
        sweeps = sweep_cases(df)
        idx = df.set_index(["suite", "case", "variant", "metric"])
        for key in keys:
            if key in idx.index:
                r = idx.loc[key]
                r = r.iloc[-1] if isinstance(r, pd.DataFrame) else r
                row = {"suite": key[0], "case": key[1], "variant": key[2], "metric": key[3],
                       **{k: r[k] for k in ("value", "tolerance", "comparison", "passed",
                                            "status")}, "message": r["message"]}
                row["verdict"] = verdict(row, sweeps)
                row["usage"] = _usage(r["value"], r["tolerance"], r["comparison"])
            else:
                row = {"suite": key[0], "case": key[1], "variant": key[2], "metric": key[3],
                       "value": None, "tolerance": None, "comparison": "", "usage": None,
                       "verdict": "MISSING"}
            rows.append({"label": label, **row})
    walls = {}
    for i, (label, _, df) in enumerate(runs):
        rr = run_rows(df)
        rr = rr[~rr["derived"]]
        for case, g in rr.groupby("case", sort=False):
            walls.setdefault(case, [None] * len(runs))[i] = float(g["wall_s"].sum())
    return labels, pd.DataFrame(rows), walls


def _wide(labels, figures, shown=None):
    """One row per key figure, one column per run (the last `shown` of them on the page,
    every run in the CSV), plus the change of the last run against the one before."""
    rows, raw = [], []
    shown = labels[-shown:] if shown else labels
    last_case = None
    for (suite, case, variant, metric), g in figures.groupby(
            ["suite", "case", "variant", "metric"], sort=False):
        by = dict(zip(g["label"], zip(g["value"], g["verdict"])))
        tol = g["tolerance"].dropna()
        comp = g["comparison"].iloc[-1]
        row = {"case": case if case != last_case else "", "variant": variant, "metric": metric,
               "tolerance": f"{comp} {g4(tol.iloc[-1])}" if len(tol) else "-"}
        vals = []
        for lab in labels:
            v, _ = by.get(lab, (None, "MISSING"))
            if lab in shown:
                row[short_label(lab)] = g4(v)
            vals.append(v)
        prev = [v for v in vals[:-1] if v is not None and not pd.isna(v)]
        last = vals[-1] if vals else None
        row["change"] = (f"{100 * (last - prev[-1]) / abs(prev[-1]):+.1f} %"
                         if prev and last is not None and not pd.isna(last) and prev[-1]
                         else "-")
        row["verdict"] = by.get(labels[-1], (None, "MISSING"))[1] if labels else "-"
        rows.append(row)
        last_case = case
        raw.append({"suite": suite, "case": case, "variant": variant, "metric": metric,
                    **{lab: v for lab, v in zip(labels, vals)}})
    return pd.DataFrame(rows), pd.DataFrame(raw)


def section(root, last=LAST, section_id="history"):
    if not os.path.isdir(root):
        return Section(section_id, "History", [Html(
            f"<p>No history: <code>{esc(root)}</code> is not a folder.</p>")])
    labels, figures, walls = trends(find_runs(root), last)
    intro = (f"<p>The last {len(labels)} report(s) under <code>{esc(root)}</code>, oldest "
             "first. Followed: each case's own orders and every judged error metric at the "
             "finest resolution of each variant group (as in the newest run). The charts "
             "show value ÷ tolerance, the share of the tolerance used (≤ 1 passes; for a "
             "≥ check, tolerance ÷ value); the table the values and the change of the "
             "newest run against the one before.</p>")
    parts = [Html(intro)]
    if figures.empty:
        parts.append(Html("<p>No earlier reports with records yet.</p>"))
        return Section(section_id, "History", parts)
    for case, g in figures.groupby("case", sort=False):
        series = {}
        for (variant, metric), h in g.groupby(["variant", "metric"], sort=False):
            by = dict(zip(h["label"], h["usage"]))
            short = split_resolution(variant).label
            series[f"{metric}" + (f" ({short})" if short else "")] = [by.get(lab)
                                                                      for lab in labels]
        parts.append(Html(f'<h3 id="hist-{slug(case)}">{esc(case)}</h3>'))
        parts.append(Image(f"history_{slug(case)}", charts.history_trends(
            f"{case}: share of the tolerance used", [short_label(x) for x in labels], series,
            "value ÷ tolerance [–]", log=True, limit=1.0),
            alt=f"history {case}"))
    wide, raw = _wide(labels, figures, TABLE_RUNS)
    shown = [short_label(x) for x in labels[-TABLE_RUNS:]]
    parts.append(Table("history", f"Key figures of the last {len(shown)} runs", wide,
                       raw=raw, numeric_columns=("tolerance", *shown, "change"),
                       group_column="case", wide=True,
                       notes=("The CSV holds every run.",) if len(labels) > len(shown)
                       else ()))
    if walls:
        parts.append(Image("history_wall_time", charts.history_trends(
            "wall time per case", [short_label(x) for x in labels], walls, "wall time [s]",
            log=True, plain=True),
            "Sum of the wall times of each case's runs; it depends on the machine.",
            alt="history of wall times"))
    return Section(section_id, "History", parts)


def text_table(root, last=LAST):
    labels, figures, _ = trends(find_runs(root), last)
    if figures.empty:
        return f"no reports with metrics.jsonl under {root}"
    wide, _ = _wide(labels, figures)
    return wide.to_string(index=False)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("root", metavar="ROOT", help="folder of nightly report folders")
    p.add_argument("--last", type=int, default=LAST, metavar="N",
                   help=f"the last N runs (default {LAST})")
    p.add_argument("--out", metavar="DIR", help="also write DIR/index.html")
    args = p.parse_args(argv)
    if not os.path.isdir(args.root):
        print(f"history: error: {args.root} is not a folder", file=sys.stderr)
        return 2
    print(text_table(args.root, args.last))
    if args.out:
        import output
        try:
            s = section(args.root, args.last)
            now = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
            index = output.write(args.out, "seepsph history", f"{args.root} · built {now}", "",
                                 [s])
        except OSError as e:
            print(f"history: error: cannot write {args.out}: {e}", file=sys.stderr)
            return 2
        print(index)
    return 0


if __name__ == "__main__":
    sys.exit(main())

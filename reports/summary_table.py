"""Summary of a results folder's metric records: the newest record per
(suite, case, variant, metric), judged, as a fixed-width table on stdout and optionally as
Markdown and CSV. With --cases stdout holds one line per case instead (case_verdicts.py:
verdict, headline figure against its tolerance, wall time), the failures with their messages
above them, and the paths of the Markdown and CSV tables last.

Usage: /usr/bin/python3 reports/summary_table.py RESULTS_DIR [--expect CASE ...]
                        [--markdown [OUT.md]] [--csv [OUT.csv]] [--cases]

Exit status: 0 nothing failed, diverged or missing; 1 otherwise; 2 metrics.jsonl missing or
malformed.
"""
import argparse
import os
import sys

import pandas as pd

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import case_verdicts  # noqa: E402
from metric_records import latest, read_records, sweep_cases, verdict  # noqa: E402

COLUMNS = ["case", "variant", "metric", "value", "tolerance", "verdict", "wall_s", "message"]
MISSING_SUITE = "(missing)"
BAD = {"FAIL", "failed", "diverged", "MISSING"}


def _g4(x):
    return "-" if pd.isna(x) else f"{x:.4g}"


def _text(x):
    return "" if pd.isna(x) else str(x)


def build_table(records, expect=()):
    """Returns (table, number of superseded records): one row per newest record plus a
    MISSING row per expected case without records. Raw numbers are kept next to the
    formatted columns for the CSV."""
    df = latest(records)
    sweeps = sweep_cases(df)
    rows = []
    for _, r in df.iterrows():
        rows.append({
            "suite": r["suite"], "case": r["case"], "variant": r["variant"],
            "metric": r["metric"], "value": _g4(r["value"]),
            "tolerance": "-" if pd.isna(r["tolerance"])
            else f"{r['comparison']} {_g4(r['tolerance'])}",
            "verdict": verdict(r, sweeps),
            "wall_s": "-" if pd.isna(r["wall_s"]) else f"{r['wall_s']:.2f}",
            "message": _text(r["message"]),
            "raw_value": r["value"], "comparison": r["comparison"],
            "raw_tolerance": r["tolerance"], "raw_wall_s": r["wall_s"],
        })
    present = set(df["case"])
    for case in expect:
        if case not in present:
            rows.append({"suite": MISSING_SUITE, "case": case, "variant": "", "metric": "",
                         "value": "-", "tolerance": "-", "verdict": "MISSING", "wall_s": "-",
                         "message": "expected case has no records",
                         "raw_value": None, "comparison": "", "raw_tolerance": None,
                         "raw_wall_s": None})
    table = pd.DataFrame(rows, columns=["suite", *COLUMNS, "raw_value", "comparison",
                                        "raw_tolerance", "raw_wall_s"])
    # Group by suite then case; within a case keep file order (variants come in run order,
    # e.g. H/dx=25 before H/dx=100, which sorting the text would not give).
    table["_missing"] = table["suite"] == MISSING_SUITE
    table = table.sort_values(["_missing", "suite", "case"], kind="stable")
    return table.drop(columns="_missing").reset_index(drop=True), len(records) - len(df)


def totals(table, superseded=0):
    v = table["verdict"]
    n = {k: int((v == k).sum()) for k in ("pass", "diverged", "recorded", "mapped", "MISSING")}
    # A missing expected case is a failure, so it is counted in "failed" and named apart.
    failed = f"{int(v.isin(['FAIL', 'failed', 'MISSING']).sum())} failed"
    if n["MISSING"]:
        failed += f" ({n['MISSING']} missing)"
    line = (f"{len(v) - n['MISSING']} records, {n['pass']} passed, {failed}, "
            f"{n['diverged']} diverged, {n['recorded']} recorded only")
    if n["mapped"]:
        line += f", {n['mapped']} mapped by stability sweeps"
    if superseded:
        line += f"; {superseded} older record(s) superseded"
    return line + (" -> FAIL" if v.isin(BAD).any() else " -> ok")


def format_text(table):
    if table.empty:
        return "(no records)"
    widths = {c: max([len(c), *(len(str(x)) for x in table[c])]) for c in COLUMNS}
    right = {"value", "tolerance", "wall_s"}

    def line(cells):
        return "  ".join(str(cells[c]).rjust(widths[c]) if c in right
                         else str(cells[c]).ljust(widths[c]) for c in COLUMNS).rstrip()

    out = []
    for suite, rows in table.groupby("suite", sort=False):
        out += ["", f"== {suite} ==", line({c: c for c in COLUMNS})]
        previous = None
        for _, r in rows.iterrows():
            cells = dict(r)
            # Name the case once per group so the groups stand out.
            if cells["case"] == previous:
                cells["case"] = ""
            previous = r["case"]
            out.append(line(cells))
    return "\n".join(out[1:])


def _md_cell(x):
    return str(x).replace("|", "\\|").replace("\n", " ")


def format_markdown(table, total):
    out = ["# Metric records summary", ""]
    for suite, rows in table.groupby("suite", sort=False):
        out += [f"## {suite}", "", "| " + " | ".join(COLUMNS) + " |",
                "|" + "|".join("---:" if c in ("value", "tolerance", "wall_s") else "---"
                               for c in COLUMNS) + "|"]
        out += ["| " + " | ".join(_md_cell(r[c]) for c in COLUMNS) + " |"
                for _, r in rows.iterrows()]
        out.append("")
    return "\n".join(out + [f"**{total}**", ""])


def write_csv(table, path):
    # Full-precision numbers in the CSV: it is for scripts, the 4 digits are for reading.
    csv = table[["suite", "case", "variant", "metric", "raw_value", "comparison",
                 "raw_tolerance", "verdict", "raw_wall_s", "message"]]
    csv.rename(columns=lambda c: c.removeprefix("raw_")).to_csv(path, index=False)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("results_dir", metavar="RESULTS_DIR")
    p.add_argument("--expect", nargs="+", default=[], metavar="CASE",
                   help="case names that must have records (missing ones count as failures)")
    p.add_argument("--markdown", nargs="?", const="", metavar="OUT.md",
                   help="write a Markdown table (default RESULTS_DIR/summary.md)")
    p.add_argument("--csv", nargs="?", const="", metavar="OUT.csv",
                   help="write a CSV table (default RESULTS_DIR/summary.csv)")
    p.add_argument("--cases", action="store_true",
                   help="print one line per case (and the failures) instead of every record")
    args = p.parse_args(argv)

    path = os.path.join(args.results_dir, "metrics.jsonl")
    try:
        records = read_records(path)
    except OSError as e:
        print(f"summary_table: error: cannot read {path}: {e.strerror or e}", file=sys.stderr)
        return 2
    except ValueError as e:  # already "FILE:LINE: reason"
        print(f"summary_table: error: malformed record at {e}", file=sys.stderr)
        return 2

    table, superseded = build_table(records, args.expect)
    total = totals(table, superseded)
    if args.cases:
        failures = case_verdicts.format_failures(table)
        if failures:
            print("\n".join(["Failures:", *failures, ""]))
        print("\n".join(case_verdicts.format_cases(case_verdicts.case_rows(table))))
    else:
        print(format_text(table))
    print(total)
    written = []
    try:
        if args.markdown is not None:
            out = args.markdown or os.path.join(args.results_dir, "summary.md")
            with open(out, "w", encoding="utf-8") as f:
                f.write(format_markdown(table, total))
            written.append(out)
        if args.csv is not None:
            out = args.csv or os.path.join(args.results_dir, "summary.csv")
            write_csv(table, out)
            written.append(out)
    except OSError as e:
        print(f"summary_table: error: cannot write output: {e}", file=sys.stderr)
        return 2
    if args.cases and written:
        print("every record: " + ", ".join(written))
    return 1 if table["verdict"].isin(BAD).any() else 0


if __name__ == "__main__":
    sys.exit(main())

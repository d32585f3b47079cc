"""One line per case from the judged records table (summary_table.build_table): the case's
verdict, its headline figure against its tolerance and its wall time; and the failures with
their messages, for the main job's terminal.

A case's verdict is its worst record's: MISSING, failed, diverged, FAIL (any of them fails
the case, as each fails the summary), else pass when a record was judged, else recorded.

Its headline figure is the judged record nearest its bound (the smallest relative margin
|tolerance - value| / |tolerance|, over the records with a non-zero tolerance; a count held
at 0 is not a figure to lead with); in a failed case, the failing record furthest beyond its
bound. A case without such a figure shows its first figure recorded without a tolerance (not
a gauge, reference, piping, order or cost figure: metric_kinds), marked recorded. A
stability sweep shows how many of its expectations were met and how many of its runs it
mapped.

case_rows(table) -> DataFrame, format_cases(rows) -> [str], format_failures(table) -> [str].
"""
import math

import pandas as pd

from metric_kinds import is_cost, kind
from metric_records import STABILITY_CLASS, STABILITY_EXPECTATION
from tables import duration

# Worst first: the first of these a case has is its verdict.
FAILING = ("MISSING", "failed", "diverged", "FAIL")
VARIANT_WIDTH = 32
FAILURES_PER_CASE = 5


def _number(x):
    return x is not None and not (isinstance(x, float) and math.isnan(x))


def margin(value, tolerance, comparison):
    """How far inside its bound a value is, relative to the bound (negative: beyond it)."""
    if not _number(value):
        return -math.inf
    slack = tolerance - value if comparison == "<=" else value - tolerance
    return slack / abs(tolerance) if tolerance else (math.inf if slack >= 0 else -math.inf)


def _shorten(text, width=VARIANT_WIDTH):
    text = str(text)
    return text if len(text) <= width else text[:width - 3] + "..."


def _figure(r):
    """'metric value <= tolerance (variant)' of one table row."""
    tol = f" {r['tolerance']}" if r["tolerance"] != "-" else " (recorded)"
    where = f" [{_shorten(r['variant'])}]" if r["variant"] else ""
    return f"{r['metric']} {r['value']}{tol}{where}"


def _judged_margins(rows):
    judged = rows[rows["verdict"].isin(("pass", "FAIL"))
                  & (rows["metric"] != STABILITY_EXPECTATION)]
    return judged.assign(_margin=[margin(v, t, c) for v, t, c in zip(
        judged["raw_value"], judged["raw_tolerance"], judged["comparison"])])


def headline(rows, verdict):
    """The headline figure of one case's rows, as text."""
    if verdict == "MISSING":
        return "no records"
    bad = rows[rows["verdict"].isin(FAILING)]
    if verdict in ("failed", "diverged"):
        r = bad[bad["verdict"] == verdict].iloc[0]
        return f"{verdict}: {_shorten(r['message'] or '(no message)', 60)}"
    expectations = rows[rows["metric"] == STABILITY_EXPECTATION]
    if not expectations.empty:
        met = int((expectations["verdict"] == "pass").sum())
        runs = rows[rows["metric"] == STABILITY_CLASS]["variant"].nunique()
        mapped = rows[rows["verdict"] == "mapped"]["variant"].nunique()
        return (f"expectations {met}/{len(expectations)} met; "
                f"{mapped} of {runs} runs mapped beyond a bound")
    judged = _judged_margins(rows)
    if verdict == "FAIL":
        return _figure(judged.sort_values("_margin", kind="stable").iloc[0])
    bounded = judged[judged["raw_tolerance"] != 0]
    if not bounded.empty:
        return _figure(bounded.sort_values("_margin", kind="stable").iloc[0])
    recorded = rows[(rows["verdict"] == "recorded") & [
        kind(m) in ("error", "other") and not is_cost(m) for m in rows["metric"]]]
    for candidates in (recorded, judged, rows):
        if not candidates.empty:
            return _figure(candidates.iloc[0])
    return "-"


def _wall_s(rows):
    """The case's wall time: its runs' (variants') wall times summed."""
    walls = rows.dropna(subset=["raw_wall_s"]).groupby("variant", sort=False)["raw_wall_s"]
    return float(walls.max().sum()) if len(walls) else None


def case_rows(table):
    """One row per (suite, case) in table order: suite, case, verdict, judged (passed/judged
    records), headline, wall_s."""
    out = []
    for (suite, case), rows in table.groupby(["suite", "case"], sort=False):
        v = set(rows["verdict"])
        verdict = next((k for k in FAILING if k in v),
                       "pass" if "pass" in v else "recorded")
        judged = rows["verdict"].isin(("pass", "FAIL"))
        out.append({"suite": suite, "case": case, "verdict": verdict,
                    "judged": f"{int((rows['verdict'] == 'pass').sum())}/{int(judged.sum())}",
                    "headline": headline(rows, verdict), "wall_s": _wall_s(rows)})
    return pd.DataFrame(out, columns=["suite", "case", "verdict", "judged", "headline",
                                      "wall_s"])


def _label(suite, case, verdict):
    # An expected case without records has no suite.
    return case if verdict == "MISSING" else f"{suite}.{case}"


def format_cases(rows):
    """The case lines with a header: verdict, suite, case, passed/judged, headline, wall."""
    if rows.empty:
        return ["(no cases)"]
    cells = [{"verdict": r["verdict"], "case": _label(r["suite"], r["case"], r["verdict"]),
              "judged": r["judged"], "headline": r["headline"], "wall": duration(r["wall_s"])}
             for _, r in rows.iterrows()]
    head = {"verdict": "verdict", "case": "case", "judged": "passed",
            "headline": "headline figure (nearest its bound)", "wall": "wall"}
    width = {c: max(len(x[c]) for x in [head, *cells]) for c in head}

    def line(x):
        return (f"{x['verdict']:<{width['verdict']}}  {x['case']:<{width['case']}}  "
                f"{x['judged']:>{width['judged']}}  {x['headline']:<{width['headline']}}  "
                f"{x['wall']:>{width['wall']}}")

    return [line(head), *(line(x) for x in cells)]


def format_failures(table):
    """The failing records, by case: a failed or diverged run once with its message, a FAIL
    with its figure and message; at most FAILURES_PER_CASE lines per case."""
    out = []
    bad = table[table["verdict"].isin(FAILING)]
    for (suite, case), rows in bad.groupby(["suite", "case"], sort=False):
        lines = []
        runs = rows[rows["verdict"].isin(("failed", "diverged", "MISSING"))]
        for (variant, verdict, message), _ in runs.groupby(
                ["variant", "verdict", "message"], sort=False):
            where = f" [{_shorten(variant)}]" if variant else ""
            lines.append(f"  {verdict}{where}: {message or '(no message)'}")
        for _, r in rows[rows["verdict"] == "FAIL"].iterrows():
            note = f": {r['message']}" if r["message"] else ""
            lines.append(f"  FAIL {_figure(r)}{note}")
        more = len(lines) - FAILURES_PER_CASE
        out.append(_label(suite, case, rows["verdict"].iloc[0]))
        out += lines[:FAILURES_PER_CASE]
        if more > 0:
            out.append(f"  ... and {more} more (summary.md)")
    return out

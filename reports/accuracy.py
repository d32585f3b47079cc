"""Accuracy tables: every newest record with its tolerance and verdict (the verdict of
metric_records.verdict, through summary_table.build_table), grouped by suite and case;
failed and diverged runs keep their message; an expected case without records is MISSING.
"""
import pandas as pd

from html_report import Html, Section, esc
from summary_table import BAD, MISSING_SUITE, build_table
from tables import Table, slug

COLUMNS = ["variant", "metric", "value", "tolerance", "verdict", "wall_s", "message"]


def judged(records, expect=()):
    """(table, superseded): summary_table.build_table on all records read."""
    return build_table(records, expect)


def bad_rows(table):
    return table[table["verdict"].isin(BAD)]


def case_anchor(suite, case):
    return f"acc-{slug(suite)}-{slug(case)}"


def _raw(rows):
    return rows[["suite", "case", "variant", "metric", "raw_value", "comparison",
                 "raw_tolerance", "verdict", "raw_wall_s", "message"]].rename(
        columns=lambda c: c.removeprefix("raw_"))


def tables(table):
    """One Table per (suite, case), in the order of the summary table."""
    out = []
    for (suite, case), rows in table.groupby(["suite", "case"], sort=False):
        frame = rows[COLUMNS].rename(columns={"wall_s": "wall time [s]"}).reset_index(drop=True)
        title = f"Accuracy — {case}" + (" (MISSING)" if suite == MISSING_SUITE else "")
        out.append((suite, case, Table(f"accuracy_{slug(suite)}_{slug(case)}", title, frame,
                                       raw=_raw(rows), caption="",
                                       numeric_columns=("value", "tolerance",
                                                        "wall time [s]"))))
    return out


def section(table, superseded):
    parts = [Html(
        "<p>Every metric of the newest run of each case (the newest record per suite, case, "
        "variant and metric), judged against its tolerance: <span class=\"badge pass\">pass"
        "</span> within tolerance, <span class=\"badge fail\">FAIL</span> outside it (or no "
        "value), <span class=\"badge diverged\">diverged</span> / <span class=\"badge fail\">"
        "failed</span> the run did not finish (its message says why), <span class=\"badge "
        "missing\">MISSING</span> an expected case wrote no records, <span class=\"badge "
        "recorded\">recorded</span> a figure without a tolerance. Values have 4 significant "
        "digits; the CSV files hold full precision.</p>")]
    if superseded:
        parts.append(Html(f'<p class="note">{superseded} older record(s) were superseded by '
                          "newer ones with the same key and are not shown.</p>"))
    suite_now = None
    for suite, case, t in tables(table):
        if suite != suite_now:
            parts.append(Html(f"<h3>{esc(suite)}</h3>"))
            suite_now = suite
        parts.append(Html(f'<h4 id="{case_anchor(suite, case)}">{esc(case)}</h4>'))
        parts.append(t)
    if table.empty:
        parts.append(Html("<p><strong>No records.</strong></p>"))
    return Section("accuracy", "Accuracy", parts)


def all_records_table(table):
    return Table("accuracy_all", "All records, judged", _raw(table))


def counts(table):
    v = table["verdict"]
    return {k: int((v == k).sum()) for k in
            ("pass", "FAIL", "failed", "diverged", "MISSING", "recorded")} | {
        "records": int((v != "MISSING").sum())}


def failure_table(table, extra=()):
    """The failed, diverged and missing rows, plus problems named by the caller (e.g. the
    nightly script's "build failed"), as a Table."""
    rows = bad_rows(table)
    frame = pd.DataFrame({
        "case": rows["case"], "variant": rows["variant"], "metric": rows["metric"],
        "value": rows["value"], "tolerance": rows["tolerance"], "verdict": rows["verdict"],
        "message": rows["message"]})
    if extra:
        frame = pd.concat([pd.DataFrame({"case": "(run)", "variant": "", "metric": "",
                                         "value": "-", "tolerance": "-", "verdict": "failed",
                                         "message": list(extra)}), frame])
    return Table("failures", "What failed", frame.reset_index(drop=True),
                 numeric_columns=("value", "tolerance"))

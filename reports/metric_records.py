"""Reading metric records (<results>/metrics.jsonl, one JSON object per line, written by
seep::append_metric_records) and judging them.

read_records(paths) -> DataFrame, latest(df) -> newest record per key, verdict(row) -> str,
sweep_cases(df) -> the stability sweeps, whose findings verdict() calls 'mapped'.
"""
import json
import math
from datetime import datetime
from numbers import Real

import numpy as np
import pandas as pd

REQUIRED = ("suite", "case", "variant", "dim", "dx", "n_particles", "steps", "dt", "t_end",
            "metric", "value", "tolerance", "comparison", "passed", "wall_s", "threads",
            "status", "message", "git", "time")
KEY = ["suite", "case", "variant", "metric"]


def _number_or_null(x):
    # bool is a Real in Python; a true/false in a numeric field is a writer bug, not a number.
    return x is None or (isinstance(x, Real) and not isinstance(x, bool))


def _check(rec):
    """Returns what is wrong with one parsed line, or None."""
    if not isinstance(rec, dict):
        return "not a JSON object"
    missing = [k for k in REQUIRED if k not in rec]
    if missing:
        return "missing key(s) " + ", ".join(missing)
    for k in ("value", "tolerance"):
        if not _number_or_null(rec[k]):
            return f"{k} must be a number or null, got {rec[k]!r}"
    if rec["comparison"] not in ("<=", ">="):
        return f"comparison must be '<=' or '>=', got {rec['comparison']!r}"
    if rec["passed"] not in (True, False, None):
        return f"passed must be true, false or null, got {rec['passed']!r}"
    try:
        # The newest record wins by time, so an unreadable time would make "newest" a guess.
        datetime.fromisoformat(str(rec["time"]))
    except ValueError:
        return f"time is not an ISO 8601 time: {rec['time']!r}"
    return None


def read_records(paths):
    """Reads one or more .jsonl files into one DataFrame, in file then line order.

    Blank lines are skipped. Raises ValueError "FILE:LINE: reason" for a malformed line, and
    OSError for a file that cannot be read. Adds _file and _line columns so a row can be
    traced back to its line.
    """
    if isinstance(paths, (str, bytes)) or hasattr(paths, "__fspath__"):
        paths = [paths]
    rows = []
    for path in paths:
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, start=1):
                if not line.strip():
                    continue
                try:
                    rec = json.loads(line)
                except json.JSONDecodeError as e:
                    raise ValueError(f"{path}:{n}: not valid JSON ({e.msg})") from None
                problem = _check(rec)
                if problem:
                    raise ValueError(f"{path}:{n}: {problem}")
                rows.append({**rec, "_file": str(path), "_line": n})
    df = pd.DataFrame(rows, columns=[*REQUIRED, "_file", "_line"] if not rows else None)
    # Keep null as None in the boolean column (pandas would otherwise mix in NaN).
    df["passed"] = df["passed"].astype(object).where(df["passed"].notna(), None)
    return df


def latest(df):
    """Keeps the newest record per (suite, case, variant, metric): latest time, then the later
    line (records of one batch share a time). Result keeps the input order."""
    if df.empty:
        return df.copy()
    order = df.assign(_t=pd.to_datetime(df["time"], utc=True), _seq=range(len(df)))
    newest = order.sort_values(["_t", "_seq"], kind="stable").drop_duplicates(KEY, keep="last")
    return newest.sort_values("_seq").drop(columns=["_t", "_seq"])


def _is_number(x):
    return _number_or_null(x) and x is not None and math.isfinite(x)


STABILITY_CLASS = "stability_class"
STABILITY_EXPECTATION = "stability_expectation"


def sweep_cases(df):
    """The (suite, case) pairs that are stability sweeps (they have `stability_class`
    records). A sweep sets out to find where a method fails: its diverged runs and its figures
    beyond tolerance are findings, drawn on its map, not failures. What the sweep asserts is in
    its `stability_expectation` records, judged as any record."""
    if df.empty:
        return frozenset()
    rows = df[df["metric"] == STABILITY_CLASS]
    return frozenset(zip(rows["suite"], rows["case"]))


def verdict(row, sweeps=frozenset()):
    """'diverged' / 'failed' for a run that did not finish ok; 'recorded' when there is no
    tolerance to judge against; else 'pass' or 'FAIL'. In a stability sweep (`sweeps`, from
    sweep_cases) a diverged run's record or a figure beyond its tolerance is 'mapped'.

    The value is judged again here rather than trusting 'passed', so a record whose stored
    verdict disagrees with its own numbers cannot pass; a null value with a tolerance fails.
    """
    v = _verdict(row)
    if (v in ("diverged", "FAIL") and (row["suite"], row["case"]) in sweeps
            and row["metric"] != STABILITY_EXPECTATION):
        return "mapped"
    return v


def _verdict(row):
    status = row["status"]
    if status != "ok":
        return "diverged" if status == "diverged" else "failed"
    tol, value = row["tolerance"], row["value"]
    if not _is_number(tol):
        return "recorded"
    stored_fail = isinstance(row["passed"], (bool, np.bool_)) and not row["passed"]
    if not _is_number(value) or stored_fail:
        return "FAIL"
    ok = value >= tol if row["comparison"] == ">=" else value <= tol
    return "pass" if ok else "FAIL"

"""Stability maps from sweep records.

Convention: a stability sweep writes one record per run with metric `stability_class`,
value 0 (stable), 1 (degraded) or 2 (unstable), and the message naming the rule that
classified the run (e.g. "stable: |u|max < 0.1 sqrt(gH), no pressure oscillation"). The
variant holds the swept parameters (e.g. `alpha=0.01,cfl=0.3`). A run with status
`diverged` counts as unstable; a failed run or a null value is shown as "no result".

The first two variant keys that vary across the case's sweep records are the axes (x, then
y); further varying keys split the sweep into one map each. One varying key gives a strip.

stability_maps(df) -> [StabilityMap].
"""
from dataclasses import dataclass, field

import pandas as pd

from metric_kinds import STABILITY
from variants import format_variant, parse_variant, sort_key, varying_keys

CLASSES = {0: "stable", 1: "degraded", 2: "unstable", None: "no result"}
COLOURS = {0: "#2da44e", 1: "#e3b341", 2: "#cf222e", None: "#d0d7de"}
LETTERS = {0: "S", 1: "D", 2: "U", None: "-"}


@dataclass
class StabilityMap:
    suite: str
    case: str
    fixed: str                  # the other variant keys, as a variant string
    x_key: str
    y_key: str                  # '' for a strip
    x_values: list
    y_values: list
    cells: dict = field(default_factory=dict)   # (x, y) -> (class or None, message)
    rules: dict = field(default_factory=dict)   # class -> [distinct messages]


def classify(row):
    """(class or None, message) of one stability_class record."""
    msg = row["message"] if isinstance(row["message"], str) else ""
    if row["status"] == "diverged":
        return 2, msg or "diverged"
    if row["status"] != "ok":
        return None, f"{row['status']}: {msg}" if msg else str(row["status"])
    v = row["value"]
    if v is None or pd.isna(v) or float(v) not in (0.0, 1.0, 2.0):
        return None, f"value {v!r} is not 0, 1 or 2"
    return int(v), msg


def stability_maps(df):
    if df.empty:
        return []
    recs = df[df["metric"] == STABILITY]
    maps = []
    for (suite, case), rows in recs.groupby(["suite", "case"], sort=False):
        keys = varying_keys(list(rows["variant"]))
        if not keys:
            continue
        x_key = keys[0]
        y_key = keys[1] if len(keys) > 1 else ""
        split_keys = keys[2:]
        by_fixed = {}
        for _, r in rows.iterrows():
            pairs = parse_variant(r["variant"])
            d = dict(pairs)
            fixed = format_variant([(k, v) for k, v in pairs if k not in (x_key, y_key)
                                    and (k in split_keys or k not in keys)])
            by_fixed.setdefault(fixed, []).append((d.get(x_key, "-"), d.get(y_key, "") if
                                                   y_key else "", classify(r)))
        for fixed, cells in by_fixed.items():
            xs = sorted({c[0] for c in cells}, key=sort_key)
            ys = sorted({c[1] for c in cells}, key=sort_key)
            m = StabilityMap(suite, case, fixed, x_key, y_key, xs, ys)
            for x, y, (cls, msg) in cells:
                m.cells[(x, y)] = (cls, msg)
                if msg and msg not in m.rules.setdefault(cls, []):
                    m.rules[cls].append(msg)
            maps.append(m)
    return maps

"""Resolution series: the newest records of one case, variant group (the variant without its
resolution keys) and error metric, ordered coarse to fine, with their orders and GCI.

resolution_series(df) -> [Series]; run_rows(df) -> one row per run (not per metric);
cost_points(df); gauge_metric_table(df, suite, case, metrics).
"""
import math
from dataclasses import dataclass, field

import pandas as pd

import convergence
import metric_kinds
from metric_records import sweep_cases
from variants import split_resolution


@dataclass
class Series:
    suite: str
    case: str
    group: str
    metric: str
    kind: str
    points: pd.DataFrame          # resolution, h, dx, n_particles, wall_s, value, order
    spacing: str                  # 'dx' (metres, from the records) or 'relative' (from keys)
    fitted_order: float = math.nan
    gci: object = None            # convergence.GciResult on the three finest, or None
    in_range: bool = False
    range_rule: str = ""
    excluded: list = field(default_factory=list)   # (resolution, verdict-ish, message)


def _num(x):
    return float(x) if x is not None and not pd.isna(x) else math.nan


def _spacing(rows):
    """Spacings for the rows of one group: the records' dx when every row has a positive
    one, else the spacing the resolution keys imply (relative units), else None."""
    dx = [_num(x) for x in rows["dx"]]
    if all(math.isfinite(x) and x > 0 for x in dx) and len(set(dx)) == len(dx):
        return dx, "dx"
    hk = [split_resolution(v).h_key for v in rows["variant"]]
    if all(x is not None and x > 0 for x in hk) and len(set(hk)) == len(hk):
        return hk, "relative"
    return None, ""


def _resolution_label(split, dx):
    """'H/dx=25' from the variant, else 'dx=0.01' from the record."""
    if split.label:
        return split.label
    return f"dx={dx:g}" if not pd.isna(dx) else "?"


def resolution_series(df):
    """Series for every (suite, case, group, error metric) with at least two resolutions
    that ran ok and have a value. Runs that did not (failed, diverged, null value) are
    listed in Series.excluded. df: newest records (metric_records.latest)."""
    if df.empty:
        return []
    d = df.copy()
    split = d["variant"].map(split_resolution)
    d["_group"] = split.map(lambda s: s.group)
    d["_res"] = [_resolution_label(s, dx) for s, dx in zip(split, d["dx"])]
    out = []
    errors = set(metric_kinds.error_metrics(d))
    for (suite, case, group, metric), rows in d.groupby(
            ["suite", "case", "_group", "metric"], sort=False):
        if metric not in errors:
            continue
        good = rows[(rows["status"] == "ok") & rows["value"].map(
            lambda v: isinstance(v, (int, float)) and math.isfinite(v))]
        bad = rows.drop(good.index)
        excluded = [(r["_res"], r["status"], r["message"] or "no value")
                    for _, r in bad.iterrows()]
        if len(good) < 2:
            if excluded and len(rows) >= 2:
                out.append(Series(suite, case, group, metric, "error", pd.DataFrame(), "",
                                  excluded=excluded))
            continue
        h, how = _spacing(good)
        if h is None:
            continue
        pts = pd.DataFrame({
            "resolution": list(good["_res"]), "h": h, "dx": list(good["dx"]),
            "n_particles": list(good["n_particles"]), "wall_s": list(good["wall_s"]),
            "value": [float(v) for v in good["value"]]})
        pts = pts.sort_values("h", ascending=False, kind="stable").reset_index(drop=True)
        orders = convergence.pairwise_orders(list(pts["h"]), list(pts["value"]))
        pts["order"] = [math.nan, *orders]
        s = Series(suite, case, group, metric, "error", pts, how,
                   convergence.fitted_order(list(pts["h"]), list(pts["value"])),
                   excluded=excluded)
        if len(pts) >= 3:
            fine = pts.tail(3)
            s.gci = convergence.gci_three_grid(list(fine["h"]), list(fine["value"]))
            # Every metric here is an error norm against an exact solution (-> 0).
            s.in_range, s.range_rule = convergence.asymptotic_check(
                s.gci, orders[-2:], exact_zero=True)
        out.append(s)
    return out


def run_rows(df):
    """One row per run (suite, case, variant) of the newest records: its dx, particles,
    wall time, threads, status and message. Derived records (no particles, no wall time,
    e.g. a case's own order fit) are marked derived."""
    if df.empty:
        return pd.DataFrame(columns=["suite", "case", "variant", "dx", "n_particles",
                                     "wall_s", "threads", "status", "message", "derived"])
    rows = []
    for (suite, case, variant), g in df.groupby(["suite", "case", "variant"], sort=False):
        statuses = list(g["status"])
        status = next((s for s in ("diverged", "failed") if s in statuses), "ok")
        msg = next((m for s, m in zip(g["status"], g["message"]) if s != "ok" and m), "")
        wall = pd.to_numeric(g["wall_s"], errors="coerce").max()
        n = pd.to_numeric(g["n_particles"], errors="coerce").max()
        rows.append({"suite": suite, "case": case, "variant": variant,
                     "dx": g["dx"].iloc[0], "n_particles": n, "wall_s": wall,
                     "threads": g["threads"].iloc[0], "status": status, "message": msg,
                     "derived": bool((not n or pd.isna(n)) and (not wall or pd.isna(wall))
                                     and status == "ok")})
    return pd.DataFrame(rows)


def cost_points(df):
    """{(suite, case, metric): {group: DataFrame(resolution, wall_s, n_particles, value)}}
    for every error metric, from runs that finished ok with a positive value, wall time and
    particle count (log axes), sorted by particle count. Only entries with >= 2 points."""
    out = {}
    if df.empty:
        return out
    errors = set(metric_kinds.error_metrics(df))
    # A stability sweep's runs differ in settings, not in resolution: their figures belong
    # on its map, not on a cost line.
    sweeps = sweep_cases(df)
    for _, r in df.iterrows():
        if r["metric"] not in errors or r["status"] != "ok" or (r["suite"], r["case"]) in sweeps:
            continue
        v, w, n = (_num(r[k]) for k in ("value", "wall_s", "n_particles"))
        if not all(math.isfinite(x) and x > 0 for x in (v, w, n)):
            continue
        split = split_resolution(r["variant"])
        key = (r["suite"], r["case"], r["metric"])
        out.setdefault(key, {}).setdefault(split.group, []).append(
            {"resolution": _resolution_label(split, r["dx"]), "wall_s": w, "n_particles": n,
             "value": v})
    result = {}
    for key, groups in out.items():
        if sum(len(p) for p in groups.values()) < 2:
            continue
        result[key] = {g: pd.DataFrame(p).sort_values("n_particles", kind="stable")
                       .reset_index(drop=True) for g, p in groups.items()}
    return result


def gauge_metric_table(df, suite, case, metrics):
    """The metrics of one case that are one figure at several gauges (metric_kinds.
    gauge_pattern), one row per gauge and variant group, the finest run of the group that
    finished ok with a positive value: DataFrame(gauge, group, value, tolerance, wall_s), in
    the order the metrics were written."""
    rows = df[(df["suite"] == suite) & (df["case"] == case) & df["metric"].isin(metrics)]
    out = []
    for _, r in rows.iterrows():
        v = _num(r["value"])
        if r["status"] != "ok" or not (math.isfinite(v) and v > 0):
            continue
        out.append({"gauge": metric_kinds.gauge_in_name(r["metric"]),
                    "group": split_resolution(r["variant"]).group, "value": v,
                    "tolerance": _num(r["tolerance"]), "wall_s": _num(r["wall_s"]),
                    "n": _num(r["n_particles"]), "_order": len(out)})
    cols = ["gauge", "group", "value", "tolerance", "wall_s"]
    if not out:
        return pd.DataFrame(columns=cols)
    t = pd.DataFrame(out).sort_values(["n", "_order"], kind="stable")
    t = t.drop_duplicates(["gauge", "group"], keep="last").sort_values("_order", kind="stable")
    return t[cols].reset_index(drop=True)

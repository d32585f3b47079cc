"""Case families for the accuracy-versus-cost comparison: per case (not a stability sweep),
its headline error metric and every run that has it, as (cost, error) points grouped by
variant group (the variant without its resolution), with the peer code's runs
(benchmarks/peer_taylor_green.py) on the Taylor-Green vortex's.

families(latest_df, peer=None) -> ([Family], [(suite, case, why not drawn)]).

The headline metric of a case is the error metric its runs share most widely: the most
variant groups, then judged (with a tolerance) over recorded only, then a case-wide figure
over one at a single gauge (`head_G7_gci_abs`), then the most runs, then the first written.
A metric whose every value is below ROUND_OFF (a conservation residual at round-off, e.g.
`flux_balance_rel`) tells nothing about accuracy and is passed over.
"""
import math
from dataclasses import dataclass, field

import pandas as pd

import metric_kinds
from metric_records import sweep_cases
from variants import short_labels, split_resolution

ROUND_OFF = 1e-12
# The peer comparison runs seepsph's Taylor-Green case and measures its error the way the
# case does (velocity_l1_rel): its runs join that case's chart.
PEER_CASE = ("verification", "taylor_green_2d")
PEER_METRIC = "velocity_l1_rel"
PEER_PREFIX = "peer run: "


@dataclass
class Family:
    suite: str
    case: str
    metric: str
    judged: bool                   # the metric has a tolerance in some record
    points: pd.DataFrame           # group, resolution, cost [s], error, source ('suite'/'peer')
    labels: dict = field(default_factory=dict)   # group -> how legends and readings name it
    tied: list = field(default_factory=list)     # other metrics ranked level with `metric`


def _positive(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v if math.isfinite(v) and v > 0 else math.nan


def usable_points(rows):
    """The runs of one case and metric that finished ok with a positive error and wall
    time: DataFrame(group, resolution, cost, error, source)."""
    out = []
    for _, r in rows.iterrows():
        err, wall = _positive(r["value"]), _positive(r["wall_s"])
        if r["status"] != "ok" or math.isnan(err) or math.isnan(wall):
            continue
        split = split_resolution(r["variant"])
        dx = _positive(r["dx"])
        res = split.label or (f"dx={dx:g}" if not math.isnan(dx) else "")
        out.append({"group": split.group, "resolution": res, "cost": wall, "error": err,
                    "source": "suite"})
    return pd.DataFrame(out, columns=["group", "resolution", "cost", "error", "source"])


def _rank(metric, rows, pts, order):
    judged = rows["tolerance"].map(lambda t: not pd.isna(t)).any()
    return (-pts["group"].nunique(), -int(judged),
            int(metric_kinds.gauge_pattern(metric) is not None), -len(pts), order)


def headline(case_rows):
    """(metric, judged, points, tied) of one case's records, or None when no error metric has
    a usable run above round-off."""
    ranked = []
    for order, metric in enumerate(metric_kinds.error_metrics(case_rows)):
        rows = case_rows[case_rows["metric"] == metric]
        pts = usable_points(rows)
        if pts.empty or (pts["error"] < ROUND_OFF).all():
            continue
        ranked.append((_rank(metric, rows, pts, order), metric, pts))
    if not ranked:
        return None
    ranked.sort(key=lambda r: r[0])
    key, metric, pts = ranked[0]
    tied = [m for k, m, _ in ranked[1:] if k[:4] == key[:4]]
    return metric, bool(-key[1]), pts, tied


def peer_points(peer):
    """The peer script's runs (peer.csv: code, nx, solve_s, l1) as points, one group per
    code."""
    rows = [{"group": PEER_PREFIX + str(r["code"]), "resolution": f"nx={int(r['nx'])}",
             "cost": _positive(r["solve_s"]), "error": _positive(r["l1"]), "source": "peer"}
            for _, r in peer.iterrows()]
    pts = pd.DataFrame(rows, columns=["group", "resolution", "cost", "error", "source"])
    return pts.dropna(subset=["cost", "error"])


def _labels(points):
    suite_groups = list(dict.fromkeys(points.loc[points["source"] == "suite", "group"]))
    labels = short_labels(suite_groups)
    for g in points.loc[points["source"] == "peer", "group"]:
        labels[g] = g
    return labels


def families(latest_df, peer=None):
    """The families with two or more runs to compare, in the records' case order, and the
    cases left out with the reason. peer: the peer script's runs (DataFrame) or None."""
    out, left_out = [], []
    sweeps = sweep_cases(latest_df) if not latest_df.empty else set()
    peer_pts = peer_points(peer) if peer is not None else None
    peer_placed = False
    for (suite, case), rows in latest_df.groupby(["suite", "case"], sort=False):
        if (suite, case) in sweeps:
            continue
        if (suite, case) == PEER_CASE and peer_pts is not None:
            own = rows[rows["metric"] == PEER_METRIC]
            found = (PEER_METRIC, bool(own["tolerance"].notna().any()),
                     pd.concat([usable_points(own), peer_pts], ignore_index=True), [])
            peer_placed = True
        else:
            found = headline(rows)
        if found is None:
            left_out.append((suite, case, "no error metric with a positive value and a wall "
                             "time"))
            continue
        metric, judged, pts, tied = found
        if len(pts) < 2:
            left_out.append((suite, case, f"one run ({metric})"))
            continue
        out.append(Family(suite, case, metric, judged, pts.reset_index(drop=True),
                          _labels(pts), tied))
    if peer_pts is not None and not peer_placed and len(peer_pts) >= 2:
        out.append(Family(*PEER_CASE, PEER_METRIC, False, peer_pts.reset_index(drop=True),
                          _labels(peer_pts)))
    return out, left_out

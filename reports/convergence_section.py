"""The convergence section: per case and variant group, the error of every error metric at
each resolution with pairwise and fitted orders, the GCI of the three finest resolutions,
the orders the case computed itself, and a log-log chart.
"""
import math

import pandas as pd

import charts
import convergence
import metric_kinds
from html_report import Html, Image, Section, esc
from metric_records import sweep_cases, verdict
from series import resolution_series
from tables import Table, g4, integer, percent, slug
from variants import group_label, split_resolution

INTRO = (
    "<p>Runs of a case that differ only in resolution (the variant without its "
    "<code>H/dx</code>, <code>nx</code>, <code>dx</code> or <code>grid</code> key) form a "
    "series. For each error metric: the <em>observed order</em> between a resolution and the "
    "next coarser one, p = ln(e<sub>coarse</sub>/e<sub>fine</sub>) / "
    "ln(dx<sub>coarse</sub>/dx<sub>fine</sub>), and the <em>fitted order</em>, the slope of "
    "the least-squares line through (ln dx, ln e). With three or more resolutions the "
    "<em>Grid Convergence Index</em> of the three finest follows Celik et al. (2008): the "
    "apparent order p (iterated when the refinement ratios differ), the Richardson "
    "extrapolation φ<sub>ext</sub>, GCI<sub>fine</sub> = 1.25 |(φ<sub>1</sub>−φ<sub>2</sub>)/"
    "φ<sub>1</sub>| / (r<sub>21</sub><sup>p</sup>−1), and Roache's check GCI<sub>23</sub> / "
    "(r<sub>21</sub><sup>p</sup> GCI<sub>12</sub>).</p>"
    "<p class=\"note\">These metrics are errors against an exact solution, so they tend to "
    "zero: φ<sub>ext</sub> should be close to 0, GCI<sub>fine</sub> close to 125 % "
    "(the whole fine-grid error is discretisation error) and Roache's ratio close to "
    "r<sup>−p</sup> rather than 1. The asymptotic-range decision for them is therefore that "
    "the errors fall monotonically and the two finest pairwise orders agree within 10 % "
    f"(|p<sub>21</sub>−p<sub>32</sub>| ≤ {convergence.RANGE_TOL:g} · mean p). Runs that "
    "failed or diverged are left out of the fits and named under the table.</p>")


RANGE_NOTE = ("asymptotic range: yes when the errors fall monotonically on the three finest "
              "grids and their two pairwise orders agree, |p21 − p32| ≤ "
              f"{convergence.RANGE_TOL:g} · mean p; GCI_fine is a fraction of the finest "
              "value φ1.")


def _short_grids(labels):
    """['H/dx=100', 'H/dx=50', 'H/dx=25'] -> 'H/dx = 100, 50, 25'."""
    keys = {lab.partition("=")[0] for lab in labels}
    if len(keys) == 1 and all("=" in lab and "," not in lab for lab in labels):
        return f"{keys.pop()} = " + ", ".join(lab.partition("=")[2] for lab in labels)
    return "; ".join(labels)


def _series_tables(case, group, series, name):
    rows, raw = [], []
    spacing = series[0].spacing
    hcol = "dx [m]" if spacing == "dx" else "h (relative) [–]"
    for s in series:
        for i, p in s.points.iterrows():
            rows.append({"metric": s.metric if i == 0 else "", "resolution": p["resolution"],
                         hcol: g4(p["h"]), "particles": integer(p["n_particles"]),
                         "error": g4(p["value"]),
                         "observed order": "" if pd.isna(p["order"]) else f"{p['order']:.3f}",
                         "fitted order": f"{s.fitted_order:.3f}" if i == 0 and
                         math.isfinite(s.fitted_order) else ""})
            raw.append({"case": case, "group": group, "metric": s.metric,
                        "resolution": p["resolution"], "h": p["h"], "dx": p["dx"],
                        "n_particles": p["n_particles"], "wall_s": p["wall_s"],
                        "error": p["value"], "observed_order": p["order"],
                        "fitted_order": s.fitted_order})
    notes = []
    for s in series:
        for res, status, msg in s.excluded:
            notes.append(f"{s.metric} at {res}: left out ({status}: {msg})")
    conv = Table(f"convergence_{name}", f"Errors and orders — {group_label(group)}",
                 pd.DataFrame(rows), raw=pd.DataFrame(raw), notes=tuple(notes),
                 numeric_columns=(hcol, "particles", "error", "observed order",
                                  "fitted order"), group_column="metric")
    gci_rows, gci_raw = [], []
    for s in series:
        r = s.gci
        if r is None:
            continue
        fine3 = list(s.points["resolution"].tail(3))[::-1]
        gci_rows.append({
            "metric": s.metric, "grids (fine → coarse)": _short_grids(fine3),
            "r21": f"{r.r21:.3g}", "r32": f"{r.r32:.3g}", "convergence": r.convergence,
            "p": g4(r.p), "φ_ext": g4(r.phi_ext), "GCI_fine": percent(r.gci_fine),
            "GCI_23/(r^p GCI_12)": g4(r.roache_ratio),
            "asymptotic range": "yes" if s.in_range else "no", "note": r.note})
        gci_raw.append({"case": case, "group": group, "metric": s.metric,
                        "grids": " ".join(fine3), "r21": r.r21, "r32": r.r32,
                        "R": r.R, "convergence": r.convergence, "p": r.p,
                        "phi1": r.phi[0], "phi2": r.phi[1], "phi3": r.phi[2],
                        "phi_ext": r.phi_ext, "ea21": r.ea21, "eext21": r.eext21,
                        "gci_fine": r.gci_fine, "gci_23": r.gci_coarse,
                        "roache_ratio": r.roache_ratio, "in_range": s.in_range,
                        "rule": s.range_rule, "note": r.note})
    tables = [conv]
    if gci_rows:
        frame = pd.DataFrame(gci_rows)
        if not frame["note"].astype(bool).any():
            frame = frame.drop(columns="note")
        tables.append(Table(f"gci_{name}", f"Grid Convergence Index — {group_label(group)}",
                            frame, raw=pd.DataFrame(gci_raw), notes=(RANGE_NOTE,),
                            verdict_columns=("convergence", "asymptotic range"),
                            wide=len(frame.columns) > 10,
                            numeric_columns=("r21", "r32", "p", "φ_ext", "GCI_fine",
                                             "GCI_23/(r^p GCI_12)")))
    return tables


def _order_records(latest_df, suite, case):
    rows = latest_df[(latest_df["suite"] == suite) & (latest_df["case"] == case)
                     & latest_df["metric"].map(lambda m: metric_kinds.kind(m) == "order")]
    if rows.empty:
        return None
    frame = pd.DataFrame({
        "variant": rows["variant"], "metric": rows["metric"], "value": rows["value"].map(g4),
        "tolerance": [f"{c} {g4(t)}" if not pd.isna(t) else "-"
                      for c, t in zip(rows["comparison"], rows["tolerance"])],
        "verdict": [verdict(r) for _, r in rows.iterrows()],
        "message": rows["message"]}).reset_index(drop=True)
    return Table(f"orders_{slug(suite)}_{slug(case)}", "Orders the case computed itself",
                 frame, numeric_columns=("value", "tolerance"))


def section(latest_df):
    series = [s for s in resolution_series(latest_df)]
    parts = [Html(INTRO)]
    cases = list(dict.fromkeys(zip(latest_df["suite"], latest_df["case"]))) \
        if not latest_df.empty else []
    shown = False
    sweeps = sweep_cases(latest_df)  # their figures are read on the stability maps
    for suite, case in cases:
        if (suite, case) in sweeps:
            continue
        mine = [s for s in series if s.suite == suite and s.case == case]
        orders = _order_records(latest_df, suite, case)
        recs = latest_df[(latest_df["suite"] == suite) & (latest_df["case"] == case)]
        has_errors = bool(metric_kinds.error_metrics(recs))
        if not mine and orders is None and not has_errors:
            continue
        shown = True
        parts.append(Html(f'<h3 id="conv-{slug(suite)}-{slug(case)}">{esc(case)}</h3>'))
        groups = list(dict.fromkeys(s.group for s in mine))
        for group in groups:
            gs = [s for s in mine if s.group == group]
            fitted = [s for s in gs if not s.points.empty]
            name = f"{slug(suite)}_{slug(case)}_{slug(group_label(group))}"
            if fitted:
                parts.extend(_series_tables(case, group, fitted, name))
                png = charts.convergence(case, group, fitted)
                parts.append(Image(f"convergence_{name}", png,
                                   f"{case}, {group_label(group)}: error against particle "
                                   "spacing (log-log) with reference slopes 1 and 2.",
                                   alt=f"convergence plot {case} {group}"))
            for s in gs:
                if s.points.empty:
                    why = "; ".join(f"{r}: {st} ({m})" for r, st, m in s.excluded)
                    parts.append(Html(f'<p class="note">{esc(s.metric)} '
                                      f"({esc(group_label(group))}): fewer than two usable "
                                      f"resolutions — {esc(why)}</p>"))
        if has_errors and not mine:
            err = recs[[metric_kinds.is_error(m, t, c) for m, t, c in
                        zip(recs["metric"], recs["tolerance"], recs["comparison"])]]
            res = list(dict.fromkeys(split_resolution(v).label or "-" for v in err["variant"]))
            parts.append(Html(f'<p class="note">Every variant group of {esc(case)} has one '
                              f"resolution ({esc(', '.join(res))}): no order of "
                              "convergence.</p>"))
        if orders is not None:
            parts.append(orders)
    if not shown:
        parts.append(Html("<p>No case has error metrics at two or more resolutions.</p>"))
    return Section("convergence", "Convergence", parts)

"""The gauge and profile section (only when there are `gauge_*:` records): per case and
quantity, the simulated values of each variant against the reference and its uncertainty,
as a chart and a table."""
import pandas as pd

import charts
import gauges
from html_report import Html, Image, Section, esc
from tables import Table, g4, percent, slug


def _table(gs):
    """One row per gauge and variant: the reference with its band, the simulated value, its
    deviation from the reference and whether it lies in the band."""
    rows, raw = [], []
    unit = f" [{gs.unit}]" if gs.unit else ""
    for g in gs.gauges:
        ref, gci = gs.ref.get(g), gs.gci.get(g)
        for i, (variant, vals) in enumerate(gs.sim.items()):
            sim = vals.get(g)
            dev = (sim - ref) / abs(ref) if sim is not None and ref else None
            inside = gauges.within_band(sim, ref, gci)
            row = {"gauge": g if i == 0 else ""}
            if gs.has_profile():
                row["x [m]"] = g4(gs.x[g]) if i == 0 else ""
            row.update({
                f"reference{unit}": g4(ref) if i == 0 else "",
                "uncertainty": percent(gci) if i == 0 else "",
                "variant": variant or "(default)", f"simulated{unit}": g4(sim),
                "deviation": percent(dev),
                "verdict": "-" if inside is None else "in band" if inside else "outside band"})
            rows.append(row)
            raw.append({"case": gs.case, "quantity": gs.quantity, "unit": gs.unit,
                        "gauge": g, "x": gs.x.get(g), "variant": variant, "value": sim,
                        "reference": ref, "reference_gci": gci, "deviation_rel": dev,
                        "within_band": inside})
    frame = pd.DataFrame(rows)
    notes = tuple(f"{v or '(default)'}: {st} — {msg}" for v, (st, msg) in gs.status.items()
                  if st != "ok")
    return Table(f"gauges_{slug(gs.case)}_{slug(gs.quantity)}",
                 f"{gs.case}: {gs.quantity} at the gauges", frame, raw=pd.DataFrame(raw),
                 notes=notes, group_column="gauge",
                 numeric_columns=tuple(c for c in frame.columns
                                       if c not in ("gauge", "variant", "verdict")))


def section(latest_df):
    sets = gauges.gauge_sets(latest_df)
    if not sets:
        return None
    parts = [Html("<p>Simulated values at the gauges (or along a profile) against the "
                  "reference, with the reference's uncertainty (GCI or measurement) as an "
                  "error bar; a value is <em>in band</em> when it lies within it.</p>")]
    for gs in sets:
        parts.append(Html(f'<h3 id="gauge-{slug(gs.case)}-{slug(gs.quantity)}">'
                          f"{esc(gs.case)}: {esc(gs.quantity)}</h3>"))
        parts.append(Image(f"gauges_{slug(gs.case)}_{slug(gs.quantity)}",
                           charts.gauge_plot(gs),
                           alt=f"gauge plot {gs.case} {gs.quantity}"))
        parts.append(_table(gs))
    return Section("gauges", "Gauges and profiles", parts)

"""The piping-map section (only when there are `piping_onset:` records): per case and
variant, the mound markers that became movable (|i| > i_c) coloured by onset time against
the zone the reference predicts, as a chart and a one-row table."""
import pandas as pd

import charts
import piping
from html_report import Html, Image, Section, esc
from tables import Table, g4, integer, percent, slug


def _place(k):
    if k is None:
        return "-"
    where = f" (x = {g4(k.x)}, z = {g4(k.z)} m)" if k.placed() else ""
    return f"{k.name}{where}"


def _table(m, s):
    """Counts, movable share, earliest onset and the overlap with the reference zone."""
    name = f"piping_{slug(m.case)}_{slug(m.variant)}"
    ref = m.ref_variant is not None
    frame = pd.DataFrame([{
        "markers": integer(s.markers), "movable": integer(s.movable),
        "movable area": percent(s.area_fraction),
        "earliest onset [s]": g4(s.earliest.onset if s.earliest else None),
        "at": _place(s.earliest),
        "max |i|/i_c": g4(s.i_max),
        "movable in both": integer(s.both) if ref else "-",
        "only SPH": integer(s.only_sim) if ref else "-",
        "only reference": integer(s.only_ref) if ref else "-"}])
    e = s.earliest
    raw = pd.DataFrame([{
        "suite": m.suite, "case": m.case, "variant": m.variant, "markers": s.markers,
        "no_result": s.no_result, "movable": s.movable, "area_fraction": s.area_fraction,
        "by_area": s.by_area, "earliest_onset_s": e.onset if e else None,
        "earliest_marker": e.name if e else None, "earliest_x": e.x if e else None,
        "earliest_z": e.z if e else None, "i_max_rel": s.i_max, "both": s.both,
        "only_sim": s.only_sim, "only_reference": s.only_ref,
        "reference_zone": s.ref_zone, "reference_variant": m.ref_variant}])
    notes = ["Movable area: " + ("the movable markers' share of the mound by their area."
                                 if s.by_area else "the share of markers (each stands for "
                                 "an equal part of the mound).")]
    if ref:
        notes.append(f"The reference (variant {m.ref_variant}) predicts {s.ref_zone} "
                     "marker(s) movable.")
        if s.ref_missing:
            notes.append(f"{len(s.ref_missing)} reference marker(s) not written by this "
                         f"variant, not compared: {', '.join(s.ref_missing[:10])}"
                         + (" …" if len(s.ref_missing) > 10 else ""))
    else:
        notes.append("No reference_piping records for this case: nothing to compare with.")
    if s.no_result:
        notes.append(f"{s.no_result} marker(s) without a result (run not ok): "
                     + "; ".join(m.notes))
    if s.unplaced:
        notes.append(f"{len(s.unplaced)} marker(s) without x and z, not drawn: "
                     + ", ".join(s.unplaced[:10]) + (" …" if len(s.unplaced) > 10 else ""))
    return Table(name, f"{m.case} — {m.variant or '(default)'}: piping", frame, raw=raw,
                 notes=tuple(notes),
                 numeric_columns=("markers", "movable", "movable area", "earliest onset [s]",
                                  "max |i|/i_c", "movable in both", "only SPH",
                                  "only reference"))


def section(latest_df):
    maps = piping.piping_maps(latest_df)
    if not maps:
        return None
    parts = [Html("<p>Markers in the mound whose hydraulic gradient |i| exceeded the critical "
                  "gradient i_c during the run (<em>movable</em>), coloured by the "
                  "time it first did, the others as small grey dots; open circles mark the "
                  "markers the reference solver predicts movable, so a coloured marker inside "
                  "a circle is movable in both. The table counts the markers movable in both, "
                  "only in the SPH run and only in the reference.</p>")]
    case_now = None
    for m in maps:
        if (m.suite, m.case) != case_now:
            parts.append(Html(f'<h3 id="piping-{slug(m.suite)}-{slug(m.case)}">'
                              f"{esc(m.case)}</h3>"))
            case_now = (m.suite, m.case)
        s = piping.summary(m)
        parts.append(Html(f"<h4>{esc(m.variant or '(default)')}</h4>"))
        parts.append(Image(f"piping_{slug(m.case)}_{slug(m.variant)}", charts.piping_map(m, s),
                           alt=f"piping map {m.case} {m.variant}"))
        parts.append(_table(m, s))
    return Section("piping", "Piping map", parts)

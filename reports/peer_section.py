"""The peer-comparison section: seepsph and PySPH on the Taylor-Green vortex at the same
resolutions (benchmarks/peer_taylor_green.py) and on the dry dam break at the same L/dx
(benchmarks/peer_dam_break.py), each shown when its files are in the FOLDER report.py is given
with --peer."""
import math
import os

import pandas as pd

from html_report import Html, Image, Section, esc
from tables import Table

INTRO = ("<p>The Taylor-Green vortex (Re = 100, to t = 1) run by PySPH's example (its ISPH "
         "scheme, Fickian shifting every step) and by seepsph's case at the same nx, in one "
         "run on this machine (<code>benchmarks/peer_taylor_green.py</code>). Both L1 errors "
         "are computed by the script from each code's final particles, the same way; the "
         "solve time is each code's own, without start-up.</p>")

DAM_BREAK_INTRO = (
    "<p>The dry dam break (a column L x 2L at the left wall of a tank 4L wide, to T = t "
    "sqrt(2g/L) = 8) run by PySPH's example (<code>dam_break_2d</code>, L = 1 m, its mass and "
    "smoothing length set from the spacing and its column trimmed to L x 2L) and by seepsph's "
    "case (L = 0.146 m) at the same L/dx, in one run on this machine "
    "(<code>benchmarks/peer_dam_break.py</code>). The front error is the case's: the RMS of the "
    "front Z(T) after every step against each measured series before the far wall, computed "
    "by the script for PySPH; seepsph's is the case's record, checked against the script's "
    "function on the case's run file. The solve time is each code's own, without start-up.</p>")
# The measured series as the tables name them (validation/dam_break/data/README.md).
SERIES_SHORT = {"koshizuka_oka_1996": "K&O 1996", "martin_moyce_1952_a1125": "M&M a = 1.125 in",
                "martin_moyce_1952_a225": "M&M a = 2.25 in"}


def g4(x):
    return "–" if isinstance(x, float) and math.isnan(x) else f"{x:.4g}"


def count(x):
    return "–" if isinstance(x, float) and math.isnan(x) else f"{int(x)}"


def peer_tables(df, ratios):
    """The runs and the ratios as the report and peer.md show them."""
    runs = pd.DataFrame({
        "code": df["code"], "nx": df["nx"], "particles": df["particles"],
        "steps": df["steps"], "solve time [s]": df["solve_s"].map(g4),
        "particle-steps/s": df["particle_steps_per_s"].map(g4),
        "L1 velocity error": df["l1"].map(g4)})
    shown = pd.DataFrame({c: ratios[c].map(g4) if c != "nx" else ratios[c]
                          for c in ratios.columns})
    numeric = ("nx", "particles", "steps", "solve time [s]", "particle-steps/s",
               "L1 velocity error")
    return [Table("peer_runs", "Taylor-Green vortex: both codes", runs, raw=df,
                  numeric_columns=numeric),
            Table("peer_ratios", "PySPH over seepsph", shown, raw=ratios,
                  numeric_columns=tuple(ratios.columns))]


def dam_break_tables(df, check):
    """The dam break's runs and seepsph's front check as the report and peer_dam_break.md
    show them."""
    series = [c[len("front_rms_"):] for c in df.columns if c.startswith("front_rms_")]
    runs = pd.DataFrame({
        "code": df["code"], "scheme": df["scheme"], "L/dx": df["L_over_dx"],
        "fluid particles": df["fluid_particles"].map(count),
        "particles": df["particles"].map(count), "steps": df["steps"].map(count),
        "T end": df["T_end"].map(g4), "solve time [s]": df["solve_s"].map(g4),
        "process time [s]": df["process_s"].map(g4),
        **{f"front RMS, {SERIES_SHORT.get(s, s)}": df[f"front_rms_{s}"].map(g4)
           for s in series},
        "status": [st if not isinstance(m, str) or not m else f"{st}: {m}"
                   for st, m in zip(df["status"], df["message"])]})
    numeric = tuple(c for c in runs.columns if c not in ("code", "scheme", "status"))
    tables = [Table("peer_dam_break_runs", "Dam break, dry bed: both codes", runs, raw=df,
                    numeric_columns=numeric)]
    if len(check):
        shown = pd.DataFrame({
            "L/dx": check["L_over_dx"],
            "series": [SERIES_SHORT.get(s, s) for s in check["series"]],
            "snapshots": check["snapshots"], "record (every step)": check["record"].map(g4),
            "script (snapshots)": check["script"].map(g4),
            "script − record": check["script_minus_record"].map(g4),
            "rerun − record": check["rerun_minus_record"].map(g4)})
        tables.append(Table(
            "peer_dam_break_check", "seepsph's front RMS: the script's function on the run "
            "file against the case's record", shown, raw=check,
            numeric_columns=tuple(c for c in shown.columns if c != "series")))
    return tables


def read_runs(folder):
    """The runs of both codes (peer.csv) in FOLDER, or None when there is none."""
    csv = os.path.join(folder, "peer.csv") if folder else ""
    return pd.read_csv(csv) if csv and os.path.isfile(csv) else None


def _image(folder, file, name, caption, alt):
    png = os.path.join(folder, file)
    if not os.path.isfile(png):
        return []
    with open(png, "rb") as f:
        return [Image(name, f.read(), caption, alt=alt)]


def taylor_green_parts(folder, runs):
    return ([Html(INTRO)]
            + peer_tables(runs, pd.read_csv(os.path.join(folder, "peer_ratios.csv")))
            + _image(folder, "peer.png", "peer_accuracy_vs_cost",
                     "L1 velocity error at t = 1 against solve time, both codes.",
                     "error against solve time, seepsph and PySPH"))


def dam_break_parts(folder):
    csv = os.path.join(folder, "peer_dam_break.csv")
    if not os.path.isfile(csv):
        return []
    check = os.path.join(folder, "peer_dam_break_check.csv")
    check = pd.read_csv(check) if os.path.isfile(check) else pd.DataFrame()
    return ([Html(DAM_BREAK_INTRO)] + dam_break_tables(pd.read_csv(csv), check)
            + _image(folder, "peer_dam_break.png", "peer_dam_break_error_vs_cost",
                     "Front RMS against Koshizuka & Oka (1996) against solve time, both codes "
                     "(failed runs left out).",
                     "dam break front error against solve time, seepsph and PySPH")
            + _image(folder, "peer_dam_break_front.png", "peer_dam_break_front",
                     "The front Z(T) of every run over the measured fronts.",
                     "dam break front against time, seepsph, PySPH and the experiments"))


def section(folder):
    runs = read_runs(folder)
    dam_break = dam_break_parts(folder) if folder else []
    if runs is None and not dam_break:
        return Section("peer", "Peer comparison", [Html(
            f"<p>No <code>peer.csv</code> nor <code>peer_dam_break.csv</code> in "
            f"<code>{esc(folder)}</code>: run <code>ci/peer</code>, or "
            "<code>benchmarks/peer_taylor_green.py --out FOLDER</code> and "
            "<code>benchmarks/peer_dam_break.py --out FOLDER</code>.</p>")])
    parts = taylor_green_parts(folder, runs) if runs is not None else []
    return Section("peer", "Peer comparison", parts + dam_break)

"""The peer-comparison section: seepsph and PySPH on the Taylor-Green vortex at the same
resolutions (benchmarks/peer_taylor_green.py), shown when report.py is given --peer FOLDER."""
import os

import pandas as pd

from html_report import Html, Image, Section, esc
from tables import Table

INTRO = ("<p>The Taylor-Green vortex (Re = 100, to t = 1) run by PySPH's example (its ISPH "
         "scheme, Fickian shifting every step) and by seepsph's case at the same nx, in one "
         "run on this machine (<code>benchmarks/peer_taylor_green.py</code>). Both L1 errors "
         "are computed by the script from each code's final particles, the same way; the "
         "solve time is each code's own, without start-up.</p>")


def g4(x):
    return f"{x:.4g}"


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


def read_runs(folder):
    """The runs of both codes (peer.csv) in FOLDER, or None when there is none."""
    csv = os.path.join(folder, "peer.csv") if folder else ""
    return pd.read_csv(csv) if csv and os.path.isfile(csv) else None


def section(folder):
    runs = read_runs(folder)
    if runs is None:
        return Section("peer", "Peer comparison", [Html(
            f"<p>No <code>peer.csv</code> in <code>{esc(folder)}</code>: run "
            "<code>benchmarks/peer_taylor_green.py --out FOLDER</code>.</p>")])
    parts = [Html(INTRO)] + peer_tables(runs,
                                        pd.read_csv(os.path.join(folder, "peer_ratios.csv")))
    png = os.path.join(folder, "peer.png")
    if os.path.isfile(png):
        with open(png, "rb") as f:
            parts.append(Image("peer_accuracy_vs_cost", f.read(),
                               "L1 velocity error at t = 1 against solve time, both codes.",
                               alt="error against solve time, seepsph and PySPH"))
    return Section("peer", "Peer comparison", parts)

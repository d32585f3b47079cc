"""The benchmark-regression section: the table and chart that `ci/bench --check`
(reports/benchmark_regression.py) left in a run folder, shown in the report when report.py is
given --benchmarks FOLDER."""
import os

import pandas as pd

from benchmark_regression import display_table
from html_report import Html, Image, Section, esc

INTRO = ("<p>Each benchmark's repetitions against the stored baseline "
         "(<code>benchmarks/baseline/</code>), every time divided by the median of the "
         "calibration benchmark of its own run, so that a slower machine is not a regression. "
         "<em>slower</em>: the normalised median grew by more than the threshold and a "
         "one-sided Mann-Whitney U test over the repetitions gives p below alpha "
         "(<code>ci/bench --check</code> then exits 1).</p>")


def section(folder):
    csv = os.path.join(folder, "regression.csv")
    if not os.path.isfile(csv):
        return Section("benchmarks", "Benchmark regression", [Html(
            f"<p>No <code>regression.csv</code> in <code>{esc(folder)}</code>: run "
            "<code>ci/bench --check</code>.</p>")])
    parts = [Html(INTRO), display_table(pd.read_csv(csv))]
    png = os.path.join(folder, "regression.png")
    if os.path.isfile(png):
        with open(png, "rb") as f:
            parts.append(Image("benchmark_regression", f.read(),
                               "Normalised time, current over baseline; the band is the "
                               "threshold.", alt="benchmark ratios against the baseline"))
    return Section("benchmarks", "Benchmark regression", parts)

"""The peer-comparison pieces (benchmarks/peer_taylor_green.py, reports/peer_section.py) on
synthetic runs: the same L1 definition for both codes, the ratios, and the report section."""
import os
import sys
import tempfile
import unittest

import numpy as np

TESTS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(TESTS))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(TESTS)), "benchmarks"))
import peer_section  # noqa: E402
import peer_taylor_green as peer  # noqa: E402
from html_report import Image  # noqa: E402
from tables import Table  # noqa: E402

ROWS = [
    {"code": "PySPH (ISPH, Fickian shifting)", "nx": 50, "particles": 2500, "steps": 400,
     "time": 1.0, "solve_s": 20.0, "process_s": 25.0, "l1": 0.02},
    {"code": "seepsph (midpoint ISPH, remeshing)", "nx": 50, "particles": 2500, "steps": 209,
     "time": 1.0, "solve_s": 4.0, "process_s": 4.5, "l1": 0.002},
]


class Peer(unittest.TestCase):
    def test_l1_of_the_exact_field_is_zero_and_of_a_scaled_field_its_scale(self):
        x, y = np.meshgrid(np.linspace(0.01, 0.99, 20), np.linspace(0.01, 0.99, 20))
        x, y = x.ravel(), y.ravel()
        u, v = peer.exact_velocity(x, y, 1.0)
        self.assertLess(peer.l1_error(x, y, u, v, 1.0), 1e-14)
        self.assertAlmostEqual(peer.l1_error(x, y, 1.03 * u, 1.03 * v, 1.0), 0.03, places=12)

    def test_ratios_and_section(self):
        df, ratios = peer.tables(ROWS)
        self.assertAlmostEqual(ratios["time ratio (PySPH / seepsph)"][0], 5.0)
        self.assertAlmostEqual(ratios["L1 ratio (PySPH / seepsph)"][0], 10.0)
        self.assertAlmostEqual(df["particle_steps_per_s"][1], 2500 * 209 / 4.0)
        with tempfile.TemporaryDirectory() as d:
            df.to_csv(os.path.join(d, "peer.csv"), index=False)
            ratios.to_csv(os.path.join(d, "peer_ratios.csv"), index=False)
            with open(os.path.join(d, "peer.png"), "wb") as f:
                f.write(peer.chart(df))
            parts = peer_section.section(d).parts
        tables = [p for p in parts if isinstance(p, Table)]
        self.assertEqual([t.name for t in tables], ["peer_runs", "peer_ratios"])
        self.assertEqual(list(tables[0].frame["L1 velocity error"]), ["0.02", "0.002"])
        self.assertTrue(any(isinstance(p, Image) and p.png.startswith(b"\x89PNG")
                            for p in parts))

    def test_the_peer_runs_are_on_the_taylor_green_cost_chart(self):
        import cost_section
        import synthetic
        from metric_records import latest
        import pandas as pd
        df, _ = peer.tables(ROWS)
        recs = [synthetic.record("taylor_green_2d", f"time=midpoint,nx={n}", "velocity_l1_rel",
                                 0.1 / n, wall_s=n / 10.0) for n in (25, 50)]
        with tempfile.TemporaryDirectory() as d:
            df.to_csv(os.path.join(d, "peer.csv"), index=False)
            runs = peer_section.read_runs(d)
        self.assertIsNone(peer_section.read_runs(""))
        parts = cost_section.section(latest(pd.DataFrame(recs)), runs).parts
        text = "".join(p.text for p in parts if hasattr(p, "text"))
        # At PySPH's error (0.02): seepsph's cheapest runs are already below it (≤).
        self.assertIn("at least 8 times cheaper than peer run: PySPH (ISPH, Fickian "
                      "shifting), the dearest (20 s)", text)
        captions = [p.caption for p in parts if isinstance(p, Image)]
        self.assertIn("4 runs in 3 variant groups", captions[0])
        self.assertIn("peer runs", captions[0])

    def test_missing_folder_says_how_to_make_it(self):
        with tempfile.TemporaryDirectory() as d:
            parts = peer_section.section(d).parts
        self.assertIn("peer_taylor_green.py", parts[0].text)


if __name__ == "__main__":
    unittest.main()

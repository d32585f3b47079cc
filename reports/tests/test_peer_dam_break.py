"""The dam break's peer comparison (benchmarks/peer_dam_break.py, pysph_dam_break.py and its part
of reports/peer_section.py) on synthetic fronts and runs: dam_break_case's front RMS, the start
check, PySPH's trimmed column, the tables, charts and the report section."""
import importlib.util
import os
import sys
import tempfile
import unittest

import numpy as np
import pandas as pd

TESTS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(TESTS))
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(TESTS)), "benchmarks"))
import peer_dam_break as peer  # noqa: E402
import peer_section  # noqa: E402
from html_report import Image  # noqa: E402
from tables import Table  # noqa: E402

MEASURED = (np.array([0.0, 1.0, 2.0, 3.0, 4.0]), np.array([1.0, 1.5, 2.5, 3.5, 4.0]))


def rows():
    ok = {s: 0.1 for s in peer.SERIES}
    common = {"fluid_particles": 800, "T_end": 8.0, "message": ""}
    return pd.DataFrame([
        {"code": "PySPH", "scheme": "wcsph", "L_over_dx": 20, "dx": 0.05, "particles": 1812,
         "steps": 6051, "solve_s": 6.5, "process_s": 8.0, "status": "ok", **common,
         **{f"front_rms_{s}": 2 * v for s, v in ok.items()}},
        {"code": "PySPH", "scheme": "sisph", "L_over_dx": 20, "dx": 0.05, "particles": 1812,
         "steps": float("nan"), "solve_s": float("nan"), "process_s": 3.0, "status": "failed",
         "fluid_particles": float("nan"), "T_end": float("nan"), "message": "exit 1: boom",
         **{f"front_rms_{s}": float("nan") for s in peer.SERIES}},
        {"code": "seepsph", "scheme": "robust", "L_over_dx": 20, "dx": 0.0073,
         "particles": 2258, "steps": 1954, "solve_s": 6.6, "process_s": 6.7, "status": "ok",
         **common, **{f"front_rms_{s}": v for s, v in ok.items()}},
        {"code": "seepsph", "scheme": "robust", "L_over_dx": 40, "dx": 0.00365,
         "particles": 7000, "steps": 4000, "solve_s": 50.0, "process_s": 51.0, "status": "ok",
         **common, **{f"front_rms_{s}": v / 2 for s, v in ok.items()}},
    ]).reindex(columns=peer.COLUMNS)


def checks():
    return pd.DataFrame([{"L_over_dx": 20, "series": s, "snapshots": 161, "record": 0.1,
                          "script": 0.1001, "script_minus_record": 1e-4,
                          "rerun_minus_record": 0.0} for s in peer.SERIES])


def fronts():
    T = np.linspace(0.0, 8.0, 50)
    runs = (("PySPH", "wcsph", 20, 1.1), ("seepsph", "robust", 20, 1.0),
            ("seepsph", "robust", 40, 0.95))
    return pd.concat([pd.DataFrame({"code": c, "scheme": s, "L_over_dx": n, "T": T,
                                    "Z": np.minimum(1 + 0.5 * T * f, 4.0)})
                      for c, s, n, f in runs], ignore_index=True)


class FrontRms(unittest.TestCase):
    def test_the_measured_front_itself_scores_zero_and_a_shifted_one_its_shift(self):
        T, Z = MEASURED
        self.assertEqual(peer.front_rms(T, Z, MEASURED, 4.0), 0.0)
        self.assertAlmostEqual(peer.front_rms(T, Z + 0.2, MEASURED, 4.0), 0.2, places=14)

    def test_points_at_the_far_wall_and_past_the_run_are_left_out(self):
        # The point at Z = 4 is never used; the run ends at T = 2.5: points at T 3 and 4 out.
        T = np.array([0.0, 2.5])
        Z = np.array([1.0, 3.0])
        e = np.array([1.0 - 1.0, 1.8 - 1.5, 2.6 - 2.5])  # linear between (0, 1) and (2.5, 3)
        self.assertAlmostEqual(peer.front_rms(T, Z, MEASURED, 4.0),
                               float(np.sqrt(np.mean(e * e))), places=14)
        self.assertEqual(peer.front_rms(T, Z, (np.array([3.0]), np.array([2.0])), 4.0), 0.0)

    def test_held_at_the_ends(self):
        # A run that starts after a measured point: its first front counts there.
        T, Z = np.array([1.0, 2.0]), np.array([1.5, 2.5])
        self.assertAlmostEqual(peer.front_rms(T, Z, (np.array([0.0]), np.array([1.0])), 4.0),
                               0.5, places=14)

    def test_the_start_must_be_the_columns_width(self):
        peer.check_start(np.array([1.0 + 0.024]), 0.05, 1.0, "ok")
        with self.assertRaises(RuntimeError):
            peer.check_start(np.array([1.05]), 0.05, 1.0, "PySPH's own column")

    def test_how_a_failed_run_ended(self):
        self.assertEqual(peer.exit_message(-11, "trace\n*** End ***\n"), "killed by SIGSEGV")
        self.assertEqual(peer.exit_message(1, "Traceback\nValueError: x\n\n"),
                         "exit 1: ValueError: x")

    def test_the_measured_series_read_as_the_case_reads_them(self):
        T, Z = peer.read_series("koshizuka_oka_1996")
        self.assertEqual((T[0], Z[0]), (0.0, 1.0))
        self.assertTrue(np.all(np.diff(T) > 0))


@unittest.skipUnless(importlib.util.find_spec("pysph"), "PySPH is not installed")
class PysphColumn(unittest.TestCase):
    def test_the_trimmed_block_is_the_column_in_particle_volume(self):
        import pysph_dam_break
        dx = 0.05
        x, y = pysph_dam_break.block_without_last_column_and_row(dx, 1.0, 2.0, [0.5, 1.0])
        self.assertEqual(len(x), 20 * 40)
        # The example adds dx to both; the particles then fill [dx/2, 1 + dx/2] x [dx/2, 2 +
        # dx/2], one spacing each, from the walls' faces at dx/2.
        self.assertAlmostEqual(x.min() + dx, dx)
        self.assertAlmostEqual(x.max() + dx, 1.0)
        self.assertAlmostEqual(y.max() + dx, 2.0)


class Section(unittest.TestCase):
    def write(self, d, with_taylor_green):
        df = rows()
        df.to_csv(os.path.join(d, "peer_dam_break.csv"), index=False)
        checks().to_csv(os.path.join(d, "peer_dam_break_check.csv"), index=False)
        with open(os.path.join(d, "peer_dam_break.png"), "wb") as f:
            f.write(peer.cost_chart(df))
        with open(os.path.join(d, "peer_dam_break_front.png"), "wb") as f:
            f.write(peer.front_chart(fronts(), {s: MEASURED for s in peer.SERIES[:2]}, 4.0))
        if with_taylor_green:
            import peer_taylor_green
            tg, ratios = peer_taylor_green.tables([
                {"code": "PySPH (ISPH, Fickian shifting)", "nx": 50, "particles": 2500,
                 "steps": 400, "time": 1.0, "solve_s": 20.0, "process_s": 25.0, "l1": 0.02},
                {"code": "seepsph (midpoint ISPH, remeshing)", "nx": 50, "particles": 2500,
                 "steps": 209, "time": 1.0, "solve_s": 4.0, "process_s": 4.5, "l1": 0.002}])
            tg.to_csv(os.path.join(d, "peer.csv"), index=False)
            ratios.to_csv(os.path.join(d, "peer_ratios.csv"), index=False)

    def test_the_dam_break_alone(self):
        with tempfile.TemporaryDirectory() as d:
            self.write(d, with_taylor_green=False)
            parts = peer_section.section(d).parts
        tables = [p for p in parts if isinstance(p, Table)]
        self.assertEqual([t.name for t in tables], ["peer_dam_break_runs", "peer_dam_break_check"])
        runs = tables[0].frame
        self.assertEqual(list(runs["front RMS, K&O 1996"]), ["0.2", "–", "0.1", "0.05"])
        self.assertEqual(list(runs["status"]), ["ok", "failed: exit 1: boom", "ok", "ok"])
        self.assertEqual(list(runs["steps"]), ["6051", "–", "1954", "4000"])
        self.assertEqual(list(tables[1].frame["script − record"]), ["0.0001"] * 3)
        images = [p for p in parts if isinstance(p, Image)]
        self.assertEqual([i.name for i in images],
                         ["peer_dam_break_error_vs_cost", "peer_dam_break_front"])
        self.assertTrue(all(i.png.startswith(b"\x89PNG") for i in images))

    def test_both_comparisons(self):
        with tempfile.TemporaryDirectory() as d:
            self.write(d, with_taylor_green=True)
            parts = peer_section.section(d).parts
        self.assertEqual([p.name for p in parts if isinstance(p, Table)],
                         ["peer_runs", "peer_ratios", "peer_dam_break_runs",
                          "peer_dam_break_check"])

    def test_the_markdown_has_both_tables(self):
        text = "\n".join(t.to_markdown() for t in peer_section.dam_break_tables(rows(), checks()))
        self.assertIn("| PySPH | sisph | 20 |", text)
        self.assertIn("seepsph's front RMS", text)

    def test_missing_folder_names_both_scripts(self):
        with tempfile.TemporaryDirectory() as d:
            text = peer_section.section(d).parts[0].text
        self.assertIn("peer_dam_break.py", text)
        self.assertIn("peer_taylor_green.py", text)


if __name__ == "__main__":
    unittest.main()

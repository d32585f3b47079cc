"""Trends over nightly folders (reports/history.py)."""
import contextlib
import io
import json
import os
import sys
import tempfile
import unittest

TESTS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(TESTS))
sys.path.insert(0, TESTS)
import history  # noqa: E402
import report  # noqa: E402
import synthetic  # noqa: E402


def nightly(root, name, day, scale, git="aaaaaaaaaaaa"):
    os.makedirs(os.path.join(root, name))
    recs = []
    for n in (25, 50):
        recs.append(synthetic.record("hydro", f"ppe=a,H/dx={n}", "pressure_L2_rel",
                                     scale / n, 0.01, dx=1 / n, wall_s=n * scale,
                                     git=git, time=f"2026-12-{day:02d}T02:00:00Z"))
    recs.append(synthetic.record("hydro", "ppe=a,order", "observed_order_pressure_L2", 1.0,
                                 0.8, ">=", dx=0.0, n_particles=0, wall_s=0.0,
                                 time=f"2026-12-{day:02d}T02:00:00Z"))
    with open(os.path.join(root, name, "metrics.jsonl"), "w", encoding="utf-8") as f:
        f.writelines(json.dumps(r) + "\n" for r in recs)


class History(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.root = self._tmp.name
        # Folder names out of time order on purpose: time decides.
        nightly(self.root, "b-2026-12-13", 13, 0.2)
        nightly(self.root, "a-2026-12-14", 14, 0.25)
        nightly(self.root, "c-2026-12-12", 12, 0.1)
        os.makedirs(os.path.join(self.root, "empty"))
        with open(os.path.join(self.root, "lock"), "w"):
            pass

    def tearDown(self):
        self._tmp.cleanup()

    def test_runs_in_time_order(self):
        runs = history.find_runs(self.root)
        self.assertEqual([r[0] for r in runs], ["c-2026-12-12", "b-2026-12-13",
                                                "a-2026-12-14"])

    def test_key_figures_are_finest_error_and_orders(self):
        labels, figures, walls = history.trends(history.find_runs(self.root))
        keys = set(zip(figures["variant"], figures["metric"]))
        self.assertEqual(keys, {("ppe=a,H/dx=50", "pressure_L2_rel"),
                                ("ppe=a,order", "observed_order_pressure_L2")})
        fine = figures[figures["metric"] == "pressure_L2_rel"]
        self.assertEqual([round(v, 6) for v in fine["usage"]], [0.2, 0.4, 0.5])
        order = figures[figures["metric"] == "observed_order_pressure_L2"]
        self.assertEqual(list(order["usage"]), [0.8, 0.8, 0.8])   # >= check: tol / value
        self.assertEqual(walls["hydro"], [7.5, 15.0, 18.75])

    def test_last_n(self):
        labels, _, _ = history.trends(history.find_runs(self.root), last=2)
        self.assertEqual(labels, ["b-2026-12-13", "a-2026-12-14"])

    def test_cli_text_and_html(self):
        out_dir = os.path.join(self.root, "..", os.path.basename(self.root) + "-hist")
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = history.main([self.root, "--out", out_dir])
        self.assertEqual(rc, 0)
        text = out.getvalue()
        self.assertIn("pressure_L2_rel", text)
        self.assertIn("+25.0 %", text)               # 0.005 -> 0.00625 at H/dx=50
        with open(os.path.join(out_dir, "index.html"), encoding="utf-8") as f:
            page = f.read()
        self.assertIn("data:image/png;base64,", page)
        self.assertIn("Key figures of the last 3 runs", page)

    def test_missing_root(self):
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            self.assertEqual(history.main([os.path.join(self.root, "nope")]), 2)

    def test_report_history_section(self):
        path = os.path.join(self.root, "a-2026-12-14", "metrics.jsonl")
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = report.main([path, "--out", self.root, "--history", self.root])
        self.assertEqual(rc, 0)
        with open(out.getvalue().strip(), encoding="utf-8") as f:
            page = f.read()
        self.assertIn('id="history"', page)
        # The new report folder holds its copy of the records, so it is part of the history.
        self.assertEqual(len(history.find_runs(self.root)), 4)


if __name__ == "__main__":
    unittest.main()

"""The benchmark regression check (reports/benchmark_regression.py), on synthetic Google
Benchmark JSON: normalisation by the calibration, the threshold and the significance test."""
import contextlib
import io
import json
import os
import sys
import tempfile
import unittest

TESTS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(TESTS))
import benchmark_regression as br  # noqa: E402
import benchmark_section  # noqa: E402
from html_report import Image  # noqa: E402
from tables import Table  # noqa: E402


def write_run(folder, times, calibration=(10.0, 10.1, 9.9, 10.05, 9.95), commit="abc"):
    """times: {name: [ms per repetition]}; written as Google Benchmark writes repetitions
    (iterations plus aggregates, which the check must skip)."""
    os.makedirs(folder, exist_ok=True)
    benches = []
    for name, reps in {"calibration/real_time": calibration, **times}.items():
        for t in reps:
            benches.append({"name": name, "run_name": name, "run_type": "iteration",
                            "real_time": t, "time_unit": "ms"})
        benches.append({"name": name + "_mean", "run_name": name, "run_type": "aggregate",
                        "real_time": 1e9, "time_unit": "ms"})
    with open(os.path.join(folder, "bench.json"), "w", encoding="utf-8") as f:
        json.dump({"context": {"commit": commit}, "benchmarks": benches}, f)


BASE = {"step/10000": [20.0, 20.2, 19.8, 20.1, 19.9], "step/40000": [80, 81, 79, 80.5, 79.5]}


class Compare(unittest.TestCase):
    def run_check(self, current, calibration=(10.0, 10.1, 9.9, 10.05, 9.95), threshold=0.10):
        with tempfile.TemporaryDirectory() as d:
            write_run(os.path.join(d, "base"), BASE)
            write_run(os.path.join(d, "cur"), current, calibration)
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                status = br.main([os.path.join(d, "base"), os.path.join(d, "cur"),
                                  "--threshold", str(threshold)])
            self.assertTrue(os.path.isfile(os.path.join(d, "cur", "regression.png")))
            import pandas as pd
            table = pd.read_csv(os.path.join(d, "cur", "regression.csv"))
            return status, dict(zip(table["benchmark"], table["verdict"]))

    def test_a_real_slowdown_fails(self):
        status, v = self.run_check({"step/10000": [26.0, 26.3, 25.8, 26.1, 25.9],
                                    "step/40000": BASE["step/40000"]})
        self.assertEqual(status, 1)
        self.assertEqual(v, {"step/10000": "slower", "step/40000": "same"})

    def test_a_slower_machine_is_not_a_regression(self):
        # Everything, the calibration included, 30% slower: normalised, nothing changed.
        slow = {k: [1.3 * t for t in ts] for k, ts in BASE.items()}
        status, v = self.run_check(slow, calibration=(13.0, 13.13, 12.87, 13.065, 12.935))
        self.assertEqual(status, 0)
        self.assertEqual(set(v.values()), {"same"})

    def test_growth_under_the_threshold_is_the_same(self):
        status, v = self.run_check({k: [1.05 * t for t in ts] for k, ts in BASE.items()})
        self.assertEqual((status, set(v.values())), (0, {"same"}))

    def test_noise_above_the_threshold_is_not_significant(self):
        # The median grows 12%, but the repetitions overlap the baseline's.
        status, v = self.run_check({"step/10000": [19.9, 22.4, 22.5, 30.0, 20.0],
                                    "step/40000": BASE["step/40000"]})
        self.assertEqual(status, 0)
        self.assertEqual(v["step/10000"], "same")

    def test_faster_new_and_missing(self):
        status, v = self.run_check({"step/10000": [10.0, 10.1, 9.9, 10.05, 9.95],
                                    "step/160000": [300, 301, 299, 300, 300]})
        self.assertEqual(status, 0)
        self.assertEqual(v, {"step/10000": "faster", "step/160000": "new",
                             "step/40000": "missing"})

    def test_the_report_section_shows_table_and_chart(self):
        with tempfile.TemporaryDirectory() as d:
            write_run(os.path.join(d, "base"), BASE)
            write_run(os.path.join(d, "cur"), {"step/10000": [26.0, 26.3, 25.8, 26.1, 25.9],
                                               "step/40000": BASE["step/40000"]})
            with contextlib.redirect_stdout(io.StringIO()):
                br.main([os.path.join(d, "base"), os.path.join(d, "cur")])
            parts = benchmark_section.section(os.path.join(d, "cur")).parts
            table = next(p for p in parts if isinstance(p, Table))
            self.assertEqual(list(table.frame["verdict"]), ["FAIL", "pass"])
            self.assertTrue(any(isinstance(p, Image) and p.png.startswith(b"\x89PNG")
                                for p in parts))

    def test_no_calibration_is_bad_input(self):
        with tempfile.TemporaryDirectory() as d:
            write_run(os.path.join(d, "base"), BASE)
            os.makedirs(os.path.join(d, "cur"))
            with open(os.path.join(d, "cur", "b.json"), "w", encoding="utf-8") as f:
                json.dump({"benchmarks": [{"name": "step/10000", "run_type": "iteration",
                                           "real_time": 1.0, "time_unit": "ms"}]}, f)
            err = io.StringIO()
            with contextlib.redirect_stderr(err):
                status = br.main([os.path.join(d, "base"), os.path.join(d, "cur")])
            self.assertEqual(status, 2)
            self.assertIn("no 'calibration' benchmark", err.getvalue())


if __name__ == "__main__":
    unittest.main()

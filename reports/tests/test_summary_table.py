"""Tests for reports/metric_records.py and reports/summary_table.py on synthetic records.

Run from the repo root: /usr/bin/python3 -m unittest discover -s reports/tests -v
"""
import contextlib
import io
import json
import os
import subprocess
import sys
import tempfile
import unittest

import pandas as pd

REPORTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPORTS)
import metric_records  # noqa: E402
import summary_table  # noqa: E402


def record(case="hydrostatic_2d", metric="pressure_L2_rel", value=0.01, tolerance=0.02,
           comparison="<=", passed=None, status="ok", time="2026-12-15T00:00:00Z",
           suite="verification", variant="H/dx=25", message=""):
    if passed is None and tolerance is not None and status == "ok" and value is not None:
        passed = value >= tolerance if comparison == ">=" else value <= tolerance
    return {"suite": suite, "case": case, "variant": variant, "dim": 2, "dx": 0.02,
            "n_particles": 1628, "steps": 1306, "dt": 0.00153, "t_end": 2.0,
            "metric": metric, "value": value, "tolerance": tolerance,
            "comparison": comparison, "passed": passed, "wall_s": 2.7, "threads": 2,
            "status": status, "message": message, "git": "85e9613abc12", "time": time}


class ResultsDir(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.dir = self._tmp.name
        self.path = os.path.join(self.dir, "metrics.jsonl")

    def tearDown(self):
        self._tmp.cleanup()

    def write(self, *records, raw_lines=()):
        with open(self.path, "a", encoding="utf-8") as f:
            for r in records:
                f.write(json.dumps(r) + "\n")
            for line in raw_lines:
                f.write(line + "\n")

    def run_main(self, *args):
        """Runs the CLI in-process; returns (exit status, stdout, stderr)."""
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = summary_table.main([self.dir, *args])
        return rc, out.getvalue(), err.getvalue()


class LatestWins(ResultsDir):
    def test_newest_time_wins_regardless_of_line_order(self):
        self.write(record(value=0.5, time="2026-12-15T02:00:00Z"),   # newest, but first line
                   record(value=0.01, time="2026-12-15T01:00:00Z"))
        df = metric_records.latest(metric_records.read_records(self.path))
        self.assertEqual(len(df), 1)
        self.assertEqual(df.iloc[0]["value"], 0.5)

    def test_same_time_later_line_wins(self):
        self.write(record(value=0.5), record(value=0.01))
        df = metric_records.latest(metric_records.read_records(self.path))
        self.assertEqual(df.iloc[0]["value"], 0.01)

    def test_key_is_suite_case_variant_metric(self):
        self.write(record(), record(variant="H/dx=50"), record(metric="other"),
                   record(suite="validation"), record(case="other_case"))
        df = metric_records.latest(metric_records.read_records(self.path))
        self.assertEqual(len(df), 5)

    def test_superseded_failure_does_not_fail_the_summary(self):
        self.write(record(value=0.5, time="2026-12-15T01:00:00Z"),
                   record(value=0.01, time="2026-12-15T02:00:00Z"))
        rc, out, _ = self.run_main()
        self.assertEqual(rc, 0)
        self.assertIn("1 records, 1 passed, 0 failed", out)
        self.assertIn("1 older record(s) superseded", out)

    def test_reads_several_files_in_order(self):
        other = os.path.join(self.dir, "more.jsonl")
        with open(other, "w") as f:
            f.write(json.dumps(record(value=0.5)) + "\n")
        self.write(record(value=0.01))
        df = metric_records.latest(metric_records.read_records([self.path, other]))
        self.assertEqual(df.iloc[0]["value"], 0.5)


class Verdicts(unittest.TestCase):
    def verdict(self, **kw):
        return metric_records.verdict(pd.Series(record(**kw)))

    def test_pass_and_fail_both_comparisons(self):
        self.assertEqual(self.verdict(value=0.01, tolerance=0.02), "pass")
        self.assertEqual(self.verdict(value=0.03, tolerance=0.02), "FAIL")
        self.assertEqual(self.verdict(value=2.0, tolerance=1.5, comparison=">="), "pass")
        self.assertEqual(self.verdict(value=1.2, tolerance=1.5, comparison=">="), "FAIL")
        self.assertEqual(self.verdict(value=0.02, tolerance=0.02), "pass")  # bound included

    def test_status_wins_over_value(self):
        self.assertEqual(self.verdict(status="diverged", passed=False), "diverged")
        self.assertEqual(self.verdict(status="failed", passed=False), "failed")

    def test_no_tolerance_is_recorded(self):
        self.assertEqual(self.verdict(tolerance=None), "recorded")

    def test_null_value_with_tolerance_fails(self):
        self.assertEqual(self.verdict(value=None, passed=None), "FAIL")
        self.assertEqual(self.verdict(value=float("nan"), passed=None), "FAIL")

    def test_stored_verdict_and_numbers_must_both_pass(self):
        self.assertEqual(self.verdict(value=0.01, passed=False), "FAIL")
        self.assertEqual(self.verdict(value=0.03, passed=True), "FAIL")

    def test_null_value_fails_after_reading_from_file(self):
        # Through the DataFrame null becomes NaN; it must still fail, never pass.
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "metrics.jsonl")
            with open(path, "w") as f:
                f.write(json.dumps(record(value=None, passed=None)) + "\n")
            row = metric_records.read_records(path).iloc[0]
        self.assertEqual(metric_records.verdict(row), "FAIL")


class Cli(ResultsDir):
    def write_mixed(self):
        self.write(record(case="a_pass", value=0.01),
                   record(case="b_fail", value=0.03),
                   record(case="c_diverged", value=None, status="diverged", passed=False,
                          message="dt collapsed"),
                   record(case="d_failed", value=None, status="failed", passed=False),
                   record(case="e_recorded", value=123.0, tolerance=None))

    def test_all_pass_exits_0(self):
        self.write(record(case="a_pass"), record(case="e_recorded", tolerance=None))
        rc, out, _ = self.run_main()
        self.assertEqual(rc, 0)
        self.assertIn("2 records, 1 passed, 0 failed, 0 diverged, 1 recorded only", out)

    def test_table_and_totals(self):
        self.write_mixed()
        rc, out, _ = self.run_main()
        self.assertEqual(rc, 1)
        self.assertIn("== verification ==", out)
        lines = {l.split()[0]: l for l in out.splitlines() if l.split() and l.split()[0] in
                 ("a_pass", "b_fail", "c_diverged", "d_failed", "e_recorded")}
        self.assertIn(" pass ", lines["a_pass"])
        self.assertIn("0.01", lines["a_pass"])
        self.assertIn("<= 0.02", lines["a_pass"])
        self.assertIn(" FAIL ", lines["b_fail"])
        self.assertIn(" diverged ", lines["c_diverged"])
        self.assertIn("dt collapsed", lines["c_diverged"])
        self.assertIn(" failed ", lines["d_failed"])
        self.assertIn(" recorded ", lines["e_recorded"])
        self.assertIn("5 records, 1 passed, 2 failed, 1 diverged, 1 recorded only", out)

    def test_value_has_4_significant_digits(self):
        self.write(record(value=0.0197412345, tolerance=0.0225))
        _, out, _ = self.run_main()
        self.assertIn("0.01974 ", out)
        self.assertNotIn("0.019741", out)

    def test_only_diverged_exits_1(self):
        self.write(record(status="diverged", value=None, passed=False))
        self.assertEqual(self.run_main()[0], 1)

    def test_missing_expected_case_exits_1(self):
        self.write(record(case="hydrostatic_2d"))
        rc, out, _ = self.run_main("--expect", "hydrostatic_2d", "poiseuille_2d")
        self.assertEqual(rc, 1)
        missing = [l for l in out.splitlines() if "MISSING" in l]
        self.assertEqual(len(missing), 1)
        self.assertIn("poiseuille_2d", missing[0])
        self.assertIn("1 failed (1 missing)", out)

    def test_expected_cases_present_exits_0(self):
        self.write(record(case="hydrostatic_2d"))
        self.assertEqual(self.run_main("--expect", "hydrostatic_2d")[0], 0)

    def test_malformed_json_exits_2_with_line_number(self):
        self.write(record(), raw_lines=["", "{not json"])
        rc, out, err = self.run_main()
        self.assertEqual(rc, 2)
        self.assertIn(f"{self.path}:3:", err)

    def test_missing_key_exits_2_naming_key_and_line(self):
        bad = record()
        del bad["tolerance"]
        self.write(record(), bad)
        rc, _, err = self.run_main()
        self.assertEqual(rc, 2)
        self.assertIn(f"{self.path}:2:", err)
        self.assertIn("tolerance", err)

    def test_read_records_raises_value_error(self):
        self.write(raw_lines=["[1, 2]"])
        with self.assertRaisesRegex(ValueError, r"metrics\.jsonl:1: not a JSON object"):
            metric_records.read_records(self.path)

    def test_missing_file_exits_2_naming_it(self):
        rc, _, err = self.run_main()
        self.assertEqual(rc, 2)
        self.assertIn(self.path, err)

    def test_markdown_and_csv_default_paths(self):
        self.write_mixed()
        self.run_main("--markdown", "--csv")
        with open(os.path.join(self.dir, "summary.md")) as f:
            md = f.read()
        self.assertIn("## verification", md)
        self.assertIn("| b_fail | H/dx=25 | pressure_L2_rel | 0.03 | <= 0.02 | FAIL |", md)
        self.assertIn("5 records, 1 passed, 2 failed", md)
        csv = pd.read_csv(os.path.join(self.dir, "summary.csv"), keep_default_na=False)
        self.assertEqual(list(csv["case"]), ["a_pass", "b_fail", "c_diverged", "d_failed",
                                             "e_recorded"])
        self.assertEqual(dict(zip(csv["case"], csv["verdict"]))["b_fail"], "FAIL")

    def test_markdown_and_csv_explicit_paths_include_missing(self):
        self.write(record())
        md_path = os.path.join(self.dir, "out.md")
        csv_path = os.path.join(self.dir, "out.csv")
        self.run_main("--markdown", md_path, "--csv", csv_path, "--expect", "gone_case")
        with open(md_path) as f:
            self.assertIn("| gone_case |", f.read())
        csv = pd.read_csv(csv_path, keep_default_na=False)
        self.assertEqual(list(csv["verdict"]), ["pass", "MISSING"])
        self.assertFalse(os.path.exists(os.path.join(self.dir, "summary.md")))

    def test_no_output_files_unless_asked(self):
        self.write(record())
        self.run_main()
        self.assertEqual(os.listdir(self.dir), ["metrics.jsonl"])

    def test_command_line(self):
        # The real entry point, as CI calls it.
        self.write(record(value=0.03))
        script = os.path.join(REPORTS, "summary_table.py")
        p = subprocess.run([sys.executable, script, self.dir], capture_output=True, text=True,
                           timeout=60)
        self.assertEqual(p.returncode, 1, p.stderr)
        self.assertIn("FAIL", p.stdout)


if __name__ == "__main__":
    unittest.main()

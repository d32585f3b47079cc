"""Tests for reports/case_verdicts.py and summary_table.py --cases (the main job's one line
per case) on synthetic records.

Run from the repo root: /usr/bin/python3 -m unittest discover -s reports/tests -v
"""
import os
import sys
import unittest

import pandas as pd

REPORTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, REPORTS)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import case_verdicts  # noqa: E402
import summary_table  # noqa: E402
import tables  # noqa: E402
from test_summary_table import ResultsDir, record  # noqa: E402


def table_of(*records, expect=()):
    df = pd.DataFrame(list(records))
    return summary_table.build_table(df, expect)[0]


def row_of(table, case):
    rows = case_verdicts.case_rows(table)
    return rows[rows["case"] == case].iloc[0]


class CaseVerdict(unittest.TestCase):
    def test_worst_record_decides(self):
        t = table_of(record(case="a", metric="m1", value=0.01),
                     record(case="a", metric="m2", value=0.03),
                     record(case="b", metric="m1", value=0.01),
                     record(case="b", metric="m2", value=None, status="diverged",
                            passed=False, message="velocity blow-up"),
                     record(case="c", metric="m1", tolerance=None),
                     record(case="d", metric="m1", value=0.01))
        self.assertEqual(row_of(t, "a")["verdict"], "FAIL")
        self.assertEqual(row_of(t, "b")["verdict"], "diverged")
        self.assertEqual(row_of(t, "c")["verdict"], "recorded")
        self.assertEqual(row_of(t, "d")["verdict"], "pass")
        self.assertEqual(row_of(t, "a")["judged"], "1/2")

    def test_missing_case_is_missing(self):
        t = table_of(record(case="a"), expect=["a", "gone"])
        self.assertEqual(row_of(t, "gone")["verdict"], "MISSING")
        self.assertEqual(row_of(t, "gone")["headline"], "no records")

    def test_every_failing_verdict_fails_its_case(self):
        # As strict as the summary: each verdict summary_table counts as bad fails the case.
        for status, value, tolerance, want in (("ok", 0.03, 0.02, "FAIL"),
                                               ("ok", None, 0.02, "FAIL"),
                                               ("failed", None, 0.02, "failed"),
                                               ("diverged", 0.01, 0.02, "diverged")):
            t = table_of(record(case="a", metric="ok_one", value=0.01),
                         record(case="a", value=value, tolerance=tolerance, status=status,
                                passed=False if status != "ok" else None))
            self.assertEqual(row_of(t, "a")["verdict"], want, (status, value))
            self.assertIn(want, summary_table.BAD)


class Headline(unittest.TestCase):
    def test_nearest_bound_among_passing(self):
        t = table_of(record(metric="far", value=0.001, tolerance=0.02),
                     record(metric="near", value=0.018, tolerance=0.02),
                     record(metric="order", value=1.9, tolerance=1.7, comparison=">="))
        self.assertEqual(row_of(t, "hydrostatic_2d")["headline"],
                         "near 0.018 <= 0.02 [H/dx=25]")

    def test_zero_bound_count_is_not_the_headline(self):
        t = table_of(record(metric="particles_in_walls", value=0.0, tolerance=0.0),
                     record(metric="volume_change", value=0.001, tolerance=0.01))
        self.assertIn("volume_change", row_of(t, "hydrostatic_2d")["headline"])

    def test_failing_case_shows_the_worst_failure(self):
        t = table_of(record(metric="a_bit", value=0.021, tolerance=0.02),
                     record(metric="far_off", value=0.5, tolerance=0.02),
                     record(metric="fine", value=0.001, tolerance=0.02))
        self.assertTrue(row_of(t, "hydrostatic_2d")["headline"].startswith("far_off 0.5"))

    def test_recorded_case_shows_its_first_figure_not_a_cost(self):
        t = table_of(record(metric="particle_steps_per_s", value=1e5, tolerance=None),
                     record(metric="gauge_eta:P1", value=0.2, tolerance=None),
                     record(metric="rms_eta_t0.35", value=0.0158, tolerance=None),
                     record(metric="water_change", value=0.0, tolerance=None))
        self.assertEqual(row_of(t, "hydrostatic_2d")["headline"],
                         "rms_eta_t0.35 0.0158 (recorded) [H/dx=25]")

    def test_diverged_case_shows_its_message(self):
        t = table_of(record(value=None, status="diverged", passed=False,
                            message="velocity blow-up at step 226"))
        self.assertEqual(row_of(t, "hydrostatic_2d")["headline"],
                         "diverged: velocity blow-up at step 226")

    def test_stability_sweep_counts_expectations_and_mapped_runs(self):
        sweep = dict(case="stability_x")
        t = table_of(record(metric="stability_class", value=0, tolerance=None, variant="a",
                            **sweep),
                     record(metric="stability_class", value=2, tolerance=None, variant="b",
                            **sweep),
                     record(metric="noise", value=0.5, tolerance=0.02, variant="b", **sweep),
                     record(metric="stability_expectation", value=1, tolerance=1,
                            comparison=">=", variant="a", **sweep))
        row = row_of(t, "stability_x")
        self.assertEqual(row["verdict"], "pass")
        self.assertEqual(row["headline"], "expectations 1/1 met; 1 of 2 runs mapped beyond a bound")

    def test_margin(self):
        self.assertAlmostEqual(case_verdicts.margin(0.015, 0.02, "<="), 0.25)
        self.assertAlmostEqual(case_verdicts.margin(2.0, 1.6, ">="), 0.25)
        self.assertLess(case_verdicts.margin(0.03, 0.02, "<="), 0)
        self.assertEqual(case_verdicts.margin(float("nan"), 0.02, "<="), -float("inf"))


class WallTime(unittest.TestCase):
    def test_runs_summed_once_each(self):
        t = table_of(record(metric="m1", variant="a"), record(metric="m2", variant="a"),
                     record(metric="m1", variant="b"))
        self.assertAlmostEqual(row_of(t, "hydrostatic_2d")["wall_s"], 2 * 2.7)

    def test_text(self):
        self.assertEqual(tables.duration(7.21), "7.2 s")
        self.assertEqual(tables.duration(261.0), "4 min 21 s")
        # Rounded before it is split: the quick tier printed "1 min 60 s" for 119.6 s.
        self.assertEqual(tables.duration(119.6), "2 min 00 s")
        self.assertEqual(tables.duration(59.97), "1 min 00 s")
        self.assertEqual(tables.duration(3599.7), "1 h 00 min")
        self.assertEqual(tables.duration(None), "-")


class Failures(unittest.TestCase):
    def test_diverged_run_once_with_message_fail_with_figure(self):
        t = table_of(*(record(case="b", metric=f"m{k}", value=None, status="diverged",
                              passed=False, message="dt collapsed") for k in range(4)),
                     record(case="a", metric="err", value=0.03, message="above target"),
                     record(case="ok_case"))
        lines = case_verdicts.format_failures(t)
        self.assertEqual(lines, ["verification.a",
                                 "  FAIL err 0.03 <= 0.02 [H/dx=25]: above target",
                                 "verification.b",
                                 "  diverged [H/dx=25]: dt collapsed"])

    def test_at_most_five_lines_per_case(self):
        t = table_of(*(record(metric=f"m{k}", value=1.0) for k in range(9)))
        lines = case_verdicts.format_failures(t)
        self.assertEqual(len(lines), 1 + 5 + 1)
        self.assertEqual(lines[-1], "  ... and 4 more (summary.md)")

    def test_missing_case_named(self):
        t = table_of(record(), expect=["gone"])
        self.assertEqual(case_verdicts.format_failures(t),
                         ["gone", "  MISSING: expected case has no records"])


class CasesCli(ResultsDir):
    def test_one_line_per_case_then_totals_then_paths(self):
        self.write(*(record(case="a", metric=f"m{k}", value=0.001 * k) for k in range(20)),
                   record(case="b", tolerance=None))
        rc, out, _ = self.run_main("--cases", "--markdown", "--csv")
        self.assertEqual(rc, 0)
        lines = out.splitlines()
        self.assertEqual(len(lines), 1 + 2 + 1 + 1)  # header, 2 cases, totals, paths
        self.assertTrue(lines[1].startswith("pass      verification.a"))
        self.assertIn("m19 0.019 <= 0.02", lines[1])
        self.assertTrue(lines[2].startswith("recorded  verification.b"))
        self.assertIn("21 records", lines[3])
        self.assertEqual(lines[4], "every record: " + os.path.join(self.dir, "summary.md")
                         + ", " + os.path.join(self.dir, "summary.csv"))
        # The files still hold every record.
        self.assertEqual(len(pd.read_csv(os.path.join(self.dir, "summary.csv"))), 21)

    def test_failures_first_and_exit_1(self):
        self.write(record(case="a"), record(case="b", value=0.5, message="far off"))
        rc, out, _ = self.run_main("--cases", "--expect", "a", "b", "gone")
        self.assertEqual(rc, 1)
        lines = out.splitlines()
        self.assertEqual(lines[:6], ["Failures:", "verification.b",
                                     "  FAIL pressure_L2_rel 0.5 <= 0.02 [H/dx=25]: far off",
                                     "gone", "  MISSING: expected case has no records", ""])
        self.assertTrue(lines[-1].endswith("-> FAIL"))

    def test_malformed_records_still_exit_2(self):
        self.write(raw_lines=["{not json"])
        self.assertEqual(self.run_main("--cases")[0], 2)


if __name__ == "__main__":
    unittest.main()

"""The report CLI end to end on synthetic records: reading several files, the folder name,
every section, failed / diverged / missing shown, the Markdown and CSV of every table."""
import contextlib
import io
import json
import os
import re
import sys
import tempfile
import unittest

import pandas as pd

TESTS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(TESTS))
sys.path.insert(0, TESTS)
import report  # noqa: E402
import synthetic  # noqa: E402


def read(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


class Base(unittest.TestCase):
    def assertHas(self, page, text):
        """assertIn without printing a whole page on failure."""
        if text not in page:
            self.fail(f"{text!r} not in the page")

    def assertHasNot(self, page, text):
        if text in page:
            self.fail(f"{text!r} unexpectedly in the page")

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.dir = self._tmp.name
        self.out = os.path.join(self.dir, "out")

    def tearDown(self):
        self._tmp.cleanup()

    def jsonl(self, name, records, raw_lines=()):
        path = os.path.join(self.dir, name)
        with open(path, "w", encoding="utf-8") as f:
            for r in records:
                f.write(json.dumps(r) + "\n")
            for line in raw_lines:
                f.write(line + "\n")
        return path

    def run_report(self, *args):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            rc = report.main([*args])
        return rc, out.getvalue(), err.getvalue()


class Reader(Base):
    def test_several_files_newest_wins_across_files(self):
        old = synthetic.record("c", "H/dx=25", "e_L2", 0.5, 0.1, time="2026-12-14T00:00:00Z")
        new = synthetic.record("c", "H/dx=25", "e_L2", 0.05, 0.1, time="2026-12-15T00:00:00Z")
        a, b = self.jsonl("a.jsonl", [new]), self.jsonl("b.jsonl", [old])
        records, texts, problems = report.read_inputs([a, b], keep_going=False)
        self.assertEqual(len(records), 2)
        self.assertEqual(problems, [])
        rc, out, _ = self.run_report(a, b, "--out", self.out)
        self.assertEqual(rc, 0)                    # the newer, passing record wins
        folder = os.path.dirname(out.strip())
        with open(os.path.join(folder, "metrics.jsonl"), encoding="utf-8") as f:
            self.assertEqual(len(f.read().splitlines()), 2)   # a copy of both files

    def test_malformed_line_exits_2_naming_file_and_line(self):
        path = self.jsonl("m.jsonl", [synthetic.record("c", "v", "e", 1.0)],
                          raw_lines=["{not json"])
        rc, out, err = self.run_report(path, "--out", self.out)
        self.assertEqual(rc, 2)
        self.assertIn("m.jsonl:2", err)
        self.assertFalse(os.path.exists(self.out))

    def test_keep_going_lists_a_malformed_file_and_reads_the_others(self):
        good = self.jsonl("good.jsonl", [synthetic.record("c", "H/dx=25", "e_L2", 0.05, 0.1)])
        bad = self.jsonl("bad.jsonl", [], raw_lines=['{"suite": "verification"}'])
        records, texts, problems = report.read_inputs([bad, good], keep_going=True)
        self.assertEqual(len(records), 1)
        self.assertEqual(len(problems), 1)
        self.assertIn("bad.jsonl:1: missing key(s)", problems[0])
        rc, out, _ = self.run_report(bad, good, "--out", self.out, "--keep-going")
        self.assertEqual(rc, 1)
        self.assertHas(read(out.strip()), "bad.jsonl:1: missing key(s)")

    def test_missing_file_exits_2_unless_keep_going(self):
        missing = os.path.join(self.dir, "nope.jsonl")
        rc, _, err = self.run_report(missing, "--out", self.out)
        self.assertEqual(rc, 2)
        self.assertIn("nope.jsonl", err)
        rc, out, _ = self.run_report(missing, "--out", self.out, "--keep-going",
                                     "--expect", "hydrostatic_2d")
        self.assertEqual(rc, 1)
        page = read(out.strip())
        self.assertHas(page, "cannot read records file")
        self.assertHas(page, "MISSING")


class Smoke(Base):
    def build(self, *extra):
        path = self.jsonl("metrics.jsonl", synthetic.all_records())
        rc, out, err = self.run_report(path, "--out", self.out, "--tier", "quick", "nightly",
                                       *extra, "--expect", "manufactured_2d",
                                       "porous_dam_break")
        self.assertEqual(err, "")
        index = out.strip().splitlines()[-1]
        self.folder = os.path.dirname(index)
        return rc, read(index)

    def test_full_report(self):
        rc, page = self.build()
        self.assertEqual(rc, 1)
        self.assertEqual(os.path.basename(self.folder), "2026-12-15_85e9613abc12")
        # Sections, with anchors, and the verdict at the top.
        for anchor in ("verdict", "failures", "overview", "accuracy", "convergence", "cost",
                       "stability", "gauges", "piping"):
            self.assertHas(page, f'id="{anchor}"')
        self.assertLess(page.index('id="verdict"'), page.index('id="overview"'))
        # Accuracy versus cost leads after the overview; its per-metric charts are folded.
        self.assertLess(page.index('id="overview"'), page.index('id="cost"'))
        self.assertLess(page.index('id="cost"'), page.index('id="accuracy"'))
        self.assertHas(page, 'class="reading">At equal error (pressure_L2_rel')
        self.assertHas(page, '<details id="cost-verification-manufactured-2d">')
        self.assertHas(page, "FAILED")
        # Failed, diverged and missing are shown with their messages.
        self.assertHas(page, "scene error: geometry.tank.width must be &gt; 0")
        self.assertHas(page, "non-finite velocity at step 812")
        self.assertHas(page, "porous_dam_break")
        self.assertHas(page, 'class="badge missing">MISSING')
        self.assertHas(page, 'class="badge diverged">diverged')
        self.assertHas(page, "2 failed runs")
        self.assertHas(page, f"<code>reports/report.py {self.dir}/metrics.jsonl --out")
        self.assertHas(page, "1 diverged run")
        # Front page facts.
        for fact in ("Commit", "85e9613abc12", "Machine", "Threads", "Wall time",
                     "quick, nightly"):
            self.assertHas(page, fact)
        # Convergence, GCI and the case's own order.
        self.assertHas(page, "Grid Convergence Index")
        self.assertHas(page, "observed_order_pressure_L2")
        self.assertHas(page, "H/dx = 200, 100, 50")
        # Stability rules under the map, gauge table.
        self.assertHas(page, "stable: all checks pass")
        self.assertHas(page, "no result")
        self.assertHas(page, "in band")
        # Charts embedded: self-contained.
        self.assertGreaterEqual(page.count("data:image/png;base64,"), 6)
        self.assertHasNot(page, 'src="charts/')

    def test_every_table_has_markdown_and_csv(self):
        self.build()
        tables = os.path.join(self.folder, "tables")
        names = {os.path.splitext(f)[0] for f in os.listdir(tables)}
        for n in names:
            self.assertTrue(os.path.isfile(os.path.join(tables, n + ".md")), n)
            self.assertTrue(os.path.isfile(os.path.join(tables, n + ".csv")), n)
        page = read(os.path.join(self.folder, "index.html"))
        on_page = set(re.findall(r'id="t-([^"]+)"', page))
        self.assertTrue(on_page <= names)
        for expected in ("failures", "cases", "accuracy_all",
                         "accuracy_verification_manufactured-2d",
                         "gci_verification_manufactured-2d_ppe-cholmod-alpha-0-010",
                         "convergence_verification_manufactured-2d_ppe-cholmod-alpha-0-010",
                         "gauges_kasama-gauges_head",
                         "piping_caisson-piping_dh-0-145-dx-0-01"):
            self.assertIn(expected, names)
        gci = pd.read_csv(os.path.join(
            tables, "gci_verification_manufactured-2d_ppe-cholmod-alpha-0-010.csv"))
        self.assertAlmostEqual(gci.loc[0, "p"], 2.0, places=9)    # full precision
        acc = pd.read_csv(os.path.join(tables, "accuracy_all.csv"))
        self.assertIn("MISSING", set(acc["verdict"]))
        self.assertTrue(os.path.isfile(os.path.join(self.folder, "report.md")))
        self.assertTrue(os.listdir(os.path.join(self.folder, "charts")))

    def test_problem_listed_at_top(self):
        rc, page = self.build("--problem", "build failed (ci/build exit 2)")
        self.assertEqual(rc, 1)
        top = page[:page.index('id="overview"')]
        self.assertHas(top, "build failed (ci/build exit 2)")

    def test_all_pass_and_no_optional_sections(self):
        path = self.jsonl("ok.jsonl", synthetic.manufactured()[:8])
        rc, out, _ = self.run_report(path, "--out", self.out, "--title", "Nightly <x>")
        self.assertEqual(rc, 0)
        page = read(out.strip())
        self.assertHas(page, "PASSED")
        self.assertHas(page, "Nightly &lt;x&gt;")
        self.assertHasNot(page, 'id="stability"')
        self.assertHasNot(page, 'id="gauges"')
        self.assertHasNot(page, 'id="piping"')
        self.assertHasNot(page, 'id="failures"')

    def test_commit_falls_back_to_git(self):
        recs = [synthetic.record("c", "H/dx=25", "e_L2", 0.05, 0.1, git="unknown")]
        path = self.jsonl("u.jsonl", recs)
        commit, note = report.commit_of(pd.DataFrame(recs))
        self.assertIn("the records name no commit", note)
        if "git rev-parse failed" not in note:        # inside a git checkout
            self.assertRegex(commit, r"^[0-9a-f]{12}$")
        rc, out, _ = self.run_report(path, "--out", self.out, "--name", "custom")
        self.assertEqual(os.path.basename(os.path.dirname(out.strip())), "custom")

    def test_rerun_replaces_old_tables(self):
        self.build()
        stale = os.path.join(self.folder, "tables", "stale.csv")
        open(stale, "w").close()
        self.build()
        self.assertFalse(os.path.exists(stale))


if __name__ == "__main__":
    unittest.main()

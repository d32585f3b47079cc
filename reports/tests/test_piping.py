"""Piping maps (reports/piping.py, piping_section.py, charts.piping_map) on synthetic
records with a known answer: 20 markers on a 5 x 4 grid, 5 movable with known onset times,
6 in the reference zone, 4 of them in both."""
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
import charts  # noqa: E402
import gauges  # noqa: E402
import piping  # noqa: E402
import piping_section  # noqa: E402
import report  # noqa: E402
import synthetic  # noqa: E402
from tables import Table  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"
CASE, VARIANT = "caisson_breakwater", "dh=0.145,dx=0.01"
ONSET = {"M3": 4.0, "M4": 2.5, "M8": 1.5, "M9": 3.0, "M15": 6.0}     # movable, s
REFERENCE = {"M3", "M4", "M8", "M9", "M10", "M14"}                   # predicted |i| > i_c


def position(name):
    """M1..M20 row by row on x = 0..4 m, z = 0..3 m."""
    n = int(name[1:]) - 1
    return float(n % 5), float(n // 5)


def records(variant=VARIANT, onset=ONSET, reference=REFERENCE, area=None, **kw):
    out = []
    for n in range(1, 21):
        name = f"M{n}"
        x, z = position(name)
        msg = f"x={x},z={z},i_max={1.5 if name in onset else 0.5}"
        if area:
            msg += f",area={area(name)}"
        out.append(synthetic.record(CASE, variant, f"piping_onset:{name}", onset.get(name),
                                    suite="validation", message=msg, **kw))
    if reference is not None:
        for n in range(1, 21):
            name = f"M{n}"
            x, z = position(name)
            out.append(synthetic.record(CASE, "reference", f"reference_piping:{name}",
                                        1.0 if name in reference else 0.0,
                                        suite="validation", message=f"x={x},z={z}"))
    return out


def one_map(recs):
    (m,) = piping.piping_maps(pd.DataFrame(recs))
    return m


class Parsing(unittest.TestCase):
    def test_markers_positions_onsets_and_reference(self):
        m = one_map(records())
        self.assertEqual((m.suite, m.case, m.variant), ("validation", CASE, VARIANT))
        self.assertEqual(list(m.markers), [f"M{n}" for n in range(1, 21)])   # as written
        self.assertEqual((m.markers["M8"].x, m.markers["M8"].z), (2.0, 1.0))
        self.assertEqual(m.markers["M8"].onset, 1.5)
        self.assertTrue(m.markers["M8"].movable)
        self.assertIsNone(m.markers["M1"].onset)                 # null value: never movable
        self.assertFalse(m.markers["M1"].movable)
        self.assertEqual(m.markers["M8"].i_max, 1.5)
        self.assertEqual(m.ref_variant, "reference")
        self.assertEqual({n for n, v in m.reference.items() if v}, REFERENCE)
        self.assertIs(m.reference["M1"], False)
        self.assertEqual(m.ref_xz["M14"], (3.0, 2.0))

    def test_newest_reference_wins_and_bad_values_are_unknown(self):
        old = records(reference={"M1"})
        for r in old:
            r["time"] = "2026-12-14T00:00:00Z"
        new = [r for r in records() if r["metric"].startswith("reference_")]
        new[1]["value"] = 0.5                                   # neither 0 nor 1
        m = one_map(old + new)
        self.assertIs(m.reference["M1"], False)
        self.assertIsNone(m.reference["M2"])
        self.assertTrue(m.reference["M3"])

    def test_a_criterion_maps_reference_is_the_one_under_that_criterion(self):
        # The same run read under "upward": its reference is the upward one, the plain map's
        # the plain reference.
        recs = records() + records(variant=VARIANT + ",criterion=upward", onset={"M4": 2.5},
                                   reference=None)
        for n in range(1, 21):
            x, z = position(f"M{n}")
            recs.append(synthetic.record(CASE, "reference,criterion=upward",
                                         f"reference_piping:M{n}", 1.0 if n == 4 else 0.0,
                                         suite="validation", message=f"x={x},z={z}"))
        plain, upward = piping.piping_maps(pd.DataFrame(recs))
        self.assertEqual(upward.variant, VARIANT + ",criterion=upward")
        self.assertEqual({n for n, v in upward.reference.items() if v}, {"M4"})
        self.assertEqual({n for n, v in plain.reference.items() if v}, REFERENCE)
        self.assertEqual(piping.summary(upward).both, 1)

    def test_piping_records_are_no_gauges(self):
        self.assertEqual(gauges.gauge_sets(pd.DataFrame(records())), [])

    def test_no_piping_records_no_map_no_section(self):
        df = pd.DataFrame(synthetic.gauges())
        self.assertEqual(piping.piping_maps(df), [])
        self.assertIsNone(piping_section.section(df))
        self.assertEqual(piping.piping_maps(df.iloc[0:0]), [])


class Counts(unittest.TestCase):
    def test_known_answer(self):
        s = piping.summary(one_map(records()))
        self.assertEqual((s.markers, s.no_result, s.movable), (20, 0, 5))
        self.assertAlmostEqual(s.area_fraction, 0.25)
        self.assertFalse(s.by_area)
        self.assertEqual((s.earliest.name, s.earliest.onset), ("M8", 1.5))
        self.assertEqual((s.earliest.x, s.earliest.z), (2.0, 1.0))
        self.assertEqual((s.both, s.only_sim, s.only_ref, s.ref_zone), (4, 1, 2, 6))
        self.assertEqual(s.i_max, 1.5)
        self.assertEqual((s.ref_missing, s.unplaced), ([], []))

    def test_area_fraction_by_marker_area(self):
        # The bottom row (z = 0) stands for twice the area: 20 * 1 + 5 * 1 = 25 m² in all;
        # movable: M3, M4 (bottom row, 2 m² each) + M8, M9, M15 (1 m² each) = 7 m².
        s = piping.summary(one_map(records(area=lambda n: 2.0 if int(n[1:]) <= 5 else 1.0)))
        self.assertTrue(s.by_area)
        self.assertAlmostEqual(s.area_fraction, 7 / 25)

    def test_without_reference(self):
        s = piping.summary(one_map(records(reference=None)))
        self.assertIsNone(s.both)
        self.assertEqual(s.movable, 5)

    def test_run_not_ok_has_no_result(self):
        recs = records()
        for r in recs[:4]:        # M1..M4 of the simulation
            r.update(status="diverged", value=None, message="non-finite pressure at t = 7 s")
        m = one_map(recs)
        s = piping.summary(m)
        self.assertEqual((s.markers, s.no_result, s.movable), (16, 4, 3))  # M3, M4 lost
        self.assertEqual((s.both, s.only_sim, s.only_ref), (2, 1, 2))
        self.assertEqual(m.notes, ["diverged — non-finite pressure at t = 7 s"])
        self.assertTrue(charts.piping_map(m, s).startswith(PNG))

    def test_reference_marker_missing_from_variant(self):
        recs = [r for r in records() if r["metric"] != "piping_onset:M10"]
        s = piping.summary(one_map(recs))
        self.assertEqual(s.markers, 19)
        self.assertEqual(s.ref_missing, ["M10"])
        self.assertEqual((s.both, s.only_sim, s.only_ref), (4, 1, 1))

    def test_table_row(self):
        m = one_map(records())
        t = piping_section._table(m, piping.summary(m))
        self.assertIsInstance(t, Table)
        row = t.frame.iloc[0]
        self.assertEqual((row["markers"], row["movable"], row["movable area"]),
                         ("20", "5", "25 %"))
        self.assertEqual((row["earliest onset [s]"], row["at"]),
                         ("1.5", "M8 (x = 2, z = 1 m)"))
        self.assertEqual((row["movable in both"], row["only SPH"], row["only reference"]),
                         ("4", "1", "2"))
        raw = t.raw.iloc[0]
        self.assertEqual((raw["earliest_marker"], raw["earliest_x"], raw["earliest_z"]),
                         ("M8", 2.0, 1.0))
        self.assertAlmostEqual(raw["area_fraction"], 0.25)


class Chart(unittest.TestCase):
    def png(self, recs):
        m = one_map(recs)
        return charts.piping_map(m, piping.summary(m))

    def test_cases_that_draw(self):
        for recs in (records(), records(onset={}), records(reference=None),
                     records(onset={"M1": 3.0}), records(onset={f"M{n}": float(n)
                                                                for n in range(1, 21)})):
            self.assertTrue(self.png(recs).startswith(PNG))

    def test_one_marker_and_no_positions(self):
        one = [synthetic.record(CASE, VARIANT, "piping_onset:A", 2.0, message="x=1,z=0.5")]
        self.assertTrue(self.png(one).startswith(PNG))
        bare = [synthetic.record(CASE, VARIANT, f"piping_onset:{n}", None) for n in "AB"]
        m = one_map(bare)
        self.assertEqual(piping.summary(m).unplaced, ["A", "B"])
        self.assertTrue(charts.piping_map(m, piping.summary(m)).startswith(PNG))

    def test_many_markers(self):
        recs = [synthetic.record(CASE, VARIANT, f"piping_onset:M{i}_{j}",
                                 float(i + j) if i + j < 12 else None,
                                 message=f"x={0.1 * i},z={0.05 * j}")
                for i in range(100) for j in range(20)]
        self.assertTrue(self.png(recs).startswith(PNG))


class Report(unittest.TestCase):
    def test_section_in_page_nav_image_and_files(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "metrics.jsonl")
            with open(path, "w", encoding="utf-8") as f:
                for r in records() + records(variant="dh=0.145,dx=0.02", onset={"M8": 2.0}):
                    f.write(json.dumps(r) + "\n")
            out = io.StringIO()
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
                rc = report.main([path, "--out", os.path.join(d, "out")])
            self.assertEqual(rc, 0)
            index = out.getvalue().strip()
            with open(index, encoding="utf-8") as f:
                page = f.read()
            folder = os.path.dirname(index)
            self.assertIn('<section id="piping"><h2>Piping map</h2>', page)
            self.assertIn('<a href="#piping">Piping map</a>', page.split("<main>")[0])
            self.assertNotIn('id="gauges"', page)        # reference_piping is no gauge
            piping_html = page[page.index('id="piping"'):]
            self.assertEqual(len(re.findall(r'<img src="data:image/png;base64,',
                                            piping_html.split("</section>")[0])), 2)
            self.assertIn('<h3 id="piping-validation-caisson-breakwater">', page)
            name = "piping_caisson-breakwater_dh-0-145-dx-0-01"
            self.assertTrue(os.path.isfile(os.path.join(folder, "charts", name + ".png")))
            csv = pd.read_csv(os.path.join(folder, "tables", name + ".csv"))
            self.assertEqual(
                tuple(csv.loc[0, ["markers", "movable", "both", "only_sim", "only_reference"]]),
                (20, 5, 4, 1, 2))
            with open(os.path.join(folder, "tables", name + ".md"), encoding="utf-8") as f:
                self.assertIn("| 20 | 5 | 25 % | 1.5 | M8 (x = 2, z = 1 m) |", f.read())
            coarse = pd.read_csv(os.path.join(
                folder, "tables", "piping_caisson-breakwater_dh-0-145-dx-0-02.csv"))
            self.assertEqual(tuple(coarse.loc[0, ["movable", "both", "only_reference"]]),
                             (1, 1, 5))


if __name__ == "__main__":
    unittest.main()

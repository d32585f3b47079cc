"""Resolution series, cost points, stability maps, gauges and the machine facts on
synthetic records."""
import math
import os
import sys
import unittest

import pandas as pd

TESTS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(TESTS))
sys.path.insert(0, TESTS)
import charts  # noqa: E402
import gauges  # noqa: E402
import machine  # noqa: E402
import stability  # noqa: E402
import synthetic  # noqa: E402
from metric_records import sweep_cases, verdict  # noqa: E402
from series import cost_points, resolution_series, run_rows  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"


def frame(records):
    return pd.DataFrame(records)


class ResolutionSeries(unittest.TestCase):
    def setUp(self):
        self.series = resolution_series(frame(synthetic.manufactured()))

    def get(self, group, metric):
        return next(s for s in self.series if s.group == group and s.metric == metric)

    def test_groups_metrics_and_exact_orders(self):
        keys = {(s.group, s.metric) for s in self.series}
        self.assertEqual(keys, {(g, m) for g in ("ppe=cholmod,alpha=0.010",
                                                 "ppe=cg_jacobi,alpha=0.010")
                                for m in ("pressure_L2_rel", "velocity_Linf")})
        s = self.get("ppe=cholmod,alpha=0.010", "pressure_L2_rel")
        self.assertEqual(list(s.points["resolution"]),
                         ["H/dx=25", "H/dx=50", "H/dx=100", "H/dx=200"])   # coarse to fine
        self.assertEqual(s.spacing, "dx")
        self.assertTrue(math.isnan(s.points["order"][0]))
        self.assertTrue(all(abs(p - 2) < 1e-9 for p in s.points["order"][1:]))
        self.assertAlmostEqual(s.fitted_order, 2.0, places=9)
        self.assertAlmostEqual(s.gci.p, 2.0, places=9)
        self.assertEqual(s.gci.h, (0.005, 0.01, 0.02))                  # the three finest
        self.assertTrue(s.in_range)

    def test_diverged_run_is_excluded_and_named(self):
        s = self.get("ppe=cg_jacobi,alpha=0.010", "pressure_L2_rel")
        self.assertEqual(len(s.points), 3)
        self.assertEqual(s.excluded, [("H/dx=200", "diverged",
                                       "non-finite velocity at step 812 (t = 0.41 s)")])
        self.assertAlmostEqual(s.fitted_order, 1.0, places=9)

    def test_order_records_and_other_metrics_are_not_series(self):
        recs = synthetic.manufactured() + [synthetic.record(
            "manufactured_2d", f"ppe=cholmod,H/dx={n}", "particle_steps_per_s", 1e5)
            for n in (25, 50)]
        metrics = {s.metric for s in resolution_series(frame(recs))}
        self.assertEqual(metrics, {"pressure_L2_rel", "velocity_Linf"})

    def test_spacing_from_key_when_dx_missing(self):
        recs = [synthetic.record("c", f"nx={n}", "e_L2", 1.0 / n ** 2, dx=0.0)
                for n in (16, 32, 64)]
        (s,) = resolution_series(frame(recs))
        self.assertEqual(s.spacing, "relative")
        self.assertAlmostEqual(s.fitted_order, 2.0, places=9)

    def test_single_resolution_gives_no_series(self):
        recs = [synthetic.record("c", "ppe=a,H/dx=25", "e_L2", 0.1)]
        self.assertEqual(resolution_series(frame(recs)), [])

    def test_run_rows_marks_derived_records(self):
        runs = run_rows(frame(synthetic.manufactured()))
        derived = runs[runs["derived"]]
        self.assertEqual(list(derived["variant"]), ["ppe=cholmod,order"])
        self.assertEqual(runs.loc[~runs["derived"], "status"].value_counts()["diverged"], 1)


class Cost(unittest.TestCase):
    def test_points_per_case_metric_and_group(self):
        pts = cost_points(frame(synthetic.manufactured()))
        groups = pts[("verification", "manufactured_2d", "pressure_L2_rel")]
        self.assertEqual(len(groups["ppe=cholmod,alpha=0.010"]), 4)
        self.assertEqual(len(groups["ppe=cg_jacobi,alpha=0.010"]), 3)   # diverged left out
        png = charts.accuracy_vs_cost("manufactured_2d", "pressure_L2_rel", groups)
        self.assertTrue(png.startswith(PNG))

    def test_needs_two_points(self):
        recs = [synthetic.record("c", "H/dx=25", "e_L2", 0.1)]
        self.assertEqual(cost_points(frame(recs)), {})


class Stability(unittest.TestCase):
    def test_map_from_sweep(self):
        (m,) = stability.stability_maps(frame(synthetic.stability_sweep()))
        self.assertEqual((m.x_key, m.y_key), ("alpha", "cfl"))
        self.assertEqual(m.x_values, ["0.000", "0.005", "0.010", "0.020"])
        self.assertEqual(m.y_values, ["0.1", "0.2", "0.4", "0.8"])
        self.assertEqual(m.fixed, "ppe=cg_jacobi")
        self.assertEqual(m.cells[("0.010", "0.1")][0], 0)
        self.assertEqual(m.cells[("0.000", "0.2")][0], 1)
        self.assertEqual(m.cells[("0.000", "0.4")][0], 2)
        self.assertIsNone(m.cells[("0.005", "0.8")][0])              # failed: no result
        self.assertEqual(m.rules[0], ["stable: all checks pass"])
        self.assertIn("unstable: |u|max > 10 sqrt(gH)", m.rules[2])
        self.assertTrue(charts.stability_map(m).startswith(PNG))

    def test_classify(self):
        base = {"status": "ok", "value": 1.0, "message": "degraded: noise"}
        self.assertEqual(stability.classify(base), (1, "degraded: noise"))
        self.assertEqual(stability.classify({**base, "status": "diverged", "value": None,
                                             "message": "blow-up"}), (2, "blow-up"))
        self.assertEqual(stability.classify({**base, "status": "failed", "value": None,
                                             "message": "oom"})[0], None)
        self.assertEqual(stability.classify({**base, "value": 7.0})[0], None)

    def test_third_varying_key_splits_maps_and_one_key_gives_strip(self):
        recs = [synthetic.record("s", f"kernel={k},alpha={a},dt={d}", "stability_class", 0.0)
                for k in ("wendland", "cubic") for a in ("0.1", "0.2") for d in ("1e-3",
                                                                              "2e-3")]
        maps = stability.stability_maps(frame(recs))
        self.assertEqual(len(maps), 2)
        self.assertEqual({(m.x_key, m.y_key) for m in maps}, {("kernel", "alpha")})
        self.assertEqual({m.fixed for m in maps}, {"dt=1e-3", "dt=2e-3"})
        self.assertEqual(maps[0].x_values, ["cubic", "wendland"])
        strip = stability.stability_maps(frame([synthetic.record(
            "s", f"cfl={c}", "stability_class", 0.0) for c in ("0.1", "0.2")]))
        self.assertEqual((strip[0].x_key, strip[0].y_key, strip[0].y_values),
                         ("cfl", "", [""]))
        self.assertTrue(charts.stability_map(strip[0]).startswith(PNG))

    def test_sweep_findings_are_mapped_and_expectations_judged(self):
        recs = [synthetic.record("s", "alpha=1", "stability_class", 2.0),
                synthetic.record("s", "alpha=1", "noise_rel", None, 0.01, status="diverged"),
                synthetic.record("s", "alpha=0", "noise_rel", 0.5, 0.01),
                synthetic.record("s", "alpha=0.5", "noise_rel", 0.005, 0.01),
                synthetic.record("s", "alpha=1", "stability_expectation", 0.0, 1.0, ">="),
                synthetic.record("t", "H/dx=25", "noise_rel", 0.5, 0.01)]
        df = frame(recs)
        sweeps = sweep_cases(df)
        self.assertEqual(sweeps, {("verification", "s")})
        self.assertEqual([verdict(r, sweeps) for _, r in df.iterrows()],
                         ["recorded", "mapped", "mapped", "pass", "FAIL", "FAIL"])
        self.assertEqual(cost_points(df), {})  # two ok points, but a sweep's: none

    def test_no_sweep_records_no_map(self):
        self.assertEqual(stability.stability_maps(frame(synthetic.manufactured())), [])


class Gauges(unittest.TestCase):
    def test_gauge_set(self):
        (g,) = gauges.gauge_sets(frame(synthetic.gauges()))
        self.assertEqual((g.case, g.quantity, g.unit), ("kasama_gauges", "head", "m"))
        self.assertEqual(g.gauges, ["G1", "G2", "G3", "G4"])
        self.assertTrue(g.has_profile())
        self.assertEqual(g.x["G3"], 1.6)
        self.assertEqual(g.ref["G2"], 0.105)
        self.assertEqual(g.gci["G2"], 0.05)
        self.assertAlmostEqual(g.sim["ppe=cholmod,H/dx=50"]["G1"], 0.12 * 1.08)
        self.assertTrue(charts.gauge_plot(g).startswith(PNG))

    def test_profiles_per_time_are_sets_of_their_own(self):
        # The porous dam break's records: one free-surface profile per measured time, the
        # time in the quantity (gauge_eta_t0.35:P0), x in the message, a diverged variant.
        recs = []
        for t in ("0.35", "1.95"):
            for k, (x, ref) in enumerate([(0.0, 0.27), (0.45, 0.15), (0.8, 0.03)]):
                recs.append(synthetic.record("dam", "measured", f"reference_eta_t{t}:P{k}", ref,
                                             message=f"x={x} unit=m", suite="validation"))
                recs.append(synthetic.record("dam", "drag=irmay,dx=0.005",
                                             f"gauge_eta_t{t}:P{k}", ref + 0.01,
                                             message=f"x={x} unit=m", suite="validation"))
                recs.append(synthetic.record("dam", "drag=ergun,dx=0.005",
                                             f"gauge_eta_t{t}:P{k}", None, status="diverged",
                                             message=f"x={x} unit=m blow-up",
                                             suite="validation"))
        sets = gauges.gauge_sets(frame(recs))
        self.assertEqual([g.quantity for g in sets], ["eta_t0.35", "eta_t1.95"])
        for g in sets:
            self.assertEqual(g.unit, "m")
            self.assertTrue(g.has_profile())
            self.assertEqual(g.gauges, ["P0", "P1", "P2"])
            self.assertEqual(g.ref["P1"], 0.15)
            self.assertAlmostEqual(g.sim["drag=irmay,dx=0.005"]["P1"], 0.16)
            self.assertIsNone(g.sim["drag=ergun,dx=0.005"]["P1"])
            self.assertEqual(g.status["drag=ergun,dx=0.005"][0], "diverged")
            self.assertNotIn("measured", g.sim)
            self.assertTrue(charts.gauge_plot(g).startswith(PNG))

    def test_within_band(self):
        self.assertTrue(gauges.within_band(1.04, 1.0, 0.05))
        self.assertFalse(gauges.within_band(1.06, 1.0, 0.05))
        self.assertIsNone(gauges.within_band(1.0, 1.0, None))

    def test_failed_gauge_run_and_order_without_x(self):
        recs = [synthetic.record("v", "a", "gauge_p:P2", 3.0, suite="validation"),
                synthetic.record("v", "a", "gauge_p:P1", 2.0, suite="validation"),
                synthetic.record("v", "b", "gauge_p:P1", None, status="failed",
                                 message="crash", suite="validation")]
        (g,) = gauges.gauge_sets(frame(recs))
        self.assertEqual(g.gauges, ["P2", "P1"])          # first appearance
        self.assertFalse(g.has_profile())
        self.assertEqual(g.unit, "Pa")
        self.assertIsNone(g.sim["b"]["P1"])
        self.assertEqual(g.status["b"], ("failed", "crash"))
        self.assertTrue(charts.gauge_plot(g).startswith(PNG))


class Machine(unittest.TestCase):
    def test_facts(self):
        m = machine.machine_info()
        self.assertTrue(m["hostname"])
        self.assertTrue(m["cpu"])
        self.assertGreaterEqual(m["logical_cpus"], 1)


if __name__ == "__main__":
    unittest.main()

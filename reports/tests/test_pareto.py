"""Accuracy versus cost on small synthetic frames: the Pareto front, the cost to reach an
error, the comparison at equal error and its reading (pareto.py, cost_reading.py), the
headline metric of a case family and the peer runs (families.py), and the section
(cost_section.py: the family charts first, the per-metric charts folded, a gauge set as one
chart)."""
import os
import sys
import unittest

import pandas as pd

TESTS = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(TESTS))
sys.path.insert(0, TESTS)
import charts  # noqa: E402
import cost_reading  # noqa: E402
import cost_section  # noqa: E402
import families  # noqa: E402
import metric_kinds  # noqa: E402
import pareto  # noqa: E402
import synthetic  # noqa: E402
from html_report import Html, Image  # noqa: E402
from metric_records import latest  # noqa: E402


def pts(rows):
    """rows: (group, cost, error)."""
    return pd.DataFrame([{"group": g, "resolution": "", "cost": c, "error": e,
                          "source": "suite"} for g, c, e in rows])


def family(rows, metric="e_rel"):
    p = pts(rows)
    groups = list(dict.fromkeys(p["group"]))
    return families.Family("verification", "c", metric, True, p, {g: g for g in groups})


class Front(unittest.TestCase):
    def test_dominated_runs_are_off_and_equal_runs_both_on(self):
        p = pts([("a", 1.0, 0.1), ("a", 2.0, 0.05), ("b", 3.0, 0.2), ("b", 2.0, 0.05),
                 ("c", 0.5, 1.0), ("c", 2.0, 0.08)])
        self.assertEqual(list(pareto.front(p)), [True, True, False, True, True, False])

    def test_index_is_kept(self):
        p = pts([("a", 1.0, 0.1), ("b", 2.0, 0.2)]).set_axis([7, 9])
        self.assertEqual(list(pareto.front(p).index), [7, 9])


class Reach(unittest.TestCase):
    # error = 1e-2 cost^(-2/3): 1 s -> 1e-2, 8 s -> 2.5e-3
    group = pts([("a", 1.0, 1e-2), ("a", 8.0, 2.5e-3), ("a", 9.0, 5e-3)])

    def test_interpolated_log_log_between_front_runs(self):
        r = pareto.cost_to_reach(self.group, 5e-3)
        self.assertEqual(r.how, "interpolated")
        self.assertAlmostEqual(r.cost, 2.0 ** 1.5, places=12)   # the dominated 9 s run ignored

    def test_a_run_at_the_error_the_cheapest_below_it_and_out_of_reach(self):
        self.assertEqual(pareto.cost_to_reach(self.group, 2.5e-3), pareto.Reach(8.0, "run"))
        self.assertEqual(pareto.cost_to_reach(self.group, 1e-2), pareto.Reach(1.0, "run"))
        self.assertEqual(pareto.cost_to_reach(self.group, 2e-2), pareto.Reach(1.0, "at most"))
        self.assertIsNone(pareto.cost_to_reach(self.group, 1e-3))


class Compare(unittest.TestCase):
    def test_four_times_cheaper_at_equal_error(self):
        # a: error = 1/cost; b the same errors at four times the cost.
        rows = [("a", c, 1 / c) for c in (1.0, 10.0, 100.0)] + \
               [("b", 4 * c, 1 / c) for c in (1.0, 10.0, 100.0)]
        cmp = pareto.compare(pts(rows))
        self.assertAlmostEqual(cmp.error, 0.01)
        self.assertEqual([g for g, _ in cmp.reaching], ["a", "b"])
        ratio, bound = cmp.ratio(cmp.runner_up)
        self.assertAlmostEqual(ratio, 4.0)
        self.assertEqual(bound, "=")
        text = cost_reading.reading(family(rows))
        self.assertEqual(text, "At equal error (e_rel = 0.01, the smallest that both variant "
                               "groups reach), a is 4 times cheaper than b (100 s against "
                               "400 s).")

    def test_interpolated_costs_and_the_order_of_the_groups(self):
        # b reaches 0.02 between its runs: 10 s at 0.04, 40 s at 0.01 -> 20 s.
        rows = [("b", 10.0, 0.04), ("b", 40.0, 0.01), ("a", 3.0, 0.02)]
        cmp = pareto.compare(pts(rows))
        self.assertAlmostEqual(cmp.error, 0.02)
        (g0, r0), (g1, r1) = cmp.reaching
        self.assertEqual((g0, r0), ("a", pareto.Reach(3.0, "run")))
        self.assertEqual((g1, r1.how), ("b", "interpolated"))
        self.assertAlmostEqual(r1.cost, 20.0, places=9)
        self.assertIn("a is 6.7 times cheaper than b (3 s against ≈ 20 s)",
                      cost_reading.reading(family(rows)))

    def test_a_more_accurate_cheapest_run_makes_the_factor_a_bound(self):
        # One run each: b is cheaper and less accurate; a's run is below b's error, so a
        # may reach it for less: b is at most 2 times cheaper.
        rows = [("a", 10.0, 0.01), ("b", 5.0, 0.02)]
        cmp = pareto.compare(pts(rows))
        self.assertEqual(cmp.ratio(cmp.runner_up), (2.0, "<="))
        self.assertIn("b is at most 2 times cheaper than a (5 s against ≤ 10 s)",
                      cost_reading.reading(family(rows)))
        # The other way round, the cheapest is the accurate one: at least.
        rows = [("a", 5.0, 0.01), ("b", 10.0, 0.02)]
        self.assertIn("a is at least 2 times cheaper than b (≤ 5 s against 10 s)",
                      cost_reading.reading(family(rows)))

    def test_about_the_same_and_the_dearest_of_three(self):
        rows = [("a", 1.0, 0.1), ("b", 1.05, 0.1), ("c", 30.0, 0.1), ("d", 1.0, 0.5)]
        cmp = pareto.compare(pts(rows))
        self.assertEqual(len(cmp.reaching), 3)       # d never gets to 0.1
        text = cost_reading.reading(family(rows))
        self.assertIn("the smallest that 3 of the 4 variant groups reach", text)
        self.assertIn("a costs about the same as b (1 s against 1.1 s)", text)
        self.assertIn("30 times cheaper than c, the dearest (30 s)", text)

    def test_all_groups_or_half_of_more_than_three_set_the_error_compared_at(self):
        # Four groups: the comparison is at the second best error, not the best.
        rows = [("a", 1.0, 1e-4), ("b", 1.0, 1e-3), ("c", 1.0, 1e-2), ("d", 1.0, 1e-1)]
        self.assertAlmostEqual(pareto.compare(pts(rows)).error, 1e-3)
        # Three: at the error all of them reach (the peer code beside two of seepsph's).
        cmp = pareto.compare(pts(rows[1:]))
        self.assertAlmostEqual(cmp.error, 1e-1)
        self.assertEqual(len(cmp.reaching), 3)
        self.assertIn("the smallest that all 3 variant groups reach",
                      cost_reading.reading(family(rows[1:])))

    def test_one_group_has_no_comparison(self):
        self.assertIsNone(pareto.compare(pts([("a", 1.0, 0.1), ("a", 2.0, 0.05)])))


class Scaling(unittest.TestCase):
    def test_halving_the_error_costs_four_times_for_error_over_sqrt_cost(self):
        rows = [("g", c, c ** -0.5) for c in (1.0, 4.0, 16.0)]
        s = pareto.scaling(pts(rows))
        self.assertAlmostEqual(s.exponent, 0.5)
        self.assertAlmostEqual(s.cost_to_halve, 4.0)
        self.assertEqual(cost_reading.reading(family(rows)),
                         "g: halving the error costs 4 times the wall time (error ∝ "
                         "cost^-0.5, fitted over 3 runs).")

    def test_an_error_that_grows_with_the_cost(self):
        rows = [("g", 1.0, 0.01), ("g", 10.0, 0.02)]
        self.assertIsNone(pareto.scaling(pts(rows)).cost_to_halve)
        self.assertIn("the error does not fall", cost_reading.reading(family(rows)))

    def test_one_cost_gives_no_slope(self):
        self.assertIsNone(pareto.scaling(pts([("g", 1.0, 0.1), ("g", 1.0, 0.2)])))
        self.assertEqual(cost_reading.reading(family([("g", 1.0, 0.1)])), "")

    def test_numbers(self):
        self.assertEqual([cost_reading.number(x) for x in (0.00521, 4.12, 66.2, 4279.8)],
                         ["0.0052", "4.1", "66", "4280"])


def rec(case, variant, metric, value, tolerance=None, wall_s=2.0, **kw):
    return synthetic.record(case, variant, metric, value, tolerance, wall_s=wall_s, **kw)


class Families(unittest.TestCase):
    def build(self, records, peer=None):
        return families.families(latest(pd.DataFrame(records)), peer)

    def test_headline_is_the_metric_most_groups_share_then_judged(self):
        recs = []
        for ppe, f in (("cholmod", 1.0), ("cg", 2.0)):
            for n in (25, 50):
                v = f"ppe={ppe},H/dx={n}"
                recs.append(rec("c", v, "a_rel", f / n, 0.1, wall_s=n / f))
                recs.append(rec("c", v, "flux_rel", 1e-15))            # round-off
                recs.append(rec("c", v, "head_G1_rel", f / n, 0.1))   # one gauge
                if ppe == "cholmod":
                    recs.append(rec("c", v, "b_rel", 1 / n, 0.1))      # one group only
        found, left = self.build(recs)
        self.assertEqual(len(found), 1)
        f = found[0]
        self.assertEqual((f.case, f.metric, f.judged), ("c", "a_rel", True))
        self.assertEqual(f.tied, [])
        self.assertEqual(len(f.points), 4)
        self.assertEqual(f.labels, {"ppe=cholmod": "ppe=cholmod", "ppe=cg": "ppe=cg"})
        self.assertEqual(set(f.points["resolution"]), {"H/dx=25", "H/dx=50"})

    def test_runs_that_cannot_be_drawn_and_one_run_cases(self):
        recs = [rec("c", "H/dx=25", "e_rel", 0.1), rec("c", "H/dx=50", "e_rel", None,
                                                       status="diverged"),
                rec("c", "H/dx=100", "e_rel", 0.0), rec("c", "order", "e_rel", 0.1,
                                                        wall_s=0.0),
                rec("d", "x=1", "e_rel", 0.1), rec("d", "x=2", "other", 3.0)]
        found, left = self.build(recs)
        self.assertEqual(found, [])
        self.assertEqual([(c, why) for _, c, why in left],
                         [("c", "one run (e_rel)"), ("d", "one run (e_rel)")])

    def test_a_sweep_is_not_a_family(self):
        recs = synthetic.stability_sweep() + [
            rec("stability_alpha_cfl", "ppe=cg_jacobi,alpha=0.000,cfl=0.1", "e_rel", 0.1),
            rec("stability_alpha_cfl", "ppe=cg_jacobi,alpha=0.000,cfl=0.2", "e_rel", 0.2)]
        self.assertEqual(self.build(recs), ([], []))

    def test_the_peer_runs_join_the_taylor_green_case(self):
        recs = [rec("taylor_green_2d", f"nx={n}", "velocity_l1_rel", 1 / n, wall_s=n / 10)
                for n in (25, 50)] + [rec("taylor_green_2d", "nx=25", "max_speed_error", 0.5)]
        peer = pd.DataFrame([{"code": "PySPH (ISPH)", "nx": 50, "solve_s": 20.0, "l1": 0.02},
                             {"code": "PySPH (ISPH)", "nx": 100, "solve_s": 90.0,
                              "l1": 0.011}])
        found, _ = self.build(recs, peer)
        (f,) = found
        self.assertEqual(f.metric, "velocity_l1_rel")
        self.assertEqual(list(f.points["source"]), ["suite", "suite", "peer", "peer"])
        self.assertEqual(f.labels["peer run: PySPH (ISPH)"], "peer run: PySPH (ISPH)")
        self.assertIn("(default) is", cost_reading.reading(f))
        # Without the case's records the peer runs are a family of their own.
        (alone,), _ = self.build([rec("other", "nx=1", "e_rel", 0.1)], peer)
        self.assertEqual((alone.case, len(alone.points)), ("taylor_green_2d", 2))


class Axes(unittest.TestCase):
    def test_runs_a_few_per_cent_apart_get_axes_spanning_four_times(self):
        lo, hi = charts._log_limits([11.3, 12.0], charts.MIN_SPAN)
        self.assertAlmostEqual(hi / lo, 4.0)
        self.assertTrue(lo < 11.3 and 12.0 < hi)
        lo, hi = charts._log_limits([0.01, 100.0], charts.MIN_SPAN)   # wide: a margin only
        self.assertAlmostEqual(lo, 0.01 / 10 ** 0.4)
        self.assertAlmostEqual(hi, 100.0 * 10 ** 0.4)


class GaugePattern(unittest.TestCase):
    def test_names(self):
        self.assertEqual(metric_kinds.gauge_pattern("head_G12_gci_abs"), "head_G*_gci_abs")
        self.assertEqual(metric_kinds.gauge_pattern("level_error:G3"), "level_error:G*")
        self.assertEqual(metric_kinds.gauge_in_name("head_G12_gci_abs"), "G12")
        for m in ("level_error:sea", "GG1", "head_G1x_gci", "pressure_L2_rel"):
            self.assertIsNone(metric_kinds.gauge_pattern(m), m)


class Section(unittest.TestCase):
    def test_families_first_per_metric_folded_and_a_gauge_set_in_one_chart(self):
        recs = synthetic.manufactured()
        for dh, wall in (("0.040", 3.0), ("0.145", 2.9)):
            for n in (10, 20):
                recs.append(rec("ref", f"dh={dh},grid=h/{n}", "flux_rel", 1.0 / n,
                                wall_s=wall * n / 20, suite="validation"))
            for g in range(1, 6):
                recs.append(rec("ref", f"dh={dh},gci", f"head_G{g}_gci_abs", g * 1e-6, 8e-5,
                                wall_s=wall, suite="validation"))
        s = cost_section.section(latest(pd.DataFrame(recs)))
        self.assertEqual(s.id, "cost")
        images = [p.name for p in s.parts if isinstance(p, Image)]
        self.assertEqual(images[:2], ["pareto_verification_manufactured-2d",
                                      "pareto_validation_ref"])
        gauge_charts = [n for n in images if "head-g" in n]
        self.assertEqual(gauge_charts, ["cost_validation_ref_head-g-gci-abs"])
        html = "".join(p.text for p in s.parts if isinstance(p, Html))
        self.assertIn('<details id="cost-validation-ref"><summary>ref: 2 charts', html)
        self.assertEqual(html.count("<details"), html.count("</details>"))
        self.assertIn('<p class="reading">At equal error (pressure_L2_rel', html)
        first_details = next(i for i, p in enumerate(s.parts)
                             if isinstance(p, Html) and "<details" in p.text)
        last_pareto = max(i for i, p in enumerate(s.parts)
                          if isinstance(p, Image) and p.name.startswith("pareto_"))
        self.assertLess(last_pareto, first_details)


if __name__ == "__main__":
    unittest.main()

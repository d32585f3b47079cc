"""Variant parsing and metric kinds (reports/variants.py, reports/metric_kinds.py)."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import metric_kinds  # noqa: E402
from variants import (format_variant, parse_variant, sort_key, split_resolution,  # noqa: E402
                      varying_keys)


class Parse(unittest.TestCase):
    def test_pairs_and_bare_tokens(self):
        self.assertEqual(parse_variant("ppe=cg_jacobi,alpha=0.010,H/dx=25"),
                         [("ppe", "cg_jacobi"), ("alpha", "0.010"), ("H/dx", "25")])
        self.assertEqual(parse_variant("ppe=cg_jacobi,order"),
                         [("ppe", "cg_jacobi"), ("order", None)])

    def test_blanks_spaces_and_empty(self):
        self.assertEqual(parse_variant(" a = 1 ,, b=2 "), [("a", "1"), ("b", "2")])
        self.assertEqual(parse_variant(""), [])
        self.assertEqual(parse_variant(None), [])

    def test_value_may_hold_equals(self):
        self.assertEqual(parse_variant("expr=a=b"), [("expr", "a=b")])

    def test_round_trip(self):
        text = "ppe=cholmod,order,alpha=0.1"
        self.assertEqual(format_variant(parse_variant(text)), text)


class Resolution(unittest.TestCase):
    def test_h_over_dx(self):
        r = split_resolution("ppe=cg_jacobi,alpha=0.010,H/dx=25")
        self.assertEqual(r.group, "ppe=cg_jacobi,alpha=0.010")
        self.assertEqual(r.label, "H/dx=25")
        self.assertAlmostEqual(r.h_key, 0.04)

    def test_bare_h_over_n(self):
        r = split_resolution("mode=3,H/20")
        self.assertEqual((r.group, r.label), ("mode=3", "H/20"))
        self.assertAlmostEqual(r.h_key, 1 / 20)
        self.assertEqual(split_resolution("a/H=0.1,order=3,H/14").group, "a/H=0.1,order=3")
        self.assertEqual(split_resolution("mode=3,order").group, "mode=3,order")

    def test_other_keys(self):
        self.assertAlmostEqual(split_resolution("nx=64,kernel=wendland").h_key, 1 / 64)
        self.assertEqual(split_resolution("nx=64,kernel=wendland").group, "kernel=wendland")
        self.assertAlmostEqual(split_resolution("dx=0.005").h_key, 0.005)
        self.assertEqual(split_resolution("dx=0.005").group, "")
        self.assertAlmostEqual(split_resolution("grid=64x16").h_key, (64 * 16) ** -0.5)
        self.assertAlmostEqual(split_resolution("grid=8x8x8,a=1").h_key, 1 / 8)

    def test_resolution_key_anywhere(self):
        r = split_resolution("H/dx=50,ppe=cholmod")
        self.assertEqual((r.group, r.label), ("ppe=cholmod", "H/dx=50"))

    def test_no_resolution(self):
        r = split_resolution("ppe=cholmod,order")
        self.assertEqual((r.group, r.label, r.h_key), ("ppe=cholmod,order", "", None))

    def test_unreadable_resolution_value(self):
        r = split_resolution("H/dx=fine")
        self.assertEqual(r.label, "H/dx=fine")
        self.assertIsNone(r.h_key)


class Sweeps(unittest.TestCase):
    def test_varying_keys_in_order(self):
        v = ["ppe=a,alpha=0.1,cfl=0.2", "ppe=a,alpha=0.2,cfl=0.2", "ppe=a,alpha=0.1,cfl=0.4"]
        self.assertEqual(varying_keys(v), ["alpha", "cfl"])
        self.assertEqual(varying_keys(["a=1", "a=1,b=2"]), ["b"])

    def test_sort_key_numeric_first(self):
        self.assertEqual(sorted(["0.4", "0.05", "x", "1e-3"], key=sort_key),
                         ["1e-3", "0.05", "0.4", "x"])


class Kinds(unittest.TestCase):
    def test_kinds(self):
        k = metric_kinds.kind
        self.assertEqual(k("observed_order_pressure_L2", 0.8, ">="), "order")
        self.assertEqual(k("stability_class"), "stability")
        self.assertEqual(k("gauge_head:G1"), "gauge")
        self.assertEqual(k("reference_head:G1"), "reference")
        self.assertEqual(k("reference_gci:G1"), "reference")
        self.assertEqual(k("piping_onset:M1"), "piping")
        self.assertEqual(k("reference_piping:M1"), "piping")
        self.assertEqual(k("piping_onset"), "other")            # no marker
        self.assertEqual(k("pressure_L2_rel", 0.02), "error")
        self.assertEqual(k("velocity_Linf"), "error")          # by name, no tolerance
        self.assertEqual(k("front_position_err"), "error")
        self.assertEqual(k("rms_eta_t0.35"), "error")          # a deviation from the measured
        self.assertEqual(k("terms_count"), "other")            # rms only as a word
        self.assertEqual(k("particle_steps_per_s"), "other")
        self.assertEqual(k("particle_steps_per_s", 1e5, "<="), "other")   # a cost
        self.assertEqual(k("mass_total"), "other")
        self.assertEqual(k("energy", float("nan")), "other")
        self.assertEqual(k("energy", 0.5, ">="), "other")


if __name__ == "__main__":
    unittest.main()

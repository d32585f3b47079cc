"""Order fitting and the Grid Convergence Index (reports/convergence.py)."""
import math
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import convergence  # noqa: E402
from convergence import asymptotic_check, fitted_order, gci_three_grid, pairwise_orders  # noqa


class Orders(unittest.TestCase):
    def test_pairwise_and_fitted_exact_power_law(self):
        for p in (0.5, 1.0, 2.0, 3.7):
            h = [0.04, 0.02, 0.01, 0.005]
            e = [3.0 * x ** p for x in h]
            for q in pairwise_orders(h, e):
                self.assertAlmostEqual(q, p, places=12)
            self.assertAlmostEqual(fitted_order(h, e), p, places=12)

    def test_order_independent_of_point_order(self):
        h = [0.005, 0.04, 0.01, 0.02]
        e = [2 * x ** 2 for x in h]
        self.assertAlmostEqual(fitted_order(h, e), 2.0, places=12)

    def test_fitted_is_least_squares_slope(self):
        # ln e = [0, 1, 3] at ln h = [0, 1, 2]: slope 1.5 by least squares.
        h = [1.0, math.e, math.e ** 2]
        e = [1.0, math.e, math.e ** 3]
        self.assertAlmostEqual(fitted_order(h, e), 1.5, places=12)

    def test_unequal_ratios(self):
        h = [0.03, 0.02, 0.0125]
        e = [x ** 1.5 for x in h]
        self.assertTrue(all(abs(q - 1.5) < 1e-12 for q in pairwise_orders(h, e)))

    def test_non_positive_and_equal_spacing_give_nan(self):
        self.assertTrue(math.isnan(pairwise_orders([0.02, 0.01], [0.0, 1e-3])[0]))
        self.assertTrue(math.isnan(pairwise_orders([0.02, 0.02], [2e-3, 1e-3])[0]))
        self.assertTrue(math.isnan(fitted_order([0.02], [1e-3])))
        self.assertTrue(math.isnan(fitted_order([0.02, 0.02], [1e-3, 2e-3])))
        # A bad point is skipped by the fit, not allowed to poison it.
        self.assertAlmostEqual(fitted_order([0.04, 0.02, 0.01], [None, 4e-4, 1e-4]), 2.0)

    def test_matches_the_cases_own_fit_on_real_hydrostatic_numbers(self):
        # hydrostatic_2d, H/dx = 25, 50, 100: the case recorded 0.98522853523952 and pairwise
        # 0.980881 0.989576 (verification/common/convergence.hpp computes the same fit).
        h = [0.02, 0.01, 0.005]
        e = [0.01974158974198785, 0.01000247270846545, 0.005037504406377845]
        self.assertAlmostEqual(fitted_order(h, e), 0.98522853523952, places=9)
        p = pairwise_orders(h, e)
        self.assertAlmostEqual(p[0], 0.980881, places=5)
        self.assertAlmostEqual(p[1], 0.989576, places=5)


class Gci(unittest.TestCase):
    def exact(self, h, phi0=1.0, c=0.3, p=2.0):
        return [phi0 + c * x ** p for x in h]

    def test_celik_2008_table1_first_column(self):
        # Celik et al. (2008), Table 1, reattachment length: N = 18000, 8000, 4500 cells in
        # 2D, h = N^(-1/2); phi = 6.063, 5.972, 5.863 -> p = 1.53, phi_ext = 6.1685,
        # e_a = 1.5 %, e_ext = 1.7 %, GCI_fine = 2.2 %.
        h = [n ** -0.5 for n in (18000, 8000, 4500)]
        r = gci_three_grid(h, [6.063, 5.972, 5.863])
        self.assertAlmostEqual(r.r21, 1.5, places=12)
        self.assertAlmostEqual(r.r32, 1.3333333, places=6)
        self.assertEqual(r.convergence, "monotone")
        self.assertAlmostEqual(r.p, 1.53, places=2)
        self.assertAlmostEqual(r.phi_ext, 6.1685, places=4)
        self.assertAlmostEqual(100 * r.ea21, 1.5, places=1)
        self.assertAlmostEqual(100 * r.eext21, 1.7, places=1)
        self.assertAlmostEqual(100 * r.gci_fine, 2.2, places=1)

    def test_exact_solution_equal_ratios(self):
        h = [0.04, 0.02, 0.01]
        r = gci_three_grid(h, self.exact(h))
        self.assertEqual(r.iterations, 0)          # r21 = r32: no iteration needed
        self.assertAlmostEqual(r.p, 2.0, places=10)
        self.assertAlmostEqual(r.phi_ext, 1.0, places=12)
        phi1, phi2 = 1 + 0.3e-4, 1 + 1.2e-4
        self.assertAlmostEqual(r.ea21, abs(phi1 - phi2) / phi1, places=14)
        # GCI_fine = Fs * e_a / (r^p - 1) = Fs * |phi_ext - phi1| / |phi1| for exact data.
        self.assertAlmostEqual(r.gci_fine, 1.25 * abs(1.0 - phi1) / phi1, places=12)
        # Roache's ratio reduces to phi1 / phi2 for exact data.
        self.assertAlmostEqual(r.roache_ratio, phi1 / phi2, places=10)

    def test_exact_solution_unequal_ratios_iterates(self):
        h = [0.01, 0.015, 0.027]                   # r21 = 1.5, r32 = 1.8
        for p in (0.8, 1.0, 2.0, 3.0):
            r = gci_three_grid(h, self.exact(h, phi0=2.5, c=-4.0, p=p))
            self.assertGreater(r.iterations, 1)
            self.assertAlmostEqual(r.p, p, places=8)
            self.assertAlmostEqual(r.phi_ext, 2.5, places=9)
            self.assertEqual(r.convergence, "monotone")

    def test_input_order_does_not_matter(self):
        h = [0.01, 0.04, 0.02]
        r = gci_three_grid(h, self.exact(h))
        self.assertEqual(r.h, (0.01, 0.02, 0.04))
        self.assertAlmostEqual(r.p, 2.0, places=10)

    def test_error_norm_tends_to_zero(self):
        # An error against an exact solution: phi_ext -> 0 and GCI_fine = Fs by construction.
        h = [0.04, 0.02, 0.01]
        r = gci_three_grid(h, [0.5 * x for x in h])
        self.assertAlmostEqual(r.p, 1.0, places=10)
        self.assertAlmostEqual(r.phi_ext, 0.0, places=14)
        self.assertAlmostEqual(r.gci_fine, convergence.FS, places=10)
        self.assertAlmostEqual(r.roache_ratio, 0.5, places=10)   # r^-p, not 1

    def test_oscillatory_and_divergent(self):
        h = [0.01, 0.02, 0.04]
        r = gci_three_grid(h, [1.0, 1.1, 0.9])
        self.assertEqual(r.convergence, "oscillatory")
        self.assertLess(r.R, 0)
        r = gci_three_grid(h, [1.0, 1.1, 1.15])          # differences grow when refined
        self.assertEqual(r.convergence, "divergent")
        self.assertGreater(r.R, 1)
        self.assertIn("not meaningful", r.note)

    def test_equal_values_give_no_order(self):
        r = gci_three_grid([0.01, 0.02, 0.04], [1.0, 1.0, 1.2])
        self.assertTrue(math.isnan(r.p))
        self.assertEqual(r.convergence, "undetermined")
        self.assertIn("same value", r.note)

    def test_needs_three_distinct_grids(self):
        with self.assertRaises(ValueError):
            gci_three_grid([0.01, 0.02], [1.0, 1.1])
        r = gci_three_grid([0.01, 0.01, 0.02], [1.0, 1.1, 1.2])
        self.assertIn("r > 1", r.note)


class AsymptoticRange(unittest.TestCase):
    def test_solution_quantity_uses_roache_ratio(self):
        h = [0.01, 0.02, 0.04]
        r = gci_three_grid(h, [1.0 + 0.3 * x ** 2 for x in h])
        ok, rule = asymptotic_check(r)
        self.assertTrue(ok)
        self.assertIn("ratio", rule)
        # Far from the asymptotic range phi1/phi2 differs from 1 by more than 10 %.
        r = gci_three_grid(h, [1.0 + 3000 * x ** 2 for x in h])
        self.assertFalse(asymptotic_check(r)[0])

    def test_error_norm_uses_pairwise_orders(self):
        h = [0.04, 0.02, 0.01]
        e = [0.5 * x for x in h]
        r = gci_three_grid(h, e)
        ok, rule = asymptotic_check(r, pairwise_orders(h, e), exact_zero=True)
        self.assertTrue(ok)
        self.assertIn("p21", rule)
        e = [0.02, 0.01, 0.002]                    # orders 1 and 2.3: not in range
        r = gci_three_grid(h, e)
        self.assertFalse(asymptotic_check(r, pairwise_orders(h, e), exact_zero=True)[0])

    def test_not_monotone_is_not_in_range(self):
        h = [0.01, 0.02, 0.04]
        r = gci_three_grid(h, [1.0, 1.1, 0.9])
        self.assertEqual(asymptotic_check(r), (False, "oscillatory"))
        self.assertEqual(asymptotic_check(None), (False, "no order"))


if __name__ == "__main__":
    unittest.main()

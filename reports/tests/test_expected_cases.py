"""The expected cases from ctest's test list (reports/expected_cases.py)."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from expected_cases import cases  # noqa: E402


def test(name, *labels):
    return {"name": name, "properties": [{"name": "LABELS", "value": list(labels)}]}


class ExpectedCases(unittest.TestCase):
    TESTS = [test("verification.hydrostatic_2d", "quick", "verification"),
             test("verification.dam_break_3d", "nightly", "verification"),
             test("validation.kasama", "validation", "nightly"),
             test("unit.cli", "unit", "quick"),
             test("RunFile.RoundTrips2D", "unit"),
             test("benchmarks.ppe", "benchmark", "nightly"),
             {"name": "verification.unlabelled"}]

    def test_a_test_of_a_refusal_gives_no_case(self):
        refusal = test("verification.stability_expect_form", "quick", "verification")
        refusal["properties"].append({"name": "PASS_REGULAR_EXPRESSION", "value": ["expected"]})
        failing = test("validation.bad_scene", "quick", "validation")
        failing["properties"].append({"name": "WILL_FAIL", "value": True})
        self.assertEqual(cases(self.TESTS + [refusal, failing], ["quick"]), ["hydrostatic_2d"])

    def test_all_and_by_tier(self):
        self.assertEqual(cases(self.TESTS), ["hydrostatic_2d", "dam_break_3d", "kasama"])
        self.assertEqual(cases(self.TESTS, ["quick"]), ["hydrostatic_2d"])
        self.assertEqual(cases(self.TESTS, ["nightly"]), ["dam_break_3d", "kasama"])
        self.assertEqual(cases([], ["nightly"]), [])


if __name__ == "__main__":
    unittest.main()

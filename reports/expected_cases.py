"""The cases a ctest tier must produce records for, from the build's test list: every test
labelled verification or validation (and with one of --tier's labels, when given) named
`<suite>.<case>` or `<suite>.<case>.<variant>` gives `<case>`. One name per line. A test
judged by its output (PASS_REGULAR_EXPRESSION) or expected to fail (WILL_FAIL) checks how a
case program refuses or fails, and writes no records to the results folder: it gives no case.

Usage: /usr/bin/python3 reports/expected_cases.py BUILD_DIR [--tier quick nightly]
Exit status: 0 (also with no cases), 2 when ctest cannot list the tests.
"""
import argparse
import json
import subprocess
import sys

SUITES = ("verification", "validation")


def cases(tests, tiers=()):
    """Case names from ctest's json-v1 'tests' list, in test order, without duplicates."""
    out = []
    for t in tests:
        labels = set()
        checks_output = False
        for p in t.get("properties", []):
            if p.get("name") == "LABELS":
                labels.update(p.get("value") or [])
            elif p.get("name") == "PASS_REGULAR_EXPRESSION" or (
                    p.get("name") == "WILL_FAIL" and p.get("value")):
                checks_output = True
        suite, _, rest = t.get("name", "").partition(".")
        case = rest.partition(".")[0]  # <suite>.<case>[.<variant>]
        if suite in SUITES and suite in labels and case and not checks_output and (
                not tiers or labels.intersection(tiers)) and case not in out:
            out.append(case)
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("build_dir", metavar="BUILD_DIR")
    p.add_argument("--tier", nargs="+", default=[], metavar="LABEL")
    args = p.parse_args(argv)
    try:
        run = subprocess.run(["ctest", "--test-dir", args.build_dir, "--show-only=json-v1"],
                             capture_output=True, text=True, timeout=120)
        tests = json.loads(run.stdout)["tests"] if run.returncode == 0 else None
    except (OSError, subprocess.SubprocessError, ValueError, KeyError):
        tests = None
    if tests is None:
        print(f"expected_cases: error: ctest cannot list the tests of {args.build_dir}",
              file=sys.stderr)
        return 2
    for c in cases(tests, args.tier):
        print(c)
    return 0


if __name__ == "__main__":
    sys.exit(main())

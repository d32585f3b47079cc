"""A picture of one stored instant of a seepsph run file, for a look without ParaView: the
water particles coloured by a field (flow_pictures.panel), at the stored snapshot nearest
--time.

Usage: /usr/bin/python3 reports/snapshot.py RUN.h5 --time T -o OUT.png
           [--field pressure|head|speed|density]

--field defaults to head for a run with mound markers (a seepage run), else pressure. A time
outside the stored ones (by more than half the largest gap between them) is refused, naming
the stored times. Prints what it drew. Exit status: 0 written; 2 a missing or unreadable
file, a time outside the run, a field it cannot draw, or OUT.png cannot be written.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import flow_pictures  # noqa: E402
from run_files import FIELDS, RunFileError, open_run  # noqa: E402


def _times_text(times, most=8):
    shown = ", ".join(f"{t:.4g}" for t in times[:most])
    return shown + (f", ... ({len(times)} in all)" if len(times) > most else "")


def pick(run, time):
    """The index of the snapshot nearest `time`; RunFileError when `time` lies outside the
    stored times by more than half the largest gap between them."""
    times = run.times
    gaps = [b - a for a, b in zip(times, times[1:])]
    slack = 0.5 * max(gaps) if gaps else 0.0
    if time < times[0] - slack - 1e-9 or time > times[-1] + slack + 1e-9:
        raise RunFileError(f"{run.path}: no snapshot near t = {time:g} s (stored: "
                           f"{_times_text(times)} s)")
    return run.nearest(time)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run_file", metavar="RUN.h5")
    p.add_argument("--time", type=float, required=True, metavar="T",
                   help="the time to show [s]; the nearest stored snapshot is drawn")
    p.add_argument("-o", "--out", required=True, metavar="OUT.png")
    p.add_argument("--field", help=f"what colours the water: {', '.join(FIELDS)} (default: "
                                   "head with mound markers, else pressure)")
    args = p.parse_args(argv)
    if args.field is not None and args.field not in FIELDS:
        print(f"snapshot: error: --field {args.field}: not a field of a run file (the fields: "
              f"{', '.join(FIELDS)})", file=sys.stderr)
        return 2
    try:
        with open_run(args.run_file) as run:
            field = args.field or ("head" if run.markers is not None else "pressure")
            k = pick(run, args.time)
            png, movable = flow_pictures.panel(
                run, [k], field, title=f"{os.path.basename(args.run_file)}: {field}")
            t, step = run.times[k], run.steps[k]
    except RunFileError as e:
        print(f"snapshot: error: {e}", file=sys.stderr)
        return 2
    try:
        with open(args.out, "wb") as f:
            f.write(png)
    except OSError as e:
        print(f"snapshot: error: cannot write {args.out}: {e.strerror or e}", file=sys.stderr)
        return 2
    extra = f"; {flow_pictures.movable_text(movable)}" if movable else ""
    print(f"{args.out}: {field} at t = {t:.6g} s (step {step}, the snapshot nearest "
          f"{args.time:g} s){extra}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

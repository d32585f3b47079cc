#!/usr/bin/python3
"""Side-by-side peer comparison on the Taylor-Green vortex (Re = 100, to t = 1): PySPH's example
(pysph.examples.taylor_green, its ISPH scheme with Fickian shifting every step) and seepsph's
case (verification/periodic_flow, scenes/taylor_green_2d.toml), at the same nx, in one run.

Both errors are measured here the same way, from each code's final particles: the L1 velocity
error sum_i |u_i - u(x_i, t)| / sum_i |u(x_i, t)| (seepsph's definition; PySPH's own l1 is of
speeds). The solve time is each code's own (PySPH's "Run took", seepsph's run wall time),
without start-up and PySPH's one-time Cython build, which the script does first.

seepsph also runs at --seepsph-only-nx (25): the chart then shows what PySPH's error costs
each code. Writes peer.csv, peer.md and peer.png (error against solve time, both codes) into --out, for
reports/report.py --peer FOLDER. Usage:
    /usr/bin/python3 benchmarks/peer_taylor_green.py --out DIR [--nx 50 100] [--threads 2]
"""
import argparse
import os
import re
import sys

import numpy as np
import pandas as pd

from peer_runs import (ROOT, error_against_time, fresh_results, pysph_missing,
                       pysph_run_seconds, read_records, run_timed, write_outputs)

RE = 100.0
T_END = 1.0


def exact_velocity(x, y, t):
    f = np.exp(-8.0 * np.pi ** 2 * t / RE)
    return (-f * np.cos(2 * np.pi * x) * np.sin(2 * np.pi * y),
            f * np.sin(2 * np.pi * x) * np.cos(2 * np.pi * y))


def l1_error(x, y, u, v, t):
    ue, ve = exact_velocity(x, y, t)
    return float(np.sum(np.hypot(u - ue, v - ve)) / np.sum(np.hypot(ue, ve)))


def run_pysph(nx, out, threads):
    """PySPH's Taylor-Green example, ISPH with Fickian shifting each step."""
    folder = os.path.join(out, f"pysph_nx{nx}")
    cmd = [sys.executable, "-m", "pysph.examples.taylor_green", "--scheme", "isph",
           "--nx", str(nx), "--re", str(RE), "--tf", str(T_END), "--shift-freq", "1",
           "--shift-kind", "fickian", "--pfreq", "1000000", "-d", folder]
    if threads > 1:
        cmd += ["--openmp"]
    code, text, wall = run_timed(cmd, threads)
    if code != 0:
        raise RuntimeError(f"PySPH failed (exit {code}):\n{text[-2000:]}")
    run_s = pysph_run_seconds(text)
    dt = float(re.search(r"dt = ([0-9.eE+-]+)", text).group(1))
    from pysph.solver.utils import get_files, load
    data = load(get_files(folder)[-1])
    fluid = data["arrays"]["fluid"]
    t = float(data["solver_data"]["t"])
    return {"code": "PySPH (ISPH, Fickian shifting)", "nx": nx, "particles": nx * nx,
            "steps": int(round(t / dt)), "time": t, "solve_s": run_s, "process_s": wall,
            "l1": l1_error(fluid.x, fluid.y, fluid.u, fluid.v, t)}


def run_seepsph(nx, out, threads, case_exe):
    results = os.path.join(out, f"seepsph_nx{nx}")
    records_file = fresh_results(results)
    cmd = [case_exe, os.path.join(ROOT, "scenes", "taylor_green_2d.toml"), "--flow",
           "taylor_green", "--resolutions", str(nx), "--results", results]
    code, text, wall = run_timed(cmd, threads)
    l1 = [r for r in read_records(records_file) if r["metric"] == "velocity_l1_rel"]
    if code not in (0, 1) or not l1 or l1[0].get("status") != "ok":
        raise RuntimeError(f"seepsph failed (exit {code}):\n{text[-2000:]}")
    r = l1[0]
    return {"code": "seepsph (midpoint ISPH, remeshing)", "nx": nx, "particles": nx * nx,
            "steps": int(r["steps"]), "time": float(r["t_end"]), "solve_s": float(r["wall_s"]),
            "process_s": wall, "l1": float(r["value"])}


def tables(rows):
    df = pd.DataFrame(rows)
    df["particle_steps_per_s"] = df["particles"] * df["steps"] / df["solve_s"]
    ratios = []
    for nx, g in df.groupby("nx"):
        if len(g) < 2:
            continue  # a seepsph-only resolution
        peer = g[g["code"].str.startswith("PySPH")].iloc[0]
        ours = g[g["code"].str.startswith("seepsph")].iloc[0]
        ratios.append({"nx": nx, "time ratio (PySPH / seepsph)": peer.solve_s / ours.solve_s,
                       "L1 ratio (PySPH / seepsph)": peer.l1 / ours.l1})
    return df, pd.DataFrame(ratios)


def chart(df):
    return error_against_time(df, "code", "nx", "l1", lambda r: f"nx = {r['nx']}",
                              "L1 velocity error at t = 1 [–]",
                              "Taylor-Green vortex, Re = 100: error against cost")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--nx", nargs="+", type=int, default=[50, 100])
    p.add_argument("--seepsph-only-nx", nargs="*", type=int, default=[25],
                   help="coarser seepsph runs for the chart: the cost of PySPH's error")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--case", default=os.path.join(
        ROOT, "build", "release", "verification", "periodic_flow", "periodic_flow_case"),
        help="seepsph's periodic_flow_case executable")
    args = p.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    missing = pysph_missing("peer_taylor_green")
    if missing:
        print(missing, file=sys.stderr)
        return 2
    # PySPH compiles its kernels on first use: do it once, untimed, at a tiny size.
    run_pysph(10, os.path.join(args.out, "warmup"), args.threads)
    rows = []
    for nx in args.nx:
        rows.append(run_pysph(nx, args.out, args.threads))
        rows.append(run_seepsph(nx, args.out, args.threads, args.case))
        print(f"nx = {nx}: " + "; ".join(
            f"{r['code']}: L1 {r['l1']:.3g}, {r['solve_s']:.1f} s" for r in rows[-2:]))
    for nx in args.seepsph_only_nx:
        rows.append(run_seepsph(nx, args.out, args.threads, args.case))
    df, ratios = tables(rows)
    from peer_section import peer_tables
    markdown = "\n".join(t.to_markdown() for t in peer_tables(df, ratios))
    write_outputs(args.out, {"peer.csv": df, "peer_ratios.csv": ratios, "peer.md": markdown,
                             "peer.png": chart(df)})
    print(markdown)
    return 0


if __name__ == "__main__":
    sys.exit(main())

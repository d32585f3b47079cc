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
import json
import os
import re
import subprocess
import sys
import time

import numpy as np
import pandas as pd

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "reports"))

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
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    start = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
    wall = time.monotonic() - start
    text = proc.stdout + proc.stderr
    if proc.returncode != 0:
        raise RuntimeError(f"PySPH failed (exit {proc.returncode}):\n{text[-2000:]}")
    run_s = float(re.search(r"Run took:\s*([0-9.eE+-]+)", text).group(1))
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
    os.makedirs(results, exist_ok=True)
    records_file = os.path.join(results, "metrics.jsonl")
    if os.path.exists(records_file):
        os.remove(records_file)  # the case appends: only this run's records
    cmd = [case_exe, os.path.join(ROOT, "scenes", "taylor_green_2d.toml"), "--flow",
           "taylor_green", "--resolutions", str(nx), "--results", results]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    start = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env, check=False)
    wall = time.monotonic() - start
    with open(records_file, encoding="utf-8") as f:
        records = [json.loads(line) for line in f]
    l1 = [r for r in records if r["metric"] == "velocity_l1_rel"]
    if proc.returncode not in (0, 1) or not l1 or l1[0].get("status") != "ok":
        raise RuntimeError(f"seepsph failed (exit {proc.returncode}):\n{proc.stdout[-2000:]}")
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
    from charts import STYLE, _legend_below, _png, _style, log_axis
    import matplotlib.pyplot as plt
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        handles, labels = [], []
        for i, (code, g) in enumerate(df.groupby("code", sort=False)):
            g = g.sort_values("nx")
            (line,) = ax.plot(g["solve_s"], g["l1"], lw=1.6, ms=6, **_style(i))
            for x, y, nx in zip(g["solve_s"], g["l1"], g["nx"]):
                ax.annotate(f"nx = {nx}", (x, y), textcoords="offset points", xytext=(5, 5),
                            fontsize=8)
            handles.append(line)
            labels.append(code)
        log_axis(ax, "x", list(df["solve_s"]), plain=True)
        log_axis(ax, "y", list(df["l1"]))
        ax.set_xlabel("solve time [s]")
        ax.set_ylabel("L1 velocity error at t = 1 [–]")
        ax.set_title("Taylor-Green vortex, Re = 100: error against cost")
        _legend_below(fig, handles, labels)
        return _png(fig)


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
    try:
        import pysph  # noqa: F401
    except ImportError:
        print("peer_taylor_green: PySPH is missing (Debian package python3-pysph)",
              file=sys.stderr)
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
    df.to_csv(os.path.join(args.out, "peer.csv"), index=False)
    ratios.to_csv(os.path.join(args.out, "peer_ratios.csv"), index=False)
    from peer_section import peer_tables
    with open(os.path.join(args.out, "peer.md"), "w") as f:
        f.write("\n".join(t.to_markdown() for t in peer_tables(df, ratios)))
    with open(os.path.join(args.out, "peer.png"), "wb") as f:
        f.write(chart(df))
    print(open(os.path.join(args.out, "peer.md")).read())
    return 0


if __name__ == "__main__":
    sys.exit(main())

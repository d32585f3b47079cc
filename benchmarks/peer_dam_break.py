#!/usr/bin/python3
"""Side-by-side peer comparison on the 2D dry dam break (a column L x 2L at the left wall of a
tank 4L wide, released at t = 0, to T = t sqrt(2g/L) = 8): PySPH's example
(pysph.examples.dam_break_2d, L = 1 m, through benchmarks/pysph_dam_break.py; its default
scheme wcsph and its incompressible sisph) and seepsph's case (validation/dam_break,
scenes/dam_break_2d.toml, L = 0.146 m), at the same L/dx, in one run.

The front error is dam_break_case's front_rms for both codes: the front Z = (largest fluid x +
dx/2 - the left wall's face) / L at t = 0 and after every step, linearly interpolated in T (held
at the ends), its RMS against each measured series at the series' points before Z = tank/L (the
far wall) and within the run. The script computes it from PySPH's front history; seepsph's is
the case's record, and the same Python function applied to the snapshots of a second, untimed
seepsph run (its run file, --snapshots instants) is checked against it (peer_dam_break_check.csv:
the difference is what reading the front at the snapshots instead of every step makes; with
--snapshots above the step count the file holds every step and the two agree to round-off).
The solve time is PySPH's "Run took" (its Cython build done first, untimed, at a tiny size) and
seepsph's record wall time (the run without a run file); process_s is each process's wall time.

Writes peer_dam_break.csv, peer_dam_break_check.csv, peer_dam_break_fronts.csv (Z(T) of every
run), peer_dam_break.md, peer_dam_break.png (front error against solve time) and
peer_dam_break_front.png (Z(T) against the measured fronts) into --out, the runs under
--out/dam_break/, for reports/report.py --peer FOLDER. Usage:
    /usr/bin/python3 benchmarks/peer_dam_break.py --out DIR [--resolutions 20 40]
        [--schemes wcsph sisph] [--threads 2] [--snapshots 161]
"""
import argparse
import glob
import math
import os
import shutil
import signal
import sys
import tomllib

import numpy as np
import pandas as pd

from peer_runs import (HERE, ROOT, error_against_time, fresh_results, pysph_missing,
                       pysph_run_seconds, read_records, run_timed, write_outputs)

T_END = 8.0  # in T = t sqrt(2 g / L)
DATA = os.path.join(ROOT, "validation", "dam_break", "data")
SERIES = ("koshizuka_oka_1996", "martin_moyce_1952_a1125", "martin_moyce_1952_a225")
SERIES_TITLES = {"koshizuka_oka_1996": "Koshizuka & Oka (1996)",
                 "martin_moyce_1952_a1125": "Martin & Moyce (1952), a = 1.125 in",
                 "martin_moyce_1952_a225": "Martin & Moyce (1952), a = 2.25 in"}
SCENE = os.path.join(ROOT, "scenes", "dam_break_2d.toml")
SEEPSPH_SCHEME = "robust"  # the scene sets no [solver] keys: solver.scheme's default


def series_path(name):
    return os.path.join(DATA, name + ".csv")


def read_series(name):
    """A measured front (T, Z), '#' lines skipped as dam_break_case skips them."""
    df = pd.read_csv(series_path(name), comment="#")
    return df["T"].to_numpy(float), df["Z"].to_numpy(float)


def front_rms(T, Z, measured, z_max):
    """dam_break_case's front_rms: the RMS of Z(T) against the measured (T, Z) points with Z
    below z_max and T within the run, Z linearly interpolated between the run's instants and
    held at its ends; 0 without such a point, as there."""
    Tm, Zm = measured
    use = (Zm < z_max) & (Tm <= T[-1])
    if not use.any():
        return 0.0
    e = np.interp(Tm[use], T, Z) - Zm[use]
    return float(np.sqrt(np.mean(e * e)))


def check_start(Z, dx, L, who):
    """The column's front at t = 0 is L from the wall's face, to within dx/2."""
    if abs(Z[0] - 1.0) > 0.5 * dx / L + 1e-12:
        raise RuntimeError(f"{who}: Z(0) = {Z[0]:.6g}, not 1 within dx/(2L): the front or the "
                           "wall is not where the comparison assumes")


def fronts_rms(T, Z, measured, z_max):
    return {f"front_rms_{name}": front_rms(T, Z, m, z_max) for name, m in measured.items()}


def failed(row, status, message):
    row.update(status=status, message=message,
               **{f"front_rms_{name}": math.nan for name in SERIES})
    return row


def exit_message(code, text):
    """How a process ended: the signal that killed it, or its exit status and last line."""
    if code < 0:
        return f"killed by {signal.Signals(-code).name}"
    lines = [x for x in text.strip().splitlines() if x.strip()]
    return f"exit {code}" + (f": {lines[-1][:300]}" if lines else "")


def pysph_command(dx, tf, scheme, folder, threads):
    # --pfreq: no periodic output files (the front is recorded every step); the example still
    # writes its first and last state and its output_at_times.
    cmd = [sys.executable, os.path.join(HERE, "pysph_dam_break.py"), "--scheme", scheme,
           "--dx", repr(dx), "--tf", repr(tf), "--pfreq", "1000000000", "-d", folder]
    return cmd + (["--openmp"] if threads > 1 else [])


def run_pysph(n, scheme, out, threads, measured):
    """PySPH's dam break at L/dx = n: its row and its front history (T, Z)."""
    import pysph.examples.dam_break_2d as example
    from pysph.solver.utils import get_files, load
    L, g, tank = example.fluid_column_width, example.g, example.container_width
    dx = L / n
    scale = math.sqrt(2 * g / L)
    folder = os.path.join(out, f"pysph_{scheme}_n{n}")
    shutil.rmtree(folder, ignore_errors=True)  # no files of an earlier run among its outputs
    code, text, wall = run_timed(pysph_command(dx, T_END / scale, scheme, folder, threads),
                                 threads)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "output.txt"), "w", encoding="utf-8") as f:
        f.write(text)  # what a failed run said, in full
    row = {"code": "PySPH", "scheme": scheme, "L_over_dx": n, "dx": dx, "process_s": wall,
           "solve_s": pysph_run_seconds(text)}
    front_file = os.path.join(folder, "front.csv")
    files = get_files(folder)
    if not files or not os.path.isfile(front_file):
        return failed(row, "failed", exit_message(code, text)), None
    arrays = load(files[0])["arrays"]
    fluid, wall_particles = arrays["fluid"], arrays["boundary"]
    # The left wall above the floor; its innermost layer + dx/2 is its face.
    left = (wall_particles.y > 0.5 * L) & (wall_particles.x < 0.5 * tank)
    wall_face = float(np.max(wall_particles.x[left])) + 0.5 * dx
    hist = pd.read_csv(front_file)
    T = hist["t"].to_numpy() * scale
    Z = (hist["x_max"].to_numpy() + 0.5 * dx - wall_face) / L
    row.update(fluid_particles=len(fluid.x), particles=len(fluid.x) + len(wall_particles.x))
    if code != 0 or row["solve_s"] is None:
        last = f"; its last front recorded: Z = {Z[-1]:.4g} at T = {T[-1]:.4g}" if len(T) else ""
        return failed(row, "failed", exit_message(code, text) + last), None
    row.update(steps=len(hist) - 1, T_end=float(T[-1]))
    if not np.all(np.isfinite(Z)):
        bad = T[np.argmin(np.isfinite(Z))]
        return failed(row, "diverged", f"non-finite front from T = {bad:.3g}"), None
    check_start(Z, dx, L, f"PySPH {scheme} L/{n}")
    row.update(status="ok", message="", **fronts_rms(T, Z, measured, tank / L))
    return row, (T, Z)


def seepsph_geometry():
    with open(SCENE, "rb") as f:
        scene = tomllib.load(f)
    box, domain = scene["fluid"][0], scene["domain"]
    return {"L": box["hi"][0] - box["lo"][0], "wall_face": domain["lo"][0],
            "tank": domain["hi"][0] - domain["lo"][0],
            "g": abs(scene["physics"]["gravity"][1])}


def seepsph_front_history(run_file, dx, geo):
    """(T, Z, fluid particles) from a run file's snapshots: the largest fluid x + dx/2 from the
    wall's face (the domain's lower x: the walls are outside it), as dam_break_case's front."""
    from run_files import FLUID, open_run
    scale = math.sqrt(2 * geo["g"] / geo["L"])
    with open_run(run_file) as run:
        T = run.times * scale
        fronts, fluid = [], 0
        for k in range(len(run.times)):
            s = run.snapshot(k)
            water = s.position[s.type == FLUID, 0]
            fronts.append(np.max(water) + 0.5 * dx)
            fluid = len(water)
    return T, (np.array(fronts) - geo["wall_face"]) / geo["L"], fluid


def run_seepsph(n, out, threads, case_exe, snapshots, measured, geo):
    """seepsph's case at L/dx = n (geo: seepsph_geometry()): its row, the check rows and its
    front history (T, Z)."""
    dx = float(f"{geo['L'] / n:.12g}")  # as the case is given it: 0.0073, not 0.00729...9
    base = [case_exe, SCENE, "--dx", repr(dx), "--front-reference",
            *[series_path(s) for s in measured], "--case", "dam_break_2d"]
    timed = os.path.join(out, f"seepsph_n{n}")
    records_file = fresh_results(timed)
    code, text, wall = run_timed(base + ["--results", timed], threads)
    records = read_records(records_file)
    row = {"code": "seepsph", "scheme": SEEPSPH_SCHEME, "L_over_dx": n, "dx": dx,
           "process_s": wall}
    if code not in (0, 1) or not records:
        return failed(row, "failed", exit_message(code, text)), [], None
    first = records[0]
    value = {r["metric"]: r["value"] for r in records}
    row.update(particles=int(first["n_particles"]), steps=int(first["steps"]),
               T_end=float(first["t_end"]) * math.sqrt(2 * geo["g"] / geo["L"]),
               solve_s=float(first["wall_s"]))
    if first["status"] != "ok":
        return failed(row, first["status"], first.get("message", "")), [], None
    row.update(status="ok", message="",
               **{f"front_rms_{s}": float(value[f"front_rms_{s}"]) for s in measured})
    # The same run again with its snapshots, untimed, for Z(T) and the check.
    again = os.path.join(out, f"seepsph_n{n}_snapshots")
    shutil.rmtree(again, ignore_errors=True)
    records_file = fresh_results(again)
    code, text, _ = run_timed(base + ["--results", again, "--runs", again,
                                      "--snapshots", str(snapshots)], threads)
    run_files = glob.glob(os.path.join(again, "*.h5"))
    again_value = {r["metric"]: r["value"] for r in read_records(records_file)}
    if code not in (0, 1) or len(run_files) != 1:
        raise RuntimeError(f"seepsph's snapshot run failed: {exit_message(code, text)}")
    T, Z, row["fluid_particles"] = seepsph_front_history(run_files[0], dx, geo)
    check_start(Z, dx, geo["L"], f"seepsph L/{n}")
    script = fronts_rms(T, Z, measured, geo["tank"] / geo["L"])
    checks = [{"L_over_dx": n, "series": s, "snapshots": len(T),
               "record": row[f"front_rms_{s}"], "script": script[f"front_rms_{s}"],
               "script_minus_record": script[f"front_rms_{s}"] - row[f"front_rms_{s}"],
               "rerun_minus_record": again_value[f"front_rms_{s}"] - row[f"front_rms_{s}"]}
              for s in measured]
    return row, checks, (T, Z)


COLUMNS = ["code", "scheme", "L_over_dx", "dx", "fluid_particles", "particles", "steps",
           "T_end", "solve_s", "process_s", *[f"front_rms_{s}" for s in SERIES], "status",
           "message"]


def run_label(code, scheme):
    return f"{code} {scheme}"


def cost_chart(df):
    shown = df.assign(run=[run_label(c, s) for c, s in zip(df["code"], df["scheme"])])
    return error_against_time(shown, "run", "L_over_dx", f"front_rms_{SERIES[0]}",
                              lambda r: f"L/{r['L_over_dx']}",
                              f"front RMS against {SERIES_TITLES[SERIES[0]]} [–]",
                              "Dam break, dry bed, to T = 8: front error against cost")


def front_chart(fronts, measured, z_max):
    """Z(T) of every run (a colour a code and scheme, a dash a resolution: the finest solid)
    over the measured points, up to a little past the last one the RMS counts (the front
    stays at the far wall after it)."""
    from charts import MARKERS, PALETTE, STYLE, _legend_below, _png
    import matplotlib.pyplot as plt
    runs = list(dict.fromkeys(zip(fronts["code"], fronts["scheme"])))
    finest_first = sorted(fronts["L_over_dx"].unique(), reverse=True)
    dashes = ["-", "--", ":", "-."]
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 4.6))
        handles, labels = [], []
        for (code, scheme, n), g in fronts.groupby(["code", "scheme", "L_over_dx"], sort=False):
            (line,) = ax.plot(g["T"], g["Z"], lw=1.3,
                              color=PALETTE[runs.index((code, scheme)) % len(PALETTE)],
                              ls=dashes[finest_first.index(n) % len(dashes)])
            handles.append(line)
            labels.append(f"{run_label(code, scheme)}, L/{n}")
        for i, (name, (Tm, Zm)) in enumerate(measured.items()):
            (points,) = ax.plot(Tm, Zm, ls="none", marker=MARKERS[i % len(MARKERS)], ms=5,
                                color="black", mfc="none")
            handles.append(points)
            labels.append(SERIES_TITLES.get(name, name))
        ax.axhline(z_max, color="grey", lw=0.8)
        counted = [Tm[Zm < z_max].max() for Tm, Zm in measured.values()]
        ax.set_xlim(0, min(T_END, max(counted) + 1.0))
        ax.set_ylim(0.8, 1.05 * z_max)
        ax.set_xlabel("T = t sqrt(2g/L) [–]")
        ax.set_ylabel("front Z = x / L [–]")
        ax.set_title(f"Dam break, dry bed: the front (far wall at Z = {z_max:g})")
        _legend_below(fig, handles, labels)
        return _png(fig)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--resolutions", nargs="+", type=int, default=[20, 40], metavar="L/DX",
                   help="column widths in particle spacings, both codes")
    p.add_argument("--schemes", nargs="+", default=["wcsph", "sisph"],
                   help="PySPH's schemes (its example's --scheme)")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--snapshots", type=int, default=161,
                   help="instants in seepsph's run file for Z(T) and the check")
    p.add_argument("--case", default=os.path.join(
        ROOT, "build", "release", "validation", "dam_break", "dam_break_case"),
        help="seepsph's dam_break_case executable")
    args = p.parse_args(argv)
    missing = pysph_missing("peer_dam_break")
    if missing:
        print(missing, file=sys.stderr)
        return 2
    work = os.path.join(args.out, "dam_break")
    os.makedirs(work, exist_ok=True)
    measured = {s: read_series(s) for s in SERIES}
    geo = seepsph_geometry()
    z_max = geo["tank"] / geo["L"]
    # PySPH compiles each scheme's kernels on first use: once, untimed, at a tiny size.
    for scheme in args.schemes:
        run_timed(pysph_command(0.1, 0.01, scheme, os.path.join(work, f"warmup_{scheme}"),
                                args.threads), args.threads)
    rows, checks, fronts = [], [], []

    def keep_front(row, history):
        if history is not None:
            fronts.append(pd.DataFrame({"code": row["code"], "scheme": row["scheme"],
                                        "L_over_dx": row["L_over_dx"], "T": history[0],
                                        "Z": history[1]}))

    for n in args.resolutions:
        for scheme in args.schemes:
            row, history = run_pysph(n, scheme, work, args.threads, measured)
            rows.append(row)
            keep_front(row, history)
        row, check, history = run_seepsph(n, work, args.threads, args.case, args.snapshots,
                                          measured, geo)
        rows.append(row)
        checks += check
        keep_front(row, history)
        print(f"L/{n}: " + "; ".join(
            f"{r['code']} {r['scheme']}: {r['status']}, front RMS "
            f"{r[f'front_rms_{SERIES[0]}']:.3g}, {r.get('solve_s') or math.nan:.1f} s"
            for r in rows[-len(args.schemes) - 1:]), flush=True)
    df = pd.DataFrame(rows).reindex(columns=COLUMNS)
    check = pd.DataFrame(checks)
    front = pd.concat(fronts, ignore_index=True) if fronts else pd.DataFrame(
        columns=["code", "scheme", "L_over_dx", "T", "Z"])
    from peer_section import dam_break_tables
    markdown = "\n".join(t.to_markdown() for t in dam_break_tables(df, check))
    outputs = {"peer_dam_break.csv": df, "peer_dam_break_check.csv": check,
               "peer_dam_break_fronts.csv": front, "peer_dam_break.md": markdown,
               "peer_dam_break.png": cost_chart(df)}
    if len(front):
        outputs["peer_dam_break_front.png"] = front_chart(front, measured, z_max)
    write_outputs(args.out, outputs)
    print(markdown)
    return 0


if __name__ == "__main__":
    sys.exit(main())

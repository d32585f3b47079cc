"""Synthetic metric records for the report tests (and a demo of every report section).

    /usr/bin/python3 reports/tests/synthetic.py OUT.jsonl   # writes the demo records

- manufactured_2d: two PPE backends over H/dx = 25, 50, 100, 200 with exact errors
  e = C h^p (p = 2 for cholmod, 1 for cg_jacobi); cg_jacobi at H/dx=200 diverged; one
  metric outside its tolerance; the case's own order record.
- dam_break_2d: a run that failed (status failed, message).
- stability_alpha_cfl: a sweep over alpha x cfl with stability_class records.
- kasama_gauges: gauge_head:G1..G4 against reference_head with reference_gci.
- caisson_piping: piping_onset:<marker> over a rubble mound for two resolutions against
  reference_piping:<marker>.
Pass --expect porous_dam_break to see a missing case.
"""
import json
import math
import sys

GIT = "85e9613abc12"
TIME = "2026-12-15T02:00:00Z"


def record(case, variant, metric, value, tolerance=None, comparison="<=", status="ok",
           message="", suite="verification", dx=0.02, n_particles=1628, wall_s=2.5,
           threads=2, dim=2, git=GIT, time=TIME, **extra):
    passed = None
    if tolerance is not None:
        passed = (status == "ok" and value is not None
                  and (value >= tolerance if comparison == ">=" else value <= tolerance))
    r = {"suite": suite, "case": case, "variant": variant, "dim": dim, "dx": dx,
         "n_particles": n_particles, "steps": 100, "dt": 1e-3, "t_end": 1.0,
         "metric": metric, "value": value, "tolerance": tolerance,
         "comparison": comparison, "passed": passed, "wall_s": wall_s, "threads": threads,
         "status": status, "message": message, "git": git, "time": time}
    r.update(extra)
    return r


def manufactured():
    out = []
    for ppe, p, c in (("cholmod", 2.0, 4.0), ("cg_jacobi", 1.0, 0.5)):
        for n in (25, 50, 100, 200):
            h = 1.0 / n
            variant = f"ppe={ppe},alpha=0.010,H/dx={n}"
            kw = dict(dx=h, n_particles=int(2.6 * n * n), wall_s=0.002 * n ** 3 / 25)
            if ppe == "cg_jacobi" and n == 200:
                out.append(record("manufactured_2d", variant, "pressure_L2_rel", None, 0.01,
                                  status="diverged",
                                  message="non-finite velocity at step 812 (t = 0.41 s)",
                                  **kw))
                continue
            err = c * h ** p
            tol = 0.01 if n < 100 else 0.001   # cg_jacobi at H/dx=100 fails (0.005 > 0.001)
            out.append(record("manufactured_2d", variant, "pressure_L2_rel", err, tol, **kw))
            out.append(record("manufactured_2d", variant, "velocity_Linf", 3 * err, **kw))
    out.append(record("manufactured_2d", "ppe=cholmod,order", "observed_order_pressure_L2",
                      2.0, 1.8, ">=", dx=0.0, n_particles=0, wall_s=0.0, threads=1,
                      message="pairwise 2.000 2.000 2.000"))
    return out


def failed_case():
    return [record("dam_break_2d", "ppe=cholmod,H/dx=50", "front_position_rel", None, 0.05,
                   status="failed", message="scene error: geometry.tank.width must be > 0")]


def stability_sweep():
    out = []
    for alpha in ("0.000", "0.005", "0.010", "0.020"):
        for cfl in ("0.1", "0.2", "0.4", "0.8"):
            a, c = float(alpha), float(cfl)
            variant = f"ppe=cg_jacobi,alpha={alpha},cfl={cfl}"
            if c >= 0.8 and a == 0.005:
                out.append(record("stability_alpha_cfl", variant, "stability_class", None,
                                  status="failed", message="out of memory"))
            elif c >= 0.8 and a < 0.02:
                out.append(record("stability_alpha_cfl", variant, "stability_class", 2.0,
                                  message="unstable: diverged (velocity blow-up)"))
            elif c >= 0.4 and a == 0.0:
                out.append(record("stability_alpha_cfl", variant, "stability_class", 2.0,
                                  message="unstable: |u|max > 10 sqrt(gH)"))
            elif c >= 0.4 or a == 0.0:
                out.append(record("stability_alpha_cfl", variant, "stability_class", 1.0,
                                  message="degraded: pressure noise > 5 % of rho g H"))
            else:
                out.append(record("stability_alpha_cfl", variant, "stability_class", 0.0,
                                  message="stable: all checks pass"))
    return out


def gauges():
    out = []
    ref = {"G1": 0.120, "G2": 0.105, "G3": 0.082, "G4": 0.060}
    xs = {"G1": 0.5, "G2": 1.0, "G3": 1.6, "G4": 2.4}
    for g, r in ref.items():
        out.append(record("kasama_gauges", "experiment", f"reference_head:{g}", r,
                          suite="validation", message=f"x={xs[g]} unit=m"))
        out.append(record("kasama_gauges", "experiment", f"reference_gci:{g}", 0.05,
                          suite="validation"))
        for n, f in ((50, 1.08), (100, 1.02)):
            out.append(record("kasama_gauges", f"ppe=cholmod,H/dx={n}", f"gauge_head:{g}",
                              r * f, suite="validation", message=f"x={xs[g]}"))
    return out


def mound_markers(spacing=0.4):
    """Markers on a grid inside a trapezoidal rubble mound (crest z = 2 m over |x| <= 4 m,
    slopes 1:2 down to z = 0): [(name, x, z)]."""
    out, n = [], 0
    for j in range(int(2.0 / spacing)):
        z = (j + 0.5) * spacing
        half = 4.0 + 2.0 * (2.0 - z)
        for i in range(-int(half / spacing), int(half / spacing) + 1):
            x = i * spacing
            if abs(x) <= half - 0.5 * spacing:
                n += 1
                out.append((f"M{n}", round(x, 3), round(z, 3)))
    return out


def _gradient(x, z, x0, width, peak):
    """|i|/i_c of the demo: highest under the harbour-side heel of the caisson."""
    return peak * math.exp(-((x - x0) / width) ** 2 - ((z - 2.0) / 1.1) ** 2)


def piping():
    out = []
    markers = mound_markers()
    for name, x, z in markers:
        pred = _gradient(x, z, 3.6, 2.0, 1.7) > 1.0
        out.append(record("caisson_piping", "reference", f"reference_piping:{name}",
                          1.0 if pred else 0.0, suite="validation", message=f"x={x},z={z}"))
    for dx, x0, peak in (("0.02", 4.6, 1.5), ("0.01", 4.2, 1.8)):
        for name, x, z in markers:
            i = _gradient(x, z, x0, 1.8, peak)
            onset = round(2.0 + 12.0 * (peak - i) / (peak - 1.0), 3) if i > 1.0 else None
            out.append(record("caisson_piping", f"dh=0.145,dx={dx}", f"piping_onset:{name}",
                              onset, suite="validation", dx=float(dx),
                              message=f"x={x},z={z},i_max={i:.3f}"))
    return out


def all_records():
    return manufactured() + failed_case() + stability_sweep() + gauges() + piping()


def write(path, records=None):
    with open(path, "w", encoding="utf-8") as f:
        for r in records if records is not None else all_records():
            f.write(json.dumps(r) + "\n")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    write(sys.argv[1])

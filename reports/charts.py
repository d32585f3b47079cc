"""The report's charts, drawn with matplotlib (Agg) and returned as PNG bytes.

pareto_chart, accuracy_vs_cost, gauge_metrics, convergence, stability_map, gauge_plot,
piping_map, history_trends, benchmark_ratios.
"""
import io
import math

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import ticker  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from mpl_toolkits.axes_grid1 import make_axes_locatable  # noqa: E402
from PIL import Image as PILImage  # noqa: E402  (Debian python3-pil, matplotlib's own)

import stability  # noqa: E402
from variants import group_label  # noqa: E402

# Okabe-Ito: readable for colour-blind readers and in print.
PALETTE = ["#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#000000",
           "#F0E442"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*"]
# Onset times: viridis without its pale yellow end, so late markers still show on white;
# early onsets are dark.
ONSET_CMAP = ListedColormap(matplotlib.colormaps["viridis"](np.linspace(0.0, 0.85, 256)),
                            name="onset")
STYLE = {
    "font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10, "legend.fontsize": 9,
    "axes.spines.top": False, "axes.spines.right": False, "axes.grid": True,
    "grid.alpha": 0.35, "grid.linewidth": 0.6, "axes.axisbelow": True,
    "figure.dpi": 110, "savefig.dpi": 110, "font.family": "DejaVu Sans",
}


def _png(fig):
    """The figure as a PNG of 256 colours at most: a chart's flat colours and antialiased
    edges fit a palette without a visible change, at a third of the bytes of full RGBA, and
    the bytes are what the page, with every chart embedded, takes to open."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", bbox_inches="tight", facecolor="white")
    plt.close(fig)
    rgb = PILImage.open(io.BytesIO(buf.getvalue())).convert("RGB")
    out = io.BytesIO()
    rgb.quantize(colors=256, method=PILImage.Quantize.MEDIANCUT,
                 dither=PILImage.Dither.NONE).save(out, format="PNG")
    return out.getvalue()


def _style(i):
    return {"color": PALETTE[i % len(PALETTE)], "marker": MARKERS[i % len(MARKERS)]}


def metric_axis_label(metric):
    """Error metrics named *_rel are relative (dimensionless)."""
    return f"{metric} [–]" if "_rel" in metric or "order" in metric else metric


def _legend_below(fig, handles, labels):
    """The legend under the whole figure, clear of the axis labels."""
    if not handles:
        return
    fig.tight_layout()
    fig.legend(handles, labels, loc="upper center", ncol=min(len(labels), 3), frameon=False,
               bbox_to_anchor=(0.5, 0.0))


def _plain(x, _pos=None):
    """1, 20, 500, 2000 ... for axes in seconds or counts."""
    return f"{x:,.0f}".replace(",", "\u2009") if x >= 1 else f"{x:g}"


def _sci(x, _pos=None):
    """2×10⁻⁵ (mathtext); 10⁻⁵ for a power of ten."""
    if x <= 0 or not math.isfinite(x):
        return ""
    e = math.floor(math.log10(x) + 1e-9)
    m = x / 10 ** e
    if abs(m - round(m)) < 1e-6:
        m = round(m)
    if m == 1:
        return f"$10^{{{e}}}$"
    return f"${m:g}\\times10^{{{e}}}$"


def log_axis(ax, which, data, plain=False):
    """A log axis that shows at least two labelled ticks: 1-2-5 steps when the data span
    less than three decades. plain: numbers (seconds, counts) instead of 2×10^k."""
    axis = ax.xaxis if which == "x" else ax.yaxis
    (ax.set_xscale if which == "x" else ax.set_yscale)("log")
    vals = [v for v in data if v is not None and v > 0 and math.isfinite(v)]
    span = math.log10(max(vals) / min(vals)) if vals else 99
    subs = (1.0, 2.0, 5.0) if span < 1.6 else (1.0, 3.0) if span < 3 else None
    if subs:
        axis.set_major_locator(ticker.LogLocator(base=10, subs=subs))
        axis.set_minor_locator(ticker.LogLocator(base=10, subs=tuple(range(1, 10))))
        axis.set_minor_formatter(ticker.NullFormatter())
    axis.set_major_formatter(ticker.FuncFormatter(_plain if plain else _sci))


def accuracy_vs_cost(case, metric, groups):
    """groups: {group: DataFrame(resolution, wall_s, n_particles, value)}, coarse to fine.
    Two log-log panels: error against wall time and against particle count."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(10, 3.9), sharey=True)
        handles, labels = [], []
        annotate = len(groups) <= 3
        for i, (group, pts) in enumerate(groups.items()):
            st = _style(i)
            for ax, xcol in zip(axes, ("wall_s", "n_particles")):
                (line,) = ax.plot(pts[xcol], pts["value"], lw=1.6, ms=6, **st)
                if annotate:
                    for x, y, lab in zip(pts[xcol], pts["value"], pts["resolution"]):
                        ax.annotate(lab, (x, y), textcoords="offset points", xytext=(5, 5),
                                    fontsize=8, color=st["color"])
            handles.append(line)
            labels.append(group_label(group))
        ys = [v for p in groups.values() for v in p["value"]]
        for ax, xcol in zip(axes, ("wall_s", "n_particles")):
            log_axis(ax, "x", [v for p in groups.values() for v in p[xcol]], plain=True)
            log_axis(ax, "y", ys)
            ax.grid(True, which="minor", alpha=0.12)
        axes[0].set_xlabel("wall time of the run [s]")
        axes[1].set_xlabel("number of particles [–]")
        axes[0].set_ylabel(metric_axis_label(metric))
        axes[0].set_title("error against wall time")
        axes[1].set_title("error against particle count")
        fig.suptitle(f"{case}: {metric}", fontweight="bold")
        _legend_below(fig, handles, labels)
        return _png(fig)


# The family charts draw their Pareto front in black: their groups take the other colours,
# and a family with more groups than that colours only those on its front.
FAMILY_PALETTE = [c for c in PALETTE if c != "#000000"]
COLOURED_GROUPS = len(FAMILY_PALETTE)


# A family's axes span at least this factor, so that runs a few per cent apart read as close
# and the axis keeps two labelled ticks.
MIN_SPAN = 4.0


def _log_limits(values, span):
    """Log-axis limits around positive values: theirs with a margin of a tenth of their
    span in decades, widened about their geometric centre to at least `span`."""
    lo, hi = float(min(values)), float(max(values))
    pad = (hi / lo) ** 0.1
    lo, hi = lo / pad, hi * pad
    if hi / lo < span:
        centre, half = math.sqrt(lo * hi), math.sqrt(span)
        lo, hi = centre / half, centre * half
    return lo, hi


def _coloured_groups(points, on_front):
    """The groups drawn in colour: all of them when they fit the palette, else those with
    runs on the front, cheapest front run first (one colour kept for the rest, grey)."""
    groups = list(dict.fromkeys(points["group"]))
    if len(groups) <= COLOURED_GROUPS:
        return groups
    lead = points[on_front].sort_values("cost", kind="stable")["group"]
    return list(dict.fromkeys(lead))[:COLOURED_GROUPS - 1]


def pareto_chart(title, metric, points, on_front, labels):
    """Every run of a family, error against wall time (log-log): one line per variant group
    through its resolutions, the Pareto front as a dashed staircase with its runs ringed.
    points: group, resolution, cost, error; on_front: boolean Series like points."""
    coloured = _coloured_groups(points, on_front)
    groups = list(dict.fromkeys(points["group"]))
    others = [g for g in groups if g not in coloured]
    annotate = len(groups) <= 3 and len(points) <= 12
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.6, 4.3))
        handles, names = [], []
        for g in others:
            pts = points[points["group"] == g].sort_values("cost", kind="stable")
            (line,) = ax.plot(pts["cost"], pts["error"], color="0.72", lw=0.8, marker="o",
                              ms=3, zorder=1)
        if others:
            handles.append(line)
            names.append(f"other variant groups ({len(others)})")
        for i, g in enumerate(coloured):
            pts = points[points["group"] == g].sort_values("cost", kind="stable")
            st = {"color": FAMILY_PALETTE[i], "marker": MARKERS[i % len(MARKERS)]}
            (line,) = ax.plot(pts["cost"], pts["error"], lw=1.5, ms=6, zorder=3, **st)
            if annotate and len(pts) >= 2:   # a lone run is named by the legend
                for x, y, lab in zip(pts["cost"], pts["error"], pts["resolution"]):
                    if lab:
                        ax.annotate(lab, (x, y), textcoords="offset points", xytext=(5, 5),
                                    fontsize=8, color=st["color"])
            handles.append(line)
            names.append(labels.get(g, g))
        best = points[on_front].sort_values(["cost", "error"], kind="stable")
        ax.plot(best["cost"], best["error"], color="black", ls="--", lw=1.0,
                drawstyle="steps-post", zorder=2)
        ax.scatter(best["cost"], best["error"], s=160, facecolors="none",
                          edgecolors="black", linewidths=1.2, zorder=4)
        handles.append(Line2D([], [], color="black", ls="--", lw=1.0, marker="o", ms=11,
                              mfc="none", mew=1.2))
        names.append(f"Pareto front ({len(best)} of {len(points)} runs)")
        for which, col, plain in (("x", "cost", True), ("y", "error", False)):
            lo, hi = _log_limits(points[col], MIN_SPAN)
            (ax.set_xlim if which == "x" else ax.set_ylim)(lo, hi)
            log_axis(ax, which, [lo, hi], plain=plain)
        ax.grid(True, which="minor", alpha=0.12)
        ax.set_xlabel("wall time of the run [s]")
        ax.set_ylabel(metric_axis_label(metric))
        ax.set_title(title, fontweight="bold")
        ax.legend(handles, names, loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False,
                  fontsize=8)
        return _png(fig)


def gauge_metrics(title, ylabel, table):
    """One figure at every gauge (e.g. the reference solver's GCI per head gauge) in one
    chart: x the gauges, y the value (log), one marker series per variant group, its
    tolerance dashed in the same colour. table: gauge, group, value, tolerance, wall_s."""
    gauges = list(dict.fromkeys(table["gauge"]))
    pos = {g: i for i, g in enumerate(gauges)}
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(max(6.0, 2.5 + 0.3 * len(gauges)), 3.8))
        for i, (group, rows) in enumerate(table.groupby("group", sort=False)):
            st = _style(i)
            wall = rows["wall_s"].max()
            ax.plot([pos[g] for g in rows["gauge"]], rows["value"], lw=0, ms=6,
                    label=f"{group_label(group)} (run: {wall:.3g} s)", **st)
            tol = rows["tolerance"].dropna().unique()
            if len(tol) == 1:
                ax.axhline(tol[0], color=st["color"], ls="--", lw=1.0,
                           label=f"tolerance {group_label(group)}: {tol[0]:.2g}")
        log_axis(ax, "y", list(table["value"]) + list(table["tolerance"].dropna()))
        ax.set_xticks(range(len(gauges)), gauges, rotation=90 if len(gauges) > 12 else 0,
                      fontsize=8)
        ax.set_xlim(-0.6, len(gauges) - 0.4)
        ax.set_xlabel("gauge")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontweight="bold")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False, fontsize=8)
        return _png(fig)


def convergence(case, group, series_list):
    """Error against spacing for every error metric of one variant group, log-log, with
    reference slopes 1 and 2 through the coarsest point of the first metric."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.8, 4.4))
        spacing = series_list[0].spacing
        for i, s in enumerate(series_list):
            p = s.points
            ax.plot(p["h"], p["value"], lw=1.6, ms=6,
                    label=f"{s.metric} (fitted p = {s.fitted_order:.2f})", **_style(i))
        p0 = series_list[0].points
        # Reference slopes start half a step below the first metric's coarsest point so
        # they do not hide a series of the same order.
        h0, e0 = p0["h"].iloc[0], 0.5 * p0["value"].iloc[0]
        hmin = min(s.points["h"].min() for s in series_list)
        for order, ls in ((1, "--"), (2, ":")):
            xs = [h0, hmin]
            ax.plot(xs, [e0 * (x / h0) ** order for x in xs], color="0.35", ls=ls, lw=1.1,
                    label=f"slope {order}")
        hs = sorted({v for s in series_list for v in s.points["h"]})
        log_axis(ax, "x", hs, plain=True)
        if len(hs) <= 8:   # tick the spacings that were run
            ax.set_xticks(hs, [_plain(h) for h in hs])
            ax.xaxis.set_minor_formatter(ticker.NullFormatter())
        log_axis(ax, "y", [v for s in series_list for v in s.points["value"]] + [e0])
        ax.grid(True, which="minor", alpha=0.12)
        ax.set_xlabel("particle spacing dx [m]" if spacing == "dx"
                      else "relative spacing h (from the resolution key) [–]")
        ax.set_ylabel("error [–]")
        ax.set_title(f"{case}: {group_label(group)}", fontweight="bold")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1), frameon=False)
        return _png(fig)


def stability_map(m):
    """A grid coloured stable / degraded / unstable / no result with a letter in each cell
    (S, D, U, -) so the map reads without colour too."""
    classes = [None, 0, 1, 2]
    cmap = ListedColormap([stability.COLOURS[c] for c in classes])
    index = {c: i for i, c in enumerate(classes)}
    ys = m.y_values or [""]
    grid = [[index[m.cells.get((x, y), (None, ""))[0]] for x in m.x_values] for y in ys]
    with plt.rc_context({**STYLE, "axes.grid": False}):
        w = min(11, 1.6 + 0.75 * len(m.x_values))
        h = min(8, 1.4 + 0.55 * len(ys))
        fig, ax = plt.subplots(figsize=(max(w, 4.8), max(h, 2.2)))
        ax.imshow(grid, cmap=cmap, vmin=-0.5, vmax=len(classes) - 0.5, aspect="auto",
                  origin="lower")
        for j, y in enumerate(ys):
            for i, x in enumerate(m.x_values):
                cls = m.cells.get((x, y), (None, ""))[0]
                ax.text(i, j, stability.LETTERS[cls], ha="center", va="center",
                        fontsize=9, fontweight="bold",
                        color="white" if cls in (0, 2) else "black")
        ax.set_xticks(range(len(m.x_values)), m.x_values)
        ax.set_yticks(range(len(ys)), ys)
        ax.set_xlabel(m.x_key)
        ax.set_ylabel(m.y_key or "")
        ax.set_xticks([i - 0.5 for i in range(1, len(m.x_values))], minor=True)
        ax.set_yticks([j - 0.5 for j in range(1, len(ys))], minor=True)
        ax.grid(which="minor", color="white", lw=2)
        ax.tick_params(which="minor", length=0)
        for side in ("top", "right", "left", "bottom"):
            ax.spines[side].set_visible(False)
        title = f"{m.case}: stability" + (f" ({m.fixed})" if m.fixed else "")
        ax.set_title(title, fontweight="bold")
        handles = [Patch(color=stability.COLOURS[c],
                         label=f"{stability.LETTERS[c]} {stability.CLASSES[c]}")
                   for c in (0, 1, 2, None)]
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1),
                  frameon=False)
        return _png(fig)


def gauge_plot(gs):
    """Simulated values per variant against the reference with its uncertainty band."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(9, 4.2))
        profile = gs.has_profile()
        pos = {g: (gs.x[g] if profile else i) for i, g in enumerate(gs.gauges)}
        ref = [(pos[g], gs.ref[g], gs.gci.get(g)) for g in gs.gauges
               if gs.ref.get(g) is not None]
        if ref:
            xs, ys, band = zip(*ref)
            err = [abs(y) * b if b is not None else 0 for y, b in zip(ys, band)]
            ax.errorbar(xs, ys, yerr=err, fmt="s", color="black", mfc="white", mew=1.5,
                        ms=9, capsize=5, lw=1.3, zorder=3,
                        label="reference ± uncertainty" if any(err) else "reference")
        markers = ["o", "^", "D", "v", "P", "X", "*"]
        for i, (variant, vals) in enumerate(gs.sim.items()):
            pts = [(pos[g], vals[g]) for g in gs.gauges if vals.get(g) is not None]
            if pts:
                xs, ys = zip(*pts)
                ax.plot(xs, ys, lw=1.4 if profile else 0, ms=6, label=variant or "(default)",
                        color=PALETTE[i % len(PALETTE)], marker=markers[i % len(markers)],
                        zorder=4)
        unit = f" [{gs.unit}]" if gs.unit else ""
        ax.set_ylabel(f"{gs.quantity}{unit}")
        if profile:
            ax.set_xlabel("position x [m]")
        else:
            ax.set_xticks(range(len(gs.gauges)), gs.gauges)
            ax.set_xlabel("gauge")
            ax.set_xlim(-0.5, len(gs.gauges) - 0.5)
        ax.set_title(f"{gs.case}: {gs.quantity} at the gauges", fontweight="bold")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False)
        return _png(fig)


def _spacing(points):
    """The median distance from a marker to its nearest neighbour (m), or None."""
    if len(points) < 2:
        return None
    p = np.asarray(points, dtype=float)
    d = np.hypot(p[:, None, 0] - p[None, :, 0], p[:, None, 1] - p[None, :, 1])
    d[d == 0] = np.inf            # itself, and markers written twice at one place
    near = d.min(axis=1)
    near = near[np.isfinite(near)]
    return float(np.median(near)) if near.size else None


def piping_map(m, s):
    """The mound markers of one variant at (x, z), equal aspect: fixed markers as small
    grey dots, movable ones coloured by onset time, the reference's predicted zone as open
    circles around its markers (so both read at once), the earliest onset starred."""
    placed = {n: m.position(n) for n in m.markers if m.position(n) is not None}
    ref = [m.position(n) for n, v in m.reference.items() if v and m.position(n)]
    pts = list(placed.values()) + [p for n, p in m.ref_xz.items() if n not in placed]
    xs, zs = [p[0] for p in pts] or [0.0], [p[1] for p in pts] or [0.0]
    span_x, span_z = max(xs) - min(xs) or 1.0, max(zs) - min(zs) or 1.0
    pad = 0.5 * (_spacing(pts) or 0.05 * max(span_x, span_z))
    mov = [k for k in m.markers.values() if k.movable and k.name in placed]
    fixed = [placed[k.name] for k in m.markers.values()
             if k.ok and not k.movable and k.name in placed]
    none = [placed[k.name] for k in m.markers.values() if not k.ok and k.name in placed]
    with plt.rc_context(STYLE):
        width = 9.0
        # The height follows the mound's aspect (equal scales), within readable bounds.
        aspect = (span_z + 2 * pad) / (span_x + 2 * pad)
        fig, ax = plt.subplots(figsize=(width, min(7.5, max(2.6, 1.8 + 0.8 * width * aspect))))
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlim(min(xs) - pad, max(xs) + pad)
        ax.set_ylim(min(zs) - pad, max(zs) + pad)
        # A colour bar as tall as the axes (fig.colorbar would span the figure, taller than
        # axes the equal aspect keeps flat); made first, since it narrows the axes.
        cax = make_axes_locatable(ax).append_axes("right", size=0.15, pad=0.12) if mov \
            else None
        # Marker sizes from the markers' spacing on the page, so that neighbouring circles
        # do not overlap whether the mound has 20 markers or 2000.
        ax.apply_aspect()
        per_m = (ax.get_window_extent().width / (ax.get_xlim()[1] - ax.get_xlim()[0])
                 * 72.0 / fig.dpi)
        d = min(14.0, max(3.0, 0.8 * 2 * pad * per_m))     # points
        if fixed:
            ax.scatter(*zip(*fixed), s=(0.45 * d) ** 2, color="0.65", edgecolors="none",
                       zorder=2)
        if none:
            ax.scatter(*zip(*none), s=(0.6 * d) ** 2, marker="x", color="0.35", lw=1.0,
                       zorder=2)
        if mov:
            onsets = [k.onset for k in mov]
            lo, hi = min(onsets), max(onsets)
            if hi <= lo:   # one onset time: a range around it so the colour bar reads
                lo, hi = lo - 0.5, hi + 0.5
            sc = ax.scatter([placed[k.name][0] for k in mov], [placed[k.name][1] for k in mov],
                            s=(0.7 * d) ** 2, c=onsets, cmap=ONSET_CMAP, vmin=lo, vmax=hi,
                            edgecolors="none", zorder=3)
            fig.colorbar(sc, cax=cax).set_label("onset time [s]")
        else:
            ax.text(0.99, 0.97, "no marker became movable", transform=ax.transAxes,
                    ha="right", va="top", fontsize=9, color="0.3")
        if ref:
            ax.scatter(*zip(*ref), s=(1.15 * d) ** 2, facecolors="none", edgecolors="black",
                       linewidths=1.1, zorder=4)
        first = s.earliest
        if first is not None and first.name in placed:
            # An outline, so the marker's own colour (the earliest time) still shows.
            ax.scatter(*zip(placed[first.name]), s=(1.7 * d) ** 2, marker="*",
                       facecolors="none", edgecolors="#D55E00", linewidths=1.4, zorder=5)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("z [m]")
        ax.grid(True, alpha=0.2)
        ax.set_title(f"{m.case}: piping map — {m.variant or '(default)'}", fontweight="bold")
        ld = max(d, 6.0)    # legend symbols stay readable when the markers are tiny
        handles = []
        if fixed:
            handles.append(Line2D([], [], ls="", marker="o", ms=0.45 * ld, color="0.65",
                                  mec="none", label=r"fixed ($|i| \leq i_c$)"))
        if mov:
            handles.append(Line2D([], [], ls="", marker="o", ms=0.7 * ld, color=ONSET_CMAP(0.5),
                                  mec="none", label=r"movable ($|i| > i_c$), by onset time"))
        if m.ref_variant is not None:
            handles.append(Line2D([], [], ls="", marker="o", ms=1.15 * ld, mfc="none",
                                  mec="black", mew=1.1, label=r"reference: $|i| > i_c$"))
        if first is not None:
            handles.append(Line2D([], [], ls="", marker="*", ms=1.3 * ld, mfc="none",
                                  mec="#D55E00", mew=1.4,
                                  label=f"first onset ({first.name}, t = {first.onset:.3g} s)"))
        if none:
            handles.append(Line2D([], [], ls="", marker="x", ms=0.6 * ld, color="0.35",
                                  label="no result (run not ok)"))
        # borderaxespad (in font sizes) clears the tick labels and the x label at any height.
        if handles:
            ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0),
                      borderaxespad=3.0, ncol=2 if len(handles) == 4 else min(3, len(handles)),
                      frameon=False, handletextpad=0.4)
        return _png(fig)


def history_trends(title, runs, series, ylabel, log=True, limit=None, plain=False):
    """runs: x labels in time order; series: {label: [value or None per run]}."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(10, 4))
        x = list(range(len(runs)))
        for i, (label, vals) in enumerate(series.items()):
            pts = [(xi, v) for xi, v in zip(x, vals) if v is not None and v > 0 or
                   (not log and v is not None)]
            if pts:
                xs, ys = zip(*pts)
                ax.plot(xs, ys, lw=1.5, ms=5, label=label, **_style(i))
        if limit is not None:
            ax.axhline(limit, color="#cf222e", lw=1.2, ls="--", label="tolerance")
        if log:
            log_axis(ax, "y", [v for vals in series.values() for v in vals if v is not None]
                     + ([limit] if limit else []), plain=plain)
        ax.set_xticks(x, runs, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontweight="bold")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1), frameon=False)
        return _png(fig)


def benchmark_ratios(table, threshold):
    """Bars of normalised time, current over baseline, per benchmark of a regression check
    (benchmark_regression.compare), the threshold band shaded."""
    t = table.dropna(subset=["ratio"])
    colours = {"slower": PALETTE[3], "faster": PALETTE[2], "same": PALETTE[0]}
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(8, 0.3 * len(t) + 1.5))
        ax.barh(t["benchmark"], t["ratio"] - 1, left=1,
                color=[colours[v] for v in t["verdict"]])
        ax.axvspan(1 - threshold, 1 + threshold, color="0.9", zorder=0)
        ax.axvline(1, color="0.3", lw=0.8)
        ax.invert_yaxis()
        ax.set_xlabel("normalised time, current / baseline (band: the threshold)")
        ax.set_title("Benchmarks against the baseline (orange: slower, green: faster)")
        return _png(fig)

"""Pictures of a flow from a run file (run_files.Run), drawn with matplotlib (Agg) and
returned as PNG bytes: the water particles coloured by a field (pressure, head, speed,
density) at one or more stored instants, on one colour scale, the walls as grey dots and
the scene's porous regions (dashed) and solids (grey) outlined; with head, contour lines of
it through the water; with the run's mound markers, the markers (movable ones, the piping
zone, in red) at the marker time nearest each instant; with measured surface profiles, the
measured points over the particles.

panel(run, indices, field, profiles=None, title="") -> (PNG bytes, movable markers per
instant); movable_text(counts) -> a caption's words for them;
spread(n, count) -> the indices of `count` instants spread over n stored ones.
"""
import io

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402
from scipy.spatial import cKDTree  # noqa: E402

from run_files import FLUID, UNITS  # noqa: E402

CMAPS = {"pressure": "viridis", "head": "viridis", "speed": "magma", "density": "cividis"}
PANEL_WIDTH = 4.2   # inches per instant
CONTOURS = 12


def spread(n, count=4):
    """Indices of up to `count` instants evenly spread over n stored ones, first and last
    included."""
    if n <= count:
        return list(range(n))
    return sorted({int(round(k * (n - 1) / (count - 1))) for k in range(count)})


def spacing(position):
    """The particle spacing: the median distance to the nearest other particle."""
    if len(position) < 2:
        return 1.0
    d, _ = cKDTree(position).query(position, k=2)
    return float(np.median(d[:, 1]))


def _regions(scene, key):
    """(kind, points) of the scene's [[porous]] or [[solids]] entries in the x-z plane."""
    out = []
    for r in scene.get(key, []):
        if r.get("shape") == "polygon" and r.get("vertices"):
            out.append(("polygon", [(v[0], v[-1]) for v in r["vertices"]]))
        elif "lo" in r and "hi" in r:
            lo, hi = r["lo"], r["hi"]
            out.append(("box", [(lo[0], lo[-1]), (hi[0], hi[-1])]))
    return out


def _outline(ax, scene, key, **style):
    for shape, pts in _regions(scene, key):
        if shape == "polygon":
            ax.add_patch(Polygon(pts, closed=True, **style))
        else:
            (x0, z0), (x1, z1) = pts
            ax.add_patch(Rectangle((x0, z0), x1 - x0, z1 - z0, **style))


def _contour_head(ax, xz, head, dx, levels):
    """Contour lines of the head through the water: the particles' triangulation without the
    triangles that bridge a gap (an edge longer than 2.5 dx: across a solid or a dry patch)."""
    levels = levels[(levels > np.nanmin(head)) & (levels < np.nanmax(head))] if len(head) else []
    if len(xz) < 3 or not len(levels):
        return
    try:
        tri = Triangulation(xz[:, 0], xz[:, 1])
    except (ValueError, RuntimeError):
        return
    p = xz[tri.triangles]
    edges = np.linalg.norm(p - np.roll(p, 1, axis=1), axis=2)
    tri.set_mask(edges.max(axis=1) > 2.5 * dx)
    if np.all(tri.mask):
        return
    cs = ax.tricontour(tri, head, levels=levels, colors="black", linewidths=0.6, alpha=0.75, zorder=4)
    ax.clabel(cs, fontsize=6, fmt="%.3g", inline=True)


def _markers(ax, markers, time):
    """The markers at the marker time nearest `time`: lattice markers as small dots, the
    movable ones (|i| > i_c) red, the head gauges as triangles."""
    if markers is None or not len(markers.times):
        return 0
    k = int(np.argmin(np.abs(markers.times - time)))
    xz = markers.position[:, [0, -1]]
    movable = markers.movable[k] & ~markers.is_gauge
    lattice = ~markers.is_gauge & ~movable
    ax.scatter(xz[lattice, 0], xz[lattice, 1], s=1.2, c="#8a8a8a", alpha=0.6, linewidths=0,
               zorder=4)
    ax.scatter(xz[movable, 0], xz[movable, 1], s=9, c="#d62728", linewidths=0, zorder=5)
    ax.scatter(xz[markers.is_gauge, 0], xz[markers.is_gauge, 1], s=14, marker="^",
               facecolors="none", edgecolors="black", linewidths=0.6, zorder=5)
    return int(movable.sum())


def _dot_size(ax, fig, dx, width):
    """Marker area in points² for a particle of spacing dx on an axis `width` metres wide."""
    points_per_m = ax.get_position().width * fig.get_figwidth() * 72 / width
    return max(0.5, (0.9 * dx * points_per_m) ** 2)


def panel(run, indices, field, profiles=None, title=""):
    """One row of snapshots (run's indices) coloured by `field` on a shared scale; returns
    (PNG bytes, the number of movable markers at each instant: [] without markers).
    profiles: {time: (x, eta)} measured surfaces, drawn at the instants within 1e-6 s."""
    snaps = [run.snapshot(k) for k in indices]
    values = [run.field(s, field)[s.type == FLUID] for s in snaps]
    every = np.concatenate(values) if values else np.array([0.0])
    finite = every[np.isfinite(every)]
    # The scale over the bulk: a few surface or spray particles would stretch it.
    lo, hi = ((float(np.percentile(finite, 0.5)), float(np.percentile(finite, 99.5)))
              if finite.size else (0.0, 1.0))
    if hi <= lo:
        hi = lo + 1.0
    first = run.snapshot(0)  # the starting lattice: its spacing is dx
    dx = spacing(first.position[first.type == FLUID][:, [0, -1]])
    allxz = np.concatenate([s.position[:, [0, -1]] for s in snaps])
    xmin, zmin = allxz.min(axis=0) - dx
    xmax = allxz[:, 0].max() + dx
    # Up to the water's height (spray above it is clipped) and the solids, not the walls' top.
    water = np.concatenate([s.position[s.type == FLUID][:, -1] for s in snaps])
    tops = [max(p[-1] for p in pts) for key in ("solids", "porous")
            for _, pts in _regions(run.scene, key)]
    zmax = min(allxz[:, 1].max(), max([np.percentile(water, 99.5) if water.size else 0.0,
                                       *tops]) + 0.15 * (xmax - xmin)) + dx
    width, height = xmax - xmin, zmax - zmin
    n = len(snaps)
    # A wide flume in two columns, so that each instant keeps a readable height.
    cols = 2 if n > 2 and width > 2.5 * height else n
    rows = -(-n // cols)
    per = (PANEL_WIDTH if cols > 2 else 7.0) if n > 1 else 7.0
    fig, grid = plt.subplots(rows, cols, figsize=(per * cols, rows * (per * height / width + 0.9)),
                             squeeze=False, sharey=True, sharex=True)
    for ax in grid.ravel()[n:]:
        ax.set_visible(False)
    axes = [list(grid.ravel()[:n])]
    levels = np.linspace(lo, hi, CONTOURS + 2)[1:-1]
    mappable = None
    movable = []
    for ax, snap, value in zip(axes[0], snaps, values):
        ax.set_xlim(xmin, xmax)
        ax.set_ylim(zmin, zmax)
        ax.set_aspect("equal")
        ax.grid(False)
        fluid = snap.type == FLUID
        xz = snap.position[:, [0, -1]]
        size = _dot_size(ax, fig, dx, width)
        ax.scatter(xz[~fluid, 0], xz[~fluid, 1], s=size, c="#9a9a9a", linewidths=0)
        mappable = ax.scatter(xz[fluid, 0], xz[fluid, 1], s=size, c=value, cmap=CMAPS[field],
                              vmin=lo, vmax=hi, linewidths=0)
        _outline(ax, run.scene, "porous", fill=False, edgecolor="#8c564b", linestyle="--",
                 linewidth=1.0, zorder=3)
        _outline(ax, run.scene, "solids", facecolor="#6e6e6e", edgecolor="#444444",
                 linewidth=0.8, zorder=3)
        if field == "head":
            _contour_head(ax, xz[fluid], value, dx, levels)
        if run.markers is not None:
            movable.append(_markers(ax, run.markers, snap.time))
        for t, (x, eta) in (profiles or {}).items():
            if abs(t - snap.time) <= 1e-6:
                ax.plot(x, eta, "o", ms=3.2, mfc="white", mec="#d62728", mew=0.9, zorder=6,
                        label="measured surface")
                if ax is axes[0][0]:
                    ax.legend(loc="upper right", fontsize=7, frameon=True, framealpha=0.8)
        when = f"t = {snap.time:.4g} s"
        ax.set_title(f"{title}, {when}" if title and n == 1 else when, fontsize=10)
        ax.set_xlabel("x [m]")
    for row in grid:
        row[0].set_ylabel("z [m]")
    fig.subplots_adjust(left=0.06, right=0.9, wspace=0.08, hspace=0.3 if rows > 1 else 0.2)
    bar = fig.colorbar(mappable, ax=list(axes[0]), fraction=0.03, pad=0.015)
    bar.set_label(f"{field} [{UNITS[field]}]")
    if title and n > 1:
        # Just above the axes' titles: the equal aspect leaves the figure's top far above.
        fig.canvas.draw()
        top = max(ax.get_position().y1 for ax in axes[0])
        fig.text(0.5 * (grid[0][0].get_position().x0 + grid[0][-1].get_position().x1),
                 top + 26 / (72 * fig.get_figheight()), title, ha="center", fontsize=11)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100, bbox_inches="tight", facecolor="white")
    plt.close(fig)
    return buf.getvalue(), movable


def movable_text(movable):
    """'no marker movable' / 'up to N markers movable' for a caption."""
    if not movable:
        return ""
    most = max(movable)
    return "no marker movable" if most == 0 else f"up to {most} markers movable (red)"

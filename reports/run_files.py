"""Reading seepsph run files (HDF5, written by seep::RunFile beside their XDMF): the particle
snapshots, the scene the run was made with, and the mound markers when the run has them.

Layout: attribute dim; /snapshots/NNNNNN (attributes step, time) with position (n x dim),
velocity (n x dim), pressure, density, type (0 fluid, 1 wall, 2 dummy); /metadata (attributes
status, message, ...; dataset scene: the scene file's text); /markers when the scene has
markers (names, position, is_gauge, critical_gradient, time, and per interpolation
/markers/<eq14|shepard>/ head, movable, onset; attribute interpolation: the deciding one).

open_run(path) -> Run; Run.snapshot(k) -> Snapshot; Run.nearest(time) -> k. Every problem
raises RunFileError with the file and what is wrong.
"""
import math
import os
import tomllib
from dataclasses import dataclass

import h5py
import numpy as np

FLUID = 0
FIELDS = ("pressure", "head", "speed", "density")
UNITS = {"pressure": "Pa", "head": "m", "speed": "m/s", "density": "kg/m³"}


class RunFileError(Exception):
    pass


@dataclass
class Snapshot:
    step: int
    time: float
    position: np.ndarray   # n x dim
    velocity: np.ndarray   # n x dim
    pressure: np.ndarray
    density: np.ndarray
    type: np.ndarray       # 0 fluid, 1 wall, 2 dummy


@dataclass
class Markers:
    names: list
    position: np.ndarray   # m x dim
    is_gauge: np.ndarray   # m, bool
    times: np.ndarray      # K
    movable: np.ndarray    # K x m, bool (the deciding interpolation's)
    onset: np.ndarray      # m, NaN: never movable


class Run:
    """An open run file's contents, read on demand (the file stays open until close())."""

    def __init__(self, path, f):
        self.path = path
        self._f = f
        self.dim = int(f.attrs.get("dim", 2))
        group = f["snapshots"]
        self._names = sorted(group.keys())
        self.times = np.array([float(group[n].attrs["time"]) for n in self._names])
        self.steps = [int(group[n].attrs["step"]) for n in self._names]
        meta = f.get("metadata")
        self.status = _text(meta.attrs.get("status", "")) if meta is not None else ""
        self.message = _text(meta.attrs.get("message", "")) if meta is not None else ""
        self.scene = _scene(path, meta)
        physics = self.scene.get("physics", {})
        self.rho = float(physics.get("rho", 1000.0))
        gravity = physics.get("gravity", [0.0, -9.81] if self.dim == 2 else [0.0, 0.0, -9.81])
        self.g = math.sqrt(sum(float(x) ** 2 for x in gravity))
        self.head_datum = float(self.scene.get("output", {}).get("head_datum", 0.0))
        self.markers = _markers(f) if "markers" in f else None
        if self.markers is not None and "head_datum" in f["markers"].attrs:
            self.head_datum = float(f["markers"].attrs["head_datum"])

    def close(self):
        self._f.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def nearest(self, time):
        """The index of the stored snapshot nearest `time` (the earlier one on a tie)."""
        return int(np.argmin(np.abs(self.times - time)))

    def snapshot(self, k):
        g = self._f["snapshots"][self._names[k]]
        try:
            return Snapshot(self.steps[k], float(self.times[k]), g["position"][()],
                            g["velocity"][()], g["pressure"][()], g["density"][()],
                            g["type"][()])
        except KeyError as e:
            raise RunFileError(f"{self.path}: snapshot {self._names[k]} lacks a dataset "
                               f"({e})") from None

    def field(self, snap, name):
        """Per-particle values of a field: pressure, head (P/(rho g) + z - datum), speed or
        density."""
        if name == "pressure":
            return snap.pressure
        if name == "density":
            return snap.density
        if name == "speed":
            return np.linalg.norm(snap.velocity, axis=1)
        if name == "head":
            return snap.pressure / (self.rho * self.g) + snap.position[:, -1] - self.head_datum
        raise RunFileError(f"{self.path}: no field {name!r} (the fields: {', '.join(FIELDS)})")


def _text(x):
    return x.decode("utf-8", "replace") if isinstance(x, bytes) else str(x)


def _scene(path, meta):
    """The scene file's settings as a dict ({} when the run file holds no scene text)."""
    if meta is None or "scene" not in meta:
        return {}
    try:
        return tomllib.loads(_text(meta["scene"][()]))
    except tomllib.TOMLDecodeError as e:
        raise RunFileError(f"{path}: the scene text in /metadata/scene is not TOML ({e})") \
            from None


def _markers(f):
    g = f["markers"]
    names = [_text(n) for n in g["names"][()]]
    m = len(names)
    if m == 0:
        return None
    pick = g[_text(g.attrs.get("interpolation", "shepard"))]
    times = np.asarray(g["time"][()], dtype=float)
    return Markers(names, np.asarray(g["position"][()], dtype=float).reshape(m, -1),
                   np.asarray(g["is_gauge"][()]).astype(bool), times,
                   np.asarray(pick["movable"][()]).reshape(len(times), m).astype(bool),
                   np.asarray(pick["onset"][()], dtype=float))


def open_run(path):
    """Opens a run file; raises RunFileError for a missing file, one that is not HDF5 or
    one without particle snapshots."""
    if not os.path.exists(path):
        raise RunFileError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise RunFileError(f"{path}: not an HDF5 file ({e})") from None
    try:
        if "snapshots" not in f or not len(f["snapshots"]):
            raise RunFileError(f"{path}: no particle snapshots (not a seepsph run file, or "
                               "one written with no output)")
        return Run(path, f)
    except (RunFileError, KeyError) as e:
        f.close()
        if isinstance(e, RunFileError):
            raise
        raise RunFileError(f"{path}: not laid out as a seepsph run file ({e})") from None

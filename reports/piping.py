"""Piping maps of validation cases (the rubble mound under a caisson breakwater), from records.

Convention (all in one case's records):
- `piping_onset:<marker>`: per variant, one record per mound marker: the simulated time (s)
  at which the marker's hydraulic gradient |i| first exceeded the critical gradient i_c
  (the marker became *movable*); a null value with status ok means it never did. The
  message holds `x=<m>,z=<m>` (the marker's position) and optionally `i_max=<max |i|/i_c>`
  and `area=<m²>` (the part of the mound the marker stands for; unless every marker has
  one, each stands for an equal share).
- `reference_piping:<marker>`: 1 when the independent reference solver predicts |i| > i_c
  at the marker, else 0; message `x=<m>,z=<m>` (under a `criterion=` key also `i_ref=<the
  reference's reading / i_c>`, not read here); any variant (the newest record wins) with
  the same `criterion=` key as the map's, or none when the map's variant has none.
- A variant key `criterion=<name>` (validation/kasama) names the piping criterion a map and
  its reference were read under (`markers.criterion`: magnitude, upward, heave_prism); a map
  without it is under the run's own criterion.
A marker whose record has a status other than ok has no result: it is neither movable nor
fixed and is left out of the counts.

piping_maps(df) -> [PipingMap]; summary(m) -> Summary.
"""
import math
from dataclasses import dataclass, field

import pandas as pd

from gauges import tokens
from metric_kinds import PIPING_ONSET, REFERENCE_PIPING
from variants import number


@dataclass
class Marker:
    name: str
    x: float = None              # m
    z: float = None              # m
    onset: float = None          # s; None: never movable (or no result)
    ok: bool = True              # False: the run did not finish ok, no result
    i_max: float = None          # max |i| / i_c, when written
    area: float = None           # m², when written

    @property
    def movable(self):
        return self.ok and self.onset is not None

    def placed(self):
        return self.x is not None and self.z is not None


@dataclass
class PipingMap:
    suite: str
    case: str
    variant: str
    markers: dict = field(default_factory=dict)     # name -> Marker, in order written
    reference: dict = field(default_factory=dict)   # name -> True / False / None (no value)
    ref_xz: dict = field(default_factory=dict)      # name -> (x, z) from the reference
    ref_variant: str = None                         # None: no reference records
    notes: list = field(default_factory=list)       # non-ok runs, as "status — message"

    def position(self, name):
        """(x, z) of a marker: the simulation's, else the reference's, else None."""
        m = self.markers.get(name)
        if m is not None and m.placed():
            return m.x, m.z
        return self.ref_xz.get(name)


@dataclass
class Summary:
    markers: int                 # markers with a result
    no_result: int
    movable: int
    area_fraction: float         # movable share of the mound (by area or by count)
    by_area: bool                # True when every marker gave its area
    earliest: Marker             # the first marker to become movable, or None
    i_max: float                 # the largest |i|/i_c written, or None
    both: int = None             # movable here and in the reference (None: no reference)
    only_sim: int = None
    only_ref: int = None
    ref_zone: int = None         # reference markers predicted movable
    ref_missing: list = field(default_factory=list)   # reference markers this variant lacks
    unplaced: list = field(default_factory=list)      # markers without x or z


def _value(v):
    return float(v) if v is not None and not pd.isna(v) and math.isfinite(v) else None


def _xz(message):
    tok = tokens(message)
    return number(tok.get("x")), number(tok.get("z")), tok


def piping_maps(df):
    if df.empty:
        return []
    maps, refs, first = {}, {}, {}
    recs = df.assign(_t=pd.to_datetime(df["time"], utc=True), _seq=range(len(df)))
    for _, r in recs.sort_values(["_t", "_seq"], kind="stable").iterrows():
        name, _, marker = str(r["metric"]).partition(":")
        if not marker or name not in (PIPING_ONSET, REFERENCE_PIPING):
            continue
        x, z, tok = _xz(r["message"])
        key = (r["suite"], r["case"], tokens(r["variant"]).get("criterion"))
        if name == REFERENCE_PIPING:
            # Sorted by time, so the newest reference record of a marker overwrites older ones.
            v = _value(r["value"]) if r["status"] == "ok" else None
            ref = refs.setdefault(key, {"values": {}, "xz": {}, "variants": []})
            ref["values"][marker] = None if v not in (0.0, 1.0) else v == 1.0
            if x is not None and z is not None:
                ref["xz"][marker] = (x, z)
            if r["variant"] not in ref["variants"]:
                ref["variants"].append(r["variant"])
            continue
        m = maps.setdefault((*key, r["variant"]), PipingMap(*key[:2], r["variant"]))
        first[id(m)] = min(first.get(id(m), r["_seq"]), r["_seq"])
        ok = r["status"] == "ok"
        m.markers[marker] = Marker(marker, x, z, _value(r["value"]) if ok else None, ok,
                                   number(tok.get("i_max")), number(tok.get("area")))
        if not ok:
            note = f"{r['status']} — {r['message'] or ''}".rstrip(" —")
            if note not in m.notes:
                m.notes.append(note)
    # In the order the variants were first written, as the other sections do.
    out = sorted(maps.values(), key=lambda m: first[id(m)])
    for m in out:
        ref = refs.get((m.suite, m.case, tokens(m.variant).get("criterion")))
        if ref:
            m.reference, m.ref_xz = dict(ref["values"]), dict(ref["xz"])
            m.ref_variant = ", ".join(v or "(default)" for v in ref["variants"])
    return out


def summary(m):
    done = [k for k in m.markers.values() if k.ok]
    movable = [k for k in done if k.movable]
    by_area = bool(done) and all(k.area is not None and k.area > 0 for k in done)
    if by_area:
        total = sum(k.area for k in done)
        fraction = sum(k.area for k in movable) / total
    else:
        fraction = len(movable) / len(done) if done else None
    earliest = min(movable, key=lambda k: k.onset) if movable else None
    peaks = [k.i_max for k in done if k.i_max is not None]
    s = Summary(len(done), len(m.markers) - len(done), len(movable), fraction, by_area,
                earliest, max(peaks) if peaks else None,
                unplaced=[n for n in m.markers if m.position(n) is None])
    if m.ref_variant is not None:
        compared = [k for k in done if m.reference.get(k.name) is not None]
        s.both = sum(1 for k in compared if k.movable and m.reference[k.name])
        s.only_sim = sum(1 for k in compared if k.movable and not m.reference[k.name])
        s.only_ref = sum(1 for k in compared if not k.movable and m.reference[k.name])
        s.ref_zone = sum(1 for v in m.reference.values() if v)
        s.ref_missing = [n for n in m.reference if n not in m.markers]
    return s

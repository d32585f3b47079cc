"""Gauge and profile values of validation cases, from records.

Convention (all in one case's records):
- `gauge_<quantity>:<gauge>`: the simulated value at a gauge or profile point, one record
  per variant (e.g. `gauge_head:G1`, `gauge_eta_max:P3`).
- `reference_<quantity>:<gauge>`: the reference value there (experiment or independent
  model), any variant (the newest one wins).
- `reference_gci:<gauge>`: optional relative uncertainty of the reference at that gauge as a
  fraction (0.05 = 5 %; a GCI_fine for a numerical reference, the measurement uncertainty for
  an experiment); drawn as a band reference * (1 +- gci).
- The message of a gauge or reference record may hold `x=<number>` (position along the
  profile, metres) and `unit=<unit>`; with x on every gauge the plot is a profile over x,
  otherwise the gauges are shown in the order they first appear.

gauge_sets(df) -> [GaugeSet].
"""
import math
import re
from dataclasses import dataclass, field

import pandas as pd

from metric_kinds import kind
from variants import number

UNITS = {"head": "m", "eta": "m", "level": "m", "depth": "m", "h": "m", "elevation": "m",
         "pressure": "Pa", "p": "Pa", "u": "m/s", "v": "m/s", "velocity": "m/s",
         "speed": "m/s", "discharge": "m³/s", "q": "m²/s", "force": "N"}
_TOKEN = re.compile(r"(\w+)=([^\s;,]+)")


def tokens(message):
    return dict(_TOKEN.findall(message)) if isinstance(message, str) else {}


def unit_of(quantity, explicit=None):
    if explicit:
        return explicit
    for part in (quantity, quantity.split("_")[0]):
        if part in UNITS:
            return UNITS[part]
    return ""


@dataclass
class GaugeSet:
    suite: str
    case: str
    quantity: str
    unit: str = ""
    gauges: list = field(default_factory=list)      # names in order
    x: dict = field(default_factory=dict)           # gauge -> position (m)
    sim: dict = field(default_factory=dict)         # variant -> {gauge: value or None}
    status: dict = field(default_factory=dict)      # variant -> (status, message)
    ref: dict = field(default_factory=dict)         # gauge -> reference value
    gci: dict = field(default_factory=dict)         # gauge -> relative uncertainty

    def has_profile(self):
        return bool(self.gauges) and all(g in self.x for g in self.gauges)


def _value(v):
    return float(v) if v is not None and not pd.isna(v) and math.isfinite(v) else None


def gauge_sets(df):
    if df.empty:
        return []
    sets, gcis = {}, {}
    for _, r in df.iterrows():
        metric = str(r["metric"])
        name, _, gauge = metric.partition(":")
        if not gauge or kind(metric) == "piping":   # reference_piping: is not a gauge
            continue
        key = (r["suite"], r["case"])
        tok = tokens(r["message"])
        if name == "reference_gci":
            gcis.setdefault(key, {})[gauge] = _value(r["value"])
            continue
        if name.startswith("gauge_"):
            quantity, is_ref = name[len("gauge_"):], False
        elif name.startswith("reference_"):
            quantity, is_ref = name[len("reference_"):], True
        else:
            continue
        s = sets.setdefault((*key, quantity), GaugeSet(*key, quantity))
        if gauge not in s.gauges:
            s.gauges.append(gauge)
        if "x" in tok and number(tok["x"]) is not None:
            s.x[gauge] = number(tok["x"])
        if tok.get("unit"):
            s.unit = tok["unit"]
        if is_ref:
            s.ref[gauge] = _value(r["value"])
        else:
            s.sim.setdefault(r["variant"], {})[gauge] = (
                _value(r["value"]) if r["status"] == "ok" else None)
            if r["status"] != "ok" or r["variant"] not in s.status:
                s.status[r["variant"]] = (r["status"], r["message"] or "")
    out = []
    for (suite, case, quantity), s in sets.items():
        s.unit = unit_of(quantity, s.unit)
        s.gci = {g: v for g, v in gcis.get((suite, case), {}).items()
                 if g in s.gauges and v is not None}
        if s.has_profile():
            s.gauges.sort(key=lambda g: s.x[g])
        out.append(s)
    return out


def within_band(sim, ref, gci):
    """True/False when the simulated value lies in reference * (1 +- gci); None without a
    value, a reference or an uncertainty."""
    if sim is None or ref is None or gci is None:
        return None
    return abs(sim - ref) <= abs(ref) * gci

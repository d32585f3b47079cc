"""Variant strings: what differs between runs of a case, as comma-separated `key=value` pairs,
e.g. `ppe=cg_jacobi,alpha=0.010,H/dx=25`. A bare token (no `=`, e.g. `order`) is kept as a
key without value.

parse_variant(text) -> [(key, value or None)], split_resolution(text) -> Resolution,
format_variant(pairs) -> text, number(text) -> float or None.
"""
import math
import re
from dataclasses import dataclass

# Keys that say how fine the run is; removing them from a variant leaves the variant group
# (the series of runs that differ only in resolution).
RESOLUTION_KEYS = ("H/dx", "nx", "dx", "grid")
# A bare token `H/N` (standing_wave_2d's `mode=3,H/20`) says the resolution too: H/dx = N.
_BARE_RESOLUTION = re.compile(r"^H/(\d+(?:\.\d*)?)$")


def parse_variant(text):
    """'a=1,b=x,order' -> [('a', '1'), ('b', 'x'), ('order', None)]. Blank parts are dropped;
    spaces around keys and values are stripped."""
    pairs = []
    for part in str(text or "").split(","):
        part = part.strip()
        if not part:
            continue
        key, sep, value = part.partition("=")
        pairs.append((key.strip(), value.strip() if sep else None))
    return pairs


def format_variant(pairs):
    return ",".join(k if v is None else f"{k}={v}" for k, v in pairs)


def number(text):
    """The value as a float when it reads as one (finite), else None."""
    try:
        x = float(text)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def _h_from_key(key, value):
    """A length proportional to the particle spacing, from one resolution key, or None.
    H/dx=N, nx=N and a bare H/N give 1/N; dx=v gives v; grid=NxM(xK) gives (N*M*K)^(-1/dims)."""
    if value is None:
        bare = _BARE_RESOLUTION.match(key)
        return 1.0 / float(bare.group(1)) if bare and float(bare.group(1)) > 0 else None
    if key == "dx":
        x = number(value)
        return x if x and x > 0 else None
    if key in ("H/dx", "nx"):
        x = number(value)
        return 1.0 / x if x and x > 0 else None
    if key == "grid":
        parts = [number(p) for p in re.split(r"[x×*]", value)]
        if parts and all(p and p > 0 for p in parts):
            return math.prod(parts) ** (-1.0 / len(parts))
    return None


def is_resolution_key(key, value):
    """A resolution key (`H/dx=25`, `nx=64`, `dx=0.01`, `grid=64x32`) or a bare `H/20`."""
    return key in RESOLUTION_KEYS or (value is None and bool(_BARE_RESOLUTION.match(key)))


@dataclass(frozen=True)
class Resolution:
    group: str    # the variant without its resolution keys ('' when nothing else is left)
    label: str    # the resolution keys as written, e.g. 'H/dx=25' ('' when there are none)
    h_key: float  # spacing from the keys (relative units), or None when they give none


def split_resolution(text):
    """Splits a variant into its group and its resolution part.

    >>> split_resolution('ppe=cg_jacobi,alpha=0.010,H/dx=25')
    Resolution(group='ppe=cg_jacobi,alpha=0.010', label='H/dx=25', h_key=0.04)
    """
    pairs = parse_variant(text)
    res = [(k, v) for k, v in pairs if is_resolution_key(k, v)]
    rest = [(k, v) for k, v in pairs if not is_resolution_key(k, v)]
    h = None
    for k, v in res:
        h = _h_from_key(k, v)
        if h is not None:
            break
    return Resolution(format_variant(rest), format_variant(res), h)


def group_label(group):
    """How a variant group is named in tables and legends."""
    return group if group else "(default)"


def varying_keys(variants):
    """Keys, in order of first appearance, whose value differs between the given variants
    (a key absent from some variants counts as differing)."""
    seen, values = [], {}
    parsed = [dict(parse_variant(v)) for v in variants]
    for p in parsed:
        for k in p:
            if k not in values:
                seen.append(k)
                values[k] = set()
    for p in parsed:
        for k in seen:
            values[k].add(p.get(k, "\0absent"))
    return [k for k in seen if len(values[k]) > 1]


def short_labels(groups):
    """{group: its values of the keys that differ between the groups}: beside each other,
    `ppe=cg_jacobi,surface_p=zero` and `ppe=cg_jacobi,surface_p=half_spacing` read
    `surface_p=zero` and `surface_p=half_spacing`. A group left empty by that keeps its
    group_label."""
    keys = set(varying_keys(groups))
    out = {}
    for g in groups:
        shown = format_variant([(k, v) for k, v in parse_variant(g) if k in keys])
        out[g] = shown or group_label(g)
    return out


def sort_key(value):
    """Sorts numbers numerically before other text."""
    x = number(value)
    return (0, x, "") if x is not None else (1, 0.0, str(value))

"""What kind of figure a metric record holds, from its name (and tolerance).

- order:      `observed_order*` - an order of convergence the case computed itself
- stability:  `stability_class` - one point of a stability sweep (0 stable, 1 degraded,
              2 unstable; the message names the rule that classified it)
- gauge:      `gauge_<quantity>:<gauge>` - a simulated value at a gauge or profile point
- reference:  `reference_<quantity>:<gauge>`, `reference_gci:<gauge>` - the reference value
              at that point and its relative uncertainty
- piping:     `piping_onset:<marker>`, `reference_piping:<marker>` - when a mound marker
              became movable, and whether the reference predicts it does (a piping map)
- error:      judged with `<=` against a tolerance, or named like an error
              (`err`, `L1`, `L2`, `Linf`, `_rel`, `_abs`, `rms`: the porous dam break's
              `rms_eta_t0.35`, its surface's RMS deviation from the measured one); these get convergence tables and
              accuracy-versus-cost charts
- other:      anything else (e.g. cost figures such as particle_steps_per_s)
"""
import math
import re

ORDER_PREFIX = "observed_order"
STABILITY = "stability_class"
PIPING_ONSET = "piping_onset"
REFERENCE_PIPING = "reference_piping"
_ERROR_NAME = re.compile(r"(err|(^|_)L(1|2|inf)(_|$)|_rel(_|$)|_abs(_|$)|(^|_)rms(_|$))",
                         re.IGNORECASE)
# A gauge's name inside a metric's name: `head_G12_gci_abs`, `level_error:G3`.
_GAUGE_IN_NAME = re.compile(r"(?<=[_:])G\d+(?=_|$)")
_COST_NAME = re.compile(r"(per_s$|^wall|^time_|_time$|^memory|^steps$|^iterations)")


def kind(metric, tolerance=None, comparison="<="):
    m = str(metric)
    if m.startswith(ORDER_PREFIX):
        return "order"
    if m == STABILITY:
        return "stability"
    # Before the gauge kinds: `reference_piping:M1` would otherwise read as a reference
    # value of a quantity "piping".
    if m.partition(":")[0] in (PIPING_ONSET, REFERENCE_PIPING) and ":" in m:
        return "piping"
    if m.startswith("gauge_") and ":" in m:
        return "gauge"
    if m.startswith("reference_") and ":" in m:
        return "reference"
    if _COST_NAME.search(m):
        return "other"
    judged = tolerance is not None and not (isinstance(tolerance, float) and math.isnan(tolerance))
    if (judged and comparison == "<=") or _ERROR_NAME.search(m):
        return "error"
    return "other"


def is_cost(metric):
    """A cost figure (wall time, throughput, memory, steps, iterations)."""
    return bool(_COST_NAME.search(str(metric)))


def is_error(metric, tolerance=None, comparison="<="):
    return kind(metric, tolerance, comparison) == "error"


def error_metrics(df):
    """The error metrics of a records frame, in order of first appearance. A metric counts
    as an error when any of its records classifies it so."""
    out = []
    for m, t, c in zip(df["metric"], df["tolerance"], df["comparison"]):
        if m not in out and is_error(m, t, c):
            out.append(m)
    return out


def gauge_pattern(metric):
    """The metric's name with its gauge written G* (`head_G12_gci_abs` -> `head_G*_gci_abs`),
    or None when the name holds no gauge (G<number> between underscores or after a colon).
    The metrics of one case with the same pattern are one figure at every gauge."""
    m = str(metric)
    return _GAUGE_IN_NAME.sub("G*", m, count=1) if _GAUGE_IN_NAME.search(m) else None


def gauge_in_name(metric):
    """The gauge a metric name holds (`head_G12_gci_abs` -> `G12`), or None."""
    found = _GAUGE_IN_NAME.search(str(metric))
    return found.group(0) if found else None

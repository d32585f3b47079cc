"""The one-line reading under a family's accuracy-versus-cost chart, in words computed from
its runs (pareto.compare with two or more variant groups, pareto.scaling with one):

- "At equal error (pressure_L2_rel = 0.005, the smallest that both variant groups reach),
  surface_p=half_spacing is at least 66 times cheaper than surface_p=zero (≤ 1.7 s against
  111 s)."
- "ppe=cg_jacobi,alpha=0.010: halving the error costs 6.8 times the wall time (error ∝
  cost^-0.36, fitted over 3 runs)."
"""
import pareto

SAME = 1.1     # cost ratios below this read "about the same"
_BOUND = {"=": "", ">=": "at least ", "<=": "at most ", "?": "roughly "}


def number(x):
    """Two significant digits, three from 100 up, never in e-notation from 1 up: 0.0052,
    4.1, 66, 4280."""
    if abs(x) >= 100:
        return f"{float(f'{x:.3g}'):.0f}"
    return f"{x:.2g}"


def seconds(reach):
    mark = {"at most": "≤ ", "interpolated": "≈ "}.get(reach.how, "")
    return f"{mark}{number(reach.cost)} s"


def _times(cmp, other, labels):
    ratio, bound = cmp.ratio(other)
    if ratio < SAME and bound != ">=":
        return f"costs about the same as {labels[other[0]]} ({seconds(cmp.cheapest[1])} " \
               f"against {seconds(other[1])})"
    return (f"is {_BOUND[bound]}{number(ratio)} times cheaper than {labels[other[0]]} "
            f"({seconds(cmp.cheapest[1])} against {seconds(other[1])})")


def comparison_text(cmp, metric, labels):
    x = labels[cmp.cheapest[0]]
    n = len(cmp.reaching)
    which = ("the smallest that both variant groups reach" if cmp.groups == 2 else
             f"the smallest that all {n} variant groups reach" if n == cmp.groups else
             f"the smallest that {n} of the {cmp.groups} variant groups reach")
    text = (f"At equal error ({metric} = {number(cmp.error)}, {which}), {x} "
            f"{_times(cmp, cmp.runner_up, labels)}")
    if n >= 3:
        ratio, bound = cmp.ratio(cmp.dearest)
        text += (f" and {_BOUND[bound]}{number(ratio)} times cheaper than "
                 f"{labels[cmp.dearest[0]]}, the dearest ({seconds(cmp.dearest[1])})")
    return text + "."


def scaling_text(s, label):
    if s.cost_to_halve is None:
        return (f"{label}: the error does not fall as the wall time grows (error ∝ "
                f"cost^{number(-s.exponent)}, fitted over {s.runs} runs).")
    return (f"{label}: halving the error costs {number(s.cost_to_halve)} times the wall time "
            f"(error ∝ cost^-{number(s.exponent)}, fitted over {s.runs} runs).")


def reading(family):
    """The reading of one family (families.Family), or '' when its runs give none."""
    pts = family.points
    cmp = pareto.compare(pts)
    if cmp is not None:
        return comparison_text(cmp, family.metric, family.labels)
    s = pareto.scaling(pts)
    if s is None:
        return ""
    group = pts["group"].iloc[0]
    return scaling_text(s, family.labels.get(group, group))

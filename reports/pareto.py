"""Accuracy against cost in numbers: the Pareto front of a case's runs in (cost, error), what
it costs a variant group to reach an error, and the comparisons the report reads off them.

points: a DataFrame with columns group, cost, error (both positive), one row per run.

front(points) -> boolean Series; cost_to_reach(points, error) -> Reach or None;
compare(points) -> Comparison or None (two or more groups); scaling(points) -> Scaling or None
(one group).
"""
import math
from dataclasses import dataclass

import numpy as np


def front(points):
    """True for the runs no other run dominates: none is at most as dear and at most as far
    off with one of the two strictly smaller. Equal runs are both on the front."""
    c = points["cost"].to_numpy(dtype=float)
    e = points["error"].to_numpy(dtype=float)
    no_worse = (c[None, :] <= c[:, None]) & (e[None, :] <= e[:, None])
    better = (c[None, :] < c[:, None]) | (e[None, :] < e[:, None])
    dominated = (no_worse & better).any(axis=1)
    return points.assign(_f=~dominated)["_f"].rename("front")


@dataclass(frozen=True)
class Reach:
    cost: float
    how: str    # 'run' (a run has this error), 'interpolated' (log-log between two runs of
    #             the group's front) or 'at most' (the group's cheapest run is already below
    #             the error: reaching it may cost less than that run)


def cost_to_reach(points, error):
    """What it costs one group to reach `error`, from its own front, or None when no run of
    the group is that accurate. Between two runs of its front the cost is interpolated
    log-log (error and cost follow power laws over a resolution series)."""
    own = points[front(points)].sort_values(["cost", "error"], kind="stable")
    costs, errors = list(own["cost"]), list(own["error"])
    if not errors or error < min(errors):
        return None
    if error >= errors[0]:
        return Reach(costs[0], "run" if error == errors[0] else "at most")
    for (c0, e0), (c1, e1) in zip(zip(costs, errors), zip(costs[1:], errors[1:])):
        if error == e1:
            return Reach(c1, "run")
        if e1 < error < e0:
            t = (math.log(e0) - math.log(error)) / (math.log(e0) - math.log(e1))
            return Reach(math.exp(math.log(c0) + t * (math.log(c1) - math.log(c0))),
                         "interpolated")
    return None   # not reached: error below the group's front (cannot happen)


@dataclass(frozen=True)
class Comparison:
    error: float        # the error compared at: the smallest that all groups (more than
    #                     three: half of them) reach
    reaching: list      # [(group, Reach)] of the groups that reach it, cheapest first
    groups: int         # groups in the family

    @property
    def cheapest(self):
        return self.reaching[0]

    @property
    def runner_up(self):
        return self.reaching[1]

    @property
    def dearest(self):
        return self.reaching[-1]

    def ratio(self, other):
        """How many times dearer `other` (a (group, Reach) of reaching) is than the cheapest,
        and whether that factor is exact ('='), a lower bound ('>=') or an upper bound
        ('<=') or unknown ('?'): a Reach 'at most' may cost less than its run."""
        (_, cheap), (_, dear) = self.cheapest, other
        low, high = cheap.how == "at most", dear.how == "at most"
        bound = "?" if low and high else ">=" if low else "<=" if high else "="
        return dear.cost / cheap.cost, bound


def compare(points):
    """The groups compared at equal error: at the smallest error that every group reaches,
    or with more than three groups half of them, each reaching group's cost
    (cost_to_reach), cheapest first. None with fewer than two groups."""
    groups = list(dict.fromkeys(points["group"]))
    if len(groups) < 2:
        return None
    best = {g: points.loc[points["group"] == g, "error"].min() for g in groups}
    need = len(groups) if len(groups) <= 3 else math.ceil(len(groups) / 2)
    target = sorted(best.values())[need - 1]
    reaching = []
    for g in groups:
        r = cost_to_reach(points[points["group"] == g], target)
        if r is not None:
            reaching.append((g, r))
    reaching.sort(key=lambda gr: gr[1].cost)
    return Comparison(target, reaching, len(groups))


@dataclass(frozen=True)
class Scaling:
    exponent: float     # k in error ~ cost^(-k), least squares over the runs
    runs: int

    @property
    def cost_to_halve(self):
        """The factor on the cost that halves the error, or None when the error does not
        fall with the cost."""
        return 2.0 ** (1.0 / self.exponent) if self.exponent > 0 else None


def scaling(points):
    """How the error of one group falls with its cost (two or more runs at distinct
    costs), or None."""
    c = np.log(points["cost"].to_numpy(dtype=float))
    e = np.log(points["error"].to_numpy(dtype=float))
    if len(c) < 2 or np.ptp(c) == 0:
        return None
    slope = np.polyfit(c, e, 1)[0]
    return Scaling(float(-slope), len(c))

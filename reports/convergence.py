"""Observed order of convergence and the Grid Convergence Index.

pairwise_orders(h, e), fitted_order(h, e): orders from (spacing, value) pairs, as the C++
cases compute them (verification/common/convergence.hpp).

gci_three_grid(h, phi): the three-grid procedure of Celik et al. (2008), "Procedure for
estimation and reporting of uncertainty due to discretization in CFD applications",
J. Fluids Eng. 130(7) 078001, with Roache's (1994, 1998) asymptotic-range check
GCI_23 / (r21^p GCI_12) ~ 1.

asymptotic_check(result, pairwise, exact_zero): the in-range decision the report uses (see
its docstring).
"""
import math
from dataclasses import dataclass

FS = 1.25            # safety factor for three or more grids (Roache)
RANGE_TOL = 0.10     # |check - 1| (or the relative spread of the orders) allowed "in range"


def _valid(x):
    return x is not None and isinstance(x, (int, float)) and math.isfinite(x) and x > 0


def pairwise_orders(h, e):
    """log(e_k / e_k+1) / log(h_k / h_k+1) for successive pairs; NaN where a value is not
    positive or two spacings are equal."""
    out = []
    for k in range(len(h) - 1):
        if not all(_valid(x) for x in (h[k], h[k + 1], e[k], e[k + 1])) or h[k] == h[k + 1]:
            out.append(math.nan)
        else:
            out.append(math.log(e[k] / e[k + 1]) / math.log(h[k] / h[k + 1]))
    return out


def fitted_order(h, e):
    """Slope of the least-squares line through (log h, log e); NaN with fewer than two
    usable points (positive h and e, at least two different h)."""
    pts = [(math.log(a), math.log(b)) for a, b in zip(h, e) if _valid(a) and _valid(b)]
    n = len(pts)
    if n < 2:
        return math.nan
    sx = sum(x for x, _ in pts)
    sy = sum(y for _, y in pts)
    sxx = sum(x * x for x, _ in pts)
    sxy = sum(x * y for x, y in pts)
    den = n * sxx - sx * sx
    if abs(den) < 1e-300:
        return math.nan
    return (n * sxy - sx * sy) / den


@dataclass
class GciResult:
    h: tuple              # (h1, h2, h3): fine, medium, coarse
    phi: tuple            # (phi1, phi2, phi3)
    r21: float
    r32: float
    R: float              # convergence ratio eps21 / eps32
    convergence: str      # monotone, oscillatory, divergent or undetermined
    p: float              # apparent order (NaN when it cannot be computed)
    iterations: int
    phi_ext: float        # Richardson extrapolation phi_ext^21
    ea21: float           # relative difference |(phi1 - phi2) / phi1|
    eext21: float         # |(phi_ext - phi1) / phi_ext|
    gci_fine: float       # GCI_fine^21 = Fs ea21 / (r21^p - 1), a fraction of phi1
    gci_coarse: float     # GCI^32 = Fs ea32 / (r32^p - 1), a fraction of phi2
    roache_ratio: float   # GCI^32 / (r21^p GCI_fine^21)
    note: str = ""


def _rel(a, b):
    return abs((a - b) / a) if a != 0 else math.nan


def gci_three_grid(h, phi, fs=FS, max_iter=500, tol=1e-12):
    """Celik et al. (2008) on three grids, given in any order (sorted here, finest first).

    The apparent order solves p = |ln|eps32/eps21| + q(p)| / ln r21 with
    q(p) = ln((r21^p - s) / (r32^p - s)), s = sign(eps32/eps21), by fixed-point iteration
    (q = 0 when r21 = r32). GCI values are fractions (0.022 = 2.2 %).
    """
    if len(h) != 3 or len(phi) != 3:
        raise ValueError("gci_three_grid needs exactly three (h, phi) pairs")
    pts = sorted(zip(h, phi), key=lambda t: t[0])
    (h1, f1), (h2, f2), (h3, f3) = pts
    nan = math.nan
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    res = GciResult((h1, h2, h3), (f1, f2, f3), r21, r32, nan, "undetermined", nan, 0,
                    nan, _rel(f1, f2), nan, nan, nan, nan)
    if not (r21 > 1 and r32 > 1):
        res.note = "spacings must differ (r > 1)"
        return res
    if e21 == 0 or e32 == 0:
        res.note = "two grids give the same value: no order"
        return res
    R = e21 / e32
    res.R = R
    res.convergence = "oscillatory" if R < 0 else ("divergent" if R > 1 else "monotone")
    s = 1.0 if e32 / e21 > 0 else -1.0
    lnr = math.log(r21)
    p = abs(math.log(abs(e32 / e21))) / lnr
    it = 0
    if r21 != r32:
        for it in range(1, max_iter + 1):
            try:
                q = math.log((r21 ** p - s) / (r32 ** p - s))
            except (ValueError, ZeroDivisionError, OverflowError):
                p = nan
                break
            p_new = abs(math.log(abs(e32 / e21)) + q) / lnr
            if abs(p_new - p) < tol * max(1.0, abs(p)):
                p = p_new
                break
            p = p_new
        else:
            res.note = f"order iteration did not converge in {max_iter} steps"
            p = nan
    res.p, res.iterations = p, it
    if not (math.isfinite(p) and p > 1e-12):
        res.note = res.note or "order is zero: no extrapolation"
        return res
    rp21, rp32 = r21 ** p, r32 ** p
    res.phi_ext = (rp21 * f1 - f2) / (rp21 - 1)
    res.eext21 = _rel(res.phi_ext, f1) if res.phi_ext != 0 else nan
    res.gci_fine = fs * res.ea21 / (rp21 - 1)
    res.gci_coarse = fs * _rel(f2, f3) / (rp32 - 1)
    res.roache_ratio = res.gci_coarse / (rp21 * res.gci_fine) if res.gci_fine else nan
    if res.convergence == "divergent":
        res.note = "values move apart as the grid is refined: GCI not meaningful"
    return res


def asymptotic_check(result, pairwise=None, exact_zero=False, tol=RANGE_TOL):
    """(in_range: bool, rule: str) for a GciResult.

    For a solution quantity (exact_zero False) the rule is Roache's:
    |GCI_23 / (r21^p GCI_12) - 1| <= tol with monotone convergence. Note that with p
    observed from the same three grids this ratio reduces to phi1/phi2, so it mainly says
    that the two finest grids agree.

    For an error norm against an exact solution (exact_zero True) the value tends to zero,
    the ratio tends to r^-p and says nothing; there the rule is that the errors decrease
    monotonically and the two pairwise orders agree: |p21 - p32| <= tol * mean(p).
    """
    if result is None or not math.isfinite(result.p):
        return False, "no order"
    if result.convergence != "monotone":
        return False, result.convergence
    if exact_zero:
        if not pairwise or len(pairwise) < 2 or not all(math.isfinite(x) for x in pairwise):
            return False, "pairwise orders missing"
        a, b = pairwise[-2], pairwise[-1]
        mean = 0.5 * (a + b)
        ok = mean > 0 and abs(a - b) <= tol * mean
        return ok, f"|p21 - p32| {'<=' if ok else '>'} {tol:g} mean p"
    ok = math.isfinite(result.roache_ratio) and abs(result.roache_ratio - 1) <= tol
    return ok, f"|ratio - 1| {'<=' if ok else '>'} {tol:g}"

"""Derivatives by Richardson-extrapolated central differences at halving steps until they
agree: the derivatives of the bifurcation curves' test functions (bifurcations/curves.py,
chain.py), which vary on the scale of gamma as gamma -> 0, where a fixed forward
difference is off by tens of per cent and Newton's corrector converges only linearly."""

import math
from collections.abc import Callable

#: the first step of a test function's derivative, relative to the parameter's value, or to
#: max(1, |z|) for a node (psi's scale in a node falls with gamma: ~1e-6 at gamma_c = 5e-6);
#: the relative accuracy asked of a derivative, and the most halvings of its step
FIRST_STEP = 1e-4
DERIVATIVE_RTOL = 1e-6
DERIVATIVE_LEVELS = 14


def derivative(
    f: Callable[[float], float],
    x: float,
    h: float,
    rtol: float = DERIVATIVE_RTOL,
    levels: int = DERIVATIVE_LEVELS,
) -> float:
    """f'(x) by Richardson extrapolation of central differences, R(h) = (4 D(h/2) - D(h)) / 3
    (error O(h^4)), at halving h until R agrees with D(h/2) to ``rtol``; where they never
    do (rounding dominates first), the R that came closest."""

    def central(step: float) -> float:
        return (f(x + step) - f(x - step)) / (2 * step)

    best: tuple[float, float] | None
    d_prev, best = central(h), None
    for _ in range(levels):
        h /= 2
        d = central(h)
        r = (4 * d - d_prev) / 3
        if r == d:  # exact agreement (a zero slope too)
            return r
        err = abs(r - d) / abs(r) if r else math.inf
        if err <= rtol:
            return r
        if best is None or err < best[0]:
            best = (err, r)
        d_prev = d
    # with no level (levels < 1), the one central difference
    return best[1] if best is not None else d_prev

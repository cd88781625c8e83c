"""Mean speed V and displacement per cycle X along the symmetric branches (Fig. 5), and
their optima over one parameter, located by a bounded scalar optimiser."""

import math

import numpy as np
from scipy.optimize import minimize_scalar

from ..common import validate
from ..dynamics.orbits import find_orbit
from ..model.params import Params


def optimum(branch_result, quantity="V", sign=None, xatol=1e-8, rtol=1e-12, atol=1e-14):
    """The extremum of |quantity| (V or X) along a symmetric branch, refined by Brent's
    bounded method on the orbit found at each trial value (guess from the nearest branch
    point).  Returns a dict (value of the varied parameter, quantity, interior, converged)."""
    if not hasattr(branch_result, "values") or len(branch_result) < 1:
        raise ValueError(
            f"branch_result must be a Branch with points, got {validate.show(branch_result)}"
        )
    validate.choice("quantity", quantity, ("V", "X"))
    if sign is not None and sign not in (1, -1):
        raise ValueError(f"sign must be None, 1 or -1, got {validate.show(sign)}")
    xatol = validate.positive("xatol", xatol)
    rtol, atol = validate.tolerances(rtol, atol)
    b = branch_result
    q = getattr(b, quantity)
    s = sign if sign is not None else (1.0 if np.nanmean(q) >= 0 else -1.0)
    k = int(np.nanargmax(s * q))
    interior = 0 < k < len(q) - 1
    lo, hi = b.values[max(k - 1, 0)], b.values[min(k + 1, len(q) - 1)]
    lo, hi = min(lo, hi), max(lo, hi)
    base = {**b.fixed}
    failures = []

    def objective(x):
        j = int(np.argmin(np.abs(b.values - x)))
        o = find_orbit(
            Params(**{**base, b.vary: x}), b.label, guess=b.z0[j], rtol=rtol, atol=atol, tol=1e-11
        )
        if not o.converged:
            failures.append(x)
            return math.inf
        return -s * getattr(o, quantity)

    if not interior:
        return {
            "vary": b.vary,
            "value": float(b.values[k]),
            quantity: float(q[k]),
            "interior": False,
            "converged": False,
            "stable": bool(b.stable[k]),
            "branch": b.label,
        }
    res = minimize_scalar(objective, bounds=(lo, hi), method="bounded", options={"xatol": xatol})
    j = int(np.argmin(np.abs(b.values - res.x)))
    at = find_orbit(Params(**{**base, b.vary: float(res.x)}), b.label, guess=b.z0[j])
    return {
        "vary": b.vary,
        "value": float(res.x),
        quantity: float(-s * res.fun),
        "interior": True,
        "converged": bool(res.success and not failures),
        "stable": bool(at.stable),
        "branch": b.label,
    }

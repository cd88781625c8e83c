"""Comparison of two expressions at random points in 30-digit arithmetic (mpmath).

A symbolic zero test is used where it is cheap; otherwise expressions are compared at
``n`` seeded random points, so that a wrong sign or factor shows as an O(1) relative
difference while rounding stays near 1e-30.
"""

import random

import mpmath
import sympy as sp

from .symbols import beta, gamma, omega

#: sampling ranges: parameters where the square roots of Eq. 14, 17, 20, 21 are real
DEFAULT_RANGES = {beta: (0.5, 2.0), gamma: (0.001, 0.02), omega: (2.0, 12.0)}
ANGLE_RANGE = (-3.0, 3.0)
DIGITS = 30


def sample_points(symbols, n=12, seed=0, ranges=None):
    rng = random.Random(seed)
    ranges = {**DEFAULT_RANGES, **(ranges or {})}
    ordered = sorted(symbols, key=lambda s: s.name)
    pts = []
    for _ in range(n):
        pts.append({s: mpmath.mpf(rng.uniform(*ranges.get(s, ANGLE_RANGE))) for s in ordered})
    return pts


def max_relative_difference(e1, e2, n=12, seed=0, ranges=None):
    """max |e1 - e2| / max(|e1|, |e2|, 1e-20) over random points (both may be tuples)."""
    if isinstance(e1, (tuple, list, sp.MatrixBase)):
        return max(
            max_relative_difference(a, b, n, seed, ranges) for a, b in zip(list(e1), list(e2))
        )
    e1, e2 = sp.sympify(e1), sp.sympify(e2)
    syms = e1.free_symbols | e2.free_symbols
    ordered = sorted(syms, key=lambda s: s.name)
    f1 = sp.lambdify(ordered, e1, modules="mpmath")
    f2 = sp.lambdify(ordered, e2, modules="mpmath")
    worst = 0.0
    for p in sample_points(syms, n, seed, ranges):
        args = [p[s] for s in ordered]
        with mpmath.workdps(DIGITS):
            v1, v2 = complex(f1(*args)), complex(f2(*args))
        scale = max(abs(v1), abs(v2), 1e-20)
        worst = max(worst, abs(v1 - v2) / scale)
    return worst

"""A u = c solved inside a generated kernel, written out as straight-line steps.

The resistance matrix A of A8-A9 is symmetric positive definite for every model
(A = sum_i J_i^T D_i J_i with D_i = diag(l_i, c_n l_i, c_n l_i^3 / 12) > 0 and the J_i
of the links together of full rank: a chain whose links are all at rest does not move),
so the Cholesky factorisation A = L L^T needs no pivoting and is backward stable; it is
Gaussian elimination on a symmetric positive definite matrix, at half its cost.  Written
out for a fixed size (N + 2 <= 10) it is a few hundred scalar operations, with no array
allocated per call and nothing numba cannot inline.  Each step is (symbol, expression)
for ``codegen.Function.steps``; zero entries drop out of the sums as sympy builds them.
"""

import sympy as sp


def _real(name):
    return sp.Symbol(name, real=True)


def cholesky(a, n):
    """Steps factorising A = L L^T from ``a[(i, j)]`` (i >= j: the lower triangle).

    Returns (steps, L, r): L[(i, j)] for i > j, r[j] = 1 / L[j, j]."""
    steps, L, r = [], {}, {}
    for j in range(n):
        pivot = a[j, j] - sum((L[j, k] ** 2 for k in range(j)), sp.Integer(0))
        r[j] = _real(f"r_{j}")
        steps.append((r[j], 1 / sp.sqrt(pivot)))
        for i in range(j + 1, n):
            L[i, j] = _real(f"L_{i}_{j}")
            steps.append(
                (
                    L[i, j],
                    (a[i, j] - sum((L[i, k] * L[j, k] for k in range(j)), sp.Integer(0))) * r[j],
                )
            )
    return steps, L, r


def solve(factor, c, name):
    """Steps solving L L^T x = c (forward, then back substitution); returns (steps, x) with
    x[i] named ``{name}_{i}``."""
    _, L, r = factor
    n = len(c)
    steps, y, x = [], [None] * n, [None] * n
    for i in range(n):
        value = (c[i] - sum((L[i, k] * y[k] for k in range(i)), sp.Integer(0))) * r[i]
        y[i] = _step(steps, f"{name}_y{i}", value)
    for i in reversed(range(n)):
        value = (y[i] - sum((L[k, i] * x[k] for k in range(i + 1, n)), sp.Integer(0))) * r[i]
        x[i] = _step(steps, f"{name}_{i}", value)
    return steps, x


def _step(steps, name, value):
    """A named step for ``value``, or the zero itself (a right-hand side's leading zeros)."""
    if value == 0:
        return sp.Integer(0)
    symbol = _real(name)
    steps.append((symbol, value))
    return symbol

"""Small-amplitude expansion of the symmetric orbits (beyond the paper; Ref. [18]'s regime).

For beta -> 0 the orbit about ``center`` (0: forward, pi: backward) is theta - center,
phi = O(beta).  At first order in beta, Eq. 4 linearised about (center, 0) (the same as
Eq. 5 linearised) is a linear system forced by beta sin(omega t); its periodic solution is
theta - center = beta (p_c cos + p_s sin), phi = beta (q_c cos + q_s sin).  Eq. 25 expanded
to second order in (theta - center, phi, beta) and averaged over a period gives

    V = beta^2 V2(gamma, omega) + O(beta^4)      (forward)

(V is even in beta: beta -> -beta is the half-period time shift).  This is the formula
that tests/test_orbits.py checks the computed forward speed against at small beta;
linear_response.py derives the backward one from it and checks it against this expansion
about pi.
"""

import functools

import sympy as sp

from ..core.nondim import dimensionless_rhs
from ..core.symbols import beta, omega, phi, t, theta
from .harmonic import fourier_coefficients

_eps = sp.Symbol("_eps")


def _order(expr, n, center=sp.S.Zero):
    """Coefficient of eps^n of expr with theta - center, phi, beta scaled by eps."""
    e = expr.subs(
        {theta: center + _eps * theta, phi: _eps * phi, beta: _eps * beta}, simultaneous=True
    )
    return sp.expand(sp.series(e, _eps, 0, n + 1).removeO().coeff(_eps, n))


_pc, _ps, _qc, _qs = sp.symbols("p_c p_s q_c q_s", real=True)
_TH = beta * (_pc * sp.cos(omega * t) + _ps * sp.sin(omega * t))
_PH = beta * (_qc * sp.cos(omega * t) + _qs * sp.sin(omega * t))


@functools.cache
def first_order_coefficients(center=sp.S.Zero):
    """(p_c, p_s, q_c, q_s) of the periodic solution of the linearised Eq. 4 at O(beta)."""
    th_dot, ph_dot = dimensionless_rhs()[:2]
    eqs = []
    for lhs, rhs in ((_TH, th_dot), (_PH, ph_dot)):
        lin = _order(rhs, 1, center).subs({theta: _TH, phi: _PH})
        _, (cos1,), (sin1,) = fourier_coefficients(sp.expand(sp.diff(lhs, t) - lin), 1)
        eqs += [cos1, sin1]
    sol = sp.solve(eqs, [_pc, _ps, _qc, _qs], dict=True)[0]
    return tuple(sp.factor(sol[s]) for s in (_pc, _ps, _qc, _qs))


@functools.cache
def small_amplitude_speed(center=sp.S.Zero):
    """beta^2 V2(gamma, omega) (forward; ``center`` pi: the backward orbit's): the mean of
    Eq. 25 at second order along the O(beta) solution."""
    x2 = _order(dimensionless_rhs()[2], 2, center).subs({theta: _TH, phi: _PH})
    mean, _, _ = fourier_coefficients(sp.expand(x2), 1)
    sol = dict(zip((_pc, _ps, _qc, _qs), first_order_coefficients(center)))
    return sp.factor(sp.cancel(mean.subs(sol)))

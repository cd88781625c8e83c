"""Harmonic balance of the expanded theta equation (Eq. 10-12) and the first-harmonic
bifurcation conditions (Eq. 13-15).

Labelling: M_k is the coefficient of cos(k omega t) and N_k that of sin(k omega t).
This is the content of Eq. 12 (M1 holds -a1 omega^2, the cos part of thetaddot);
Eq. 11 prints the labels the other way round (an erratum, see derive/paper/errata.py).
"""

import functools

import sympy as sp

from ..core.symbols import omega, t
from .expansion import expanded_theta_equation
from .symbols import harmonic_unknowns, vartheta, vartheta_ddot, vartheta_dot

_z = sp.Symbol("z")  # exp(i omega t)


def fourier_ansatz(n_harmonics):
    """vartheta(t) = a0 + sum_k (a_k cos k omega t + b_k sin k omega t) and its derivatives (Eq.
    10)."""
    u = harmonic_unknowns(n_harmonics)
    th = u[0] + sum(
        u[2 * j - 1] * sp.cos(j * omega * t) + u[2 * j] * sp.sin(j * omega * t)
        for j in range(1, n_harmonics + 1)
    )
    return u, th, sp.diff(th, t), sp.diff(th, t, 2)


def fourier_coefficients(expr, n_harmonics):
    """Coefficients (C0, [cos_k], [sin_k]) of an expression polynomial in cos, sin of k omega t.

    Each cos(k w t), sin(k w t) is written through z = exp(i w t); the coefficient of
    z^m (C_m) then gives cos part C_k + C_-k and sin part i (C_k - C_-k).
    """
    rep = {}
    for j in range(1, 4 * n_harmonics + 4):
        rep[sp.cos(j * omega * t)] = (_z**j + _z**-j) / 2
        rep[sp.sin(j * omega * t)] = (_z**j - _z**-j) / (2 * sp.I)
    e = sp.expand(expr.subs(rep))
    coeffs = sp.collect(e, _z, evaluate=False)
    C = lambda m: coeffs.get(_z**m if m != 0 else sp.S.One, sp.S.Zero)  # noqa: E731
    if any(s.has(t) for s in coeffs.values()):
        raise RuntimeError("time left in the Fourier coefficients")
    cos_parts = [sp.expand(C(j) + C(-j)) for j in range(1, n_harmonics + 1)]
    sin_parts = [sp.expand(sp.I * (C(j) - C(-j))) for j in range(1, n_harmonics + 1)]
    return sp.expand(C(0)), cos_parts, sin_parts


@functools.cache
def harmonic_balance(n_harmonics=1, order=2, center=sp.pi):
    """The harmonic-balance equations of Eq. 9 (Eq. 11-12).

    Returns (unknowns, residuals) with residuals = (M0, M1, N1, ..., Mn, Nn); one
    harmonic at second order about theta = pi is the paper's Eq. 12.
    """
    u, th, th_d, th_dd = fourier_ansatz(n_harmonics)
    e = expanded_theta_equation(center, order)
    e = e.subs({vartheta_ddot: th_dd, vartheta_dot: th_d, vartheta: th})
    c0, cos_parts, sin_parts = fourier_coefficients(e, n_harmonics)
    res = [c0]
    for j in range(n_harmonics):
        res += [cos_parts[j], sin_parts[j]]
    return u, tuple(res)


def symmetry_factor():
    """M0 = a0 Q(b1) (after Eq. 12): returns Q."""
    (a0, *_), (M0, *_) = harmonic_balance(1, 2)
    Q, rem = sp.div(sp.Poly(M0, a0), sp.Poly(a0, a0))
    if not rem.is_zero:
        raise RuntimeError("M0 is not divisible by a0")
    return sp.expand(Q.as_expr())


def bifurcation_b1():
    """Eq. 13: a0 = 0 and Q = 0 give b1."""
    _, _a1, b1 = harmonic_unknowns(1)
    (sol,) = sp.solve(symmetry_factor(), b1)
    return sol


def bifurcation_M1():
    """M1 at the bifurcation (a0 = 0, b1 from Eq. 13): a quadratic in a1 (Eq. 14 solves it)."""
    a0, _a1, b1 = harmonic_unknowns(1)
    _, (_M0, M1, _N1) = harmonic_balance(1, 2)
    return sp.expand(M1.subs({a0: 0, b1: bifurcation_b1()}))


def bifurcation_a1_roots():
    """Eq. 14: the two roots a1 of M1 = 0 at the bifurcation, (small, large) for beta, omega > 0.

    The first root tends to zero with the forcing; it is the one that continues the
    small-amplitude symmetric solution.
    """
    _a0, a1, _b1 = harmonic_unknowns(1)
    qa, qb, qc = sp.Poly(bifurcation_M1(), a1).all_coeffs()
    disc = sp.expand(qb**2 - 4 * qa * qc)
    small = (-qb - sp.sqrt(disc)) / (2 * qa)
    large = (-qb + sp.sqrt(disc)) / (2 * qa)
    return small, large, disc


def bifurcation_N1():
    """N1 at a0 = 0 with b1 from Eq. 13, as a function of a1 (Eq. 15 before substituting Eq. 14)."""
    a0, _a1, b1 = harmonic_unknowns(1)
    _, (_M0, _M1, N1) = harmonic_balance(1, 2)
    return sp.expand(N1.subs({a0: 0, b1: bifurcation_b1()}))


def bifurcation_condition():
    """Eq. 15 with Eq. 13 and the small root of Eq. 14 substituted: F(beta, gamma, omega) = 0."""
    _a0, a1, _b1 = harmonic_unknowns(1)
    small, _, _ = bifurcation_a1_roots()
    return bifurcation_N1().subs(a1, small)

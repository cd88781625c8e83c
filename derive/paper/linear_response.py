"""Two results the paper does not state, from its own equations (docs/derivation.md,
Sections 12 and 15).

1. **The linear-response transition.**  On the symmetric backward orbit the first harmonic
   at O(beta) is the forced response of the linear part of Eq. 9 (no gamma, no nonlinear
   term): M1 = N1 = 0 of Eq. 12 at a0 = 0 kept to first degree in (a1, b1, beta) at
   gamma = 0.  The mean equation M0 = a0 Q(b1) (Eq. 12, 13) changes sign where
   Q(b1) = 0, so the transition is gamma (omega^2 + 144) = 18 beta^2.  It is the leading
   order of Eq. 20 (report/bifurcations.py shows the expansion).

2. **The exact small-beta speeds.**  V = beta^2 V2(gamma, omega) + O(beta^4) on the forward
   orbit (small_amplitude.py).  theta -> theta + pi is the same as (beta, gamma) ->
   (-beta, -gamma) in Eq. 4 and turns xdot of Eq. 25 into -xdot; V is even in beta, so the
   backward orbit's speed is -beta^2 V2(-gamma, omega) + O(beta^4).  ``backward_speed``
   checks this against the expansion about pi itself.  V2 = (27/4) / ((omega - 9 gamma /
   omega)^2 + (12 + 15 gamma / 4)^2) is largest at omega = 3 sqrt(gamma), the backward
   |V2(-gamma)| likewise.
"""

import functools

import sympy as sp

from ..core.symbols import beta, gamma, omega
from .harmonic import harmonic_balance, symmetry_factor
from .small_amplitude import small_amplitude_speed
from .symbols import harmonic_unknowns

a0, a1, b1 = harmonic_unknowns(1)


def _linear_part(expr):
    """The terms of ``expr`` of first degree in (a1, b1, beta), at gamma = 0."""
    e = sp.expand(expr.subs(gamma, 0))
    return sp.Add(
        *[term for term in sp.Add.make_args(e) if sp.Poly(term, a1, b1, beta).total_degree() == 1]
    )


@functools.cache
def linear_balance():
    """(M1, N1) of Eq. 12 at a0 = 0, linear part: the balance of the linear forced response."""
    _, (_M0, M1, N1) = harmonic_balance(1, 2)
    return _linear_part(M1.subs(a0, 0)), _linear_part(N1.subs(a0, 0))


@functools.cache
def linear_response():
    """(a1, b1) of the linear forced response of the backward orbit (O(beta))."""
    sol = sp.solve(linear_balance(), [a1, b1], dict=True)[0]
    return sp.factor(sol[a1]), sp.factor(sol[b1])


@functools.cache
def linear_transition():
    """F(beta, gamma, omega) = gamma (omega^2 + 144) - 18 beta^2, zero at the transition:
    Q(b1) = -(9/2) beta b1 - 9 gamma with b1 of the linear response, times -(omega^2+144)/9."""
    Q = symmetry_factor().subs(b1, linear_response()[1])
    F = sp.factor(sp.cancel(-Q * (omega**2 + 144) / 9))
    if sp.expand(F - (gamma * (omega**2 + 144) - 18 * beta**2)) != 0:
        raise RuntimeError(f"unexpected linear-response transition {F}")
    return sp.expand(F)


def critical_values():
    """(beta_c(gamma, omega), gamma_c(beta, omega), omega_c(beta, gamma)) where F = 0:
    the positive roots (omega_c is real only where 18 beta^2 > 144 gamma)."""
    F = linear_transition()
    beta_c = sp.sqrt(gamma * (omega**2 + 144) / 18)
    gamma_c = 18 * beta**2 / (omega**2 + 144)
    omega_c = sp.sqrt(18 * beta**2 / gamma - 144)
    for var, root in ((beta, beta_c), (gamma, gamma_c), (omega, omega_c)):
        if sp.simplify(F.subs(var, root)) != 0:
            raise RuntimeError(f"{root} is not a root of {F} in {var}")
    return beta_c, gamma_c, omega_c


def V2():
    """V2(gamma, omega) = lim V / beta^2 of the forward orbit."""
    return sp.factor(small_amplitude_speed() / beta**2)


@functools.cache
def backward_speed():
    """beta^2 times the backward orbit's V2: -beta^2 V2(-gamma, omega), checked equal to
    the small-amplitude expansion about theta = pi."""
    by_symmetry = sp.factor(-(beta**2) * V2().subs(gamma, -gamma))
    direct = small_amplitude_speed(sp.pi)
    if sp.simplify(by_symmetry - direct) != 0:
        raise RuntimeError("the backward small-beta speed is not -beta^2 V2(-gamma)")
    return by_symmetry


def speed_optimum():
    """The omega > 0 where V2 is largest (and |V2(-gamma)|): 3 sqrt(gamma), for gamma > 0."""
    g = sp.Symbol("g", positive=True)
    roots = set()
    for v in (V2(), V2().subs(gamma, -gamma)):
        roots |= set(sp.solve(sp.numer(sp.factor(sp.diff(v.subs(gamma, g), omega))), omega))
    if len(roots) != 1:
        raise RuntimeError(f"V2 should have one stationary omega, not {roots}")
    return roots.pop().subs(g, gamma)

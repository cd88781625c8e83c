"""Section 3.2: the small-phi reduction (Eq. 5) and the elimination of phi with the
D operator (Eq. 6-8), giving a second-order equation in theta alone."""

import functools

import sympy as sp

from ..core.nondim import dimensionless_rhs
from ..core.symbols import phi, t, theta, theta_dot
from .symbols import theta_ddot


def linearise_in_phi(expr):
    """expr(phi) ~ expr(0) + expr'(0) phi: the linear term of the Taylor series in phi."""
    e0 = sp.simplify(expr.subs(phi, 0))
    e1 = sp.simplify(sp.diff(expr, phi).subs(phi, 0))
    return e0 + e1 * phi


@functools.cache
def small_phi_system():
    """(thetadot, phidot) of Eq. 4 linearised in phi about phi = 0 (Eq. 5)."""
    th_dot, ph_dot = dimensionless_rhs()[:2]
    return linearise_in_phi(th_dot), linearise_in_phi(ph_dot)


def _split(expr):
    """expr = e0(theta, t) + e1 phi with e1 constant (Eq. 5 is affine in phi)."""
    e1 = sp.diff(expr, phi)
    if e1.has(theta, t, phi):
        raise ValueError("Eq. 5 is expected to have constant coefficients of phi")
    return sp.expand(expr.subs(phi, 0)), e1


@functools.cache
def phi_operator_equation():
    """Eq. 6: (D - g1) phi = g0 from the second row of Eq. 5; returns (-g1, g0)."""
    g0, g1 = _split(small_phi_system()[1])
    return -g1, g0


def d_operator_step():
    """Eq. 7: (D - g1) applied to the first row of Eq. 5, as (lhs, rhs) in theta(t), phi(t).

    lhs = (D - g1) thetadot, rhs = (D - g1)(f0) + f1 (D - g1) phi with thetadot = f0 + f1 phi.
    """
    f0, f1 = _split(small_phi_system()[0])
    shift, _ = phi_operator_equation()
    Th, Ph = sp.Function("theta")(t), sp.Function("phi")(t)
    D = lambda e: sp.diff(e, t) + shift * e  # noqa: E731  the operator D + 12
    f0_t = f0.subs(theta, Th)
    return D(sp.diff(Th, t)), D(f0_t) + f1 * D(Ph)


@functools.cache
def theta_equation():
    """Eq. 8: substituting Eq. 6 into Eq. 7 eliminates phi.

    Returns the left-hand side E(theta, thetadot, thetaddot, t) of E = 0, with the
    coefficient of thetaddot equal to 1.
    """
    lhs, rhs = d_operator_step()
    shift, g0 = phi_operator_equation()
    Th, Ph = sp.Function("theta")(t), sp.Function("phi")(t)
    # (D + 12) phi = g0 (Eq. 6)
    rhs = rhs.subs(sp.diff(Ph, t), g0.subs(theta, Th) - shift * Ph)
    e = sp.expand(lhs - rhs)
    e = e.subs({sp.diff(Th, t, 2): theta_ddot}).subs({sp.diff(Th, t): theta_dot})
    e = sp.expand(e.subs(Th, theta))
    if e.has(Ph):
        raise RuntimeError("phi was not eliminated from Eq. 7")
    return e


def theta_first_order_system():
    """Eq. 8 as a first-order system: (thetadot, thetaddot) in terms of (theta, thetadot, t)."""
    e = theta_equation()
    return theta_dot, sp.expand(theta_ddot - e)

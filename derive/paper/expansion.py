"""Eq. 9: the second-order Taylor expansion of Eq. 8 about theta = pi (backward,
theta = pi + vartheta) and likewise about theta = 0 (forward)."""

import sympy as sp

from ..core.symbols import theta, theta_dot
from .reduction import theta_equation
from .symbols import theta_ddot, vartheta, vartheta_ddot, vartheta_dot


def taylor_trig(center, order, var=vartheta):
    """sin, cos of (center + var) as Taylor polynomials in var of the given order."""
    s = sp.series(sp.sin(center + var), var, 0, order + 1).removeO()
    c = sp.series(sp.cos(center + var), var, 0, order + 1).removeO()
    return s, c


def expanded_theta_equation(center=sp.pi, order=2):
    """Eq. 8 with theta = center + vartheta and sin, cos expanded to ``order`` (Eq. 9)."""
    s, c = taylor_trig(center, order)
    e = theta_equation().subs({sp.sin(theta): s, sp.cos(theta): c})
    e = e.subs({theta_dot: vartheta_dot, theta_ddot: vartheta_ddot})
    if e.has(theta):
        raise RuntimeError("theta left in the expanded equation")
    return sp.expand(e)

"""Section 2: the dimensionless equations of motion, Eq. 4 (thetadot, phidot) and
Eq. 25 (xdot) with the matching ydot, from A12 and A13.

beta = b h / k, gamma = c h / k, t_k = c_t l^3 / k, omega = Omega t_k; time is
measured in t_k and lengths in l.
"""

import functools

import sympy as sp

from .mechanics import body_velocities, world_velocities
from .symbols import Omega, b, beta, c, c_t, gamma, h, k, l, omega, t


def time_scale():
    """t_k = c_t l^3 / k, the elastic time scale (Section 2)."""
    return c_t * l**3 / k


def _dimensionless(expr, scale):
    """expr * scale with b, c, Omega, t written through beta, gamma, omega and t / t_k."""
    t_k = time_scale()
    subs = {b: beta * k / h, c: gamma * k / h, Omega: omega / t_k, t: t * t_k}
    e = sp.expand(expr.subs(subs, simultaneous=True) * scale)
    return sp.collect(sp.factor_terms(e), [beta, gamma], func=sp.factor)


@functools.cache
def dimensionless_rhs():
    """(thetadot, phidot, xdot, ydot) in units of 1/t_k and l/t_k: Eq. 4 and Eq. 25.

    The result depends on (t, theta, phi, beta, gamma, omega) only: l, c_t, k, h cancel.
    """
    _, _, th_dot, ph_dot = body_velocities()
    x_dot, y_dot = world_velocities()
    t_k = time_scale()
    return (
        _dimensionless(th_dot, t_k),
        _dimensionless(ph_dot, t_k),
        _dimensionless(x_dot, t_k / l),
        _dimensionless(y_dot, t_k / l),
    )

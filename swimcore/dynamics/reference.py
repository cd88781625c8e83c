"""A plain scipy reference, written as a MATLAB user would: the equations of motion
typed by hand from the (corrected) Eq. 4 and Eq. 25, solve_ivp(DOP853) and fsolve, with
the monodromy by central finite differences.  Slow on purpose: it is the independent
check (tests) and the baseline (benchmarks) for swimcore, not part of the fast path.
"""

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve


def rhs(t, y, beta, gamma, omega):
    """(thetadot, phidot, xdot) of Eq. 4 (alpha = 1) and Eq. 25."""
    theta, phi = y[0], y[1]
    G = gamma * math.sin(theta) + phi - beta * math.cos(theta) * math.sin(omega * t)
    c2p = math.cos(2 * phi)
    cp, sp = math.cos(phi), math.sin(phi)
    th_dot = (3 * cp**2 * G - 3 * (sp**2 - 19) * G + 36 * phi * cp) / (c2p - 17)
    ph_dot = 6 * (cp + 3) ** 2 * (G + phi) / (c2p - 17)
    x_dot = -3 * math.sin(theta) * (cp**2 * G - (sp**2 + 5) * G + 4 * phi * cp) / (
        34 - 2 * c2p
    ) - 3 * sp * math.cos(theta) * (cp * G + 3 * phi) / (cp**2 - 9)
    return [th_dot, ph_dot, x_dot]


def flow(z0, t1, beta, gamma, omega, rtol=1e-12, atol=1e-14, t_eval=None):
    sol = solve_ivp(
        rhs,
        (0.0, t1),
        [z0[0], z0[1], 0.0],
        method="DOP853",
        rtol=rtol,
        atol=atol,
        args=(beta, gamma, omega),
        t_eval=t_eval,
    )
    if not sol.success:
        raise RuntimeError(sol.message)
    return sol


def stroboscopic_map(z0, beta, gamma, omega, **tol):
    return flow(z0, 2 * math.pi / omega, beta, gamma, omega, **tol).y[:2, -1]


def find_orbit(guess, beta, gamma, omega, xtol=1e-12, **tol):
    """fsolve on F(z) - z = 0; returns (z0, multipliers, V, info)."""
    z, info, ier, msg = fsolve(
        lambda z: stroboscopic_map(z, beta, gamma, omega, **tol) - z,
        guess,
        xtol=xtol,
        full_output=True,
    )
    h = 1e-6
    J = np.empty((2, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = h
        J[:, j] = (
            stroboscopic_map(z + e, beta, gamma, omega, **tol)
            - stroboscopic_map(z - e, beta, gamma, omega, **tol)
        ) / (2 * h)
    T = 2 * math.pi / omega
    X = flow(z, T, beta, gamma, omega, **tol).y[2, -1]
    return z, np.linalg.eigvals(J), X / T, {"ier": ier, "message": msg, "nfev": info["nfev"]}

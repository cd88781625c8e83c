"""The power the field puts into the swimmer, from the generated right-hand side.

The field B = c x + b sin(Omega t) y (Eq. 1) acts on the magnetised head only, by the
torque L = h t x B (Section 2); in units of k (torque) and 1/t_k (rate) it is

    tau(t, theta) = beta sin(omega t) cos(theta) - gamma sin(theta),

and its power is tau thetadot (the head's angular velocity is thetadot).  By the force
balance of A7-A9, A u = b with u = (v_t, v_n, thetadot, phidot) and b = (0, 0, tau,
-phi), so the power dissipated in the fluid is u^T A u = u^T b = tau thetadot -
phi phidot: the field's power less the rate of change of the spring's energy phi^2 / 2,
which averages to zero over a period.  The mean power the field puts in is therefore the
mean dissipated power (tests/test_optimize.py checks both, the dissipation from the
resistance matrix of derive/core/mechanics.py).  Powers are in units of k / t_k.

The torque is not among the generated functions (generated/model.py gives the
velocities); it is written here from Eq. 1 and Section 2 and checked against the
generated phidot, which is 3 (cos phi + 3) / (cos phi - 3) (2 phi - tau).
"""

import math

import numba
import numpy as np

from generated.variational import rhs_variational


@numba.njit(cache=True, error_model="numpy")
def field_torque(t, theta, beta, gamma, omega):
    """tau = L.z / k = beta sin(omega t) cos(theta) - gamma sin(theta) (Eq. 1, Section 2)."""
    return beta * math.sin(omega * t) * math.cos(theta) - gamma * math.sin(theta)


@numba.njit(cache=True, error_model="numpy")
def field_power_terms(ts, zs, beta, gamma, omega):
    """The field's power q = tau thetadot at times ts and states zs (n x 2), with dq/dz
    (n x 2) and dq/d(beta, gamma, omega) (n x 3) in scaled time s = t / T: the field and
    the right-hand side depend on t and omega only through omega t (Eq. 1), which is
    fixed at fixed s, so the omega entry is 0 (the motion of the state with the sample
    time is the caller's, through the sensitivities)."""
    n = ts.shape[0]
    q, dq_dz, dq_dp = np.empty(n), np.empty((n, 2)), np.zeros((n, 3))
    for i in range(n):
        t, th, ph = ts[i], zs[i, 0], zs[i, 1]
        r = rhs_variational(t, th, ph, beta, gamma, omega)
        s, c = math.sin(th), math.cos(th)
        forcing = math.sin(omega * t)
        tau = beta * forcing * c - gamma * s
        thd = r[0]
        q[i] = tau * thd
        # d thetadot / d(theta, phi) = r[4], r[5]; d thetadot / d(beta, gamma) = r[10], r[11]
        dq_dz[i, 0] = (-beta * forcing * s - gamma * c) * thd + tau * r[4]
        dq_dz[i, 1] = tau * r[5]
        dq_dp[i, 0] = forcing * c * thd + tau * r[10]
        dq_dp[i, 1] = -s * thd + tau * r[11]
    return q, dq_dz, dq_dp


def lighthill_efficiency(V, power):
    """Lighthill's efficiency c_t L V^2 / <P>: the power that tows the straight swimmer of
    total length L = 2 l along its axis at the mean speed V, over the mean power put in.
    In units of l / t_k (V) and k / t_k (power) with t_k = c_t l^3 / k, c_t L V^2 is
    2 V^2."""
    return 2.0 * V * V / power


def lighthill_gradient(V, dV, power, dpower):
    """d eta / dp of ``lighthill_efficiency`` from dV/dp and d<P>/dp."""
    return 4.0 * V * np.asarray(dV) / power - 2.0 * V * V * np.asarray(dpower) / power**2

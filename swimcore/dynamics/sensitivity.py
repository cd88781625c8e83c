"""Exact derivatives of a periodic orbit's speed, displacement and mean power with
respect to the field parameters p = (beta, gamma, omega), by the implicit function
theorem on the shooting conditions (shooting.py).

The orbit is the zero of r(nodes, p) = 0 (r_k = phi(t_{k+1}; t_k, z_k) - z_{k+1}, the
last one against S z_0 or z_0).  Differentiating along the family of orbits,

    dr/dnodes . dnodes/dp = - dr/dp,

with dr/dnodes the block-bidiagonal shooting Jacobian (M_k and the corner block; solved
by shooting.solve_cyclic) and dr/dp the segments' sensitivities.  Every quantity Q
integrated over segment k from its node then follows by the chain rule,

    dQ/dp = dQ/dz_k (dz_k/dp - f(t_k, z_k) dt_k/dp) + dQ/dp|_t + Qdot(t) dt/dp,

(for an integral Q = int_{t_k}^t q dt, also - q(t_k) dt_k/dp)

where dQ/dz_k and dQ/dp|_t (at fixed times) are the integrated variational equations
(integrate.py: the monodromy and S for z, dx/dz0 and dx/dp for x) and the node and
sample times t = s tau move with omega (dt/domega = -t / omega, tau = T/2 or T).  From
X = x over the period (2 x(T/2) for a symmetric orbit, orbits.orbit_from_shooting) and
T = 2 pi / omega: dV/dp = (dX/dp - X dT/dp / T) / T.

The mean power <P> = (1/tau) int_0^tau tau_B thetadot dt (power.py; for a symmetric
orbit the integrand is T/2-periodic, so the half period gives the mean) is a composite
Gauss-Legendre sum over the shooting interval in scaled time s = t / tau, the states at
its nodes integrated with their variational equations, and differentiated as above.
"""

import math
from dataclasses import dataclass

import numpy as np

from generated.model import rhs

from . import shooting
from .integrate import (
    FULL,
    I_DXDP,
    I_DXDZ,
    I_PHI,
    I_S,
    I_X,
    N_ERR_MONODROMY,
    N_VAR,
    STATUS_MESSAGES,
    SUCCESS,
    initial_state,
    integrate_level,
)
from .power import field_power_terms
from .shooting import IntegrationError

#: the Gauss-Legendre rule of the mean power: this many nodes per panel, panels at most
#: PANEL_LENGTH long (units of t_k: the spring relaxes phi at rates ~ 12) and at most
#: T / PANELS_PER_PERIOD (the forcing); against 16 nodes on panels of 0.005 the mean
#: power is within 1e-11 (relative) at beta <= 6, omega in [0.7, 20]
GAUSS_NODES = 10
PANEL_LENGTH = 0.1
PANELS_PER_PERIOD = 16


@dataclass
class OrbitDerivatives:
    """An orbit's speed V, displacement X and (with ``power``) mean power, each with its
    derivatives with respect to (beta, gamma, omega) along the family of orbits."""

    dnodes_dp: np.ndarray  # (K, 2, 3): the shooting nodes' derivatives
    X: float
    dX_dp: np.ndarray
    V: float
    dV_dp: np.ndarray
    power: float = math.nan
    dpower_dp: np.ndarray | None = None

    @property
    def dz0_dp(self):
        """d(theta0, phi0)/d(beta, gamma, omega), 2 x 3."""
        return self.dnodes_dp[0]


def _moving(t, omega):
    """dt/d(beta, gamma, omega) of a time t = s tau: only omega moves it."""
    return np.array([0.0, 0.0, -t / omega])


def _gauss_times(t0, t1, period):
    """The composite Gauss-Legendre nodes and weights of [t0, t1]."""
    n = max(1, math.ceil((t1 - t0) / min(PANEL_LENGTH, period / PANELS_PER_PERIOD)))
    x, w = np.polynomial.legendre.leggauss(GAUSS_NODES)
    edges = np.linspace(t0, t1, n + 1)
    half = 0.5 * np.diff(edges)
    ts = ((edges[:-1] + half)[:, None] + half[:, None] * x[None, :]).ravel()
    return ts, (half[:, None] * w[None, :]).ravel()


def orbit_derivatives(orbit, power=False, rtol=1e-11, atol=1e-13, max_steps=200_000):
    """d(V, X, <P>)/d(beta, gamma, omega) of a converged orbit (orbits.Orbit with its
    shooting solution), by the implicit function theorem (module docstring).
    ``power``: also the mean power the field puts in and its derivatives.
    Raises ValueError for an orbit that did not converge, IntegrationError where an
    integration fails."""
    if not getattr(orbit, "converged", False) or getattr(orbit, "shooting", None) is None:
        raise ValueError("orbit must be a converged Orbit with its shooting solution")
    params, kind, res = orbit.params, orbit.method, orbit.shooting
    p, omega = params.as_tuple(), params.omega
    nodes, mesh = np.asarray(res.nodes, float).reshape(-1, 2), res.mesh
    t = shooting.node_times(params, kind, mesh)
    tau, K = t[-1], mesh.K
    jacs, sens = np.empty((K, 2, 2)), np.empty((K, 2, 3))
    x_total, dx_dz, dx_b = 0.0, np.empty((K, 2)), np.zeros(3)
    samples = []
    for k in range(K):
        f_k = np.array(rhs(t[k], nodes[k, 0], nodes[k, 1], *p))
        node_shift = -np.outer(f_k[:2], _moving(t[k], omega))  # the node time's motion
        ts, ws = (
            _gauss_times(t[k], t[k + 1], params.period) if power else (np.empty(0), np.empty(0))
        )
        rows = np.full((ts.size, N_VAR), np.nan)
        y, status, _, _, _ = integrate_level(
            initial_state(nodes[k], FULL),
            t[k],
            t[k + 1],
            *p,
            FULL,
            N_ERR_MONODROMY,
            rtol,
            atol,
            max_steps,
            ts,
            rows,
        )
        if status != SUCCESS:
            raise IntegrationError(
                f"segment {k + 1} of {K}: {STATUS_MESSAGES[int(status)]} "
                f"(t = {t[k]:.6g} to {t[k + 1]:.6g}, {params})"
            )
        f_end = np.array(rhs(t[k + 1], y[0], y[1], *p))
        M = y[I_PHI : I_PHI + 4].reshape(2, 2)
        jacs[k] = M
        # the end state and x: d/dz_k is M (dx/dz0); the rest is known once dz_k/dp is
        sens[k] = (
            M @ node_shift
            + y[I_S : I_S + 6].reshape(2, 3)
            + np.outer(f_end[:2], _moving(t[k + 1], omega))
        )
        dxz = y[I_DXDZ : I_DXDZ + 2]
        dx_dz[k] = dxz
        # x_k = int_{t_k}^{t_{k+1}} xdot dt: both limits move, and the start state with t_k
        dx_b += (
            dxz @ node_shift
            + y[I_DXDP : I_DXDP + 3]
            + f_end[2] * _moving(t[k + 1], omega)
            - f_k[2] * _moving(t[k], omega)
        )
        x_total += y[I_X]
        if power:
            samples.append((k, ts, ws, rows, node_shift))
    # the implicit function theorem: J dnodes/dp = -sens, one column of p at a time
    dnodes = np.empty((K, 2, 3))
    c = shooting.corner(kind)
    for j in range(3):
        d, ok = shooting.solve_cyclic(jacs, c, -sens[:, :, j].ravel())
        if not ok:
            raise ValueError(
                f"the shooting Jacobian of {params} is singular: the orbit is "
                f"at a fold, where it has no derivative in the parameters"
            )
        dnodes[:, :, j] = d.reshape(K, 2)
    factor = 2.0 if kind == "symmetric" else 1.0
    X = factor * x_total
    dX = factor * (np.einsum("ki,kij->j", dx_dz, dnodes) + dx_b)
    T = params.period
    dT = np.array([0.0, 0.0, -T / omega])
    out = OrbitDerivatives(dnodes, X, dX, X / T, (dX - X * dT / T) / T)
    if power:
        out.power, out.dpower_dp = _mean_power(samples, dnodes, p, tau)
    return out


def _mean_power(samples, dnodes, p, tau):
    """<P> and d<P>/dp from the sampled segments: at each Gauss node the state's total
    derivative is Phi (dz_k/dp + node shift) + S + f dt/dp (module docstring)."""
    omega = p[2]
    total, grad = 0.0, np.zeros(3)
    for k, ts, ws, rows, node_shift in samples:
        zs = np.ascontiguousarray(rows[:, :2])
        q, dq_dz, dq_dp = field_power_terms(ts, zs, *p)
        base = dnodes[k] + node_shift
        for i in range(ts.size):
            Phi = rows[i, I_PHI : I_PHI + 4].reshape(2, 2)
            S = rows[i, I_S : I_S + 6].reshape(2, 3)
            f = rhs(ts[i], zs[i, 0], zs[i, 1], *p)
            dz = Phi @ base + S + np.outer(f[:2], _moving(ts[i], omega))
            total += ws[i] * q[i]
            grad += ws[i] * (dq_dz[i] @ dz + dq_dp[i])
    return total / tau, grad / tau

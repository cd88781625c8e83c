"""The stability surface gamma_c(beta, omega) as a two-parameter curve (curves.py) into
gamma -> 0: the corrector of the extended system (shooting conditions +
psi = det(M_half - I) / (1 + ||M_half||)) converges quadratically at small gamma_c,
where psi varies on the scale of gamma itself.  Forward differences at a fixed step
(1e-6, absolute in gamma) are off by 30 % in a node and 5 % in gamma there, and Newton
with them converges linearly (rate ~0.1), the curve's steps shrinking until it stalls.
Each solved point is checked by a second method: ln rho of find_orbit's orbit changes
sign at the solved gamma."""

import math

import numpy as np
import pytest

from swimcore import Params, find_orbit
from swimcore.bifurcations.curves import CurveProblem


def _log_rho(beta, gamma, omega):
    o = find_orbit(Params(beta, gamma, omega), "backward")
    assert o.converged
    return o.log_spectral_radius


@pytest.mark.parametrize(
    "beta,omega,gamma0,over",
    [
        (6.0, 0.31, 3.4e-5, "omega"),  # gamma_c ~ 3.2e-5
        (6.0, 0.264, 5.2e-6, "omega"),  # gamma_c ~ 5.0e-6
        (30.0, 0.5, 2.7e-5, "beta"),  # gamma_c ~ 2.6e-5 (the omega = 0.5 line)
    ],
)
def test_small_gamma_c_newton_quadratic_and_on_the_stability_boundary(beta, omega, gamma0, over):
    """From the orbit at a gamma 4-6 % off gamma_c (|psi| ~ 0.3), Newton on the extended
    system at fixed ``over`` converges to 1e-8 within 5 steps (it took more than 8, linearly
    at rate ~0.1, with the forward differences; 1e-8, not less: psi's rounding is ~1e-10 at
    beta 30, and a change of the right-hand side's last bits moved it across 1e-10), and
    ln rho of find_orbit changes sign across the root."""
    p = Params(beta, gamma0, omega)
    o = find_orbit(p, "backward")
    problem = CurveProblem(p, "gamma", over, mesh=o.shooting.mesh, criticality=False)
    got = problem.solve_point(
        np.append(o.shooting.nodes.ravel(), gamma0), getattr(p, over), tol=1e-8, max_iter=5
    )
    assert got is not None
    g = float(got[0][-1])
    assert abs(g - gamma0) < 0.1 * gamma0
    lo, hi = (_log_rho(beta, g * f, omega) for f in (1 - 1e-6, 1 + 1e-6))
    assert lo < 0 < hi


def test_extrapolated_derivative_resolves_a_narrow_scale():
    """derivative on a function that varies on a scale 1e-6 (tanh((x - x0) / s)) and
    saturates beyond: the exact slope to 1e-6, from a first step 100 times the scale; a
    constant's zero slope."""
    from swimcore.numerics.differences import derivative

    s, x0 = 1e-6, 0.3

    def f(x):
        return math.tanh((x - x0) / s) + 0.2 * x

    x = x0 + 0.5 * s
    exact = 1.0 / (s * math.cosh(0.5) ** 2) + 0.2
    assert derivative(f, x, 1e-4) == pytest.approx(exact, rel=1e-6)
    assert derivative(lambda x: 2.0, x, 1e-4) == 0.0  # a zero slope, at once

"""Variational equations of the full model: Jacobians of (thetadot, phidot, xdot) of
Eq. 4 and Eq. 25 with respect to the state (theta, phi) and the parameters
(beta, gamma, omega), for the monodromy matrix and the parameter sensitivities of the
stroboscopic map (Section 3.1)."""
import sympy as sp

from .nondim import dimensionless_rhs
from .symbols import beta, gamma, omega, phi, theta


def rhs_jacobians():
    """(f, df/dz, df/dp): f = (thetadot, phidot, xdot, ydot); rows thetadot, phidot, xdot."""
    f = dimensionless_rhs()
    rows = sp.Matrix(f[:3])
    return f, rows.jacobian([theta, phi]), rows.jacobian([beta, gamma, omega])

"""What ``python -m derive`` writes into generated/ for the model itself: its right-hand side
and variational equations (the paper's analysis adds its own, derive/paper/targets.py)."""
from .codegen import Function
from .nondim import dimensionless_rhs
from .symbols import PARAMS, phi, t, theta
from .variational import rhs_jacobians

STATE_ARGS = (t, theta, phi) + PARAMS


def _model():
    return [Function("rhs", STATE_ARGS, dimensionless_rhs(),
                     "(thetadot, phidot, xdot, ydot) of Eq. 4 and Eq. 25 (derived, corrected).",
                     inline=True)]


def _variational():
    f, dz, dp = rhs_jacobians()
    return [Function("rhs_monodromy", STATE_ARGS, tuple(f[:2]) + tuple(dz[:2, :]),
                     "(thetadot, phidot), then d(thetadot, phidot)/d(theta, phi) row-major (4): "
                     "what the monodromy needs, without the terms of x and the sensitivities.",
                     inline=True),
            Function("rhs_variational", STATE_ARGS, tuple(f) + tuple(dz) + tuple(dp),
                     "f (4), then d(thetadot, phidot, xdot)/d(theta, phi) row-major (6), then "
                     "d(thetadot, phidot, xdot)/d(beta, gamma, omega) row-major (9).",
                     inline=True, first=(0, 1, 4, 5, 6, 7))]


#: module name -> (docstring, derive module it comes from, builder of its functions)
TARGETS = {
    "model": ("Full right-hand side of the two-link swimmer (Eq. 4, Eq. 25).",
              "derive/core/nondim.py", _model),
    "variational": ("Variational equations of the full model (monodromy and sensitivities).",
                    "derive/core/variational.py", _variational),
}

"""Numerical harmonic balance of a model of the family: hbnum.py's alternating
frequency-time balance of the full equations (Eq. 4 for the paper's two links) in N
dimensions, on the model's compiled flow.

The unknowns are the Fourier coefficients of theta and of every joint angle phi_j up to
harmonic H, in hbnum.Basis's basis [1, cos wt, sin wt, ..., cos Hwt, sin Hwt]; the
residual zdot - f(z, t) is evaluated at M equally spaced times (f and its N x N Jacobian
from the model's compiled derivative, nlink._velocity) and projected back on the basis
(Galerkin); Newton is harmonic.newton.  V is the mean of xdot over the M samples (the
trapezoidal rule of a periodic function: spectrally accurate).
"""

from dataclasses import dataclass

import numpy as np

from ..common import validate
from ..dynamics import nlink
from ..model.params import as_params
from .fourier import Basis, HarmonicSolution
from .harmonic import newton


def _collocate(model, basis, C, params):
    """f (M x N) and its Jacobian (M x N x N) at the samples of z = E C."""
    z = basis.E @ C.T
    n = model.n_links
    f, J = np.empty((basis.M, n)), np.empty((basis.M, n, n))
    for m, t in enumerate(basis.t):
        f[m], J[m] = nlink._velocity(model, t, z[m], *params.as_tuple())
    return f, J


def balance(model, basis, u, params):
    """(projected residual, its Jacobian in u) of the coefficients u (N blocks of 2H + 1)."""
    n, k = model.n_links, basis.size
    C = u.reshape(n, k)
    f, J = _collocate(model, basis, C, params)
    r = np.concatenate([basis.P @ (basis.dE @ C[i] - f[:, i]) for i in range(n)])
    jac = np.block(
        [
            [
                basis.P @ ((basis.dE if i == j else 0.0) - J[:, i, j, None] * basis.E)
                for j in range(n)
            ]
            for i in range(n)
        ]
    )
    return r, jac


@dataclass
class ChainHarmonicSolution(HarmonicSolution):
    """A harmonic balance solution of an N-link model: ``coefficients`` (N, 2H + 1) in the
    order of the model's state (theta, phi_1, ..., phi_{N-1}); ``z0`` their values at
    t = 0; ``V`` the mean speed."""

    swimmer: object = None
    V: float = float("nan")
    branch: str = ""

    def to_dict(self):
        return {
            **self.params.as_dict(),
            "model": self.swimmer.name,
            "model_hash": self.swimmer.content_hash,
            "n_links": self.swimmer.n_links,
            "state_names": list(self.swimmer.state_names),
            "branch": self.branch,
            "n_harmonics": self.n_harmonics,
            "converged": bool(self.converged),
            "residual": float(self.residual),
            "z0": [float(v) for v in self.z0],
            "V": float(self.V),
            "coefficients": self.coefficients.tolist(),
        }


def _guess_from_orbit(model, params, branch, basis):
    """Fourier coefficients of the shooting orbit sampled at the basis's times (Newton's
    start only); the branch's static equilibrium where it does not converge."""
    o = nlink.find_orbit(params, branch, model=model)
    n = model.n_links
    if not o.converged:
        c = np.zeros((n, basis.size))
        c[:, 0] = nlink.static_equilibrium(model, params.gamma, branch)
        return c.ravel()
    samples = [o.z0] + [
        nlink.flow_map(params, o.z0, t, model=model, sensitivities=False).z for t in basis.t[1:]
    ]
    return np.array([basis.project(np.array(samples)[:, i]) for i in range(n)]).ravel()


def chain_harmonic_balance(
    params, n_harmonics, branch="backward", model=None, guess=None, tol=1e-11
):
    """The H-harmonic balance solution of ``model``'s full equations (N dimensions).

    Without a guess Newton starts from the Fourier coefficients of the shooting orbit
    (nlink.find_orbit); the solution is that of the balance equations whatever the guess
    (N (2H + 1) numbers, theta's first)."""
    params, model = as_params(params), nlink.as_model(model)
    n_harmonics = validate.integer("n_harmonics", n_harmonics, 1, 200)
    validate.choice("branch", branch, ("forward", "backward"))
    tol = validate.positive("tol", tol, validate.MAX_TOL)
    basis = Basis(n_harmonics, params.omega)
    n = model.n_links
    u0 = (
        _guess_from_orbit(model, params, branch, basis)
        if guess is None
        else validate.point("guess", guess, n * basis.size)
    )
    u, norm, ok = newton(lambda u: balance(model, basis, u, params), u0, tol=tol)
    C = u.reshape(n, -1)
    z = basis.E @ C.T
    xdot = [model.rhs(t, *z[m], *params.as_tuple())[n] for m, t in enumerate(basis.t)]
    return ChainHarmonicSolution(
        params,
        "full",
        n_harmonics,
        C,
        norm,
        ok,
        swimmer=model,
        V=float(np.mean(xdot)) if ok else float("nan"),
        branch=branch,
    )

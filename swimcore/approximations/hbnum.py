"""Numerical N-harmonic balance (alternating frequency-time, as NLvib does it) of the
full equations (Eq. 4) and of the theta equation (Eq. 8), beyond the paper's first
harmonic.

The unknowns are the Fourier coefficients of theta (and phi) up to harmonic N, in the
basis [1, cos wt, sin wt, ..., cos Nwt, sin Nwt]; the residual zdot - f(z, t) is
evaluated in the time domain at M equally spaced points (compiled, on the generated
right-hand side and its Jacobian) and projected back on the basis (Galerkin).
"""

import numba
import numpy as np

from generated.small_phi import rhs_theta_equation
from generated.variational import rhs_variational

from ..common import validate
from ..dynamics.orbits import CENTERS, find_orbit
from ..dynamics.simulate import simulate
from ..model.params import as_params
from .fourier import Basis, HarmonicSolution
from .harmonic import newton


@numba.njit(cache=True)
def _collocate_eq4(ts, theta, phi, beta, gamma, omega):
    """f = (thetadot, phidot) and its Jacobian in (theta, phi) at each time."""
    m = ts.shape[0]
    f, J = np.empty((m, 2)), np.empty((m, 2, 2))
    for i in range(m):
        r = rhs_variational(ts[i], theta[i], phi[i], beta, gamma, omega)
        f[i, 0], f[i, 1] = r[0], r[1]
        J[i, 0, 0], J[i, 0, 1], J[i, 1, 0], J[i, 1, 1] = r[4], r[5], r[6], r[7]
    return f, J


@numba.njit(cache=True)
def _collocate_eq8(ts, theta, theta_dot, beta, gamma, omega):
    """g = thetaddot of Eq. 8 and dg/dtheta, dg/dthetadot (central differences) at each time."""
    m = ts.shape[0]
    g, gt, gd = np.empty(m), np.empty(m), np.empty(m)
    for i in range(m):
        g[i] = rhs_theta_equation(ts[i], theta[i], theta_dot[i], beta, gamma, omega)[1]
        h = 1e-6
        gt[i] = (
            rhs_theta_equation(ts[i], theta[i] + h, theta_dot[i], beta, gamma, omega)[1]
            - rhs_theta_equation(ts[i], theta[i] - h, theta_dot[i], beta, gamma, omega)[1]
        ) / (2 * h)
        gd[i] = (
            rhs_theta_equation(ts[i], theta[i], theta_dot[i] + h, beta, gamma, omega)[1]
            - rhs_theta_equation(ts[i], theta[i], theta_dot[i] - h, beta, gamma, omega)[1]
        ) / (2 * h)
    return g, gt, gd


class NHarmonicProblem:
    """The N-harmonic balance residual as a continuation problem in one parameter."""

    test_names = ()

    def __init__(self, params, vary, n_harmonics, model="eq4"):
        if model not in ("eq4", "eq8"):
            raise ValueError(f"model must be 'eq4' or 'eq8', got {model!r}")
        self.params, self.vary, self.N, self.model = params, vary, int(n_harmonics), model

    def _basis(self, p):
        return Basis(self.N, p.omega)

    def balance(self, u, p):
        """(projected residual, its Jacobian in u) at parameters p."""
        B = self._basis(p)
        n = B.size
        if self.model == "eq4":
            ct, cp = u[:n], u[n:]
            th, ph = B.E @ ct, B.E @ cp
            f, J = _collocate_eq4(B.t, th, ph, *p.as_tuple())
            r = np.concatenate([B.P @ (B.dE @ ct - f[:, 0]), B.P @ (B.dE @ cp - f[:, 1])])
            Jac = np.block(
                [
                    [B.P @ (B.dE - J[:, 0, 0, None] * B.E), -B.P @ (J[:, 0, 1, None] * B.E)],
                    [-B.P @ (J[:, 1, 0, None] * B.E), B.P @ (B.dE - J[:, 1, 1, None] * B.E)],
                ]
            )
            return r, Jac
        th, thd, thdd = B.E @ u, B.dE @ u, B.ddE @ u
        g, gt, gd = _collocate_eq8(B.t, th, thd, *p.as_tuple())
        r = B.P @ (thdd - g)
        Jac = B.P @ (B.ddE - gt[:, None] * B.E - gd[:, None] * B.dE)
        return r, Jac

    def residual(self, u, lam):
        p = self.params.replace(**{self.vary: float(lam)})
        r, Ju = self.balance(u, p)
        h = 1e-7 * max(1.0, abs(lam))
        rp, _ = self.balance(u, self.params.replace(**{self.vary: float(lam + h)}))
        rm, _ = self.balance(u, self.params.replace(**{self.vary: float(lam - h)}))
        return r, Ju, (rp - rm) / (2 * h), None


def _guess_from_orbit(params, branch, basis, model):
    """Fourier coefficients of the shooting orbit (used only as Newton's starting guess)."""
    o = find_orbit(params, branch)
    if not o.converged:
        c = np.zeros((2, basis.size))
        c[0, 0] = CENTERS[branch]
    else:
        tr = simulate(params, o.z0, 1, samples_per_period=basis.M)
        c = np.array([basis.project(tr.theta[:-1]), basis.project(tr.phi[:-1])])
    return c.ravel() if model == "eq4" else c[0]


def harmonic_balance_orbit(
    params, n_harmonics, branch="backward", model="eq4", guess=None, tol=1e-11
):
    """The N-harmonic balance solution of Eq. 4 (theta, phi) or Eq. 8 (theta).

    Without a guess, Newton starts from the Fourier coefficients of the shooting orbit;
    the solution is that of the balance equations, whatever the guess.

    ``model`` may also be a model of the family (a swimcore.Model, ModelSpec, or a model
    file's path ending in .toml): the paper's is Eq. 4; any other has its full equations
    balanced in N dimensions (hbchain.chain_harmonic_balance).
    """
    if not isinstance(model, str) or model.endswith(".toml"):
        from ..dynamics.nlink import as_model

        swimmer = as_model(model)
        if not swimmer.is_paper:
            from .hbchain import chain_harmonic_balance

            return chain_harmonic_balance(params, n_harmonics, branch, swimmer, guess, tol)
        model = "eq4"
    params = as_params(params)
    n_harmonics = validate.integer("n_harmonics", n_harmonics, 1, 200)
    validate.choice("branch", branch, tuple(CENTERS))
    validate.choice("model", model, ("eq4", "eq8"))
    tol = validate.positive("tol", tol, validate.MAX_TOL)
    prob = NHarmonicProblem(params, "beta", n_harmonics, model)
    B = Basis(n_harmonics, params.omega)
    n_unknowns = (2 if model == "eq4" else 1) * B.size
    u0 = (
        _guess_from_orbit(params, branch, B, model)
        if guess is None
        else validate.point("guess", guess, n_unknowns)
    )
    u, norm, ok = newton(lambda u: prob.balance(u, params), u0, tol=tol)
    coef = u.reshape(2, -1) if model == "eq4" else u.reshape(1, -1)
    return HarmonicSolution(params, model, n_harmonics, coef, norm, ok)

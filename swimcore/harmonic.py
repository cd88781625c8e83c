"""Harmonic balance about the backward orbit (Section 3.2) on the generated equations:
the first-harmonic symmetric (a0 = 0) and asymmetric (Q = 0) solutions of Eq. 12 and
their continuation, the first-harmonic pitchfork condition (Eq. 13-15), the asymptotic
condition (Eq. 20) and the asymptotic mean speed (Eq. 21-27)."""
import math

import numpy as np

from generated import asymptotic as gen_asym
from generated import harmonic_balance as gen_hb

from . import validate
from .params import PARAM_INDEX, PARAM_NAMES


def newton(fun, x0, tol=1e-12, max_iter=50):
    """Plain Newton on fun(x) -> (r, J); returns (x, |r|, converged)."""
    x = np.asarray(x0, dtype=float).copy()
    for _ in range(max_iter):
        r, J = fun(x)
        norm = float(np.linalg.norm(r))
        if not math.isfinite(norm):
            return x, norm, False
        if norm < tol:
            return x, norm, True
        try:
            x = x - np.linalg.solve(J, r)
        except np.linalg.LinAlgError:
            return x, norm, False
    r, _ = fun(x)
    return x, float(np.linalg.norm(r)), bool(np.linalg.norm(r) < tol)


def _split_jacobian(out, n_res, n_unk):
    """(residual, d/d unknowns, d/d params) from a generated flat tuple."""
    r = np.array(out[:n_res])
    Ju = np.array(out[n_res:n_res + n_res * n_unk]).reshape(n_res, n_unk)
    Jp = np.array(out[n_res + n_res * n_unk:]).reshape(n_res, 3)
    return r, Ju, Jp


class HarmonicBalanceProblem:
    """First-harmonic balance (Eq. 12) as a continuation problem in one parameter.

    kind "symmetric": unknowns (a1, b1) with a0 = 0 (M1 = N1 = 0);
    kind "asymmetric": unknowns (a0, a1, b1) with Q = M1 = N1 = 0 (a0 != 0).
    theta_mean = pi + a0.
    """

    test_names = ()

    def __init__(self, params, vary, kind="symmetric"):
        self.params, self.vary, self.kind = params, vary, kind
        self.k = PARAM_INDEX[vary]

    def at(self, lam):
        return self.params.replace(**{self.vary: float(lam)})

    def residual(self, u, lam):
        p = self.at(lam).as_tuple()
        if self.kind == "symmetric":
            r, Ju, Jp = self._symmetric(u, p)
            return r, Ju, Jp[:, self.k], None
        out = gen_hb.hb1_asymmetric_residual(*u, *p)
        r, Ju, Jp = _split_jacobian(out, 3, 3)
        return r, Ju, Jp[:, self.k], None

    @staticmethod
    def _symmetric(u, p):
        r = np.array(gen_hb.hb1_residual(0.0, *u, *p))[1:]
        jac = np.array(gen_hb.hb1_jacobian(0.0, *u, *p))
        Ju = jac[:9].reshape(3, 3)[1:, 1:]
        Jp = jac[9:].reshape(3, 3)[1:]
        return r, Ju, Jp

    def theta_mean(self, u):
        return math.pi + (u[0] if self.kind == "asymmetric" else 0.0)


def hb1_symmetric(params, guess=None):
    """(a1, b1) of the first-harmonic symmetric backward solution (Eq. 12, a0 = 0)."""
    p = params.as_tuple()
    if guess is None:
        guess = gen_asym.asymptotic_speed_backward(*p)[:2]
    prob = HarmonicBalanceProblem(params, "beta")
    x, norm, ok = newton(lambda u: prob.residual(u, params.beta)[:2], guess)
    return x, ok


def hb1_asymmetric(params, guess):
    """(a0, a1, b1) of a first-harmonic asymmetric solution (Q = M1 = N1 = 0) from a guess."""
    prob = HarmonicBalanceProblem(params, "beta", "asymmetric")
    x, norm, ok = newton(lambda u: prob.residual(u, params.beta)[:2], guess)
    return x, ok


def transition_hb(params, vary, near):
    """The first-harmonic pitchfork of the backward orbit (Eq. 13-15) in ``vary`` near ``near``.

    Solves (M1, N1) = 0 at a0 = 0, b1 = -2 gamma / beta for (a1, lam) by Newton with the
    generated Jacobian; returns (lam, a1, converged).
    """
    params, vary = validate.params(params), validate.choice("vary", vary, PARAM_NAMES)
    near = validate.param_value("near", vary, near)
    k = PARAM_INDEX[vary]
    base = params.replace(**{vary: near})
    (a1_guess, _), _ = hb1_symmetric(base)

    def fun(x):
        p = list(params.as_tuple())
        p[k] = x[1]
        out = np.array(gen_hb.bifurcation_residual(x[0], *p))
        J = out[2:].reshape(2, 4)
        return out[:2], J[:, [0, 1 + k]]
    x, norm, ok = newton(fun, [a1_guess, near])
    return float(x[1]), float(x[0]), bool(ok and validate.in_domain(vary, x[1]))


def transition_asymptotic(params, vary, near):
    """The asymptotic pitchfork condition (Eq. 20, corrected root) solved for ``vary`` near ``near``."""
    params, vary = validate.params(params), validate.choice("vary", vary, PARAM_NAMES)
    near = validate.param_value("near", vary, near)
    k = PARAM_INDEX[vary]

    def fun(x):
        p = list(params.as_tuple())
        p[k] = x[0]
        out = gen_asym.bifurcation_condition_eq20(*p)
        return np.array([out[0]]), np.array([[out[1 + k]]])
    x, norm, ok = newton(fun, [near])
    return float(x[0]), bool(ok and validate.in_domain(vary, x[0]))


def asymptotic_speed(params, branch="backward"):
    """V of Eq. 27 (derived mean of Eq. 26, with Eq. 21 and 24) for the symmetric orbit."""
    params = validate.params(params)
    validate.choice("branch", branch, ("forward", "backward"))
    f = (gen_asym.asymptotic_speed_backward if branch == "backward"
         else gen_asym.asymptotic_speed_forward)
    return float(f(*params.as_tuple())[4])

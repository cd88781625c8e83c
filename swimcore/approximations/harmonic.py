"""Harmonic balance about the backward orbit (Section 3.2) on the generated equations:
the first-harmonic symmetric (a0 = 0) and asymmetric (Q = 0) solutions of Eq. 12 and
their continuation, the first-harmonic pitchfork condition (Eq. 13-15), the asymptotic
condition (Eq. 20) and the asymptotic mean speed (Eq. 21-27)."""

import math

import numpy as np

from generated import asymptotic as gen_asym
from generated import harmonic_balance as gen_hb

from ..common import validate
from ..model.params import PARAM_INDEX, PARAM_NAMES, as_params


class Solution(tuple):
    """A root found by Newton: unpacks as the tuple ``(*values, converged)`` and says why.

    ``converged`` (bool), ``status`` ("converged", "no_root_in_domain" or
    "not_converged") and ``message`` (one line).  Where there is no root, the values are
    nan and ``converged`` is False: callers must check it, never use the value alone.
    """

    def __new__(cls, values, status, message=""):
        obj = super().__new__(cls, (*values, status == "converged"))
        obj.status, obj.message = status, message or status.replace("_", " ")
        return obj

    @property
    def converged(self):
        return self[-1]

    @property
    def value(self):
        return self[0]


#: the radicands under the square roots of the closed-form conditions: (name, formula)
EQ_NAMES = {"eq20": "Eq. 20", "eq15": "Eq. 15"}
RADICANDS = {
    "eq20": "S = 450 beta^2 + 64 (omega^2 - 45 gamma) of Eq. 17",
    "eq15": "the discriminant of Eq. 14 (M1 = 0 as a quadratic in a1)",
}


def condition(params, eq="eq20"):
    """(F, radicand) of the pitchfork condition Eq. 20 (asymptotic, corrected root) or Eq. 15
    (first harmonic, small root of Eq. 14) at ``params``.  Where the radicand is negative the
    condition is not defined (no real a1): F is then nan, and ``radicand < 0`` says why."""
    p = as_params(params).as_tuple()
    if eq == "eq20":
        out = gen_asym.bifurcation_condition_eq20(*p)
        return float(out[0]), float(out[4])
    if eq == "eq15":
        F, disc = gen_hb.bifurcation_condition_eq15(*p)
        return float(F), float(disc)
    raise validate.invalid("eq", "one of 'eq20', 'eq15'", eq)


def _domain_newton(fun, x0, eq, vary, tol=1e-12, max_iter=60):
    """Scalar Newton on fun(x) -> (F, dF/dx, radicand) that never leaves the domain of the
    closed form (radicand >= 0): a step that would is halved.  Returns a Solution."""
    where = RADICANDS[eq]
    x = float(x0)
    F, dF, rad = fun(x)
    if not rad >= 0:
        return Solution(
            (math.nan,),
            "no_root_in_domain",
            f"no root in the domain: at {vary} = {x:g}, {where} is {rad:.6g} < 0, "
            f"so the condition {EQ_NAMES[eq]} has no real value there",
        )

    def done(x):
        why = validate.domain_problem(vary, x, x0)
        if why is not None:
            return Solution(
                (math.nan,),
                "no_root_in_domain",
                f"no root in the domain: Newton on {EQ_NAMES[eq]} from {vary} = "
                f"{x0:g} converged, but {why}",
            )
        return Solution((x,), "converged")

    for _ in range(max_iter):
        if abs(F) < tol * max(1.0, abs(x)) and math.isfinite(F):
            return done(x)
        if not (math.isfinite(dF) and dF != 0.0):
            break
        step = -F / dF
        for _ in range(40):
            if vary != "omega" or x + step > 0:
                Fn, dFn, radn = fun(x + step)
                if radn >= 0 and math.isfinite(Fn):
                    break
            step /= 2
        else:
            return Solution(
                (math.nan,),
                "no_root_in_domain",
                f"no root in the domain: Newton from {vary} = {x0:g} is driven to "
                f"the edge where {where} vanishes",
            )
        x, F, dF, rad = x + step, Fn, dFn, radn
        if abs(step) < 1e-15 * max(1.0, abs(x)) and abs(F) < 1e-8:
            return done(x)
    return Solution(
        (math.nan,),
        "not_converged",
        f"Newton on {EQ_NAMES[eq]} from {vary} = {x0:g} did not converge (|F| = {abs(F):.3g})",
    )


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
    Ju = np.array(out[n_res : n_res + n_res * n_unk]).reshape(n_res, n_unk)
    Jp = np.array(out[n_res + n_res * n_unk :]).reshape(n_res, 3)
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
    params, guess = as_params(params), None if guess is None else validate.point("guess", guess)
    p = params.as_tuple()
    if guess is None:
        guess = gen_asym.asymptotic_speed_backward(*p)[:2]
    prob = HarmonicBalanceProblem(params, "beta")
    x, _norm, ok = newton(lambda u: prob.residual(u, params.beta)[:2], guess)
    return x, ok


def hb1_asymmetric(params, guess):
    """(a0, a1, b1) of a first-harmonic asymmetric solution (Q = M1 = N1 = 0) from a guess."""
    params, guess = as_params(params), validate.point("guess", guess, 3)
    prob = HarmonicBalanceProblem(params, "beta", "asymmetric")
    x, _norm, ok = newton(lambda u: prob.residual(u, params.beta)[:2], guess)
    return x, ok


#: a small amplitude, where the first-harmonic symmetric solution is the linear one
#: (hb1_symmetric's guess is exact there): the start of the branch that roots are checked on
SMALL_BETA = 1e-3


def symmetric_branch(params):
    """(a1, b1) of the first-harmonic symmetric backward solution (Eq. 12, a0 = 0) on its
    branch: continued in beta from SMALL_BETA * beta, where it is the linear solution, to
    params.beta (hb1_symmetric from the asymptotic guess at params itself can land on
    another solution of Eq. 12).  Returns ((a1, b1), None), or (None, why)."""
    from ..numerics.continuation import continuation

    if params.beta == 0:
        return None, "at beta = 0 there is no amplitude to follow the branch in"
    start = params.replace(beta=SMALL_BETA * params.beta)
    x0, ok = hb1_symmetric(start)
    if not ok:
        return None, f"no first-harmonic solution at the small amplitude beta = {start.beta:g}"
    res = continuation(
        HarmonicBalanceProblem(params, "beta"),
        x0,
        start.beta,
        params.beta,
        step_max=max(0.05, abs(params.beta) / 20),
        max_points=2000,
        bounds=tuple(sorted((start.beta, params.beta))),
    )
    last = res.points[-1]
    if last.lam != params.beta:
        return None, (
            f"the first-harmonic branch continued in beta from {start.beta:g} did "
            f"not reach beta = {params.beta:g} ({res.stop_reason} at "
            f"beta = {last.lam:.6g})"
        )
    return last.u, None


def transition_hb(params, vary, near):
    """The first-harmonic pitchfork of the backward orbit (Eq. 13-15) in ``vary`` near ``near``.

    Solves (M1, N1) = 0 at a0 = 0, b1 = -2 gamma / beta for (a1, lam) by Newton with the
    generated Jacobian; returns a Solution (lam, a1, converged).  A root counts only where
    it lies on the symmetric first-harmonic branch (``symmetric_branch`` at the root:
    (a1, b1) agree to 1e-6); Eq. 12 has other solutions (at beta 1, gamma 0.06 Newton from
    omega = 0.01 converges to (M1, N1) = 0 at omega = 0.2157 with a1 = -4.26, off the
    branch), which are "not_converged".
    """
    params, vary = as_params(params), validate.choice("vary", vary, PARAM_NAMES)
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
    why = validate.domain_problem(vary, x[1], near) if ok else None
    if not ok:
        return Solution(
            (math.nan, math.nan),
            "not_converged",
            f"Newton on (M1, N1) of Eq. 13-15 from {vary} = {near:g} did not "
            f"converge (|r| = {norm:.3g})",
        )
    if why is not None:
        return Solution(
            (math.nan, math.nan),
            "no_root_in_domain",
            f"no root in the domain: Newton on (M1, N1) of Eq. 13-15 from {vary} = "
            f"{near:g} converged (|r| = {norm:.3g}), but {why}",
        )
    root = params.replace(**{vary: float(x[1])})
    on, why = symmetric_branch(root)
    where = f"{vary} = {x[1]:.10g}, a1 = {x[0]:.6g}"
    if on is None:
        return Solution(
            (math.nan, math.nan),
            "not_converged",
            f"the root at {where} could not be checked to lie on the symmetric "
            f"first-harmonic branch: {why}",
        )
    b1 = -2 * root.gamma / root.beta
    if not np.allclose(on, (x[0], b1), rtol=1e-6, atol=1e-6):
        return Solution(
            (math.nan, math.nan),
            "not_converged",
            f"the root at {where} is not on the symmetric first-harmonic branch, "
            f"which has (a1, b1) = ({on[0]:.6g}, {on[1]:.6g}) there, not "
            f"({x[0]:.6g}, {b1:.6g})",
        )
    return Solution((float(x[1]), float(x[0])), "converged")


def transition_asymptotic(params, vary, near):
    """The asymptotic pitchfork condition (Eq. 20, corrected root) solved for ``vary`` near
    ``near``.

    Returns a Solution ``(value, converged)``; where Eq. 20 is not defined (its radicand
    S < 0, e.g. beta 1, gamma 1, omega 5) the status is "no_root_in_domain" and the value nan.
    """
    params, vary = as_params(params), validate.choice("vary", vary, PARAM_NAMES)
    near = validate.param_value("near", vary, near)
    k = PARAM_INDEX[vary]

    def fun(x):
        # Newton on beta F, Eq. 20's numerator: F itself carries a factor 1 / (25 beta)
        # and tends to 0 as beta -> infinity, where a residual test would accept it as a
        # root (it "converged" to beta ~ 1e14 from beta = 3 at gamma 0.1, omega 0.8)
        p = params.replace(**{vary: x})
        out = gen_asym.bifurcation_condition_eq20(*p.as_tuple())
        return (p.beta * out[0], p.beta * out[1 + k] + (out[0] if vary == "beta" else 0.0), out[4])

    return _domain_newton(fun, near, "eq20", vary)


def transition_eq15(params, vary, near, h=1e-7):
    """The first-harmonic pitchfork from the closed form Eq. 15 (small root of Eq. 14
    substituted) solved for ``vary`` near ``near``; a central difference gives dF.

    Returns a Solution ``(value, converged)``, "no_root_in_domain" where the radicand of
    Eq. 14 is negative.  ``transition_hb`` solves the same condition without the square root.
    """
    params, vary = as_params(params), validate.choice("vary", vary, PARAM_NAMES)
    near, h = validate.param_value("near", vary, near), validate.positive("h", h, 1e-2)

    def at(x):
        return condition(params.replace(**{vary: x}), "eq15")

    def fun(x):
        F, rad = at(x)
        d = h * max(1.0, abs(x))
        if vary == "omega":  # x - d stays in the domain omega > 0
            d = min(d, x / 2)
        dF = (at(x + d)[0] - at(x - d)[0]) / (2 * d)
        return F, dF, rad

    return _domain_newton(fun, near, "eq15", vary, tol=1e-10)


def asymptotic_speed(params, branch="backward", form="eq27"):
    """V of the symmetric orbit in the asymptotic approximation (Eq. 21, 24): ``form``
    "eq27" is Eq. 27 as printed (the mean of Eq. 26 to O(eps^4)); "full" the whole mean of
    Eq. 26, with the gamma terms that Eq. 27 drops as O(eps^5) (docs/derivation.md)."""
    params = as_params(params)
    validate.choice("branch", branch, ("forward", "backward"))
    validate.choice("form", form, ("eq27", "full"))
    f = (
        gen_asym.asymptotic_speed_backward
        if branch == "backward"
        else gen_asym.asymptotic_speed_forward
    )
    return float(f(*params.as_tuple())[4 if form == "eq27" else 5])


def criticality_hb(params, vary, near):
    """The criticality of the first-harmonic pitchfork (Eq. 13-15) in ``vary`` near
    ``near``, in closed form.

    Eq. 12's M0 = a0 Q(b1), Q = -(9/2) beta b1 - 9 gamma, is the mean of Eq. 9, whose mean
    part reads a0'' + D a0' + M0 = 0 with D = 12 + (15/4) (-beta b1 / 2 - gamma + gamma
    (a1^2 + b1^2) / 4) (the mean of Eq. 9's theta' terms), D = 12 + (15/16) gamma (a1^2 +
    b1^2) at the pitchfork (b1 = -2 gamma / beta, Eq. 13).  The symmetric orbit is stable
    against a0 where Q > 0.  M1 and N1 hold a0 only as a0^2 (Eq. 12), so near a0 = 0 the
    first harmonic follows a0 as (a1, b1) + a0^2 (da1, db1), with J (da1, db1) = -dR/d(a0^2)
    (J = d(M1, N1)/d(a1, b1)), and M0 = a0 (Q + g a0^2) with the cubic coefficient g =
    -(9/2) beta db1.  The asymmetric solutions a0^2 = -Q / g exist where the symmetric one
    is unstable (Q < 0) when g > 0: supercritical; where it is stable when g < 0:
    subcritical.  Over a period T = 2 pi / omega the slow flow a0' = -(Q a0 + g a0^3) / D
    is the stroboscopic map's normal form in the mean a0, a0 -> (1 + 2 mu) a0 - 2 c a0^3
    (normal_form.py), so c = g T / (2 D), the numerical coefficient's counterpart in a
    coordinate along theta (the first harmonic's neutral mode is a0 itself).

    Returns {"value" (the pitchfork, Eq. 15), "g", "c" (= g T / (2 D)), "criticality":
    "supercritical" | "subcritical" | "undecided (why)"}."""
    sol = transition_hb(params, vary, near)
    if not sol.converged:
        return {"value": None, "g": None, "c": None, "criticality": f"undecided ({sol.message})"}
    value, a1 = sol[0], sol[1]
    p = as_params(params).replace(**{vary: value})
    b1 = -2 * p.gamma / p.beta
    args = p.as_tuple()
    # M1, N1 are polynomials in a0^2 of degree one (Eq. 12): the difference of a0 = 1 and
    # a0 = 0 is their a0^2 coefficient exactly
    dr = (
        np.array(gen_hb.hb1_residual(1.0, a1, b1, *args))[1:]
        - np.array(gen_hb.hb1_residual(0.0, a1, b1, *args))[1:]
    )
    J = np.array(gen_hb.hb1_jacobian(0.0, a1, b1, *args))[:9].reshape(3, 3)[1:, 1:]
    db1 = float(-np.linalg.solve(J, dr)[1])
    g = -4.5 * p.beta * db1
    D = 12 + 15 / 16 * p.gamma * (a1**2 + b1**2)
    return {
        "value": float(value),
        "g": g,
        "c": g * p.period / (2 * D),
        "criticality": "supercritical" if g > 0 else "subcritical",
    }

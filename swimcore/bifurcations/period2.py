"""Period doubling: switching from a period-1 orbit at a multiplier -1 onto the period-2
branch born there, and continuing that branch in the same parameter with its own
multipliers (those of F^2) and its own bifurcations.

F is the stroboscopic map of a family in one parameter lam (an object with
``step(z, lam)`` -> (F(z), dF/dz, dF/dlam, log det dF/dz)): the paper's swimmer by its
variational equations, ``SwimmerFamily``; any stroboscopic map of the cylinder,
``StroboscopicFamily`` (a two-link model of the family: ``lambda lam:
maps.strobe.ModelMap(params.replace(omega=lam), model)``, or an injected map).  A period-1 orbit z*
= F(z*) has a period doubling
where M = dF/dz has the multiplier -1 (ShootingProblem's test function det(M + I)); F^2
then has the multiplier +1 with eigenvector v (M v = -v), and the period-2 orbits
{z_a, z_b = F(z_a)} branch off along (v, -v).  They are zeros of the shooting on F^2
over two periods (one node a period),

    r(z_a, z_b, lam) = (F(z_a) - z_b, F(z_b) - z_a)      (theta compared modulo 2 pi),

on which the period-1 orbit is (z*, z*) and, at the period doubling, dr/du =
[[M, -I], [-I, M]] has the null vector (v, -v) beside the period-1 branch's tangent.  The
first period-2 point is corrected on the hyperplane through (z* + eps v, z* - eps v)
normal to (v, -v) (a pitchfork of F^2, as asymmetric.switch_branches does for H), then
continued by continuation.py.  Along the branch its multipliers are those of
M2 = M(z_b) M(z_a); the test functions are det(M2 - sigma I) / (1 + ||M2||) (sigma = +1:
a fold or branch point of the period-2 orbit; -1: a period doubling to period 4) and
det M2 - 1 (a complex pair through the unit circle); the branch ends where its
amplitude |z_a - z_b| / 2 falls below AMPLITUDE_FLOOR (it rejoins a period-1 orbit, at a
period doubling of that orbit).  Near the birth the amplitude grows as
sqrt|lam - lam_c| (the normal form of a flip, Kuznetsov, Elements of Applied
Bifurcation Theory, Sec. 4.4).
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ..common import validate
from ..dynamics import shooting
from ..dynamics.floquet import LogMonodromy, multipliers
from ..dynamics.integrate import I_LOGDET
from ..model.params import PARAM_INDEX, as_params
from ..numerics.continuation import StepFailed, _correct, continuation

#: the amplitude |z_a - z_b| / 2 below which a period-2 point is the period-1 orbit
AMPLITUDE_FLOOR = 1e-7
#: how far a multiplier's log modulus may be from 0 at a point still called marginal
MARGINAL = 1e-9


class SwimmerFamily:
    """F of the paper's swimmer over one period at ``params`` with ``vary`` = lam: the
    state, M and d F / d lam from the variational equations (shooting.evaluate_segment,
    the period moving with omega), log det M by Liouville."""

    def __init__(self, params, vary, rtol=1e-11, atol=1e-13):
        self.params = as_params(params)
        self.vary = validate.choice("vary", vary, tuple(PARAM_INDEX))
        self.integ = {"rtol": rtol, "atol": atol}

    def at(self, lam):
        return self.params.replace(**{self.vary: float(lam)})

    def step(self, z, lam):
        p = self.at(lam)
        end, M, sens, y, _ = shooting.evaluate_segment(
            p, np.asarray(z, float), 0.0, p.period, True, need="sensitivities", **self.integ
        )
        return end, M, sens[:, PARAM_INDEX[self.vary]], float(y[I_LOGDET])


class StroboscopicFamily:
    """F of any stroboscopic map of the cylinder (maps.strobe.StroboscopicMap protocol:
    ``linear(z)`` gives F, DF and log |det DF|), ``make(lam)`` giving the map at lam;
    d F / d lam by central differences of step ``rel_step`` max(1, |lam|)."""

    def __init__(self, make, rel_step=1e-6):
        self.make = validate.callback("make", make)
        self.rel_step = validate.positive("rel_step", rel_step)

    def step(self, z, lam):
        z = np.asarray(z, float)
        Fz, M, log_det = self.make(lam).linear(z)
        h = self.rel_step * max(1.0, abs(lam))
        dl = (self.make(lam + h).linear(z)[0] - self.make(lam - h).linear(z)[0]) / (2 * h)
        return np.asarray(Fz, float), np.asarray(M, float), dl, float(log_det)


def _step(family, z, lam):
    try:
        out = family.step(z, lam)
    except (shooting.IntegrationError, ArithmeticError) as exc:
        raise StepFailed(str(exc)) from None
    if not all(np.all(np.isfinite(a)) for a in out[:3]):
        raise StepFailed(f"F is not finite at z = {list(z)}, lam = {lam:g}")
    return out


def _wrapped(d):
    """A difference of states with its theta component taken modulo 2 pi."""
    d = np.array(d, float)
    d[0] = math.remainder(d[0], 2 * math.pi)
    return d


def _tests(lm):
    return np.array([lm.scaled_det_shift(1.0), lm.scaled_det_shift(-1.0), math.expm1(lm.log_det)])


class PeriodOneProblem:
    """u = z, lam: the fixed points of F (r = F(z) - z) with the test functions of M: the
    period doubling's det(M + I) (and a multiplier +1, a complex pair)."""

    test_names = ("fold", "period_doubling", "neimark_sacker")

    def __init__(self, family):
        self.family = family

    def residual(self, u, lam):
        Fz, M, dl, ld = _step(self.family, u, lam)
        return _wrapped(Fz - u), M - np.eye(2), dl, LogMonodromy.product([M], ld)

    def test_functions(self, u, lam, lm):
        return _tests(lm)


class PeriodTwoProblem:
    """u = (z_a, z_b), lam: the shooting on F^2 over two periods (module docstring), with
    the test functions of M2 = M(z_b) M(z_a)."""

    test_names = ("fold", "period_doubling", "neimark_sacker")

    def __init__(self, family):
        self.family = family

    def residual(self, u, lam):
        za, zb = np.asarray(u[:2], float), np.asarray(u[2:], float)
        Fa, Ma, la, da = _step(self.family, za, lam)
        Fb, Mb, lb, db = _step(self.family, zb, lam)
        J = np.block([[Ma, -np.eye(2)], [-np.eye(2), Mb]])
        return (
            np.concatenate([_wrapped(Fa - zb), _wrapped(Fb - za)]),
            J,
            np.concatenate([la, lb]),
            LogMonodromy.product([Ma, Mb], da + db),
        )

    def test_functions(self, u, lam, lm):
        return _tests(lm)

    def stop(self, u, lam, lm):
        a = amplitude(u)
        return f"rejoined a period-1 orbit (amplitude {a:.1e})" if a < AMPLITUDE_FLOOR else None


def amplitude(u):
    """|z_a - z_b| / 2 of a period-2 point u = (z_a, z_b) (theta modulo 2 pi)."""
    return float(np.linalg.norm(_wrapped(np.asarray(u[:2]) - np.asarray(u[2:])))) / 2


@dataclass
class OrbitBranch:
    """A continued branch of period-k orbits (k = 1 or 2) of a map family: at each point
    lam, the orbit's points (k of them, one a period), the multipliers of M^(k) (largest
    modulus first; log moduli finite where the values over- or underflow), stability,
    and for k = 2 the amplitude; the special points located on it and why it stopped."""

    k: int
    values: np.ndarray
    points: np.ndarray  # (n, k, 2)
    multipliers: np.ndarray  # (n, 2) complex
    log_multipliers: np.ndarray  # (n, 2)
    stability: np.ndarray  # (n,) "stable", "unstable", "marginal"
    special_points: list = field(default_factory=list)
    stop_reason: str = ""

    @property
    def amplitude(self):
        """|z_a - z_b| / 2 at each point (0 for k = 1)."""
        return np.array([amplitude(p.ravel()) if self.k == 2 else 0.0 for p in self.points])

    def __len__(self):
        return len(self.values)

    def to_dict(self):
        return {
            "k": self.k,
            "stop_reason": self.stop_reason,
            "special_points": [dict(sp) for sp in self.special_points],
            "points": [
                {
                    "value": float(self.values[i]),
                    "points": self.points[i].tolist(),
                    "amplitude": float(self.amplitude[i]),
                    "multipliers": [
                        [float(m.real), float(m.imag)] if np.isfinite(m) else None
                        for m in self.multipliers[i]
                    ],
                    "log_multipliers": self.log_multipliers[i].tolist(),
                    "stability": str(self.stability[i]),
                }
                for i in range(len(self))
            ],
        }


def _stability(log_moduli):
    top = float(log_moduli[0])
    return "stable" if top < -MARGINAL else "unstable" if top > MARGINAL else "marginal"


def _branch(k, result, names, born=None):
    """The OrbitBranch of a continuation result; ``born`` = (u, lam, LogMonodromy): the
    period doubling the branch starts from, prepended as a marginal point."""
    rows = [(p.u, p.lam, p.info) for p in result.points]
    if born is not None:
        rows = [born, *rows]
    mults = [multipliers(lm) for _, _, lm in rows]
    stab = [_stability(m.log_moduli) for m in mults]
    if born is not None:
        stab[0] = "marginal"  # a multiplier +1 of F^2 there
    special = []
    offset = 1 if born is not None else 0
    for c in result.crossings:
        kind = _classify(c, result, names)
        if kind is None:
            continue
        m = multipliers(c.point.info)
        special.append(
            {
                "type": kind,
                "value": float(c.point.lam),
                "index": c.index + offset,
                "points": c.point.u.reshape(k, 2).tolist(),
                "multipliers": [[float(v.real), float(v.imag)] for v in m.values],
            }
        )
    return OrbitBranch(
        k,
        np.array([lam for _, lam, _ in rows], float),
        np.array([np.asarray(u, float).reshape(k, 2) for u, _, _ in rows]),
        np.array([m.values for m in mults], complex),
        np.array([m.log_moduli for m in mults], float),
        np.array(stab),
        special,
        result.stop_reason,
    )


def _classify(crossing, result, names):
    """The type of a located test-function zero (branches._classify's rules: a fold is
    reported once, by the turning point; a multiplier +1 without a turn is a branch
    point; det M - 1 through 0 with real multipliers is no bifurcation)."""
    pts = result.points
    turned = pts[crossing.index - 1].tangent[-1] * pts[crossing.index].tangent[-1] < 0
    if crossing.name == "turning_point":
        return "fold"
    if crossing.name == "fold":
        return None if turned else "branch_point"
    if crossing.name == "neimark_sacker":
        m = multipliers(crossing.point.info)
        return "neimark_sacker" if abs(m.values[0].imag) > 1e-12 else None
    return crossing.name


def continue_period1(family, z0, lam0, to, step=0.01, step_max=None, max_points=300, tol=1e-10):
    """The fixed point of F near ``z0`` at ``lam0``, solved and continued in lam to ``to``:
    an OrbitBranch (k = 1) whose special points include its period doublings
    ("period_doubling", located where det(M + I) = 0)."""
    from ..numerics.continuation import solve_at

    lam0, to = validate.number("lam0", lam0), validate.number("to", to)
    problem = PeriodOneProblem(family)
    got = solve_at(problem, validate.point("z0", z0), lam0, tol)
    if got is None:
        raise RuntimeError(f"no fixed point of F near z0 = {list(z0)} at {lam0:g}")
    step_max = step_max if step_max is not None else max(step, abs(to - lam0) / 10)
    result = continuation(
        problem,
        got[0],
        lam0,
        to,
        step=step,
        step_max=step_max,
        max_points=max_points,
        tol=tol,
        bounds=(min(lam0, to), max(lam0, to)),
    )
    return _branch(1, result, problem.test_names)


def period_doubling_direction(family, z, lam):
    """The eigenvector v of M = dF/dz at the period-1 orbit z for its multiplier nearest
    -1, and that multiplier; ValueError where M is -I (both multipliers -1: the period
    doubling of a symmetric orbit, M = M_half^2 with M_half = +-i, has no single
    direction) or no multiplier is within 1e-4 of -1."""
    _, M, _, _ = _step(family, z, lam)
    vals, vecs = np.linalg.eig(M)
    i = int(np.argmin(np.abs(vals + 1.0)))
    if abs(vals[i] + 1.0) > 1e-4 or abs(vals[i].imag) > 1e-8:
        raise ValueError(
            f"special_point is no period doubling: the multipliers of M there "
            f"are {vals[0]:.6g}, {vals[1]:.6g}"
        )
    if np.all(np.abs(vals + 1.0) < 1e-4):
        raise ValueError(
            "special_point: M = -I there (both multipliers -1), so the "
            "period-2 direction is not unique"
        )
    v = np.real(vecs[:, i])
    return v / np.linalg.norm(v), float(vals[i].real)


def period2_branch(
    family, z, lam, to, eps=1e-3, step=0.01, step_max=None, max_points=300, tol=1e-10
):
    """Switch from the period-1 orbit z at its period doubling lam onto the period-2
    branch and continue it on the side of lam where it is born (that of ``to`` for a
    supercritical flip of a stable orbit), up to |to - lam| from lam or to where it
    rejoins a period-1 orbit: an OrbitBranch (k = 2) from the period doubling
    (its first point, marginal) with the multipliers of F^2 and its special points.
    Raises RuntimeError where the first period-2 point is not found."""
    z = validate.point("z", z)
    lam, to = validate.number("lam", lam), validate.number("to", to)
    eps, step = validate.positive("eps", eps), validate.positive("step", step)
    v, _ = period_doubling_direction(family, z, lam)
    problem = PeriodTwoProblem(family)
    w_star = np.concatenate([z, z, [lam]])
    d = np.concatenate([v, -v, [0.0]]) / math.sqrt(2)
    res = _correct(problem, w_star + eps * math.sqrt(2) * d, d, tol, 12)
    if res is None or amplitude(res[0][:4]) < AMPLITUDE_FLOOR:
        raise RuntimeError(f"no period-2 orbit near the period doubling at {lam:g}")
    w = res[0]
    end = lam + math.copysign(abs(to - lam), w[4] - lam)  # the side it is born on
    lo, hi = sorted((lam, end))
    step_max = step_max if step_max is not None else max(step, (hi - lo) / 10)
    result = continuation(
        problem,
        w[:4],
        w[4],
        end,
        step=step,
        step_max=step_max,
        max_points=max_points,
        tol=tol,
        seed=w - w_star,
        bounds=(lo, hi),
    )
    _, _, _, lm_star = problem.residual(w_star[:4], lam)
    return _branch(2, result, problem.test_names, (w_star[:4], lam, lm_star))


def switch_period2(
    branch, special_point, to=None, eps=1e-3, step=0.01, max_points=300, rtol=1e-11, atol=1e-13
):
    """The period-2 branch born at a "period_doubling" special point of a period-1
    Branch of the paper's swimmer (continue_branch, kind "periodic": a symmetric orbit's
    M = M_half^2 has the multiplier -1 only as M = -I), continued in the branch's
    parameter on the side where it is born, up to |to - lam| from the period doubling
    (default: the branch's widest extent from it; period2_branch's rule)."""
    from .branches import Branch

    if not isinstance(branch, Branch) or branch.model is not None:
        raise ValueError("branch must be a Branch of the paper's model (continue_branch)")
    validate.special_point("special_point", special_point, "period_doubling")
    if branch.kind == "symmetric":
        raise ValueError(
            "special_point: a period doubling of a symmetric orbit has "
            "M = M_half^2 = -I (no single period-2 direction)"
        )
    lam = float(special_point["value"])
    family = SwimmerFamily({**branch.fixed, branch.vary: lam}, branch.vary, rtol, atol)
    if to is None:
        lo, hi = float(branch.values.min()), float(branch.values.max())
        to = hi if hi - lam >= lam - lo else lo
    return period2_branch(
        family, np.asarray(special_point["z0"], float), lam, to, eps, step, max_points=max_points
    )

"""Pseudo-arclength continuation of the zeros of r(u, lam) = 0, with detection and
location of sign changes of test functions (BifurcationKit / pacopy in spirit: the driver
knows nothing of swimmers; a problem is any object with

    residual(u, lam) -> (r, dr/du, dr/dlam, info)
    test_functions(u, lam, info) -> 1-D array (optional; named by ``test_names``)
    tangent_tests -> ((name, index), ...) (optional): tangent components whose sign
        changes are turning points; by default the lam component, named "turning_point"
    noise_floor(u, info) -> float (optional): the residual that the evaluation's own
        errors produce; the corrector accepts |r| < max(tol, noise_floor)
    remesh(u, lam, info) -> new u or None (optional): a new discretisation of the
        accepted point (multiple shooting re-placing its nodes)
    stop(u, lam, info) -> reason or None (optional): end the continuation here

where u has n entries and r has n entries).
"""

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

from ..common import validate

#: a vector or matrix of the problem
Array = NDArray[np.float64]
#: residual(u, lam): (r, dr/du, dr/dlam, info)
Evaluation = tuple[Array, Array, Array, Any]


class Problem(Protocol):
    """What the driver needs of a problem (the optional methods: the module docstring)."""

    def residual(self, u: Array, lam: float, /) -> Evaluation: ...


class StepFailed(RuntimeError):
    """An evaluation of the problem failed at this point (an integration that stopped, say):
    the driver shrinks its step and tries again."""


@dataclass
class RawPoint:
    u: Array
    lam: float
    info: object
    tests: Array
    tangent: Array


@dataclass
class Crossing:
    """A located sign change of test function ``name`` between points ``index - 1`` and
    ``index``."""

    name: str
    index: int
    point: RawPoint


@dataclass
class ContinuationResult:
    points: list[RawPoint]
    crossings: list[Crossing]
    stop_reason: str
    steps_rejected: int = 0


def _tangent(Ju: Array, Jl: Array, previous: Array) -> Array:
    """Unit null vector of [Ju | Jl], oriented along ``previous``."""
    A = np.hstack([Ju, Jl[:, None]])
    _, _, vt = np.linalg.svd(A)
    t = vt[-1]
    return t if t @ previous >= 0 else -t


def _correct(
    problem: Problem, w_pred: Array, normal: Array, tol: float, max_iter: int
) -> tuple[Array, Evaluation, int] | None:
    """Newton on [r(w); normal . (w - w_pred)] = 0; returns (w, (r, Ju, Jl, info), iterations)
    or None.  The constraint is linear, so it holds after any Newton step; the point is
    accepted when, after at least one step, |r| < tol."""
    w = w_pred.copy()
    n = w.size - 1
    for it in range(max_iter + 1):
        try:
            r, Ju, Jl, info = problem.residual(w[:n], w[n])
        except (StepFailed, ValueError):  # ValueError: parameter out of domain
            return None
        if it > 0 and np.linalg.norm(r) < _tolerance(problem, w[:n], info, tol):
            return w, (r, Ju, Jl, info), it
        if it == max_iter:
            return None
        F = np.append(r, normal @ (w - w_pred))
        J = np.vstack([np.hstack([Ju, Jl[:, None]]), normal])
        try:
            w = w + np.linalg.solve(J, -F)
        except np.linalg.LinAlgError:
            return None
    return None


def _tolerance(problem: Problem, u: Array, info: Any, tol: float) -> float:
    floor = getattr(problem, "noise_floor", None)
    return max(tol, floor(u, info)) if floor else tol


def _stays_on_branch(
    res: tuple[Array, Evaluation, int], w_prev: Array, h: float, tangent: Array
) -> bool:
    """False when the corrector went far from the predictor or the branch bends sharply:
    a smaller step then keeps the continuation on this branch (no jump to another one)."""
    w, (_r, Ju, Jl, _info), _ = res
    return bool(
        np.linalg.norm(w - w_prev - h * tangent) <= 0.5 * h
        and _tangent(Ju, Jl, tangent) @ tangent >= 0.9
    )


def solve_at(
    problem: Problem,
    u: ArrayLike,
    lam: float,
    tol: float,
    max_iter: int = 20,
    errors: tuple[type[Exception], ...] = (),
) -> tuple[Array, Evaluation] | None:
    """Newton in u at fixed lam: (u, (r, dr/du, dr/dlam, info)) once |r| is below tol (or
    the problem's noise floor), None where it does not converge in ``max_iter`` steps or an
    evaluation fails (StepFailed, ValueError, a singular dr/du, or one of ``errors``)."""
    u = np.asarray(u, float).copy()
    failed: tuple[type[Exception], ...] = (StepFailed, ValueError, np.linalg.LinAlgError, *errors)
    for _ in range(max_iter):
        try:
            r, Ju, Jl, info = problem.residual(u, lam)
            if np.linalg.norm(r) < _tolerance(problem, u, info, tol):
                return u, (r, Ju, Jl, info)
            u = u + np.linalg.solve(Ju, -r)
        except failed:
            return None
    return None


def _tangent_tests(problem: Problem) -> tuple[tuple[str, int], ...]:
    return tuple(getattr(problem, "tangent_tests", (("turning_point", -1),)))


def _tests(problem: Problem, u: Array, lam: float, info: Any, tangent: Array) -> Array:
    """The problem's test functions, then the tangent components watched for turning
    points (by default the lam component)."""
    f = getattr(problem, "test_functions", None)
    own = np.asarray(f(u, lam, info), dtype=float) if f else np.zeros(0)
    return np.append(own, [tangent[i] for _, i in _tangent_tests(problem)])


def test_names(problem: Problem) -> tuple[str, ...]:
    return tuple(getattr(problem, "test_names", ())) + tuple(n for n, _ in _tangent_tests(problem))


def continuation(
    problem: Problem,
    u0: ArrayLike,
    lam0: float,
    lam_end: float,
    step: float = 0.02,
    step_min: float = 1e-6,
    step_max: float = 0.2,
    max_points: int = 500,
    tol: float = 1e-10,
    max_corrector: int = 8,
    locate_tol: float = 1e-11,
    progress: Callable[[int, float], object] | None = None,
    seed: ArrayLike | None = None,
    bounds: tuple[float, float] | None = None,
) -> ContinuationResult:
    """Follow the solution through (u0, lam0) towards lam_end with adaptive arclength steps.

    Stops at the end of the range (the last point lands exactly on lam_end, or on either
    end of ``bounds`` = (lo, hi) when given: a branch may turn at a fold and leave through
    the other end), below the step-size floor ``step_min``, or after ``max_points``;
    ``stop_reason`` says which.
    Every sign change of a test function between consecutive points is located by
    Brent's method along the secant hyperplanes, to ``locate_tol`` in arclength.
    The first tangent is oriented along ``seed`` (a vector in (u, lam)), by default
    towards lam_end.
    """
    u0 = validate.point("u0", u0, np.size(u0))
    lam0, lam_end = validate.number("lam0", lam0), validate.number("lam_end", lam_end)
    step, step_min, step_max = validate.steps(step, step_min, step_max)
    max_points = validate.max_points(max_points)
    tol, locate_tol = validate.positive("tol", tol), validate.positive("locate_tol", locate_tol)
    max_corrector = validate.integer("max_corrector", max_corrector, 1, 100)
    bounds = None if bounds is None else validate.interval("bounds", bounds)
    progress = validate.callback("progress", progress)
    n = u0.size
    r, Ju, Jl, info = problem.residual(u0, lam0)
    if np.linalg.norm(r) > 1e3 * _tolerance(problem, u0, info, tol):
        raise ValueError(f"the starting point is not a solution (|r| = {np.linalg.norm(r):.2e})")
    direction = 1.0 if lam_end >= lam0 else -1.0
    if seed is None:
        seed = np.zeros(n + 1)
        seed[n] = direction
    t = _tangent(Ju, Jl, np.asarray(seed, dtype=float))
    lo, hi = (
        bounds
        if bounds is not None
        else ((lam_end, np.inf) if direction < 0 else (-np.inf, lam_end))
    )
    pts = [RawPoint(u0, float(lam0), info, _tests(problem, u0, lam0, info, t), t)]
    crossings: list[Crossing]
    crossings, rejected, h = [], 0, step
    reason = f"maximum number of points ({max_points}) reached"
    while len(pts) < max_points:
        prev = pts[-1]
        w_prev = np.append(prev.u, prev.lam)
        res = _correct(problem, w_prev + h * prev.tangent, prev.tangent, tol, max_corrector)
        if res is None or not _stays_on_branch(res, w_prev, h, prev.tangent):
            rejected += 1
            h *= 0.5
            if h < step_min:
                reason = f"step size below the floor {step_min:g} at {prev.lam:.10g}"
                break
            continue
        w, (r, Ju, Jl, info), its = res
        n = w.size - 1  # the problem may have re-meshed (remesh)
        lam = w[n]
        if lam < lo or lam > hi:  # passed an end of the range
            edge = lo if lam < lo else hi
            landed = solve_at(
                problem, prev.u + (w[:n] - prev.u) * (edge - prev.lam) / (lam - prev.lam), edge, tol
            )
            if landed is not None:
                u_end, (r, Ju, Jl, info) = landed
                w = np.append(u_end, edge)
                reason = "end of the parameter range reached"
            else:
                reason = "end of the parameter range passed (could not land on it)"
            _accept(problem, pts, crossings, w, Ju, Jl, info, locate_tol, tol, max_corrector)
            break
        _accept(problem, pts, crossings, w, Ju, Jl, info, locate_tol, tol, max_corrector)
        if progress is not None:
            progress(len(pts), lam)
        stop = getattr(problem, "stop", None)
        why = stop(pts[-1].u, pts[-1].lam, pts[-1].info) if stop else None
        if why:
            reason = why
            break
        _remesh(problem, pts)
        h = min(step_max, h * 1.5) if its <= 3 else (h * 0.7 if its >= 6 else h)
    return ContinuationResult(pts, crossings, reason, rejected)


def _remesh(problem: Problem, pts: list[RawPoint]) -> None:
    """Let the problem re-discretise the last point (``remesh``); the tangent is then
    recomputed and oriented like the old one on the entries both share (the first two
    entries of u, as the first shooting node, and lam)."""
    hook = getattr(problem, "remesh", None)
    last = pts[-1]
    u_new = hook(last.u, last.lam, last.info) if hook else None
    if u_new is None:
        return
    _r, Ju, Jl, info = problem.residual(u_new, last.lam)
    shared = np.zeros(u_new.size + 1)
    shared[:2], shared[-1] = last.tangent[:2], last.tangent[-1]
    t = _tangent(Ju, Jl, shared)
    pts[-1] = RawPoint(
        np.asarray(u_new, float), last.lam, info, _tests(problem, u_new, last.lam, info, t), t
    )


def _accept(
    problem: Problem,
    pts: list[RawPoint],
    crossings: list[Crossing],
    w: Array,
    Ju: Array,
    Jl: Array,
    info: Any,
    locate_tol: float,
    tol: float,
    max_corrector: int,
) -> None:
    n = w.size - 1
    prev = pts[-1]
    t = _tangent(Ju, Jl, prev.tangent)
    point = RawPoint(w[:n].copy(), float(w[n]), info, _tests(problem, w[:n], w[n], info, t), t)
    names = test_names(problem)
    for k in np.nonzero(np.sign(prev.tests) * np.sign(point.tests) < 0)[0]:
        located = _locate(problem, prev, w, int(k), locate_tol, tol, max_corrector)
        if located is not None:
            crossings.append(Crossing(names[k], len(pts), located))
    pts.append(point)


def _locate(
    problem: Problem,
    prev: RawPoint,
    w_next: Array,
    k: int,
    locate_tol: float,
    tol: float,
    max_corrector: int,
) -> RawPoint | None:
    """The zero of test function k between prev and w_next, along the secant."""
    w_prev = np.append(prev.u, prev.lam)
    secant = w_next - w_prev
    length = np.linalg.norm(secant)
    direction = secant / length
    n = w_prev.size - 1
    cache: dict[float, tuple[Array, Any, Array]] = {}

    def on_branch(s: float) -> float:
        res = _correct(problem, w_prev + s * direction, direction, tol, max_corrector)
        if res is None:
            raise RuntimeError("corrector failed while locating a test-function zero")
        w, (_r, Ju, Jl, info), _ = res
        t = _tangent(Ju, Jl, prev.tangent)
        cache[s] = (w, info, t)
        return _tests(problem, w[:n], w[n], info, t)[k]

    try:
        s = brentq(on_branch, 0.0, length, xtol=locate_tol, rtol=1e-14, maxiter=100)
    except (RuntimeError, ValueError):
        return None
    if s not in cache:
        on_branch(s)
    w, info, t = cache[s]
    return RawPoint(w[:n].copy(), float(w[n]), info, _tests(problem, w[:n], w[n], info, t), t)

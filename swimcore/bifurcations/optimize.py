"""The best gait: maximise the speed |V|, the displacement per cycle |X| = |V| T or
Lighthill's efficiency eta = c_t L V^2 / <P> of a symmetric periodic orbit over chosen
parameters within bounds, optionally subject to its stability (docs/optimize.md).

- Gradients are exact: dV/dp, dX/dp and d<P>/dp by the implicit function theorem on the
  shooting conditions (dynamics/sensitivity.py); the stability constraint
  log rho <= -margin (rho the spectral radius of the monodromy) has its gradient by
  central differences of step FD_STEP (in the unit box) along the family of orbits, each
  neighbour continued from the orbit by its first-order predictor.  (The exact gradient
  of a multiplier needs the second-order variational equations, which are not
  integrated.)
- scipy's SLSQP optimises in the unit box x = (p - lo) / (hi - lo), from several starts:
  the local maxima of the objective over a coarse grid of the box (the objective has
  several), among the points that satisfy the constraint (or, where none does, the least
  unstable ones).
- Every orbit is continued from the nearest one already solved (its shooting nodes and
  mesh, moved by dnodes/dp when they are known), never found cold unless that fails.

Parameters are looked up in model/registry.py's ``parameters(model)`` (name -> index into
the sensitivities, domain): the field's (beta, gamma, omega) and, with ``model``, the
model's own (``lengths[1]``, ``stiffness[1]``, ``magnetization[i]``, ...).  A
model other than the paper's, or any optimisation over a model parameter, runs in N
dimensions (``_ChainProblem``): each point's orbit by dynamics/nlink.py, the model at the
point's values a parametric model (Model.with_values: no derivation per point; the paper's
model varied too), the gradients of |V| and |X| by nlink.orbit_derivatives (the implicit
function theorem on the full-period condition, exact), the constraint's gradient by the
same central differences; the bifurcation beside an active constraint located by the
N-link transition_numeric on the model at the optimum (chain.py; in a model parameter too);
the efficiency objective needs the paper's model's power (not for such a model).
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..common import validate
from ..dynamics import nlink
from ..dynamics.orbits import CENTERS, Orbit
from ..dynamics.shooting import IntegrationError
from ..model.model import ModelLike
from ..model.registry import PARAMETERS, check_box
from .problem import FD_STEP, _ChainProblem, _Point, _Problem, objective_value  # noqa: F401

OBJECTIVES = ("speed", "displacement", "efficiency")
#: the default stability margin: log rho <= -MARGIN (a multiplier at most e^-1e-4 ~ 0.9999)
MARGIN = 1e-4
#: a bound or the constraint is reported active within this of it (unit box, log rho)
ACTIVE_TOL = 1e-6


@dataclass
class Optimum:
    """The result of ``optimize``: the optimum (parameters, orbit, V, X, eta, Floquet
    multipliers in ``orbit``), which constraints are active, the stability constraint's
    Lagrange multiplier (d value / d(allowed log rho), None when it is not imposed or
    inactive), and what it took."""

    objective: str
    value: float
    params: dict
    orbit: object
    V: float
    X: float
    efficiency: float
    active: list
    stability_multiplier: float
    orbits_solved: int
    starts: int
    converged: bool
    feasible: bool
    message: str
    boundary: dict | None = None
    seconds: float = math.nan

    def to_dict(self):
        """The JSON form of ``python -m swimcore optimize --json``."""
        fin = lambda v: None if v is None or not math.isfinite(v) else float(v)  # noqa: E731
        return {
            "objective": self.objective,
            "value": fin(self.value),
            "params": dict(self.params),
            "orbit": self.orbit.to_dict(),
            "active": list(self.active),
            "stability_multiplier": fin(self.stability_multiplier),
            "orbits_solved": int(self.orbits_solved),
            "starts": int(self.starts),
            "message": self.message,
        }


def optimize(
    objective: str = "speed",
    over: str | Sequence[str] = ("gamma", "omega"),
    bounds: Sequence[Sequence[float]] = ((0.005, 1.0), (0.7, 20.0)),
    fixed: Mapping[str, float] | None = None,
    branch: str = "backward",
    stable: bool = False,
    margin: float = MARGIN,
    grid: int = 6,
    starts: int = 3,
    check_boundary: bool = True,
    rtol: float = 1e-11,
    atol: float = 1e-13,
    tol: float | None = None,
    max_iter: int = 100,
    ftol: float = 1e-12,
    start: Mapping[str, float] | None = None,
    seed: Orbit | None = None,
    model: ModelLike | None = None,
) -> Optimum:
    """The maximum of ``objective`` ("speed" |V|, "displacement" |X| or "efficiency"
    eta = c_t L V^2 / <P>) of the symmetric orbit of ``branch`` over the parameters
    ``over`` within ``bounds`` (one (lo, hi) each), the others ``fixed`` ({name: value});
    with ``stable``, subject to log rho <= -``margin``.  ``model``: a swimcore.Model,
    ModelSpec or model file (None: the paper's); ``over`` may then name its own
    parameters (``lengths[1]``, ``drag_ratio``, ...: Model.model_parameter_names), which
    run in N dimensions (the module docstring), the others keeping the model's values.

    Starts: the best ``starts`` local maxima of a ``grid``^d grid of the box (module
    docstring), or ``start`` ({name: value}, one start without a grid); ``seed``: an
    orbit of ``branch`` to continue the first orbit from (e.g. a previous optimum's),
    else it is found by ``find_orbit``.  Returns an
    ``Optimum``; where no point satisfies the constraint it says so (``feasible``
    False, ``converged`` False), never returning an unconstrained optimum instead.
    ``check_boundary``: where the constraint is active, locate the bifurcation the
    optimum sits beside (``Optimum.boundary``).
    """
    t0 = time.perf_counter()
    validate.choice("objective", objective, OBJECTIVES)
    validate.choice("branch", branch, tuple(CENTERS))
    model = nlink.as_model(model)  # None: the paper's
    over, lo, hi, fixed = check_box(over, bounds, fixed, model=model)
    chain = not model.is_paper or any(n not in PARAMETERS for n in over)
    if chain and objective == "efficiency":
        raise ValueError(
            f"objective 'efficiency' needs the field's power, which only the "
            f"paper's model has at present: optimise speed or displacement "
            f"of model {model.name!r}" + (" over its own parameters" if model.is_paper else "")
        )
    margin = validate.nonnegative("margin", margin)
    grid = validate.integer("grid", grid, 2, 50)
    starts = validate.integer("starts", starts, 1, 100)
    rtol, atol = validate.tolerances(rtol, atol)
    tol = None if tol is None else validate.tolerances(rtol, atol, tol)[2]
    max_iter = validate.integer("max_iter", max_iter, 1, 10_000)
    ftol = validate.positive("ftol", ftol, 1e-3)
    if grid ** len(over) > 10_000:
        raise ValueError(f"grid ** {len(over)} = {grid ** len(over)} points: at most 10000")
    args = (
        objective,
        over,
        lo,
        hi,
        fixed,
        branch,
        bool(stable),
        margin,
        {"tol": tol, "rtol": rtol, "atol": atol},
    )
    prob = _ChainProblem(model, *args) if chain else _Problem(*args)
    if seed is not None:
        if not getattr(seed, "converged", False) or getattr(seed, "branch", None) != branch:
            raise ValueError(f"seed must be a converged {branch} orbit")
        if chain != isinstance(seed, nlink.ChainOrbit):
            raise ValueError("seed must be an orbit of the model optimised")
        prob.add(_Point(seed.params, seed, model=getattr(seed, "model", None)))
    if start is not None:
        candidates = [np.array([_unit(prob, start, i) for i in range(len(over))])]
    else:
        candidates = _starts(prob, grid, starts)
    results = [_run(prob, x, max_iter, ftol) for x in candidates]
    best = _best(prob, results)
    return _finish(prob, best, len(candidates), check_boundary, time.perf_counter() - t0)


def _unit(prob, start, i):
    """The start's value of parameter i in the unit box."""
    name = prob.over[i]
    if not isinstance(start, dict) or name not in start:
        raise ValueError(
            f"start must give a value of each of {', '.join(prob.over)}, got {validate.show(start)}"
        )
    value = validate.number(f"start[{name!r}]", start[name])
    if not prob.lo[i] <= value <= prob.hi[i]:
        raise ValueError(
            f"start of {prob.over[i]} must lie in the bounds "
            f"[{prob.lo[i]:g}, {prob.hi[i]:g}], got {validate.show(value)}"
        )
    return (value - prob.lo[i]) / (prob.hi[i] - prob.lo[i])


def _starts(prob, n, count):
    """The ``count`` best grid points that are local maxima of the objective among the
    feasible grid points (then the best others); where none is feasible, the least
    unstable ones."""
    xs, index = prob.grid(n)
    vals, rho, failures = np.full(len(xs), -np.inf), np.full(len(xs), np.inf), []
    for i, x in enumerate(xs):  # a grid point without an orbit is no start
        try:
            vals[i], rho[i] = prob.value(prob.point(x)), prob.log_rho(x)
        except (IntegrationError, ValueError) as exc:
            failures.append(str(exc))
    if len(failures) == len(xs):
        raise IntegrationError(
            f"no grid point of the box has a {prob.branch} orbit "
            f"({len(xs)} tried; the first: {failures[0]})"
        )
    solved = np.isfinite(rho)
    ok = (rho <= -prob.margin) if prob.stable else solved
    if not ok.any():
        return [xs[i] for i in np.argsort(rho)[: min(count, int(solved.sum()))]]

    def neighbours(i):
        near = np.max(np.abs(index - index[i]), axis=1) == 1
        return np.nonzero(near & ok)[0]

    order = [int(i) for i in np.argsort(-np.where(ok, vals, -np.inf)) if ok[i]]
    peaks = [i for i in order if all(vals[j] <= vals[i] for j in neighbours(i))]
    chosen = (peaks + [i for i in order if i not in peaks])[:count]
    return [xs[i] for i in chosen]


def _run(prob, x0, max_iter, ftol):
    """One SLSQP run from x0: (x, scipy's result or None, failure message)."""
    from scipy.optimize import minimize  # loaded where it is used: import swimcore stays light

    try:
        v0 = prob.value(prob.point(x0))
    except (IntegrationError, ValueError) as exc:
        return x0, None, str(exc)
    scale = v0 if v0 > 0 else 1.0

    def fun(x):
        v, g = prob.value(prob.point(x), gradient=True)
        return -v / scale, -g / scale

    cons = []
    if prob.stable:
        cons = [
            {
                "type": "ineq",
                "fun": lambda x: -prob.margin - prob.log_rho(x),
                "jac": lambda x: -prob.log_rho_gradient(x),
            }
        ]
    try:
        res = minimize(
            fun,
            x0,
            jac=True,
            method="SLSQP",
            bounds=[(0.0, 1.0)] * len(x0),
            constraints=cons,
            options={"maxiter": max_iter, "ftol": ftol},
        )
    except (IntegrationError, ValueError) as exc:
        return x0, None, f"stopped: {' '.join(str(exc).split())}"
    x = np.clip(res.x, 0.0, 1.0)
    x[x < 1e-10], x[x > 1 - 1e-10] = 0.0, 1.0  # on a bound: exactly on it
    return x, res, res.message


def _best(prob, results):
    """The best feasible run (converged ones first); else the least infeasible."""
    scored = []
    for x, res, msg in results:
        try:
            pt = prob.point(x)
        except (IntegrationError, ValueError):
            continue
        feasible = not prob.stable or pt.orbit.log_spectral_radius <= -prob.margin + 1e-8
        success = feasible and res is not None and res.success
        score = prob.value(pt) if feasible else -pt.orbit.log_spectral_radius
        scored.append(((feasible, success, score), x, msg))
    if not scored:
        raise RuntimeError(f"no start could be solved: {results[0][2]}")
    return max(scored, key=lambda s: s[0])


def _finish(prob, best, n_starts, check_boundary, seconds):
    (feasible, success, value), x, msg = best
    pt = prob.point(x)
    o = pt.orbit
    active = []
    lam, boundary = None, None
    on_boundary = prob.stable and abs(o.log_spectral_radius + prob.margin) <= ACTIVE_TOL
    if on_boundary and feasible:
        active.append("stability")
    for i, name in enumerate(prob.over):
        if feasible and x[i] <= ACTIVE_TOL:
            active.append(f"{name} lower bound")
        elif feasible and x[i] >= 1 - ACTIVE_TOL:
            active.append(f"{name} upper bound")
    if "stability" in active:
        lam = _stability_multiplier(prob, pt, x)
        if check_boundary:
            boundary = _boundary(prob, pt, x)
    # V (every objective is |V|, |X| or eta ~ V^2) below its accuracy floor at the optimum:
    # the value is rounding noise (e.g. beta = 0, where V = 0), not a located optimum
    unresolved = "V" in o.inaccurate
    converged = bool(feasible and success and not unresolved)
    params = prob.values(pt)
    where = ", ".join(f"{k} = {v:.8g}" for k, v in params.items())
    if not feasible:
        message = (
            f"infeasible: no point of the box found with log spectral radius <= "
            f"{-prob.margin:g} (the least unstable has {o.log_spectral_radius:.4g}, "
            f"at {where})"
        )
    else:
        message = (
            f"{'converged' if converged else 'NOT CONVERGED'} ({msg}): "
            f"{prob.objective} {value:.10g} at {where}"
        )
        if boundary is not None:
            message += f"; on the stability boundary: {boundary['note']}"
        if unresolved:
            message += (
                f"; V = {o.V:.3g} is below its error estimate's accuracy floor "
                f"(V_error {o.V_error:.2g}): the objective is not resolved there"
            )
    return Optimum(
        prob.objective,
        value if feasible else math.nan,
        params,
        o,
        o.V,
        o.X,
        prob.efficiency(pt),
        active,
        lam,
        prob.solved,
        n_starts,
        converged,
        bool(feasible),
        message,
        boundary,
        seconds,
    )


def _stability_multiplier(prob, pt, x):
    """lambda of the KKT condition grad J = lambda grad log rho on the coordinates not held
    by a bound: the objective gained per unit of log rho allowed (>= 0 at a maximum)."""
    _, g = prob.value(pt, gradient=True)
    c = prob.log_rho_gradient(x)
    free = (x > ACTIVE_TOL) & (x < 1 - ACTIVE_TOL)
    if not free.any() or not np.any(c[free]):
        return math.nan
    return float(g[free] @ c[free] / (c[free] @ c[free]))


def _boundary(prob, pt, x):
    """The bifurcation beside an optimum on the stability boundary: the half-period
    multipliers say which (branches.py: M_h -> +1 a pitchfork, -> -1 a fold, complex a
    Neimark-Sacker; for a model of the family, N links, the located crossing's own
    classification, chain.py), and ``transition_numeric`` locates it in the parameter
    along which log rho changes fastest (a model's own parameter too, on the model at the
    optimum); it should lie about margin / |d log rho / dp| away."""
    from ..dynamics.floquet import multipliers
    from .branches import transition_numeric

    chain = isinstance(prob, _ChainProblem)
    out, kind = {}, None
    if not chain:
        lead = multipliers(pt.orbit.shooting.segments.log_monodromy()).values[0]
        kind = (
            "neimark_sacker"
            if abs(lead.imag) > 1e-9 * abs(lead)
            else "pitchfork"
            if lead.real > 0
            else "fold"
        )
        out["half_period_multiplier"] = [float(lead.real), float(lead.imag)]
    c = prob.log_rho_gradient(x) / (prob.hi - prob.lo)  # d log rho / dp
    i = int(np.argmax(np.abs(c) * (prob.hi - prob.lo)))
    name = prob.over[i]
    value = prob.values(pt)[name]
    expected = value + prob.margin / c[i]
    out.update({"type": kind, "vary": name, "optimum": value, "expected": float(expected)})
    window = min(0.3, max(20 * abs(expected - value) / abs(value), 1e-3))
    try:
        r = transition_numeric(
            pt.params,
            name,
            value,
            prob.branch,
            window=window,
            step=window * abs(value) / 20,
            **({"model": pt.model} if chain else {}),
        )
    except (IntegrationError, ValueError) as exc:
        r, out["error"] = None, str(exc)
    what = kind or "bifurcation"
    if r is None:
        out.update(
            located=None,
            agrees=False,
            note=f"a {what} expected near {name} = {expected:.8g}, none located",
        )
        return out
    gap = abs(r["value"] - expected)
    agrees = (kind is None or r["type"] == kind) and gap <= max(
        1e-6 * abs(value), 0.1 * abs(expected - value)
    )
    out.update(
        located=float(r["value"]),
        located_type=r["type"],
        agrees=bool(agrees),
        type=kind or r["type"],
        note=f"{r['type']} of the {prob.branch} orbit at {name} = {r['value']:.8g} "
        f"(expected {expected:.8g} from the margin)" + ("" if agrees else ", which does not match"),
    )
    return out


def optimize_along(
    along: str,
    values: Iterable[float],
    objective: str = "speed",
    over: str | Sequence[str] = ("gamma", "omega"),
    bounds: Sequence[Sequence[float]] = ((0.005, 1.0), (0.7, 20.0)),
    fixed: Mapping[str, float] | None = None,
    **options: Any,
) -> tuple[list[Optimum], list[dict[str, Any]]]:
    """``optimize`` at each value of the parameter ``along`` (in order), each started from
    the optimum before it (a full multi-start where that does not converge).  ``along``
    is a field parameter or one of the model's own (``lengths[1]``, ``drag_ratio``, ...:
    the model of ``options["model"]``, the paper's by default, at each value; a
    parametric model, docs/models.md).  Returns (list of Optimum, changes: where the
    stability constraint becomes active or inactive between consecutive values)."""
    fixed = dict(fixed or {})
    model = nlink.as_model(options.get("model"))
    known = (*PARAMETERS, *model.model_parameter_names)
    if along not in known:
        raise ValueError(
            f"along: unknown parameter {validate.show(along)} (known: {', '.join(known)})"
        )
    if along in ([over] if isinstance(over, str) else list(over)) or along in fixed:
        raise ValueError(f"along: {along} is optimised or fixed; it cannot also be traced")
    values = [validate.number(f"values[{i}]", v) for i, v in enumerate(values)]
    if not values:
        raise ValueError("values must hold at least one value")
    own = along not in PARAMETERS
    # every value's model checked before the first optimisation (a non-positive length)
    models = [model.with_values({along: v}, "along") for v in values] if own else None
    names = [over] if isinstance(over, str) else list(over)
    out: list[Optimum]
    changes: list[dict[str, Any]]
    out, changes, previous = [], [], None
    for i, v in enumerate(values):
        opts = dict(options)
        at = dict(fixed) if own else {**fixed, along: v}
        if models is not None:
            opts["model"] = models[i]
        if previous is not None:
            opts["seed"] = previous.orbit
            if previous.feasible:
                opts["start"] = {n: previous.params[n] for n in names}
        r = optimize(objective, over, bounds, at, **opts)
        if not r.converged and "start" in opts:
            opts.pop("start")
            r = optimize(objective, over, bounds, at, **opts)
        if out and ("stability" in out[-1].active) != ("stability" in r.active):
            changes.append(
                {
                    "between": [values[i - 1], v],
                    "stability": "active" if "stability" in r.active else "inactive",
                }
            )
        out.append(r)
        previous = r
    return out, changes

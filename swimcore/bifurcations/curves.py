"""Two-parameter continuation of a bifurcation of the symmetric orbit (Fig. 3): the curve
in a plane of two of (beta, gamma, omega) on which the orbit has a pitchfork (or a fold).

The extended system is the shooting conditions of the symmetric orbit (shooting.py, any
number of segments) and the test function of the bifurcation,
psi = det(M_half - sigma I) / (1 + ||M_half||) (sigma = +1 for a pitchfork, -1 for a fold),
in the unknowns (nodes, vary), continued in ``over`` by pseudo-arclength
(continuation.py).  So the curve may turn in ``over`` (the nose of Fig. 3(a), where the
lower and upper boundaries of the stable region meet) or in ``vary``; both are turning
points, located by Brent's method on the tangent.  Along a pitchfork curve the cubic
normal-form coefficient (normal_form.py) is computed at every point and a change of its
sign, a change of criticality, is located.  The derivatives of psi are central
differences, Richardson-extrapolated at halving steps until they agree
(numerics/differences.py): psi varies on the scale of gamma itself as gamma -> 0 (in a node on a
scale ~1e-5 at
gamma_c = 3e-5, beta 6, omega 0.31), where a forward difference at a fixed step of 1e-6
is off by 30 % (5 % in gamma, with a step of 1e-6 absolute) and the corrector converges
only linearly, its steps shrinking until it stalls (at gamma ~ 1e-4).  The step in a
parameter is relative to its value.  With respect to a node only that node's segment is
integrated again.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ..common import outputs, validate
from ..dynamics import shooting
from ..dynamics.floquet import LogMonodromy
from ..dynamics.integrate import I_LOGDET
from ..dynamics.orbits import CENTERS
from ..model.params import PARAM_INDEX, PARAM_NAMES, as_params
from ..numerics.continuation import continuation, solve_at
from ..numerics.differences import FIRST_STEP, derivative
from .branches import transition_numeric
from .chain import (
    as_chain,
    left_range,
    model_value,
)
from .chain import transition_curve as chain_curve
from .chain import value as parameter_value
from .normal_form import decided, pitchfork_coefficient

SIGMA = {"pitchfork": 1.0, "fold": -1.0}


class CurveProblem:
    """u = (nodes, vary), lam = over: the symmetric orbit of ``branch`` at a bifurcation."""

    def __init__(
        self,
        params,
        vary,
        over,
        branch="backward",
        kind="pitchfork",
        rtol=1e-11,
        atol=1e-13,
        mesh=shooting.SINGLE,
        criticality=True,
        vary_range=None,
    ):
        self.params, self.vary, self.over, self.branch, self.kind = params, vary, over, branch, kind
        self.center = CENTERS[branch]
        self.sigma = SIGMA[kind]
        self.integ = {"rtol": rtol, "atol": atol}
        self.mesh = mesh
        self.criticality = criticality and kind == "pitchfork"
        self.test_names = ("criticality change",) if self.criticality else ()
        self.tangent_tests = ((f"turning point in {over}", -1), (f"turning point in {vary}", -2))
        self.vary_range = vary_range

    def stop(self, u, lam, seg):
        return left_range(self.vary, self.vary_range, u[-1])

    def at(self, v, lam):
        return self.params.replace(**{self.vary: float(v), self.over: float(lam)})

    def _psi(self, jacobians, log_det):
        return LogMonodromy.product(jacobians, log_det).scaled_det_shift(self.sigma)

    def residual(self, u, lam):
        nodes, v = np.asarray(u[:-1], float).reshape(-1, 2), float(u[-1])
        p = self.at(v, lam)
        seg = shooting.evaluate(p, nodes, "symmetric", self.mesh, **self.integ)
        r = shooting.residual(seg, nodes, "symmetric", self.center)
        psi = self._psi(seg.jacobians, seg.log_det)
        n = nodes.size
        J = np.zeros((n + 1, n + 1))
        J[:n, :n] = shooting.dense_jacobian(seg, "symmetric")
        J[:n, n] = seg.sensitivities[:, :, PARAM_INDEX[self.vary]].ravel()
        Jl = np.append(seg.sensitivities[:, :, PARAM_INDEX[self.over]].ravel(), 0.0)
        # d psi / d node: only that node's segment changes
        t = shooting.node_times(p, "symmetric", self.mesh)
        for k in range(nodes.shape[0]):
            for j in range(2):

                def psi_at(x, k=k, j=j):
                    z = nodes[k].copy()
                    z[j] = x
                    _, Mk, _, y, _ = shooting.evaluate_segment(
                        p, z, t[k], t[k + 1], k == 0, need="monodromy", **self.integ
                    )
                    jacs = seg.jacobians.copy()
                    jacs[k] = Mk
                    return self._psi(jacs, seg.log_det - seg.log_dets[k] + y[I_LOGDET])

                J[n, 2 * k + j] = derivative(
                    psi_at, nodes[k, j], FIRST_STEP * max(1.0, abs(nodes[k, j]))
                )
        # d psi / d vary and d psi / d over, at steps relative to the parameter's value
        for which, value in ((self.vary, v), (self.over, lam)):

            def psi_of(x, which=which):
                s2 = shooting.evaluate(
                    p.replace(**{which: x}),
                    nodes,
                    "symmetric",
                    self.mesh,
                    need="monodromy",
                    **self.integ,
                )
                return self._psi(s2.jacobians, s2.log_det)

            d = derivative(psi_of, value, FIRST_STEP * (abs(value) or 1.0))
            if which == self.vary:
                J[n, n] = d
            else:
                Jl[n] = d
        return np.append(r, psi), J, Jl, seg

    def noise_floor(self, u, seg):
        return 10 * shooting.noise_floor(seg, np.asarray(u[:-1]), **self.integ)

    def test_functions(self, u, lam, seg):
        if not self.criticality:
            return np.zeros(0)
        c = self.coefficient(u, lam, seg)["criticality_coefficient"]
        return np.array([math.nan if c is None else c])

    def coefficient(self, u, lam, seg):
        sp = {"nodes": list(u[:-1]), "mesh": list(seg.mesh.fractions), "z0": list(u[:2])}
        return pitchfork_coefficient(self.at(u[-1], lam), sp, self.branch)

    def remesh(self, u, lam, seg):
        """New nodes as the orbit's growth changes (shooting.remesh); vary stays last."""
        new = shooting.remesh(self.at(u[-1], lam), u[:-1], "symmetric", seg, **self.integ)
        if new is None:
            return None
        self.mesh = new[0]
        return np.append(new[1].ravel(), u[-1])

    def solve_point(self, u, lam, tol=1e-10, max_iter=20):
        """Newton on the extended system at fixed ``over`` = lam; (u, seg) or None."""
        got = solve_at(self, u, lam, tol, max_iter, (shooting.IntegrationError,))
        return None if got is None else (got[0], got[1][3])


@dataclass
class Curve:
    """A continued bifurcation curve: its points (both parameters, z0, the normal-form
    coefficient), its special points and why it stopped."""

    vary: str
    over: str
    fixed: dict
    kind: str
    branch: str
    points: list
    special_points: list = field(default_factory=list)
    stop_reason: str = ""
    problem: object = field(default=None, repr=False, compare=False)
    raw: list | None = field(default=None, repr=False, compare=False)
    #: the model of the family ({name, model_hash, n_links}; None: the paper's)
    model: dict | None = None
    #: where the curve leaves the half-period symmetry and is shot on the full period:
    #: {from, to, at (the value of ``over``), reason}; None where it keeps one formulation
    formulation_switch: dict | None = None

    def arrays(self):
        """(over values, vary values) along the curve, in order."""
        return (
            np.array([p[self.over] for p in self.points]),
            np.array([p[self.vary] for p in self.points]),
        )

    def values_at(self, value, tol=1e-10):
        """Every value of ``vary`` at which the curve crosses ``over`` = value, each solved
        on the extended system from the two points that bracket it (a crossing between
        the last point and a turn of the curve beyond it is not seen).  Raises
        RuntimeError when a bracketed crossing cannot be solved."""
        value = validate.number("value", value)
        tol = validate.positive("tol", tol)
        x, _ = self.arrays()
        out = []
        for i in range(len(x) - 1):
            a, b = x[i] - value, x[i + 1] - value
            if a == 0.0:
                out.append(self.points[i][self.vary])
                continue
            if a * b >= 0:
                continue
            f = a / (a - b)
            u0, u1 = self.raw[i].u, self.raw[i + 1].u
            if u0.size != u1.size:  # re-meshed in between: the later mesh
                u0 = u1
            guess = u0 + f * (u1 - u0)
            self.problem.mesh = self.raw[i + 1].info.mesh
            got = self.problem.solve_point(guess, value, tol)
            if got is None:
                raise RuntimeError(
                    f"the crossing of the curve with {self.over} = {value:g} "
                    f"between points {i} and {i + 1} could not be solved"
                )
            out.append(float(got[0][-1]))
        if len(x) and x[-1] == value:
            out.append(self.points[-1][self.vary])
        return out

    def to_dict(self):
        d = {
            "vary": self.vary,
            "over": self.over,
            "fixed": dict(self.fixed),
            "kind": self.kind,
            "branch": self.branch,
            "points": list(self.points),
            "special_points": list(self.special_points),
            "stop_reason": self.stop_reason,
            "formulation_switch": (
                None if self.formulation_switch is None else dict(self.formulation_switch)
            ),
        }
        if self.model is not None:
            d["model"] = dict(self.model)
        return d

    def save(self, path):
        """Write the curve's JSON form to ``path`` (.json), atomically."""
        path = validate.output_file("path", path, (".json",))
        with outputs.atomic_file(path) as tmp:
            tmp.write_text(outputs.dumps(self.to_dict(), indent=1))


def transition_curve(
    params,
    vary,
    over,
    to,
    near=None,
    branch="backward",
    kind="pitchfork",
    step=0.05,
    step_min=1e-5,
    step_max=None,
    max_points=400,
    rtol=1e-11,
    atol=1e-13,
    criticality=True,
    vary_range=None,
    progress=None,
    model=None,
):
    """Continue the ``kind`` bifurcation of the symmetric orbit of ``branch`` in the plane
    (over, vary), from ``over`` = its value in ``params`` towards ``to``.

    ``near`` is the guess for ``vary`` at the start (default: the asymptotic Eq. 20).  The
    curve may turn; it ends where it leaves [min(start, to), max(start, to)] in ``over``
    through either end, at the step floor or at ``max_points`` (``stop_reason`` says
    which), or where ``vary`` leaves ``vary_range`` = (lo, hi) when given.  Numerical
    failures end the curve with a reason, they do not raise; a start that cannot be found
    raises RuntimeError.  ``model``: as branches.continue_branch's; any model other than
    the paper's, or any with ``vary`` or ``over`` one of its own parameters
    (``lengths[1]``, ...), is continued in N dimensions (chain.transition_curve: ``near``
    required, no criticality; a model without the symmetry has folds only).
    """
    params = as_params(params)
    # a model parameter as vary or over: the model (the paper's too) in N dimensions
    chain = as_chain(model, next((v for v in (vary, over) if v not in PARAM_NAMES), None))
    for name, v in (("vary", vary), ("over", over)):
        validate.choice(name, v, PARAM_NAMES + (chain.model_parameter_names if chain else ()))
    if vary == over:
        raise validate.ArgumentError(
            "over", f"must differ from vary, got {over!r} twice", ("vary",)
        )
    validate.choice("kind", kind, tuple(SIGMA))
    validate.choice("branch", branch, tuple(CENTERS))
    start = parameter_value(chain, params, over)
    to = validate.range_end("to", over, to, start)
    if over not in PARAM_NAMES:
        model_value(chain, over, to, "to")
    vary_range = None if vary_range is None else validate.interval("vary_range", vary_range)
    max_points = validate.max_points(max_points)
    step, step_min, step_max = validate.step_bounds(step, step_min, step_max, abs(to - start), 25)
    rtol, atol = validate.tolerances(rtol, atol)
    progress = validate.callback("progress", progress)
    criticality = validate.flag("criticality", criticality)
    if chain is not None:
        if near is None:
            raise validate.ArgumentError(
                "near",
                f"is required for model {chain.name!r} (the "
                f"asymptotic guess, Eq. 20, is the paper's "
                f"model's)",
            )
        near = validate.param_value("near", vary, near)
        if vary not in PARAM_NAMES:
            model_value(chain, vary, near, "near")
        return chain_curve(
            params,
            vary,
            over,
            to,
            near,
            branch,
            kind,
            step,
            step_min,
            step_max,
            max_points,
            rtol,
            atol,
            vary_range,
            progress,
            transition_numeric,
            _make_curve,
            model=chain,
        )
    if near is None:
        from ..approximations.harmonic import transition_asymptotic

        sol = transition_asymptotic(params, vary, getattr(params, vary))
        if not sol.converged:
            raise RuntimeError(f"no asymptotic guess for {vary}; give near")
        near = sol.value
    near = validate.param_value("near", vary, near)
    if vary_range is not None and not vary_range[0] <= near <= vary_range[1]:
        raise validate.ArgumentError(
            "near",
            f"must lie in vary_range [{validate.show(vary_range[0])}, "
            f"{validate.show(vary_range[1])}], got {validate.show(near)}",
            ("vary_range",),
        )
    for window in (0.3, 0.6, 0.9):  # widen the search until a transition shows
        found = transition_numeric(
            params.replace(**{vary: near}), vary, near, branch, window=window, rtol=rtol, atol=atol
        )
        if found is not None and found["type"] == kind:
            break
    if found is None or found["type"] != kind:
        raise RuntimeError(
            f"no {kind} of the {branch} orbit near {vary} = {near:g} at {over} = {start:g}"
        )
    sp = found["special_point"]
    mesh = shooting.Mesh(tuple(sp["mesh"]))
    problem = CurveProblem(
        params, vary, over, branch, kind, rtol, atol, mesh, criticality, vary_range
    )
    u0 = np.append(np.asarray(sp["nodes"], float), sp["value"])
    got = problem.solve_point(u0, start)
    if got is None:
        raise RuntimeError(f"the {kind} at {vary} = {sp['value']:g} could not be refined")
    u0 = got[0]
    try:
        result = continuation(
            problem,
            u0,
            start,
            to,
            step=step,
            step_min=step_min,
            step_max=step_max,
            max_points=max_points,
            tol=1e-10,
            progress=progress,
            bounds=(min(start, to), max(start, to)),
        )
    except (shooting.IntegrationError, ValueError, np.linalg.LinAlgError) as exc:
        raise RuntimeError(f"the curve could not start: {exc}") from None
    return _make_curve(problem, result)


def _make_curve(problem, result):
    vary, over = problem.vary, problem.over
    names = problem.test_names + tuple(n for n, _ in problem.tangent_tests)
    n = getattr(problem, "dimension", 2)  # N of a model of the family (chain.py)
    points = []
    raw = list(result.points)
    if problem.vary_range is not None and raw and "left the range" in result.stop_reason:
        raw = raw[:-1]  # the point outside the range of vary
    for p in raw:
        nf = (
            problem.coefficient(p.u, p.lam, p.info)
            if problem.criticality
            else {"criticality_coefficient": None, "criticality_coefficient_error": None}
        )
        points.append(
            {
                over: float(p.lam),
                vary: float(p.u[-1]),
                "z0": p.u[:n].tolist(),
                "segments": p.info.mesh.K,
                **{k: nf[k] for k in ("criticality_coefficient", "criticality_coefficient_error")},
            }
        )
    special = []
    for cr in result.crossings:
        kind = "turning point" if cr.name.startswith("turning point") else cr.name
        sp = {
            "type": kind,
            over: float(cr.point.lam),
            vary: float(cr.point.u[-1]),
            "z0": cr.point.u[:n].tolist(),
            "index": cr.index,
        }
        if kind == "turning point":
            sp["in"] = cr.name.rsplit(" ", 1)[-1]
        else:
            # a sign change of the coefficient is a change of criticality where it passes
            # through zero while decided on both sides (|c| above DECIDED times its error
            # at the two bracketing points); through a pole (M_half near a double
            # multiplier +1, where the centre-manifold reduction degenerates) or within
            # its error it is not
            nf = problem.coefficient(cr.point.u, cr.point.lam, cr.point.info)
            c, err = nf["criticality_coefficient"], nf["criticality_coefficient_error"]
            sides = [points[i] for i in (cr.index - 1, cr.index) if 0 <= i < len(points)]
            resolved = all(
                decided(p["criticality_coefficient"], p["criticality_coefficient_error"])
                for p in sides
            )
            if (
                c is None
                or abs(c) > 10 * err
                or not resolved
                or err > 0.1 * min(abs(p["criticality_coefficient"]) for p in sides)
            ):
                sp["type"] = "criticality undetermined"
            sp["criticality_coefficient_error"] = err
        special.append(sp)
    assert len(names) == len(result.points[0].tests)
    fixed = {k: v for k, v in problem.params.as_dict().items() if k not in (vary, over)}
    special = [sp for sp in special if sp["index"] < len(points) or sp["type"] == "turning point"]
    return Curve(
        vary,
        over,
        fixed,
        problem.kind,
        problem.branch,
        points,
        special,
        result.stop_reason,
        problem,
        raw,
    )

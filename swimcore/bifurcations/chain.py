"""Continuation and bifurcations of the periodic orbits of any model of the family in N
dimensions: branches.continue_branch and transition_numeric, given a
model other than the paper's, or a parameter of the model's own to vary (the paper's too:
a tail's length, a stiffness ratio), come here.

The problem for the driver (numerics/continuation.py) is nshooting's: u = the states at the
K shooting nodes (K = 1: single shooting), the conditions G(u, lam) = 0 those of the
symmetric half period where the model has the symmetry (nlink.py), of the full period
otherwise.  The test functions are those of branches.ShootingProblem for N multipliers,
each a product over them of (mu - sigma) / (1 + |mu|), from the multipliers' phases and
log moduli (finite however unstable the orbit), zero exactly where a multiplier is sigma:

- symmetric, with mu_i those of the half-period map M_h (M = M_h^2, dS = -I): fold,
  sigma = -1 (G_u = M_h + I singular); pitchfork, sigma = +1 (G_u regular: the
  symmetry-breaking multiplier +1 of M = M_h^2, the S-reflected map -M_h through -1);
  period doubling, a multiplier mu_i^2 of M through -1 (mu_i -> +-i);
- periodic: fold, sigma = +1 of M; period doubling, sigma = -1;
- Neimark-Sacker: the bialternate product prod_{i<j} (mu_i mu_j - 1) of M (for N = 2,
  det M - 1, the paper's test), zero where a pair has mu_i mu_j = 1: a complex pair on
  the unit circle or a neutral real saddle; a located zero is named neimark_sacker only
  where the pair is complex.

The problem, its test functions and the drivers that pose it (branches, transitions,
curves, and where a path leaves the symmetry) are one construction, which reads best whole.
"""

import math

import numpy as np

from ..common import validate
from ..dynamics import nlink, nshooting
from ..dynamics.shooting import IntegrationError
from ..model.model import parse_parameter
from ..model.params import PARAM_INDEX
from ..model.spec import SAME_TILT
from ..numerics.continuation import continuation, solve_at
from ..numerics.differences import FIRST_STEP, derivative

#: how close to the unit circle a located pair must be to be named Neimark-Sacker
PAIR_TOLERANCE = 1e-4


def _shift(phase, logs, sigma):
    """prod_i (mu_i - sigma) / (1 + |mu_i|), mu_i = e^(logs_i) phase_i, without forming
    mu_i (its real part: the product is real for a real matrix)."""
    small = logs <= 0
    r = np.exp(np.where(small, logs, -logs))  # |mu| or 1 / |mu|, at most 1
    f = np.where(small, (r * phase - sigma) / (1 + r), (phase - sigma * r) / (1 + r))
    return float(np.real(np.prod(f)))


def _bialternate(phase, logs):
    """prod_{i<j} (mu_i mu_j - 1) / (1 + |mu_i mu_j|)."""
    n = len(logs)
    i, j = np.triu_indices(n, 1)
    return _shift(phase[i] * phase[j], logs[i] + logs[j], 1.0)


def test_functions(kind, seg):
    """The problem's test functions (module docstring) from the segments' multipliers."""
    phase, logs = seg.floquet()
    if kind == "symmetric":
        full_phase, full_logs = phase * phase, 2 * logs
        return np.array(
            [
                _shift(phase, logs, -1.0),
                _shift(phase, logs, 1.0),
                _shift(full_phase, full_logs, -1.0),
                _bialternate(full_phase, full_logs),
            ]
        )
    return np.array(
        [_shift(phase, logs, 1.0), _shift(phase, logs, -1.0), _bialternate(phase, logs)]
    )


class ChainProblem:
    """Periodic orbits of ``model`` as zeros of G(u, lam), u the states at the nodes of
    ``mesh`` (nshooting), re-placed as the orbit's growth changes along the branch; lam
    one of beta, gamma, omega, or one of the model's own parameters
    (Model.model_parameter_names): then G at lam is that of the model with that parameter
    at lam (Model.with_values: the parametric package, nothing derived per value) and
    dG/dlam the flow's model sensitivity dF_k/dq (nshooting.evaluate), exact as dF_k/dp
    is for the field's."""

    def __init__(self, model, params, vary, kind, branch, center, integ, mesh, turn=0.0):
        self.model, self.params, self.vary, self.kind = model, params, vary, kind
        self.branch, self.center, self.integ, self.mesh = branch, center, integ, mesh
        self.turn, self.lam0 = turn, value(model, params, vary)
        self.dimension = model.n_links
        self.q_index = None if vary in PARAM_INDEX else model.model_parameter_names.index(vary)
        self._last = (None, model)  # (lam, the model at lam): the last asked
        self.test_names = (
            ("fold", "pitchfork", "period_doubling", "neimark_sacker")
            if kind == "symmetric"
            else ("fold", "period_doubling", "neimark_sacker")
        )

    def at(self, lam):
        """The field's parameters at lam."""
        return (
            self.params
            if self.q_index is not None
            else moved(self.model, self.params, self.vary, lam)[1]
        )

    def model_at(self, lam):
        """The model at lam: ``model`` for a field parameter, else moved to lam."""
        if self.q_index is not None and self._last[0] != lam:
            self._last = (lam, moved(self.model, self.params, self.vary, lam)[0])
        return self._last[1]

    def center_at(self, lam):
        """The symmetry's theta_c at lam: it turns with the tilt of the only magnetised
        link where that is varied (``path_symmetry``'s turn), else stays."""
        return self.center + self.turn * (lam - self.lam0)

    def residual(self, u, lam):
        q = self.q_index is not None
        seg = nshooting.evaluate(
            self.model_at(lam),
            self.at(lam),
            u,
            self.kind,
            self.mesh,
            self.integ,
            model_sensitivities=q,
        )
        dlam = column(seg, self.model, self.vary).copy()
        # r_{K-1} = F_{K-1}(z_{K-1}) - S z_0 and S theta = 2 theta_c - theta
        dlam[-self.dimension] -= 2.0 * self.turn
        return (
            nshooting.residual(seg, u, self.kind, self.center_at(lam)),
            nshooting.jacobian(seg, self.kind),
            dlam,
            seg,
        )

    def noise_floor(self, u, seg):
        return nshooting.noise_floor(seg, self.integ)

    def remesh(self, u, lam, seg):
        if not nshooting.growth_mismatch(seg):
            return None
        try:
            self.mesh, nodes = nshooting.mesh_for_growth(
                self.model_at(lam), self.at(lam), u, self.kind, seg.mesh, self.integ
            )
        except IntegrationError:
            return None
        return nodes.ravel()

    def test_functions(self, u, lam, seg):
        return test_functions(self.kind, seg)

    def orbit(self, u, lam, seg):
        return nshooting.orbit(
            self.model_at(lam),
            self.at(lam),
            self.branch,
            self.kind,
            self.center_at(lam),
            u,
            seg.mesh,
            self.integ,
        )

    def classify(self, result, crossing):
        """The type of a located test-function zero (None: no bifurcation), as
        branches._classify: a fold once, by the turning point; a multiplier +1 of a periodic
        branch without a turn, a branch point; the bialternate zero of a real pair, none."""
        pts = result.points
        name = crossing.name
        if name == "neimark_sacker":
            phase, logs = crossing.point.info.floquet(self.kind == "symmetric")
            pair = np.abs(phase.imag) > 1e-12
            return "neimark_sacker" if np.any(pair & (np.abs(logs) < PAIR_TOLERANCE)) else None
        turned = pts[crossing.index - 1].tangent[-1] * pts[crossing.index].tangent[-1] < 0
        if name == "turning_point":
            return "fold"
        if name == "fold":
            return None if turned else ("branch_point" if self.kind == "periodic" else "fold")
        return name


def column(seg, model, name):
    """dr/d(name) of the shooting conditions (K N): the segments' dF_k/dp of a field
    parameter, or their dF_k/dq of one of ``model``'s own (evaluated with them)."""
    return (
        seg.sensitivities[:, :, PARAM_INDEX[name]]
        if name in PARAM_INDEX
        else seg.model_sensitivities[:, :, model.model_parameter_names.index(name)]
    ).ravel()


def _integ(rtol, atol, max_steps=200_000):
    return {"tol": None, "max_iter": 30, "rtol": rtol, "atol": atol, "max_steps": max_steps}


def _start(model, params, branch, kind, start, integ):
    """(nodes, mesh, center) of the branch's orbit at params: nshooting.find_orbit, or
    Newton from ``start`` (z0, N values) on one segment."""
    center = float(nlink.static_equilibrium(model, params.gamma, branch)[0])
    if start is None:
        o = nshooting.find_orbit(
            params, branch, method=kind, rtol=integ["rtol"], atol=integ["atol"], model=model
        )
        if not o.converged:
            raise RuntimeError(f"no starting orbit: {o.message}")
        return o.shooting.nodes, o.shooting.mesh, center
    start = validate.point("start", start, model.n_links)
    try:
        nodes, _, _, ok, message = nshooting.newton(
            model, params, start, kind, center, nshooting.SINGLE, integ
        )
    except IntegrationError as exc:
        ok, message = False, str(exc)
    if not ok:
        raise RuntimeError(f"no orbit from the given start: {message}")
    return nodes.reshape(1, -1), nshooting.SINGLE, center


def value(model, params, vary):
    """The value of ``vary``: a field parameter's in ``params``, or ``model``'s own."""
    return getattr(params, vary) if vary in PARAM_INDEX else model.value(vary)


def orbit_value(orbit, vary):
    """The value of ``vary`` at an orbit (its model's own, for a model parameter)."""
    return value(getattr(orbit, "model", None), orbit.params, vary)


def moved(model, params, vary, lam):
    """(model, params) with ``vary`` at lam: the field's parameters replaced, or the model
    at changed values (a parametric model, Model.with_values)."""
    if vary in PARAM_INDEX:
        return model, params.replace(**{vary: float(lam)})
    return model.with_values({vary: float(lam)}), params


def model_value(model, vary, lam, name):
    """``lam`` as a value of the model parameter ``vary`` of ``model``: the model there
    valid as a model file is (a positive length, stiffness or drag ratio, not every
    magnetisation 0); a one-line error naming the argument ``name`` otherwise."""
    try:
        model.with_values({vary: lam})
    except ValueError as exc:
        raise validate.ArgumentError(
            name, f"puts {vary} = {validate.show(lam)} outside the model's domain ({exc})"
        ) from None
    return lam


def path_symmetry(model, vary):
    """(kind, turn, reason) for a path of ``model``'s orbits in ``vary``.  The half-period
    symmetry (ModelSpec.symmetry_angle: every magnetised link at one tilt modulo pi, no
    ellipticity) holds along the whole path, or only at isolated values of it: kind
    "symmetric" in the first case, "periodic" in the second, with ``reason`` saying why
    (None where the model has no symmetry to leave).  ``turn`` is d theta_c / d vary: -1
    where the tilt of the only magnetised link is varied (the chain turns with it, the
    paper's orbit turned by -alpha), else 0."""
    spec = model.spec
    if not spec.has_symmetry:
        return "periodic", 0.0, None
    if vary in PARAM_INDEX:
        return "symmetric", 0.0, None
    key, index = parse_parameter(vary, model.n_links)
    magnetised = [i for i, m in enumerate(spec.magnetization) if m != 0.0]
    if key == "ellipticity":
        return "periodic", 0.0, "an elliptic field (ellipticity != 0) has no half-period symmetry"
    if key == "magnetization_angle" and index in magnetised:
        if magnetised == [index]:
            return "symmetric", -1.0, None
        return (
            "periodic",
            0.0,
            f"{vary} away from the other magnetised links' tilt (modulo pi) breaks "
            f"the half-period symmetry",
        )
    if key == "magnetization" and index not in magnetised:
        off = math.remainder(spec.magnetization_angle[index] - spec.symmetry_angle, math.pi)
        if abs(off) > SAME_TILT:
            return (
                "periodic",
                0.0,
                f"{vary} != 0 magnetises link {index} at a tilt other than the other "
                f"magnetised links' (modulo pi): no half-period symmetry",
            )
    return "symmetric", 0.0, None


def _periodic_start(model, params, branch, start, integ):
    """(nodes, mesh, center) of the branch's symmetric orbit at params (``_start``) shot on
    the full period: where a path leaves the symmetric set it goes on from that orbit."""
    nodes, _, center = _start(model, params, branch, "symmetric", start, integ)
    try:
        full_mesh, full = nshooting.mesh_for_growth(
            model, params, nodes[:1], "periodic", nshooting.SINGLE, integ
        )
        full, _, _, ok, message = nshooting.newton(
            model, params, full, "periodic", center, full_mesh, integ
        )
    except IntegrationError as exc:
        ok, message = False, str(exc)
    if not ok:
        raise RuntimeError(f"the symmetric orbit could not be shot on the full period: {message}")
    return full, full_mesh, center


def continue_branch(
    params,
    vary,
    to,
    branch,
    kind,
    start,
    step,
    step_min,
    step_max,
    max_points,
    rtol,
    atol,
    progress,
    label,
    make_branch,
    *,
    model,
):
    """branches.continue_branch for ``model`` (a Model other than the paper's, or any in
    a model parameter ``vary``; arguments validated there; ``make_branch``:
    branches._make_branch, given by it as this module is below it): ``kind`` "symmetric"
    is full-period shooting where the symmetry does not hold along the path
    (``path_symmetry``; family.find_orbit's convention: the branch's kind says which).  A
    path that leaves the symmetric set at its start goes on from the symmetric orbit there,
    shot on the full period, and its ``formulation_switch`` says so."""
    path_kind, turn, reason = path_symmetry(model, vary)
    switch = None
    if kind == "symmetric" and path_kind == "periodic":
        kind = "periodic"
        if reason is not None:
            switch = {"from": "symmetric", "to": "periodic", "at": None, "reason": reason}
    integ = _integ(rtol, atol)
    lam0 = value(model, params, vary)
    problem = ChainProblem(
        model, params, vary, kind, branch, None, integ, None, turn if kind == "symmetric" else 0.0
    )
    at_start = problem.model_at(lam0)
    if switch is None:
        nodes, problem.mesh, problem.center = _start(at_start, params, branch, kind, start, integ)
    else:
        nodes, problem.mesh, problem.center = _periodic_start(
            at_start, params, branch, start, integ
        )
    result = continuation(
        problem,
        nodes.ravel(),
        lam0,
        to,
        step=step,
        step_min=step_min,
        step_max=step_max,
        max_points=max_points,
        tol=1e-10,
        progress=progress,
        bounds=(min(lam0, to), max(lam0, to)),
    )
    made = make_branch(problem, result, label or branch)
    if switch is not None:
        switch["at"] = float(lam0)
        made.formulation_switch = switch
    return made


def crossing(model, params, special_point, kind, tolerance, branch):
    """What crosses the unit circle at a located bifurcation (branches.crossing for N
    multipliers): the multipliers of M (and, symmetric, of M_half) there, the one nearest
    the unit circle named where within ``tolerance`` of it (crossing.CROSSING_TOLERANCE);
    at a pitchfork of the symmetric orbit of ``branch`` its criticality, the normal-form
    coefficient of the half-period map (normal_form.chain_pitchfork_coefficient)."""
    from .normal_form import chain_pitchfork_coefficient

    n = model.n_links
    mesh = nshooting.Mesh(tuple(special_point["mesh"]))
    nodes = np.asarray(special_point["nodes"], float).reshape(mesh.K, n)
    seg = nshooting.evaluate(model, params, nodes, kind, mesh, _integ(1e-11, 1e-13), False)
    phase, logs = seg.floquet(kind == "symmetric")
    k = int(np.argmin(np.abs(logs)))
    name = None
    if abs(logs[k]) <= tolerance:
        name = (
            "complex pair"
            if abs(phase[k].imag) > tolerance
            else "+1"
            if phase[k].real > 0
            else "-1"
        )

    def listed(vals):
        return [[float(m.real), float(m.imag)] if np.isfinite(m) else None for m in vals]

    out = {"multipliers": listed(nshooting.multipliers(phase, logs)), "multiplier": name}
    if special_point["type"] == "pitchfork" and kind == "symmetric":
        center = float(nlink.static_equilibrium(model, params.gamma, branch)[0])
        out.update(chain_pitchfork_coefficient(model, params, special_point, center))
    else:
        out.update(
            {
                "criticality_coefficient": None,
                "criticality_coefficient_error": None,
                "normal_form_criticality": (
                    "none (a fold)"
                    if special_point["type"] == "fold"
                    else f"not computed (model of {n} links)"
                ),
            }
        )
    out["log_multipliers"] = logs.tolist()
    if kind == "symmetric":
        out["half_multipliers"] = listed(nshooting.multipliers(*seg.floquet()))
    return out


def model_info(model):
    """{name, model_hash, n_links} of a model of the family (a Branch's or a Curve's
    ``model``); None for None (the paper's path)."""
    return (
        None
        if model is None
        else {"name": model.name, "model_hash": model.content_hash, "n_links": model.n_links}
    )


def as_chain(model, vary=None):
    """The Model of ``model`` where it is one other than the paper's, or where ``vary``
    is none of the field's beta, gamma, omega (a model parameter: the paper's model
    varied runs in N dimensions too, Model.with_values), else None (the paper's path)."""
    field = vary is None or vary in tuple(PARAM_INDEX)  # any vary: validated after
    if model is None and field:
        return None
    model = nlink.as_model(model)
    return None if model.is_paper and field else model


#: which multiplier each curve follows: (the test function's sigma, of M_half or of M)
CURVE_SIGMA = {
    ("symmetric", "pitchfork"): 1.0,
    ("symmetric", "fold"): -1.0,
    ("periodic", "fold"): 1.0,
}


class ChainCurveProblem:
    """u = (nodes, vary), lam = over: the orbit of ``model`` at a fold or pitchfork
    (curves.CurveProblem in N dimensions): the shooting conditions and
    psi = prod_i (mu_i - sigma) / (1 + |mu_i|) = 0 (the test function of ChainProblem),
    its derivatives extrapolated central differences (numerics.differences: psi varies on
    the scale of gamma as gamma -> 0), a node's only through its own segment."""

    def __init__(
        self,
        model,
        params,
        vary,
        over,
        branch,
        kind,
        shooting,
        center,
        integ,
        mesh,
        vary_range,
        turns=(0.0, 0.0),
    ):
        self.model, self.params, self.vary, self.over = model, params, vary, over
        self.branch, self.kind, self.shooting, self.center = branch, kind, shooting, center
        # theta_c turns with the tilt of the only magnetised link (path_symmetry)
        self.turns = turns
        self.origin = (value(model, params, vary), value(model, params, over))
        self.sigma = CURVE_SIGMA[shooting, kind]
        self.integ, self.mesh, self.vary_range = integ, mesh, vary_range
        self.dimension, self.criticality, self.test_names = model.n_links, False, ()
        self.tangent_tests = ((f"turning point in {over}", -1), (f"turning point in {vary}", -2))

    def at(self, v, lam):
        """(model, params) with ``vary`` at v and ``over`` at lam (either a field
        parameter or one of the model's own: moved)."""
        return moved(*moved(self.model, self.params, self.vary, v), self.over, lam)

    def _psi(self, jacobians, log_dets):
        seg = nshooting.ChainSegments(
            self.mesh, np.zeros((len(log_dets), self.dimension)), jacobians, log_dets, 0
        )
        return _shift(*seg.floquet(), self.sigma)

    def residual(self, u, lam):
        v, n = float(u[-1]), len(u) - 1
        model, p = self.at(v, lam)
        nodes = np.asarray(u[:-1], float).reshape(self.mesh.K, self.dimension)
        own = not {self.vary, self.over} <= set(PARAM_INDEX)
        seg = nshooting.evaluate(
            model, p, nodes, self.shooting, self.mesh, self.integ, model_sensitivities=own
        )
        psi = self._psi(seg.jacobians, seg.log_dets)
        J = np.zeros((n + 1, n + 1))
        J[:n, :n] = nshooting.jacobian(seg, self.shooting)
        J[:n, n] = column(seg, model, self.vary)
        Jl = np.append(column(seg, model, self.over), 0.0)
        flow, t = model.package.flow, nshooting.node_times(p, self.shooting, self.mesh)
        for k in range(self.mesh.K):
            for j in range(self.dimension):

                def psi_at(x, k=k, j=j):
                    z = nodes[k].copy()
                    z[j] = x
                    y, _ = nlink._integrate(
                        model,
                        p,
                        z,
                        t[k + 1],
                        flow.MONODROMY,
                        self.integ["rtol"],
                        self.integ["atol"],
                        self.integ["max_steps"],
                        t0=float(t[k]),
                    )
                    jacs, dets = seg.jacobians.copy(), seg.log_dets.copy()
                    jacs[k] = y[flow.I_PHI : flow.I_LOGDET].reshape(self.dimension, self.dimension)
                    dets[k] = y[flow.I_LOGDET]
                    return self._psi(jacs, dets)

                J[n, k * self.dimension + j] = derivative(
                    psi_at, nodes[k, j], FIRST_STEP * max(1.0, abs(nodes[k, j]))
                )
        for which, value in ((self.vary, v), (self.over, lam)):

            def psi_of(x, which=which):
                s2 = nshooting.evaluate(
                    *moved(model, p, which, x), nodes, self.shooting, self.mesh, self.integ, False
                )
                return self._psi(s2.jacobians, s2.log_dets)

            d = derivative(psi_of, value, FIRST_STEP * (abs(value) or 1.0))
            if which == self.vary:
                J[n, n] = d
            else:
                Jl[n] = d
        # r_{K-1} = F_{K-1}(z_{K-1}) - S z_0 and S theta = 2 theta_c - theta
        J[n - self.dimension, n] -= 2.0 * self.turns[0]
        Jl[n - self.dimension] -= 2.0 * self.turns[1]
        center = (
            self.center
            + self.turns[0] * (v - self.origin[0])
            + self.turns[1] * (lam - self.origin[1])
        )
        r = nshooting.residual(seg, nodes, self.shooting, center)
        return np.append(r, psi), J, Jl, seg

    def noise_floor(self, u, seg):
        return 10 * nshooting.noise_floor(seg, self.integ)

    def stop(self, u, lam, seg):
        return left_range(self.vary, self.vary_range, u[-1])

    def remesh(self, u, lam, seg):
        if not nshooting.growth_mismatch(seg):
            return None
        try:
            self.mesh, nodes = nshooting.mesh_for_growth(
                *self.at(u[-1], lam), u[:-1], self.shooting, seg.mesh, self.integ
            )
        except IntegrationError:
            return None
        return np.append(nodes.ravel(), u[-1])

    def solve_point(self, u, lam, tol=1e-10, max_iter=20):
        """Newton on the extended system at fixed ``over`` = lam; (u, seg) or None."""
        got = solve_at(self, u, lam, tol, max_iter, (IntegrationError,))
        return None if got is None else (got[0], got[1][3])


def left_range(vary, vary_range, value):
    """Why a two-parameter curve stops: ``vary`` (the curve's other parameter) at ``value``
    has left ``vary_range`` (lo, hi; None: unbounded), else None (the problems' stop)."""
    lo, hi = vary_range if vary_range is not None else (-np.inf, np.inf)
    if not lo <= value <= hi:
        return f"left the range of {vary} [{lo:g}, {hi:g}] at {vary} = {value:.10g}"
    return None


def transition_curve(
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
    make_curve,
    *,
    model,
):
    """curves.transition_curve for ``model`` (arguments validated there; ``near``
    required: the asymptotic guess, Eq. 20, is the paper's model's; ``transition_numeric``
    and ``make_curve``: branches' and curves._make_curve, given by curves as this module is
    below both).  ``vary`` and ``over`` may be model parameters (ChainCurveProblem.at).
    The criticality along the curve is not computed.  The curve is shot on the half
    period where the symmetry holds along both parameters (``path_symmetry``), else on
    the full period (a fold of the full period's multiplier +1; its
    ``formulation_switch`` says why where the start has the symmetry)."""
    paths = [path_symmetry(model, name) for name in (vary, over)]
    shooting = "symmetric" if all(k == "symmetric" for k, _, _ in paths) else "periodic"
    reason = next((why for _, _, why in paths if why is not None), None)
    if (shooting, kind) not in CURVE_SIGMA:
        raise validate.ArgumentError(
            "kind",
            "'pitchfork' needs the half-period symmetry along the curve, "
            + (
                f"which model {model.name!r} lacks"
                if reason is None
                else f"which the curve leaves ({reason})"
            )
            + ": use 'fold'",
        )
    start = value(model, params, over)
    near_model, near_params = moved(model, params, vary, near)
    for window in (0.3, 0.6, 0.9):  # widen the search until a transition shows
        found = transition_numeric(
            near_params, vary, near, branch, window=window, rtol=rtol, atol=atol, model=near_model
        )
        if found is not None and found["type"] == kind:
            break
    if found is None or found["type"] != kind:
        raise RuntimeError(
            f"no {kind} of the {branch} orbit of model {model.name!r} near "
            f"{vary} = {near:g} at {over} = {start:g}"
        )
    sp = found["special_point"]
    integ = _integ(rtol, atol)
    center = float(nlink.static_equilibrium(model, params.gamma, branch)[0])
    nodes, mesh = np.asarray(sp["nodes"], float), nshooting.Mesh(tuple(sp["mesh"]))
    if found["branch"].kind != shooting:  # found on the half period: shot on the full
        nodes = nodes.reshape(mesh.K, model.n_links)[:1]
        mesh, nodes = nshooting.mesh_for_growth(
            near_model, near_params, nodes, shooting, nshooting.SINGLE, integ
        )
    problem = ChainCurveProblem(
        model,
        params,
        vary,
        over,
        branch,
        kind,
        shooting,
        center,
        integ,
        mesh,
        vary_range,
        tuple(turn if shooting == "symmetric" else 0.0 for _, turn, _ in paths),
    )
    got = problem.solve_point(np.append(np.ravel(nodes), sp["value"]), start)
    if got is None:
        raise RuntimeError(f"the {kind} at {vary} = {sp['value']:g} could not be refined")
    try:
        result = continuation(
            problem,
            got[0],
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
    except (IntegrationError, ValueError, np.linalg.LinAlgError) as exc:
        raise RuntimeError(f"the curve could not start: {exc}") from None
    curve = make_curve(problem, result)
    curve.model = model_info(model)
    if shooting == "periodic" and reason is not None:
        curve.formulation_switch = {
            "from": "symmetric",
            "to": "periodic",
            "at": float(start),
            "reason": reason,
        }
    return curve

"""Periodic orbits of any model of the family in N dimensions: the stroboscopic
map with its N x N monodromy from the model package's compiled flow (derive/core/flow.py),
Newton's single shooting, N log Floquet multipliers, V and X.

The paper's model keeps its own path (orbits.py, integrate.py, shooting/); family.py's
find_orbit, flow_map and stroboscopic_map (swimcore's) send any other model here.  A model
with the half-period symmetry (ModelSpec.symmetry_angle: every magnetised link at one tilt
modulo pi, no ellipticity) has symmetric orbits z(t + T/2) = S z(t),
S(theta, phi_1..phi_{N-1}) = (2 theta_c - theta, -phi_1, ..., -phi_{N-1}) (the paper's
symmetry of docs/design.md, 'Symmetry', for N links; theta_c turned by the tilt), and is
shot on the half period; any other on the full period F(z) = z.  Without a guess Newton
starts from the branch's static equilibrium (beta = 0: forward, the chain's net
magnetisation along +x; backward, along -x), and where that fails follows the orbit from
small beta, as orbits.find_orbit does; on the full period the orbit is always followed
from the equilibrium (the branch's definition: Newton there at the full beta may find
another orbit).  Single shooting only: an orbit whose monodromy overflows over one (half)
period is reported as not converged (multiple shooting is the paper's path alone).

The map, its Newton and the orbit it returns are one computation, which reads best whole.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from ..common import validate
from ..model import Model
from ..model.model import ModelLike
from ..model.params import as_params
from .orbits import MAX_RESIDUAL, STABILITY_MARGIN, Orbit, finite_or_none, wrap_angle
from .shooting import IntegrationError

TWO_PI = 2 * math.pi
#: the flow's status codes (derive/core/flow.py), as integrate.STATUS_MESSAGES
_STATUS = {
    1: "integration stopped: maximum number of steps reached",
    2: "integration stopped: step size underflow",
    3: "integration stopped: the solution is not finite",
}


def as_model(model: ModelLike | None, name: str = "model") -> Model:
    """A Model from a Model, a ModelSpec, a model file's path or None (the paper's)."""
    if isinstance(model, Model):
        return model
    try:
        return Model(model)
    except (TypeError, ValueError) as exc:
        raise validate.ArgumentError(name, f"is not a model: {exc}") from None


def _flow(model):
    return model.package.flow


def _initial(flow, z0, level):
    """The augmented state of ``level`` at z0: Phi = I, the rest 0."""
    y0 = np.zeros(flow.N_LEVEL[level])
    y0[: flow.N] = z0
    if level not in (flow.STATE, flow.REDUCED):
        y0[flow.I_PHI : flow.I_LOGDET : flow.N + 1] = 1.0
    return y0


def _velocity(model, t, z, beta, gamma, omega):
    """(zdot, d zdot / dz) at z, by the flow's compiled derivative (the specialisation the
    integration uses: nothing more to compile)."""
    flow = _flow(model)
    out = np.empty((1, flow.N_LEVEL[flow.MONODROMY]))
    flow.derivative(
        float(t),
        _initial(flow, z, flow.MONODROMY),
        float(beta),
        float(gamma),
        float(omega),
        out,
        0,
        flow.MONODROMY,
        model.q,
    )
    n = flow.N
    return out[0, :n].copy(), out[0, flow.I_PHI : flow.I_LOGDET].reshape(n, n).copy()


def _integrate(model, params, z0, t1, level, rtol, atol, max_steps, t0=0.0):
    """The model's augmented state of ``level`` at t1 from z0 at t0 (Phi(t0) = I, the
    quadratures 0 at t0; t0 > 0: a segment of multiple shooting, nshooting.py)."""
    flow = _flow(model)
    y0 = _initial(flow, z0, level)
    n_err = flow.N_LEVEL[level] if level in (flow.STATE, flow.REDUCED) else flow.N_ERR_MONODROMY
    y, status, _, _, nfev = flow.integrate_level(
        y0,
        t0,
        float(t1),
        *params.as_tuple(),
        level,
        n_err,
        float(rtol),
        float(atol),
        int(max_steps),
        model.q,
    )
    if status != 0:
        raise IntegrationError(
            f"{_STATUS[int(status)]} (t1 = {t1:g}, z0 = "
            f"{[float(v) for v in z0]}, {params}, model {model.name!r})"
        )
    return y, int(nfev)


def sampled_run(model, params, z0, ts, rtol, atol, max_steps):
    """z (len(ts) x N) and the head's centre (x, y) at the times ts (ts[0] = 0), integrated
    from z0, x = y = 0 interval by interval by the compiled flow (simulate's path for a model
    of the family); ``max_steps`` bounds the steps of the whole run.  Returns (z, xy,
    success, message); after a failure the samples are NaN."""
    flow = _flow(model)
    z = np.full((len(ts), flow.N), np.nan)
    xy = np.full((len(ts), 2), np.nan)
    z[0], xy[0] = z0, 0.0
    steps_left = int(max_steps)
    for k in range(1, len(ts)):
        y, status, accepted, rejected, _ = flow.integrate_level(
            _initial(flow, z[k - 1], flow.STATE),
            float(ts[k - 1]),
            float(ts[k]),
            *params.as_tuple(),
            flow.STATE,
            flow.N,
            float(rtol),
            float(atol),
            steps_left,
            model.q,
        )
        if status != 0:
            return z, xy, False, f"{_STATUS[int(status)]} at t = {ts[k - 1]:g}"
        steps_left -= accepted + rejected
        z[k] = y[: flow.N]
        xy[k] = xy[k - 1] + y[flow.N : flow.N + 2]
    return z, xy, True, "success"


@dataclass
class ChainMap:
    """z(t1) from z0 at t = 0 with the monodromy dz/dz0 (N x N) and log det of it
    (Liouville); with ``sensitivities``, dz/dp (p = (beta, gamma, omega), t1 fixed),
    x(t1) - x(0), dx/dz0 and dx/dp; with ``model_sensitivities`` also dz/dq (N x P) and
    dx/dq (P) at fixed t1, q the model parameters (Model.model_parameter_names)."""

    z: np.ndarray
    monodromy: np.ndarray
    log_det: float
    nfev: int
    x: float = math.nan
    sensitivity: np.ndarray | None = None
    dx_dz: np.ndarray | None = None
    dx_dp: np.ndarray | None = None
    z_mean: np.ndarray | None = None
    dz_dq: np.ndarray | None = None
    dx_dq: np.ndarray | None = None


def flow_map(
    params,
    z0,
    t1,
    rtol=1e-11,
    atol=1e-13,
    max_steps=200_000,
    *,
    model,
    sensitivities=True,
    model_sensitivities=False,
):
    """The flow of ``model`` from t = 0 to t1 with its monodromy (and, with
    ``sensitivities``, everything else the flow integrates but, unless
    ``model_sensitivities``, dz/dq and dx/dq); raises IntegrationError.  The arguments of
    orbits.flow_map."""
    model, params = as_model(model), as_params(params)
    n = model.n_links
    z0 = validate.point("z0", z0, n)
    t1 = validate.positive("t1", t1)
    rtol, atol = validate.tolerances(rtol, atol)
    max_steps = validate.integer("max_steps", max_steps, 1, validate.MAX_STEPS)
    flow = _flow(model)
    level = flow.MODEL if model_sensitivities else flow.FULL if sensitivities else flow.MONODROMY
    y, nfev = _integrate(model, params, z0, t1, level, rtol, atol, max_steps)
    m = ChainMap(
        y[:n].copy(),
        y[flow.I_PHI : flow.I_LOGDET].reshape(n, n).copy(),
        float(y[flow.I_LOGDET]),
        nfev,
    )
    if sensitivities or model_sensitivities:
        m.x = float(y[flow.I_X])
        m.z_mean = y[flow.I_MEAN : flow.I_MEAN + n] / t1
        m.sensitivity = y[flow.I_S : flow.I_DXDZ].reshape(n, 3).copy()
        m.dx_dz = y[flow.I_DXDZ : flow.I_DXDP].copy()
        m.dx_dp = y[flow.I_DXDP : flow.N_VAR].copy()
    if model_sensitivities:
        m.dz_dq = y[flow.I_SQ : flow.I_DXDQ].reshape(n, flow.P).copy()
        m.dx_dq = y[flow.I_DXDQ : flow.N_MODEL].copy()
    return m


def stroboscopic_map(params, z0, *, model, **tol):
    """F(z0) = z(T) of ``model``, the monodromy dF/dz (N x N) and dF/d(beta, gamma, omega)
    (T = 2 pi / omega moves with omega: f(T) dT/domega added, as orbits.period_map)."""
    model, params = as_model(model), as_params(params)
    m = flow_map(params, z0, params.period, model=model, **tol)
    f, _ = _velocity(model, params.period, m.z, *params.as_tuple())
    sens = m.sensitivity.copy()
    sens[:, 2] += f * (-params.period / params.omega)
    return m.z, m.monodromy, sens


def static_equilibrium(model, gamma, branch):
    """z of the branch's static equilibrium at beta = 0: forward, the chain's net
    magnetisation along +x; backward, along -x.  The straight chain turned so that
    sum_i M_i e^(i alpha_i) points that way, then Newton on zdot = 0 (a tilted or
    mixed magnetisation bends the chain); the straight chain where gamma = 0 (every
    orientation is at rest) or Newton does not converge."""
    s = model.spec
    net = sum(
        m * complex(math.cos(a), math.sin(a))
        for m, a in zip(s.magnetization, s.magnetization_angle)
    )
    theta = -math.atan2(net.imag, net.real) + (math.pi if branch == "backward" else 0.0)
    z = np.zeros(model.n_links)
    z[0] = wrap_angle(theta, math.pi / 2)
    if gamma == 0.0 or net == 0:
        return z
    start = z.copy()
    for _ in range(50):
        f, J = _velocity(model, 0.0, z, 0.0, gamma, 1.0)
        if np.max(np.abs(f)) < 1e-14:
            return z
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(J))):
            break  # an extreme model's velocities overflow: no Newton step to take
        try:
            z = z - np.linalg.lstsq(J, f, rcond=None)[0]
        except np.linalg.LinAlgError:
            break
    return start


def _reflect(z, center):
    """S z: theta -> 2 theta_c - theta, every phi_j -> -phi_j."""
    out = -np.asarray(z, dtype=float)
    out[0] += 2 * center
    return out


@dataclass
class _Newton:
    z: np.ndarray
    residual: float
    iterations: int
    converged: bool
    message: str
    jacobian: np.ndarray  # of the shooting conditions
    r: np.ndarray
    noise_floor: float


def _conditions(model, params, z, method, center, integ):
    """(r, dr/dz, monodromy, log det, noise floor) of the shooting conditions at z:
    symmetric r = z(T/2) - S z, periodic r = z(T) - z."""
    frac = 0.5 if method == "symmetric" else 1.0
    m = flow_map(
        params,
        z,
        frac * params.period,
        integ["rtol"],
        integ["atol"],
        integ["max_steps"],
        model=model,
        sensitivities=False,
    )
    if method == "symmetric":
        r, J = m.z - _reflect(z, center), m.monodromy + np.eye(len(z))
    else:
        r, J = m.z - z, m.monodromy - np.eye(len(z))
    growth = max(1.0, float(np.linalg.norm(m.monodromy, 2)))
    noise = (integ["rtol"] * float(np.max(np.abs(m.z))) + integ["atol"]) * growth
    return r, J, noise


def _newton(model, params, z, method, center, integ):
    """Damped Newton on the shooting conditions from z (the step halved, at most 10
    times, until the residual decreases)."""
    tol = integ["tol"]
    z = np.asarray(z, dtype=float).copy()
    r, J, noise = _conditions(model, params, z, method, center, integ)
    norm = float(np.max(np.abs(r)))
    for it in range(integ["max_iter"] + 1):
        bound = max(1e-10, noise) if tol is None else tol
        if norm <= bound:
            return _Newton(z, norm, it, True, "converged", J, r, noise)
        if it == integ["max_iter"] or not math.isfinite(norm):
            break
        try:
            step = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return _Newton(z, norm, it, False, "the shooting Jacobian is singular", J, r, noise)
        lam = 1.0
        for _ in range(11):
            trial = z + lam * step
            tr, tJ, tnoise = _conditions(model, params, trial, method, center, integ)
            tnorm = float(np.max(np.abs(tr)))
            if tnorm < norm:
                break
            lam /= 2
        else:
            return _Newton(
                z, norm, it, False, f"Newton stalled at residual {norm:.2e}", J, r, noise
            )
        z, r, J, noise, norm = trial, tr, tJ, tnoise, tnorm
    return _Newton(
        z,
        norm,
        integ["max_iter"],
        False,
        f"no convergence in {integ['max_iter']} Newton iterations (residual {norm:.2e})",
        J,
        r,
        noise,
    )


def _solve(model, params, start, method, center, integ, homotopy_steps):
    """Newton from ``start``, then (where that fails and homotopy_steps > 0) following the
    orbit from small beta up to params.beta.  Returns (_Newton or None, message)."""
    try:
        res = _newton(model, params, start, method, center, integ)
    except IntegrationError as exc:
        res, failure = None, str(exc)
    if res is not None and res.converged:
        return res, res.message
    if homotopy_steps == 0:
        return res, failure if res is None else res.message
    z, total = start, 0
    for beta in np.linspace(params.beta / homotopy_steps, params.beta, homotopy_steps):
        try:
            res = _newton(model, params.replace(beta=float(beta)), z, method, center, integ)
        except IntegrationError as exc:
            return None, f"{exc} (while following beta up to {beta:g})"
        total += res.iterations
        if not res.converged:
            res.message += f" (while following beta up to {beta:g})"
            return res, res.message
        z = res.z
    res.iterations, res.message = total, "converged (followed from small beta)"
    return res, res.message


def period_x(model, params, z0, method, x, dx_dz, integ):
    """(X, dX/dz0) over the period of the orbit from z0 from its shooting interval's x and
    dx/dz0.  The half-period symmetry reflects the chain in the line at theta_c
    (ModelSpec.symmetry_angle), which carries the half period's displacement d to its
    mirror image in that line: X = 2 (d . e) e_x, e along the line.  Along the x axis
    (the paper's and every untilted model) that is 2 x(T/2); a tilted line needs y(T/2),
    which the flow does not carry, so the full period is integrated instead."""
    if method != "symmetric":
        return x, dx_dz
    if model.spec.symmetry_angle == 0.0:
        return 2.0 * x, 2.0 * dx_dz
    m = flow_map(
        params, z0, params.period, integ["rtol"], integ["atol"], integ["max_steps"], model=model
    )
    return m.x, m.dx_dz


#: the largest change of z0 (radians) one step of ``_follow`` may make beyond its
#: predictor: a larger one has jumped to another orbit, and the step is halved
FOLLOW_JUMP = 0.3
#: Newton iterations per step of ``_follow`` (from its predictor a step converges in a few;
#: more only spend time where the branch ends) and its smallest step, a fraction of one
FOLLOW_ITERATIONS = 10
FOLLOW_SMALLEST = 1 / 16


def _follow(model, params, start, method, center, integ, steps):
    """The orbit born from the static equilibrium ``start`` at beta = 0, followed in beta
    up to params.beta in ``steps`` steps from the secant predictor, a step halved (down to
    FOLLOW_SMALLEST of one) where Newton fails or lands more than FOLLOW_JUMP from the
    predictor.  Returns (_Newton or None, message)."""
    step_integ = {**integ, "max_iter": min(integ["max_iter"], FOLLOW_ITERATIONS)}
    full = params.beta / steps
    z, slope, beta, h, total, res = np.asarray(start, float), 0.0, 0.0, full, 0, None
    while beta < params.beta:
        b = min(params.beta, beta + h)
        guess = z + slope * (b - beta)
        try:
            trial = _newton(model, params.replace(beta=float(b)), guess, method, center, step_integ)
        except IntegrationError as exc:
            trial, why = None, str(exc)
        if trial is not None and trial.converged and np.max(np.abs(trial.z - guess)) <= FOLLOW_JUMP:
            slope = (trial.z - z) / (b - beta)
            res, z, beta, total = trial, trial.z, b, total + trial.iterations
            h = min(2 * h, full)
            continue
        if trial is not None:
            why = trial.message if not trial.converged else "a jump to another orbit"
        h /= 2
        if h < full * FOLLOW_SMALLEST:
            message = f"{why} (while following beta up to {b:g} from the static equilibrium)"
            if trial is not None:
                trial.converged, trial.message = False, message
            return trial, message
    if res is None:  # beta = 0: the static equilibrium itself
        return _solve(model, params, start, method, center, integ, 0)
    res = _polish(model, params, res, method, center, integ)
    res.iterations, res.message = total + 1, "converged (followed from the static equilibrium)"
    return res, res.message


def _polish(model, params, res, method, center, integ):
    """One more Newton step from a converged ``res`` (kept where it lowers the residual):
    from a close predictor Newton stops just under its bound, a step more puts the orbit
    at the accuracy a cold Newton's last, quadratic, step gives."""
    try:
        z = res.z + np.linalg.solve(res.jacobian, -res.r)
        r, J, noise = _conditions(model, params, z, method, center, integ)
    except (np.linalg.LinAlgError, IntegrationError):
        return res
    norm = float(np.max(np.abs(r)))
    if not norm < res.residual:
        return res
    return _Newton(z, norm, res.iterations, True, res.message, J, r, noise)


def log_floquet(monodromy, log_det, squared=False):
    """(multipliers, log moduli), largest first, of M (``squared``: of M^2, the full
    period of a symmetric orbit from its half period, dS = -I), M normalised before its
    eigenvalues are taken; the smallest modulus (the pair, where it is complex) is set by
    Liouville, sum log |mu| = log det M, as floquet.multipliers does for N = 2."""
    scale = float(np.linalg.norm(monodromy))
    if not (math.isfinite(scale) and scale > 0 and math.isfinite(log_det)):
        n = len(monodromy)
        return np.full(n, np.nan, complex), np.full(n, np.nan)
    ev = np.linalg.eigvals(monodromy / scale)
    with np.errstate(divide="ignore"):
        logs = math.log(scale) + np.log(np.abs(ev))
    if squared:
        ev, logs, log_det = ev * ev, 2 * logs, 2 * log_det
    order = np.argsort(-logs, kind="stable")
    ev, logs = ev[order], logs[order]
    last = 2 if abs(ev[-1].imag) > 0 else 1
    logs[-last:] = (log_det - np.sum(logs[:-last])) / last
    with np.errstate(over="ignore"):
        moduli = np.where(logs < -708.0, np.nan, np.exp(np.minimum(logs, 710.0)))
    phase = np.where(ev == 0, 1.0, ev / np.where(ev == 0, 1.0, np.abs(ev)))
    return phase * moduli, logs


@dataclass
class ChainOrbit(Orbit):
    """An Orbit of a model of the family: z0 and ``z_mean`` of length N in the order of
    ``state_names`` (theta_mean and phi_mean: their first two), ``model`` its Model."""

    model: object = field(default=None, repr=False, compare=False)
    state_names: tuple = ()
    z_mean: np.ndarray | None = None

    @property
    def equilibrium_distance(self):
        """Not computed for a model of the family (nan, JSON null): the guard of
        orbits.Orbit is the paper's model's (its exact equilibria theta = +-pi/2 at
        gamma = 0), and a chain's equilibria at gamma = 0 depend on its magnetisations."""
        return math.nan

    def to_dict(self):
        d = super().to_dict()
        ok = bool(self.converged)
        d.update(
            model=self.model.name,
            model_hash=self.model.content_hash,
            n_links=self.model.n_links,
            state_names=list(self.state_names),
            z_mean=([finite_or_none(v) for v in self.z_mean] if ok else None),
        )
        return d


def find_orbit(
    params,
    branch="forward",
    guess=None,
    method=None,
    tol=None,
    max_iter=30,
    rtol=1e-11,
    atol=1e-13,
    homotopy_steps=12,
    max_steps=200_000,
    *,
    model,
):
    """A periodic orbit of ``model``'s branch with its N Floquet multipliers.

    ``method``: "symmetric" (the half-period condition; only for a model with the
    symmetry), "periodic" (F(z) = z), or None: symmetric where the model has the
    symmetry, periodic otherwise.  The rest as orbits.find_orbit (the same arguments in
    the same order, ``model`` by keyword)."""
    model, params = as_model(model), as_params(params)
    n = model.n_links
    validate.choice("branch", branch, ("forward", "backward"))
    if method is None:
        method = "symmetric" if model.has_symmetry else "periodic"
    validate.choice("method", method, ("symmetric", "periodic"))
    if method == "symmetric" and not model.has_symmetry:
        raise validate.ArgumentError(
            "method",
            f"'symmetric' needs the half-period symmetry, "
            f"which model {model.name!r} lacks (magnetised "
            f"links at different tilts or an elliptic field): use "
            f"'periodic'",
        )
    guess = None if guess is None else validate.point("guess", guess, n)
    rtol, atol = validate.tolerances(rtol, atol)
    tol = None if tol is None else validate.tolerances(rtol, atol, tol)[2]
    integ = {
        "tol": tol,
        "max_iter": validate.integer("max_iter", max_iter, 1, 1000),
        "rtol": rtol,
        "atol": atol,
        "max_steps": validate.integer("max_steps", max_steps, 1, validate.MAX_STEPS),
    }
    homotopy_steps = validate.integer("homotopy_steps", homotopy_steps, 0, 1000)
    equilibrium = static_equilibrium(model, params.gamma, branch)
    other = static_equilibrium(
        model, params.gamma, "forward" if branch == "backward" else "backward"
    )
    center = float(equilibrium[0])
    start = equilibrium if guess is None else guess
    if method == "periodic" and guess is None and homotopy_steps > 0:
        # without the symmetry the branch is the orbit continued from its static
        # equilibrium (docs/models.md, 'Branches'): Newton from the equilibrium at the
        # full beta may converge onto another orbit
        res, message = _follow(model, params, start, method, center, integ, homotopy_steps)
    else:
        res, message = _solve(
            model, params, start, method, center, integ, homotopy_steps if guess is None else 0
        )
    return _orbit(
        model,
        params,
        branch,
        method,
        center,
        float(other[0]),
        res,
        message,
        MAX_RESIDUAL if tol is None else math.inf,
        start,
        integ,
    )


def _orbit(
    model, params, branch, method, center, other_center, res, message, max_residual, start, integ
):
    n, T = model.n_links, params.period
    converged = res is not None and res.converged
    if converged and res.residual > max_residual:
        converged, message = (
            False,
            (
                f"residual {res.residual:.1e} above {max_residual:g}: "
                f"the integration is too loose for this orbit "
                f"(tighten rtol)"
            ),
        )
    z = start if res is None else res.z
    nan = np.full(n, np.nan)
    mult, logs, M, X, x_error, log_error, z_mean = (
        nan.astype(complex),
        nan,
        np.full((n, n), np.nan),
        math.nan,
        math.nan,
        math.nan,
        nan,
    )
    if converged:
        frac = 0.5 if method == "symmetric" else 1.0
        m = flow_map(
            params, z, frac * T, integ["rtol"], integ["atol"], integ["max_steps"], model=model
        )
        squared = method == "symmetric"
        mult, logs = log_floquet(m.monodromy, m.log_det, squared)
        M = m.monodromy @ m.monodromy if squared else m.monodromy
        X, dX_dz = period_x(model, params, z, method, m.x, m.dx_dz, integ)
        # the means: exactly (theta_c, 0, ..., 0) by the symmetry, else the flow's
        z_mean = np.zeros(n) if squared else m.z_mean.copy()
        z_mean[0] = center if squared else m.z_mean[0]
        try:
            delta = np.linalg.solve(res.jacobian, res.r)
            w = np.linalg.solve(res.jacobian.T, dX_dz)
            log_error = float(res.noise_floor + np.max(np.abs(delta)))
            x_error = float(abs(w @ res.r) + res.noise_floor * np.sum(np.abs(w)))
        except np.linalg.LinAlgError:
            log_error = x_error = math.inf
        if not np.all(np.isfinite(logs)):
            converged, message = False, "the Floquet multipliers are not representable"
        elif method == "periodic" and (
            abs(wrap_angle(z_mean[0] - center)) > abs(wrap_angle(z_mean[0] - other_center))
        ):
            converged, message = (
                False,
                (
                    f"the orbit found has theta mean {z_mean[0]:.4g}, "
                    f"nearer the other branch's centre "
                    f"{other_center:.4g}: not the {branch} orbit"
                ),
            )
    if not converged:
        X, z_mean = math.nan, nan
        mult, logs = nan.astype(complex), nan
    z0 = np.asarray(z, dtype=float).copy()
    z0[0] = wrap_angle(z0[0], center)
    stability, margin, stable, rho = classify_stability(converged, logs, mult, log_error)
    return ChainOrbit(
        params,
        branch,
        z0,
        T,
        mult,
        rho,
        stable,
        float(z_mean[0]),
        float(z_mean[1]),
        X / T,
        X,
        math.nan if res is None else float(res.residual),
        0 if res is None else res.iterations,
        converged,
        message,
        M,
        method,
        float(logs[0]),
        logs.copy(),
        1,
        None,
        stability,
        margin,
        log_error,
        x_error if converged else math.nan,
        model=model,
        state_names=model.state_names,
        z_mean=z_mean,
    )


def classify_stability(converged, logs, mult, log_error):
    """(stability, margin, stable, rho) of an orbit from its log multipliers (largest
    first) and their error: "marginal" within the margin max(STABILITY_MARGIN, error) of
    the unit circle, else "stable" or "unstable" (stable then None, True or False); all
    undecided (None, STABILITY_MARGIN, None, nan) for an orbit that did not converge:
    nothing is known of its stability."""
    if not converged:
        return None, STABILITY_MARGIN, None, math.nan
    margin = max(STABILITY_MARGIN, log_error)
    distance = math.expm1(float(logs[0]))
    stability = "marginal" if abs(distance) <= margin else "stable" if distance < 0 else "unstable"
    return (
        stability,
        margin,
        {"stable": True, "marginal": None}.get(stability, False),
        float(np.abs(mult[0])),
    )


@dataclass
class ChainOrbitDerivatives:
    """The derivatives of a converged orbit in its parameters ``names`` (beta, gamma,
    omega, then the model parameters q, Model.model_parameter_names): dz0 (N x (3 + P)),
    dV and dX (3 + P each), by the implicit function theorem on the shooting condition."""

    names: tuple
    dz0: np.ndarray
    dV: np.ndarray
    dX: np.ndarray


def _xdot(model, t, z, params):
    """xdot at (t, z): the flow's compiled derivative at the STATE level."""
    flow = _flow(model)
    out = np.empty((1, flow.N_STATE))
    flow.derivative(
        float(t), _initial(flow, z, flow.STATE), *params.as_tuple(), out, 0, flow.STATE, model.q
    )
    return float(out[0, flow.N])


def orbit_derivatives(orbit, rtol=None, atol=None):
    """dz0, dV and dX of a converged ChainOrbit with respect to (beta, gamma, omega) and
    the model parameters q, by the implicit function theorem on the full-period condition
    r(z0, p) = z(T; z0, p) - z0 = 0 (for a symmetric orbit too: a magnetisation angle or
    the ellipticity may break the half-period symmetry or turn its centre, and the
    half-period condition at a fixed centre has no solution there):
    dz0/dp = -(Phi - I)^-1 dr/dp with dr/dp = dz/dp at fixed T (the flow's sensitivities;
    dz/dq for the model's own) plus zdot(T) dT/domega for omega (T = 2 pi / omega).
    X = x(T) moves with z0 (dx/dz0), p and T, and V = X / T."""
    if not orbit.converged:
        raise ValueError("orbit must be a converged orbit")
    model, params = orbit.model, orbit.params
    T = orbit.period
    tol = {"rtol": 1e-11 if rtol is None else rtol, "atol": 1e-13 if atol is None else atol}
    m = flow_map(params, orbit.z0, T, model=model, model_sensitivities=True, **tol)
    f, _ = _velocity(model, T, m.z, *params.as_tuple())
    dT = np.zeros(3 + len(model.q))
    dT[2] = -T / params.omega
    dr = np.hstack([m.sensitivity, m.dz_dq]) + np.outer(f, dT)
    dz0 = -np.linalg.solve(m.monodromy - np.eye(model.n_links), dr)
    dX = m.dx_dz @ dz0 + np.concatenate([m.dx_dp, m.dx_dq]) + _xdot(model, T, m.z, params) * dT
    dV = dX / T
    dV[2] += m.x / (T * params.omega)  # dT/domega = -T/omega
    return ChainOrbitDerivatives(
        ("beta", "gamma", "omega", *model.model_parameter_names), dz0, dV, dX
    )

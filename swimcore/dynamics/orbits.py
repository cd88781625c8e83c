"""The stroboscopic map with its monodromy (Section 3.1), shooting for periodic orbits
and their Floquet stability.

F(z0) = z(T): a periodic orbit is a fixed point of F, stable when every Floquet
multiplier (eigenvalue of dF/dz) has modulus < 1.  Symmetric orbits satisfy the
half-period condition z(T/2) = S z(0), S(theta, phi) = (2c - theta, -phi), c = 0
(forward) or pi (backward) (docs/design.md, 'Symmetry'); shooting on it finds them
whether stable or not.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from generated.model import rhs

from . import shooting
from ..common import validate
from .floquet import multipliers
from .integrate import I_DXDP, I_DXDZ, I_MEAN, I_PHI, I_S, I_X, SUCCESS, run
from ..model.params import Params
from .shooting import IntegrationError

CENTERS = {"forward": 0.0, "backward": math.pi}
#: the largest residual the default tolerance accepts as converged, whatever the
#: integration's noise floor: beyond it the integration (rtol) is too loose for the orbit
#: to mean anything (an explicit tol is held to as given)
MAX_RESIDUAL = 1e-6
TWO_PI = 2 * math.pi


def wrap_angle(theta, center=0.0):
    """theta modulo 2 pi, in [center - pi, center + pi)."""
    return (theta - center + math.pi) % TWO_PI - math.pi + center


@dataclass
class MapResult:
    """z(t1) of the flow from z0 at t = 0, with dz/dz0 and dz/dp, p = (beta, gamma, omega)."""
    z: np.ndarray
    jacobian: np.ndarray          # dz(t1)/dz0, 2x2
    sensitivity: np.ndarray       # dz(t1)/dp with t1 fixed, 2x3
    x: float                      # x(t1) - x(0)
    dx_dz: np.ndarray
    dx_dp: np.ndarray
    mean_theta: float
    mean_phi: float
    nfev: int
    steps: int


def flow_map(params, z0, t1, rtol=1e-11, atol=1e-13, max_steps=200_000):
    """The flow from t = 0 to t1 with its variational equations; raises IntegrationError."""
    params, z0 = validate.params(params), validate.point("z0", z0)
    t1 = validate.positive("t1", t1)
    rtol, atol = validate.tolerances(rtol, atol)
    max_steps = validate.integer("max_steps", max_steps, 1, validate.MAX_STEPS)
    r = run(params, np.asarray(z0, dtype=float), t1, variational=True, rtol=rtol, atol=atol,
            max_steps=max_steps)
    if r["status"] != SUCCESS:
        raise IntegrationError(f"{r['message']} (t1 = {t1:g}, z0 = {list(z0)}, "
                               f"{params})")
    y = r["y"]
    return MapResult(z=y[0:2].copy(), jacobian=y[I_PHI:I_PHI + 4].reshape(2, 2).copy(),
                     sensitivity=y[I_S:I_S + 6].reshape(2, 3).copy(), x=float(y[I_X]),
                     dx_dz=y[I_DXDZ:I_DXDZ + 2].copy(), dx_dp=y[I_DXDP:I_DXDP + 3].copy(),
                     mean_theta=float(y[I_MEAN] / t1), mean_phi=float(y[I_MEAN + 1] / t1),
                     nfev=r["nfev"], steps=r["accepted"] + r["rejected"])


def period_map(params, z0, fraction=1.0, **tol):
    """The flow over ``fraction`` of the period T = 2 pi / omega: (MapResult, dz/dp).

    The end time depends on omega, so dz/domega adds f(t1) dt1/domega to the sensitivity
    at fixed time (t1 = fraction T, dt1/domega = -t1 / omega).
    """
    t1 = fraction * params.period
    m = flow_map(params, z0, t1, **tol)
    f = rhs(t1, m.z[0], m.z[1], *params.as_tuple())
    sens = m.sensitivity.copy()
    sens[:, 2] += np.array(f[:2]) * (-t1 / params.omega)
    return m, sens


def stroboscopic_map(params, z0, **tol):
    """F(z0) = z(T), the monodromy dF/dz and dF/d(beta, gamma, omega)."""
    params = validate.params(params)
    m, sens = period_map(params, z0, 1.0, **tol)
    return m.z, m.jacobian, sens


@dataclass
class Orbit:
    """A periodic orbit (fixed point of the stroboscopic map) and its stability.

    ``log_multipliers`` are the natural logs of the multipliers' moduli (largest first)
    and ``log_spectral_radius`` the first of them: finite however unstable the orbit
    (floquet.py).  ``multipliers``/``spectral_radius``/``monodromy`` hold inf or nan
    where the values are not representable as floats; ``segments`` is the number of
    shooting segments used (1: single shooting).
    """
    params: Params
    branch: str
    z0: np.ndarray
    period: float
    multipliers: np.ndarray
    spectral_radius: float
    stable: bool
    theta_mean: float
    phi_mean: float
    V: float
    X: float
    residual: float
    iterations: int
    converged: bool
    message: str
    monodromy: np.ndarray = field(repr=False)
    method: str = "symmetric"
    log_spectral_radius: float = math.nan
    log_multipliers: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    segments: int = 1
    #: the shooting solution (nodes, mesh, segments) behind the orbit, when there is one
    shooting: object = field(default=None, repr=False, compare=False)

    def to_dict(self):
        """The JSON form (docs/design.md): multipliers and spectral radius are null where
        they are not representable, and every Floquet entry is null when not converged."""
        ok = bool(self.converged)
        mult = None
        if ok and np.all(np.isfinite(self.multipliers)):
            mult = [[float(m.real), float(m.imag)] for m in self.multipliers]
        rho = self.spectral_radius if ok and math.isfinite(self.spectral_radius) else None
        return {"beta": self.params.beta, "gamma": self.params.gamma, "omega": self.params.omega,
                "branch": self.branch, "method": self.method,
                "z0": [float(v) for v in self.z0], "period": self.period,
                "theta_mean": _finite(self.theta_mean), "phi_mean": _finite(self.phi_mean),
                "V": _finite(self.V), "X": _finite(self.X),
                "multipliers": mult, "spectral_radius": rho,
                "log_spectral_radius": _finite(self.log_spectral_radius) if ok else None,
                "log_multipliers": ([float(v) for v in self.log_multipliers] if ok else None),
                "stable": bool(self.stable), "segments": int(self.segments),
                "residual": _finite(self.residual), "iterations": self.iterations,
                "converged": ok, "message": self.message}


def _finite(v):
    v = float(v)
    return v if math.isfinite(v) else None


def find_orbit(params, branch="forward", guess=None, method="symmetric", tol=None,
               max_iter=30, rtol=1e-11, atol=1e-13, homotopy_steps=12, max_steps=200_000):
    """A periodic orbit of the given branch, with its Floquet multipliers.

    method "symmetric" shoots on z(T/2) = S z(0) (symmetric forward or backward orbits,
    stable or not); "periodic" on F(z) - z = 0 (any orbit, e.g. asymmetric ones, from
    ``guess``).  Without a guess, Newton starts from (c, 0), and if that fails the orbit is
    followed from small beta (where (c, 0) is close) up to the requested beta.  Single
    shooting is tried first; where it fails or its monodromy grows by more than
    shooting.GROWTH_MAX, multiple shooting takes over (``segments`` says how many).
    ``tol`` bounds max |r| of the shooting conditions; by default it is
    max(1e-10, the noise floor of the integration: (rtol |z| + atol) times the largest
    growth of a segment), and a ``tol`` given explicitly is held to as it is.
    Non-convergence is reported in ``converged``/``message``, never returned as an answer.
    """
    params = validate.params(params)
    validate.choice("branch", branch, tuple(CENTERS))
    validate.choice("method", method, ("symmetric", "periodic"))
    guess = None if guess is None else validate.point("guess", guess)
    rtol, atol = validate.tolerances(rtol, atol)
    tol = None if tol is None else validate.tolerances(rtol, atol, tol)[2]
    max_iter = validate.integer("max_iter", max_iter, 1, 1000)
    homotopy_steps = validate.integer("homotopy_steps", homotopy_steps, 0, 1000)
    max_steps = validate.integer("max_steps", max_steps, 1, validate.MAX_STEPS)
    integ = {"tol": tol, "max_iter": max_iter, "rtol": rtol, "atol": atol,
             "max_steps": max_steps}
    center = CENTERS[branch]
    start = np.array([center, 0.0]) if guess is None else np.asarray(guess, dtype=float)
    try:
        res = shooting.solve(params, start, method, center, **integ)
    except IntegrationError as exc:
        res, failure = None, str(exc)
    if (res is None or not res.converged) and guess is None and homotopy_steps > 0:
        res, failure = _homotopy(params, start, method, center, integ, homotopy_steps)
    if res is None:
        return _failed(params, branch, start, method, failure)
    return validate.branch_found(orbit_from_shooting(
        params, branch, method, res, MAX_RESIDUAL if tol is None else math.inf))


def _homotopy(params, start, method, center, integ, steps):
    """Follow the orbit from small beta, where (c, 0) is close to it, up to params.beta;
    the nodes and mesh of each stage start the next.  Returns (result or None, message)."""
    nodes, mesh, total = start[None, :], None, 0
    for beta in np.linspace(params.beta / steps, params.beta, steps):
        try:
            res = shooting.solve(params.replace(beta=float(beta)), nodes, method, center,
                                 mesh=mesh, **integ)
        except IntegrationError as exc:
            return None, f"{exc} (while following beta up to {beta:g})"
        total += res.iterations
        if not res.converged:
            res.message += f" (while following beta up to {beta:g})"
            return res, res.message
        nodes, mesh = res.nodes, res.mesh
    res.iterations, res.message = total, "converged (followed from small beta)"
    return res, res.message


def _failed(params, branch, z, method, message):
    nan2 = np.full(2, np.nan)
    return Orbit(params, branch, np.asarray(z, float), params.period, nan2.astype(complex),
                 math.nan, False, math.nan, math.nan, math.nan, math.nan, math.nan, 0, False,
                 message, np.full((2, 2), np.nan), method)


def orbit_from_shooting(params, branch, method, res, max_residual=MAX_RESIDUAL):
    """Multipliers, means and speed of a shooting result (shooting.ShootingResult).

    Full-period shooting (method "periodic"): M, X and the means come from the
    full-period segments.  Symmetric shooting: F = (S F_half)^2 with dS = -I, so
    M = M_half^2; xdot is invariant under the symmetry, so X = 2 x(T/2); and the means are
    exactly (c, 0).  M is kept in log form (floquet.py).
    """
    seg = res.segments
    converged, message = bool(res.converged), res.message
    if converged and res.residual > max_residual:
        converged, message = False, (f"residual {res.residual:.1e} above {max_residual:g}: "
                                     f"the integration is too loose for this orbit "
                                     f"(tighten rtol)")
    lm = seg.log_monodromy()
    if method == "symmetric":
        lm, X = lm.squared(), 2 * seg.x
        th_mean, ph_mean = CENTERS[branch], 0.0
    else:
        X = seg.x
        th_mean = wrap_angle(seg.int_theta / params.period, math.pi / 2)
        ph_mean = seg.int_phi / params.period
    mult = multipliers(lm)
    if converged and not math.isfinite(mult.log_spectral_radius):
        converged, message = False, "the Floquet multipliers are not representable"
    if not converged:                   # nothing of a non-orbit is reported as a value
        X, th_mean, ph_mean = math.nan, math.nan, math.nan
    z = res.nodes[0]
    z0 = np.array([wrap_angle(z[0], th_mean if converged else CENTERS[branch]), z[1]])
    return Orbit(params, branch, z0, params.period, mult.values, mult.spectral_radius,
                 bool(converged and mult.log_spectral_radius < 0), float(th_mean),
                 float(ph_mean), X / params.period, X, float(res.residual), res.iterations,
                 converged, message, lm.matrix(), method,
                 mult.log_spectral_radius, mult.log_moduli.copy(), res.mesh.K, res)

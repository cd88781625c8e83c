"""The stroboscopic map with its monodromy (Section 3.1), shooting for periodic orbits
and their Floquet stability.

F(z0) = z(T): a periodic orbit is a fixed point of F, stable when every Floquet
multiplier (eigenvalue of dF/dz) has modulus < 1.  Symmetric orbits satisfy the
half-period condition z(T/2) = S z(0), S(theta, phi) = (2c - theta, -phi), c = 0
(forward) or pi (backward) (docs/design.md, 'Symmetry'); shooting on it finds them
whether stable or not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from generated.model import rhs

from ..common import outputs, validate
from ..model.params import Params, ParamsLike, as_params
from . import shooting
from .floquet import _value, multipliers
from .integrate import I_DXDP, I_DXDZ, I_MEAN, I_PHI, I_S, I_X, SUCCESS, run
from .shooting import IntegrationError

CENTERS = {"forward": 0.0, "backward": math.pi}
#: the largest residual the default tolerance accepts as converged, whatever the
#: integration's noise floor: beyond it the integration (rtol) is too loose for the orbit
#: to mean anything (an explicit tol is held to as given)
MAX_RESIDUAL = 1e-6
#: stability is decided only where |rho - 1| exceeds this, or the multipliers' error
#: estimate where that is larger; closer the orbit is "marginal" (the claims' convention
#: 'stability_margin', claims.py; docs/design.md, 'Accuracy')
STABILITY_MARGIN = 1e-6
#: a value whose error estimate exceeds this fraction of it is flagged as inaccurate
#: (``Orbit.inaccurate``; docs/design.md, 'Accuracy')
ACCURACY = 0.01
TWO_PI = 2 * math.pi
#: an orbit that passes closer than this to theta = +-pi/2 (in |cos theta|) is not
#: resolved in double precision (``Orbit.unresolved``).  At gamma = 0 these are exact
#: equilibria (the torque of Eq. 4-5, gamma sin(theta) - beta cos(theta) sin(omega t),
#: vanishes there), and the orbit's way out of the passage (towards theta = 0 or pi) is
#: set by a distance that rounding knows only to ulp(theta) ~ 2e-16 to 9e-16, amplified by
#: 1 / distance on the way out, whatever rtol.  Measured at gamma = 0 on the forward and
#: backward orbits, which are mirror images there (theta -> pi - theta, phi -> -phi), so
#: their log spectral radii agree exactly: apart by 8e-8 at a closest approach of 9e-8
#: (beta 10, omega 0.25), 5e-5 at 1.6e-9 (10, 0.2), 2e-2 at 8e-10 (50, 0.3), 0.6 at 1e-12
#: (10, 0.15), 14 at 1e-15 (10, 0.1), the same at rtol 1e-9, 1e-11 and 1e-13, while
#: log_multipliers_error stays ~1e-10: the error estimate does not see it, so such an orbit
#: is flagged instead.  1e-8 keeps the measured discrepancy below 1e-5 of the value on the
#: resolved side; it is reached at beta / omega ~ 30 to 50 (gamma = 0), and for
#: gamma > 0 the orbit keeps about gamma / beta away from pi/2 (the torque's zero).
EQUILIBRIUM_RESOLUTION = 1e-8


#: an angle or an array of them
_Angle = TypeVar("_Angle", float, NDArray[np.float64])


def wrap_angle(theta: _Angle, center: float = 0.0) -> _Angle:
    """theta modulo 2 pi, in [center - pi, center + pi)."""
    return (theta - center + math.pi) % TWO_PI - math.pi + center


@dataclass
class MapResult:
    """z(t1) of the flow from z0 at t = 0, with dz/dz0 and dz/dp, p = (beta, gamma, omega)."""

    z: NDArray[np.float64]
    jacobian: NDArray[np.float64]  # dz(t1)/dz0, 2x2
    sensitivity: NDArray[np.float64]  # dz(t1)/dp with t1 fixed, 2x3
    x: float  # x(t1) - x(0)
    dx_dz: NDArray[np.float64]
    dx_dp: NDArray[np.float64]
    mean_theta: float
    mean_phi: float
    nfev: int
    steps: int


def flow_map(
    params: ParamsLike,
    z0: ArrayLike,
    t1: float,
    rtol: float = 1e-11,
    atol: float = 1e-13,
    max_steps: int = 200_000,
) -> MapResult:
    """The flow from t = 0 to t1 with its variational equations; raises IntegrationError."""
    params, z0 = as_params(params), validate.point("z0", z0)
    t1 = validate.positive("t1", t1)
    rtol, atol = validate.tolerances(rtol, atol)
    max_steps = validate.integer("max_steps", max_steps, 1, validate.MAX_STEPS)
    r = run(
        params,
        np.asarray(z0, dtype=float),
        t1,
        variational=True,
        rtol=rtol,
        atol=atol,
        max_steps=max_steps,
    )
    if r["status"] != SUCCESS:
        raise IntegrationError(f"{r['message']} (t1 = {t1:g}, z0 = {list(z0)}, {params})")
    y = r["y"]
    return MapResult(
        z=y[0:2].copy(),
        jacobian=y[I_PHI : I_PHI + 4].reshape(2, 2).copy(),
        sensitivity=y[I_S : I_S + 6].reshape(2, 3).copy(),
        x=float(y[I_X]),
        dx_dz=y[I_DXDZ : I_DXDZ + 2].copy(),
        dx_dp=y[I_DXDP : I_DXDP + 3].copy(),
        mean_theta=float(y[I_MEAN] / t1),
        mean_phi=float(y[I_MEAN + 1] / t1),
        nfev=r["nfev"],
        steps=r["accepted"] + r["rejected"],
    )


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


def stroboscopic_map(
    params: ParamsLike, z0: ArrayLike, **tol: Any
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """F(z0) = z(T), the monodromy dF/dz and dF/d(beta, gamma, omega)."""
    params = as_params(params)
    m, sens = period_map(params, z0, 1.0, **tol)
    return m.z, m.jacobian, sens


@dataclass
class Orbit:
    """A periodic orbit (fixed point of the stroboscopic map) and its stability.

    ``log_multipliers`` are the natural logs of the multipliers' moduli (largest first)
    and ``log_spectral_radius`` the first of them: finite however unstable or stable the
    orbit (floquet.py).  ``multipliers``/``spectral_radius``/``monodromy`` hold inf or
    nan where the values are not representable as floats; ``segments`` is the number of
    shooting segments used (1: single shooting).

    ``stability`` is "stable", "unstable" or "marginal" (|rho - 1| within
    ``stability_margin``: not decided), None when not converged; ``stable`` is True,
    False or None (marginal, or not converged: nothing known).  ``X_error``/``V_error``
    and ``log_multipliers_error`` are error estimates (docs/design.md, 'Accuracy');
    ``inaccurate`` names the values whose estimate exceeds ACCURACY of them.
    """

    params: Params
    branch: str
    z0: NDArray[np.float64]
    period: float
    multipliers: NDArray[np.complex128]
    spectral_radius: float
    stable: bool | None
    theta_mean: float
    phi_mean: float
    V: float
    X: float
    residual: float
    iterations: int
    converged: bool
    message: str
    monodromy: NDArray[np.float64] = field(repr=False)
    method: str = "symmetric"
    log_spectral_radius: float = math.nan
    log_multipliers: NDArray[np.float64] = field(default_factory=lambda: np.full(2, np.nan))
    segments: int = 1
    #: the shooting solution (nodes, mesh, segments) behind the orbit, when there is one
    #: (shooting.ShootingResult; a model of the family's: nshooting.ChainShooting)
    shooting: Any = field(default=None, repr=False, compare=False)
    stability: str | None = None
    stability_margin: float = STABILITY_MARGIN
    log_multipliers_error: float = math.nan
    #: X's error estimate, computed on first use (``X_error``)
    _x_error: float | None = field(default=None, repr=False, compare=False)
    #: the closest approach to theta = +-pi/2, computed on first use
    _equilibrium_distance: float | None = field(default=None, repr=False, compare=False)

    @property
    def X_error(self) -> float:
        """First-order error estimate of X (docs/design.md, 'Accuracy'); nan when not
        converged.  Computed on first use: it may integrate the derivatives of x at the
        shooting nodes once."""
        if self._x_error is None:
            self._x_error = (
                _quadrature_error(self.params, self.branch, self.method, self.shooting)
                if self.converged and self.shooting is not None
                else math.nan
            )
        return self._x_error

    @property
    def V_error(self) -> float:
        return self.X_error / self.period

    @property
    def equilibrium_distance(self) -> float:
        """min |cos theta(t)| over the orbit (``equilibrium_distance``); nan when not
        converged.  Computed on first use (one integration of the state)."""
        if self._equilibrium_distance is None:
            integ = (self.shooting.integration or {}) if self.shooting is not None else {}
            self._equilibrium_distance = (
                equilibrium_distance(
                    self.params,
                    self.z0,
                    self.method,
                    integ.get("rtol", 1e-11),
                    integ.get("atol", 1e-13),
                )
                if self.converged
                else math.nan
            )
        return self._equilibrium_distance

    @property
    def unresolved(self) -> str | None:
        """Why the orbit is not resolved in double precision, or None: it passes within
        EQUILIBRIUM_RESOLUTION of theta = +-pi/2 (exact equilibria at gamma = 0), where
        every value of it (z0, V, X, the multipliers) is set by rounding."""
        return unresolved_reason(self.equilibrium_distance)

    @property
    def inaccurate(self) -> list[str]:
        if not self.converged:
            return []
        if self.unresolved:
            return ["V", "X", "log_multipliers"]
        return inaccurate(self.X, self.X_error, self.log_multipliers, self.log_multipliers_error)

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (docs/design.md): multipliers and spectral radius are null where
        they are not representable, and every Floquet entry is null when not converged."""
        ok = bool(self.converged)
        mult = None
        if ok and np.all(np.isfinite(self.multipliers)):
            mult = [[float(m.real), float(m.imag)] for m in self.multipliers]
        rho = self.spectral_radius if ok and math.isfinite(self.spectral_radius) else None
        unrepresentable = (
            "not representable as a float (a modulus beyond e^+-708): see log_multipliers"
        )
        nulls = {
            **({"multipliers": unrepresentable} if ok and mult is None else {}),
            **({"spectral_radius": unrepresentable} if ok and rho is None else {}),
        }
        return {
            "beta": self.params.beta,
            "gamma": self.params.gamma,
            "omega": self.params.omega,
            "branch": self.branch,
            "method": self.method,
            "z0": [float(v) for v in self.z0],
            "period": self.period,
            "theta_mean": finite_or_none(self.theta_mean),
            "phi_mean": finite_or_none(self.phi_mean),
            "V": finite_or_none(self.V),
            "X": finite_or_none(self.X),
            "multipliers": mult,
            "spectral_radius": rho,
            "log_spectral_radius": finite_or_none(self.log_spectral_radius) if ok else None,
            "log_multipliers": ([float(v) for v in self.log_multipliers] if ok else None),
            "stability": self.stability if ok else None,
            "stable": None if self.stable is None else bool(self.stable),
            "stability_margin": self.stability_margin if ok else None,
            "V_error": finite_or_none(self.V_error) if ok else None,
            "X_error": finite_or_none(self.X_error) if ok else None,
            "log_multipliers_error": finite_or_none(self.log_multipliers_error) if ok else None,
            "inaccurate": self.inaccurate,
            "accuracy": ACCURACY,
            "equilibrium_distance": finite_or_none(self.equilibrium_distance) if ok else None,
            "unresolved": self.unresolved if ok else None,
            "segments": int(self.segments),
            "residual": finite_or_none(self.residual),
            "iterations": self.iterations,
            "converged": ok,
            "message": self.message,
            **({outputs.NULLS: nulls} if nulls else {}),
        }


def unresolved_reason(distance):
    """Why an orbit at ``distance`` (equilibrium_distance) from theta = +-pi/2 is not
    resolved in double precision, or None (Orbit.unresolved, Branch.unresolved)."""
    if not distance < EQUILIBRIUM_RESOLUTION:
        return None
    return (
        f"passes within {distance:.1e} of theta = +-pi/2 (|cos theta|; below "
        f"{EQUILIBRIUM_RESOLUTION:g}): rounding decides the orbit there, its values "
        f"are not resolved"
    )


def inaccurate(X, X_error, log_multipliers, log_multipliers_error):
    """The values of a converged orbit whose error estimate exceeds ACCURACY of them (or
    is not known): "V" and "X" (one relative error), "log_multipliers" (the smaller
    modulus of the two)."""
    out = [] if X_error <= ACCURACY * abs(X) else ["V", "X"]
    if not log_multipliers_error <= ACCURACY * float(np.min(np.abs(log_multipliers))):
        out.append("log_multipliers")
    return out


def equilibrium_distance(params, z0, method="symmetric", rtol=1e-11, atol=1e-13, samples=512):
    """min |cos theta(t)| over the orbit through z0 (its distance to theta = +-pi/2, the
    exact equilibria at gamma = 0; see EQUILIBRIUM_RESOLUTION): ``samples`` points of the
    half period (|cos theta| is invariant under the symmetry S; the full period for
    method "periodic"), then the two intervals beside the smallest sampled 64 times
    again.  nan when the integration fails."""
    params, z0 = as_params(params), validate.point("z0", z0)
    t1 = params.period * (0.5 if method == "symmetric" else 1.0)
    ts = np.linspace(0.0, t1, samples + 1)
    r = run(params, z0, t1, rtol=rtol, atol=atol, t_samples=ts)
    if r["status"] != SUCCESS:
        return math.nan
    c = np.abs(np.cos(r["samples"][:, 0]))
    k = int(np.argmin(c))
    a, b = ts[max(k - 1, 0)], ts[min(k + 1, samples)]
    if a > 0:
        start = r["samples"][max(k - 1, 0), 0:2]
        fine = run(params, start, b, rtol=rtol, atol=atol, t0=a, t_samples=np.linspace(a, b, 65))
        if fine["status"] == SUCCESS:
            return float(min(c[k], np.min(np.abs(np.cos(fine["samples"][:, 0])))))
    return float(c[k])


def finite_or_none(v):
    """float(v), or None where it is not finite (JSON null)."""
    v = float(v)
    return v if math.isfinite(v) else None


def find_orbit(
    params: ParamsLike,
    branch: str = "forward",
    guess: ArrayLike | None = None,
    method: str = "symmetric",
    tol: float | None = None,
    max_iter: int = 30,
    rtol: float = 1e-11,
    atol: float = 1e-13,
    homotopy_steps: int = 12,
    max_steps: int = 200_000,
) -> Orbit:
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
    params = as_params(params)
    validate.choice("branch", branch, tuple(CENTERS))
    validate.choice("method", method, ("symmetric", "periodic"))
    guess = None if guess is None else validate.point("guess", guess)
    rtol, atol = validate.tolerances(rtol, atol)
    tol = None if tol is None else validate.tolerances(rtol, atol, tol)[2]
    max_iter = validate.integer("max_iter", max_iter, 1, 1000)
    homotopy_steps = validate.integer("homotopy_steps", homotopy_steps, 0, 1000)
    max_steps = validate.integer("max_steps", max_steps, 1, validate.MAX_STEPS)
    integ = {"tol": tol, "max_iter": max_iter, "rtol": rtol, "atol": atol, "max_steps": max_steps}
    center = CENTERS[branch]
    start = np.array([center, 0.0]) if guess is None else np.asarray(guess, dtype=float)
    # single shooting and its Floquet values in one compiled call; other meshes where
    # shooting.solve needs them (from this first result, not computed again)
    try:
        res, strain, floquet = shooting.single_orbit(params, start, method, center, **integ)
    except IntegrationError as exc:
        res, strain, floquet = exc, math.nan, None
    if isinstance(res, IntegrationError) or not shooting.settled(res, strain):
        floquet = None
        try:
            res = shooting.solve(params, start, method, center, first=res, **integ)
        except IntegrationError as exc:
            res, failure = None, str(exc)
    if (res is None or not res.converged) and guess is None and homotopy_steps > 0:
        res, failure = _homotopy(params, start, method, center, integ, homotopy_steps)
    if res is None:
        return _failed(params, branch, start, method, failure)
    return validate.branch_found(
        orbit_from_shooting(
            params, branch, method, res, MAX_RESIDUAL if tol is None else math.inf, floquet
        )
    )


def _homotopy(params, start, method, center, integ, steps):
    """Follow the orbit from small beta, where (c, 0) is close to it, up to params.beta;
    the nodes and mesh of each stage start the next.  Returns (result or None, message)."""
    nodes, mesh, total = start[None, :], None, 0
    for beta in np.linspace(params.beta / steps, params.beta, steps):
        try:
            res = shooting.solve(
                params.replace(beta=float(beta)), nodes, method, center, mesh=mesh, **integ
            )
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
    return Orbit(
        params,
        branch,
        np.asarray(z, float),
        params.period,
        nan2.astype(complex),
        math.nan,
        False,
        math.nan,
        math.nan,
        math.nan,
        math.nan,
        math.nan,
        0,
        False,
        message,
        np.full((2, 2), np.nan),
        method,
    )


def orbit_from_shooting(params, branch, method, res, max_residual=MAX_RESIDUAL, floquet=None):
    """Multipliers, means and speed of a shooting result (shooting.ShootingResult).

    Full-period shooting (method "periodic"): M, X and the means come from the
    full-period segments.  Symmetric shooting: F = (S F_half)^2 with dS = -I, so
    M = M_half^2; xdot is invariant under the symmetry, so X = 2 x(T/2); and the means are
    exactly (c, 0).  M is kept in log form (floquet.py).  ``floquet``: the multipliers,
    their log moduli, M and the offset max |J^-1 r| where the caller has them
    (``shooting.single_orbit``, compiled), else they are computed here.
    """
    seg = res.segments
    converged, message = bool(res.converged), res.message
    if converged and res.residual > max_residual:
        converged, message = (
            False,
            (
                f"residual {res.residual:.1e} above {max_residual:g}: "
                f"the integration is too loose for this orbit "
                f"(tighten rtol)"
            ),
        )
    if method == "symmetric":
        X = 2 * seg.x
        th_mean, ph_mean = CENTERS[branch], 0.0
    else:
        X = seg.x
        th_mean = wrap_angle(seg.int_theta / params.period, math.pi / 2)
        ph_mean = seg.int_phi / params.period
    if floquet is None:
        lm = seg.log_monodromy()
        lm = lm.squared() if method == "symmetric" else lm
        mult = multipliers(lm)
        values, log_moduli, monodromy, offset = (
            mult.values,
            mult.log_moduli.copy(),
            lm.matrix(),
            None,
        )
    else:
        values, log_moduli, monodromy, offset = floquet
    log_rho = float(log_moduli[0])
    if converged and not math.isfinite(log_rho):
        converged, message = False, "the Floquet multipliers are not representable"
    if not converged:  # nothing of a non-orbit is reported as a value
        X, th_mean, ph_mean = math.nan, math.nan, math.nan
    z = res.nodes[0]
    z0 = np.array([wrap_angle(z[0], th_mean if converged else CENTERS[branch]), z[1]])
    stability, margin, log_error = None, STABILITY_MARGIN, math.nan
    if converged:
        log_error = _floquet_error(res, method, CENTERS[branch], offset)
        margin = max(STABILITY_MARGIN, log_error)
        # rho - 1, however small (and, capped, however large: e^710 overflows, and a
        # log spectral radius of 700 is unstable whatever the margin)
        distance = math.expm1(min(log_rho, 700.0))
        stability = (
            "marginal" if abs(distance) <= margin else "stable" if distance < 0 else "unstable"
        )
    # nothing is known of a non-orbit's stability: None, as for a marginal one
    stable = None if stability is None else {"stable": True, "marginal": None}.get(stability, False)
    return Orbit(
        params,
        branch,
        z0,
        params.period,
        values,
        float(_value(log_rho)),
        stable,
        float(th_mean),
        float(ph_mean),
        X / params.period,
        X,
        float(res.residual),
        res.iterations,
        converged,
        message,
        monodromy,
        method,
        log_rho,
        log_moduli,
        res.mesh.K,
        res,
        stability,
        margin,
        log_error,
    )


def _solve_linearised(seg, nodes, method, center, transpose=False, rhs=None):
    """J^-1 r (or J^-T rhs) for the shooting conditions r at ``nodes`` and their dense
    Jacobian J (2K x 2K); inf where J is singular (a fold: the orbit is not determined).
    J^-1 r is the nodes' offset from the exact orbit, to first order."""
    r = shooting.residual(seg, nodes, method, center)
    J = shooting.dense_jacobian(seg, method)
    try:
        return np.linalg.solve(J.T, rhs) if transpose else np.linalg.solve(J, r), r
    except np.linalg.LinAlgError:
        return np.full(r.shape, math.inf), r


def _floquet_error(res, method, center, offset=None):
    """Error estimate of the log multipliers: the relative error of the product of K
    segment monodromies, each about the noise floor (the integration's error of a
    segment, scaled by its growth), plus the nodes' offset max |J^-1 r| (multipliers
    move by about as much as the orbit does; ``offset`` where the caller has it), solved
    in O(K) on the block-bidiagonal J (``shooting.solve_cyclic``; inf where J is
    singular: a fold)."""
    if offset is None:
        seg = res.segments
        r = shooting.residual(seg, res.nodes, method, center)
        delta, ok = shooting.solve_cyclic(seg.jacobians, shooting.corner(method), r)
        offset = float(np.max(np.abs(delta))) if ok else math.inf
    return float(res.mesh.K * res.noise_floor + offset)


def _quadrature_error(params, branch, method, res):
    """Error estimate of X from the nodes' error (docs/design.md, 'Accuracy').

    X = f sum_k x_k(z_k) (f = 2 for symmetric shooting, X = 2 x(T/2); 1 periodic) moves
    with the nodes to first order: X - X* = w . r with w = J^-T f dx/dz (J the shooting
    Jacobian, r the residual), and r is known only to the noise floor e of the
    integration, so |X - X*| <= |w . r| + e ||w||_1.  Where the orbit is small and the
    period short, this is no longer small against X (e.g. V ~ 1e-9 at omega = 1e6).
    """
    seg = res.segments
    if seg.dx_dz is None:  # Newton integrates no derivatives of x: one evaluation
        seg = shooting.evaluate(params, res.nodes, method, res.mesh, **(res.integration or {}))
    fac = 2.0 if method == "symmetric" else 1.0
    w, r = _solve_linearised(seg, res.nodes, method, CENTERS[branch], True, fac * seg.dx_dz.ravel())
    return float(abs(w @ r) + res.noise_floor * np.sum(np.abs(w)))


def checked_orbit(name, value, params=None):
    """An Orbit (from find_orbit), at ``params`` when given."""
    if not isinstance(value, Orbit):
        raise validate.invalid(name, "an Orbit from find_orbit", value)
    if params is not None and value.params != params:
        raise validate.ArgumentError(
            name,
            f"must be an orbit at params = {validate.show(params.as_tuple())}, got one at "
            f"{validate.show(value.params.as_tuple())}",
            ("params",),
        )
    return value

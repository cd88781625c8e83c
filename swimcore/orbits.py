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

from .integrate import I_DXDP, I_DXDZ, I_MEAN, I_PHI, I_S, I_X, SUCCESS, run
from . import validate
from .params import Params

CENTERS = {"forward": 0.0, "backward": math.pi}
TWO_PI = 2 * math.pi


class IntegrationError(RuntimeError):
    """The integrator stopped before the end of the interval."""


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
    """A periodic orbit (fixed point of the stroboscopic map) and its stability."""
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

    def to_dict(self):
        return {"beta": self.params.beta, "gamma": self.params.gamma, "omega": self.params.omega,
                "branch": self.branch, "method": self.method,
                "z0": [float(v) for v in self.z0], "period": self.period,
                "theta_mean": self.theta_mean, "phi_mean": self.phi_mean,
                "V": self.V, "X": self.X,
                "multipliers": [[float(m.real), float(m.imag)] for m in self.multipliers],
                "spectral_radius": self.spectral_radius, "stable": bool(self.stable),
                "residual": self.residual, "iterations": self.iterations,
                "converged": bool(self.converged), "message": self.message}


def shooting_residual(params, z, method, center, **tol):
    """The shooting condition G(z), dG/dz, dG/dp and the map it came from.

    method "symmetric": G = F_half(z) - S z with S z = (2c - theta, -phi), dS = -I;
    method "periodic": G = F(z) - z.
    """
    z = np.asarray(z, dtype=float)
    if method == "symmetric":
        m, dp = period_map(params, z, 0.5, **tol)
        return m.z - np.array([2 * center - z[0], -z[1]]), m.jacobian + np.eye(2), dp, m
    m, dp = period_map(params, z, 1.0, **tol)
    return m.z - z, m.jacobian - np.eye(2), dp, m


#: the loosest integration tolerance of an early Newton iteration
LOOSEST_RTOL = 1e-6


def _newton(residual, z0, tol, max_iter, rtol):
    """Damped, inexact Newton on residual(z, rtol) -> (r, dr/dz, map result).

    Early iterations integrate at a tolerance tied to the residual,
    rtol_k = clip(1e-3 |r_k|, rtol, LOOSEST_RTOL), which costs fewer steps while the
    Newton error dominates; a residual below ``tol`` is accepted only when it was
    computed at the final tolerance ``rtol``.
    Returns (z, |r|, iterations, converged, message, map result at z).
    """
    z = np.asarray(z0, dtype=float).copy()
    acc = LOOSEST_RTOL
    r, J, m = residual(z, acc)
    norm = float(np.linalg.norm(r))
    it = 0
    while True:
        if norm < tol:
            if acc <= rtol:
                return z, norm, it, True, "converged", m
            acc = rtol                                   # confirm at the final tolerance
            r, J, m = residual(z, acc)
            norm = float(np.linalg.norm(r))
            continue
        if it >= max_iter:
            return z, norm, it, False, f"no convergence in {max_iter} Newton iterations", m
        it += 1
        try:
            dz = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return z, norm, it, False, "singular Jacobian in Newton's method", m
        acc = min(LOOSEST_RTOL, max(rtol, 1e-3 * norm))
        lam = 1.0
        while True:
            z_try = z + lam * dz
            try:
                r_try, J_try, m_try = residual(z_try, acc)
                n_try = float(np.linalg.norm(r_try))
            except IntegrationError:
                n_try = math.inf
            if n_try < (1 - 1e-4 * lam) * norm or n_try < tol:
                break
            lam *= 0.5
            if lam < 1e-4:
                return z, norm, it, False, "line search failed: no decrease of the residual", m
        z, r, J, m, norm = z_try, r_try, J_try, m_try, n_try


def _scaled(integ, rtol):
    """Integration settings at relative tolerance rtol (atol scaled alike)."""
    return {**integ, "rtol": rtol, "atol": integ["atol"] * rtol / integ["rtol"]}


def _solve(params, branch, guess, method, tol, max_iter, integ):
    center = CENTERS[branch]

    def residual(z, rtol):
        r, J, _, m = shooting_residual(params, z, method, center, **_scaled(integ, rtol))
        return r, J, m
    return _newton(residual, guess, tol, max_iter, integ["rtol"])


def find_orbit(params, branch="forward", guess=None, method="symmetric", tol=1e-10,
               max_iter=30, rtol=1e-11, atol=1e-13, homotopy_steps=12, max_steps=200_000):
    """A periodic orbit of the given branch, with its Floquet multipliers.

    method "symmetric" shoots on z(T/2) = S z(0) (symmetric forward or backward orbits,
    stable or not); "periodic" on F(z) - z = 0 (any orbit, e.g. asymmetric ones, from
    ``guess``).  Without a guess, Newton starts from (c, 0), and if that fails the orbit is
    followed from small beta (where (c, 0) is close) up to the requested beta.
    Non-convergence is reported in ``converged``/``message``, never returned as an answer.
    """
    params = validate.params(params)
    validate.choice("branch", branch, tuple(CENTERS))
    validate.choice("method", method, ("symmetric", "periodic"))
    guess = None if guess is None else validate.point("guess", guess)
    rtol, atol, tol = validate.tolerances(rtol, atol, tol)
    max_iter = validate.integer("max_iter", max_iter, 1, 1000)
    homotopy_steps = validate.integer("homotopy_steps", homotopy_steps, 0, 1000)
    max_steps = validate.integer("max_steps", max_steps, 1, validate.MAX_STEPS)
    integ = {"rtol": rtol, "atol": atol, "max_steps": max_steps}
    center = CENTERS[branch]
    start = np.array([center, 0.0]) if guess is None else np.asarray(guess, dtype=float)
    try:
        out = _solve(params, branch, start, method, tol, max_iter, integ)
        if not out[3] and guess is None and homotopy_steps > 0:
            out = _homotopy(params, branch, start, method, tol, max_iter, integ, homotopy_steps)
        z, norm, its, ok, msg, m = out
        return validate.branch_found(orbit_from_map(params, branch, method, z, m, norm, its,
                                                    ok, msg))
    except IntegrationError as exc:
        return _failed(params, branch, start, method, str(exc))


def _homotopy(params, branch, start, method, tol, max_iter, integ, steps):
    z, total = start, 0
    for beta in np.linspace(params.beta / steps, params.beta, steps):
        z, norm, its, ok, msg, m = _solve(params.replace(beta=beta), branch, z, method, tol,
                                          max_iter, integ)
        total += its
        if not ok:
            return z, norm, total, False, f"{msg} (while following beta up to {beta:g})", m
    return z, norm, total, True, "converged (followed from small beta)", m


def _failed(params, branch, z, method, message):
    nan2 = np.full(2, np.nan)
    return Orbit(params, branch, np.asarray(z, float), params.period, nan2.astype(complex),
                 math.nan, False, math.nan, math.nan, math.nan, math.nan, math.nan, 0, False,
                 message, np.full((2, 2), np.nan), method)


def orbit_from_map(params, branch, method, z, m, residual=0.0, iterations=0, converged=True,
                   message="converged"):
    """Multipliers, means and speed from the map ``m`` evaluated at z.

    Full-period shooting (method "periodic"): M, X and the means come from the
    full-period map.  Symmetric shooting: F = (S F_half)^2 with dS = -I, so M = M_half^2;
    xdot is invariant under the symmetry, so X = 2 x(T/2); and the means are exactly (c, 0).
    """
    if method == "symmetric":
        M, X = m.jacobian @ m.jacobian, 2 * m.x
        th_mean, ph_mean = CENTERS[branch], 0.0
    else:
        M, X = m.jacobian, m.x
        th_mean, ph_mean = wrap_angle(m.mean_theta, math.pi / 2), m.mean_phi
    mult = np.linalg.eigvals(M)
    mult = mult[np.argsort(-np.abs(mult))]
    rho = float(np.max(np.abs(mult)))
    z0 = np.array([wrap_angle(z[0], th_mean), z[1]])
    return Orbit(params, branch, z0, params.period, mult, rho, bool(converged and rho < 1),
                 float(th_mean), float(ph_mean), X / params.period, X, float(residual),
                 iterations, converged, message, M, method)

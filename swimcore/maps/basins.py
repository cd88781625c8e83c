"""Basins of attraction (Fig. 2(c)): a grid of initial conditions (theta0, phi0), each
followed period by period (stroboscopically) until it is captured by a known attractor
(theta modulo 2 pi), or until it has settled elsewhere, or until the period budget is
spent.  The grid is computed in parallel over all cores (numba prange), in chunks so that
a progress bar can follow it.

Capture: within ``capture`` of the attractor, or inside its linear capture region, the
ellipse e^T P e < R^2 (e = z - z*) of the Lyapunov function of its monodromy M
(M^T P M - P = -I, so that the linearised map decreases e^T P e).  R is chosen where the
nonlinear map decreases e^T P e too: checked on rings of points of the ellipse, each
integrated over one period at a tight tolerance, and halved until every one of them
does (``capture_regions``).  A trajectory is followed only until it enters the region,
not until it is within ``capture`` of the orbit: fewer periods for the same labels.
The trajectories integrate theta and phi alone (``integrate.REDUCED``), the error norm
over both."""

import itertools
import math

import numba
import numpy as np

from ..common import validate
from ..dynamics.integrate import N_VAR, REDUCED, SUCCESS, integrate_level
from ..dynamics.orbits import checked_orbit, find_orbit
from ..model.params import as_params
from .basin_result import MAX_PERIODS, NOT_CONVERGED, OTHER, REGION_AXIS, Basins


@numba.njit(cache=True)
def _angle_distance(a, b):
    d = (a - b + math.pi) % (2 * math.pi) - math.pi
    return abs(d)


@numba.njit(cache=True)
def _follow_regions(
    theta0,
    phi0,
    beta,
    gamma,
    omega,
    attractors,
    shapes,
    radii2,
    max_periods,
    capture,
    settle,
    rtol,
    atol,
):
    """Label of the attractor that (theta0, phi0) converges to, and the periods it took;
    captured within ``capture`` of attractor a, or where e^T shapes[a] e < radii2[a]."""
    T = 2 * math.pi / omega
    y = np.zeros(2)
    y[0], y[1] = theta0, phi0
    none_t, none_rows = np.empty(0), np.empty((0, N_VAR))
    prev0, prev1 = theta0, phi0
    n_regions = shapes.shape[0]
    zero = 0 * max_periods  # no literal constants as arguments (integrate.derivative)
    level, n_err, max_steps = REDUCED + zero, 2 + zero, 100000 + zero
    for k in range(1, max_periods + 1):
        y, status, _, _, _ = integrate_level(
            y, 0.0, T, beta, gamma, omega, level, n_err, rtol, atol, max_steps, none_t, none_rows
        )
        if status != SUCCESS:
            return NOT_CONVERGED, k
        for a in range(attractors.shape[0]):
            d0 = (y[0] - attractors[a, 0] + math.pi) % (2 * math.pi) - math.pi
            d1 = y[1] - attractors[a, 1]
            if abs(d0) < capture and abs(d1) < capture:
                return a, k
            if a < n_regions:
                v = (
                    shapes[a, 0, 0] * d0 * d0
                    + 2.0 * shapes[a, 0, 1] * d0 * d1
                    + shapes[a, 1, 1] * d1 * d1
                )
                if v < radii2[a]:
                    return a, k
        if _angle_distance(y[0], prev0) < settle and abs(y[1] - prev1) < settle:
            return OTHER, k
        prev0, prev1 = y[0], y[1]
    return NOT_CONVERGED, max_periods


@numba.njit(cache=True)
def _follow(theta0, phi0, beta, gamma, omega, attractors, max_periods, capture, settle, rtol, atol):
    """Label of the attractor that (theta0, phi0) converges to, and the periods it took
    (captured within ``capture`` of an attractor only)."""
    return _follow_regions(
        theta0,
        phi0,
        beta,
        gamma,
        omega,
        attractors,
        np.zeros((0, 2, 2)),
        np.zeros(0),
        max_periods,
        capture,
        settle,
        rtol,
        atol,
    )


@numba.njit(cache=True, parallel=True)
def _basin_chunk(
    thetas,
    phis,
    beta,
    gamma,
    omega,
    attractors,
    shapes,
    radii2,
    max_periods,
    capture,
    settle,
    rtol,
    atol,
    labels,
    periods,
):
    n = thetas.shape[0]
    for i in numba.prange(n):
        labels[i], periods[i] = _follow_regions(
            thetas[i],
            phis[i],
            beta,
            gamma,
            omega,
            attractors,
            shapes,
            radii2,
            max_periods,
            capture,
            settle,
            rtol,
            atol,
        )


def stable_orbits(params, strict=False):
    """The stable symmetric forward and backward orbits of params, by name.  ``strict``:
    an orbit that is not converged, or whose stability is marginal, raises RuntimeError
    (whether it is an attractor is not known); otherwise it is left out."""
    params = as_params(params)
    out = {}
    for branch in ("forward", "backward"):
        o = find_orbit(params, branch)
        if strict and o.stability in (None, "marginal"):
            why = (
                f"not converged: {o.message}"
                if not o.converged
                else (f"its stability is marginal, |rho - 1| within {o.stability_margin:.1e}")
            )
            at = ", ".join(f"{k} = {v:g}" for k, v in params.as_dict().items())
            raise RuntimeError(
                f"whether the {branch} orbit at {at} is an attractor is not "
                f"known ({why}), so its basin cannot be computed"
            )
        if o.converged and o.stable:
            out[branch] = o
    return out


#: rings and points per ring on which a capture region is checked
_RINGS, _RING_POINTS = (1.0, 0.75, 0.5, 0.25), 24


def lyapunov_shape(M):
    """P with M^T P M - P = -I (spectral radius of M < 1), normalised to its largest
    eigenvalue 1."""
    M = np.asarray(M, float)
    P = np.linalg.solve(np.kron(M.T, M.T) - np.eye(4), -np.eye(2).ravel()).reshape(2, 2)
    P = 0.5 * (P + P.T)
    return P / np.linalg.eigvalsh(P).max()


@numba.njit(cache=True)
def _decreases(points, z0, P, beta, gamma, omega, rtol, atol):
    """Whether e^T P e decreases over one period from each of z0 + points[i]."""
    T = 2 * math.pi / omega
    y = np.zeros(2)
    none_t, none_rows = np.empty(0), np.empty((0, N_VAR))
    zero = 0 * points.shape[0]  # no literal constants as arguments (integrate.derivative)
    level, n_err, max_steps = REDUCED + zero, 2 + zero, 100000 + zero
    for i in range(points.shape[0]):
        e0, e1 = points[i, 0], points[i, 1]
        y[0], y[1] = z0[0] + e0, z0[1] + e1
        y, status, _, _, _ = integrate_level(
            y, 0.0, T, beta, gamma, omega, level, n_err, rtol, atol, max_steps, none_t, none_rows
        )
        if status != SUCCESS:
            return False
        d0 = (y[0] - z0[0] + math.pi) % (2 * math.pi) - math.pi
        d1 = y[1] - z0[1]
        v0 = P[0, 0] * e0 * e0 + 2.0 * P[0, 1] * e0 * e1 + P[1, 1] * e1 * e1
        v1 = P[0, 0] * d0 * d0 + 2.0 * P[0, 1] * d0 * d1 + P[1, 1] * d1 * d1
        if not v1 < v0:
            return False
    return True


def capture_region(params, orbit, rtol=1e-10, atol=1e-12, halvings=12, exclude=()):
    """(P, R^2) of the orbit's linear capture region e^T P e < R^2 (module docstring);
    R^2 = 0 where none is found (then only the ``capture`` ball captures).  ``exclude``:
    the other attractors' points (theta, phi); the region reaches at most half way to each
    in its own metric, so that it never holds another attractor (the rings it is checked
    on can miss one: at gamma -> 0 the forward and backward orbits' points lie 4e-3 apart
    near theta = -pi/2, beta 6, omega 0.5, and the forward region swallowed the backward
    orbit's whole basin)."""
    params = as_params(params)
    orbit = checked_orbit("orbit", orbit, params)
    halvings = validate.integer("halvings", halvings, 0, 60)
    rtol, atol = validate.tolerances(rtol, atol)
    exclude = np.asarray(exclude, float).reshape(-1, 2)
    M = np.asarray(orbit.monodromy, float)
    if not (np.all(np.isfinite(M)) and orbit.spectral_radius < 1):
        return np.eye(2), 0.0
    P = lyapunov_shape(M)
    lam, vec = np.linalg.eigh(P)
    if not np.all(lam > 0):
        return np.eye(2), 0.0
    L_inv_T = vec / np.sqrt(lam)  # e = L^-T u has e^T P e = |u|^2
    R = REGION_AXIS * math.sqrt(lam.min())  # the largest semi-axis is REGION_AXIS
    z0 = np.asarray(orbit.z0, float)
    for other in exclude:
        d = np.array([math.remainder(other[0] - z0[0], 2 * math.pi), other[1] - z0[1]])
        R = min(R, 0.5 * math.sqrt(float(d @ P @ d)))
    angles = np.linspace(0.0, 2 * math.pi, _RING_POINTS, endpoint=False)
    units = np.concatenate(
        [ring * np.stack([np.cos(angles), np.sin(angles)], axis=1) for ring in _RINGS]
    )
    for _ in range(halvings):
        points = np.ascontiguousarray((R * units) @ L_inv_T.T)
        if _decreases(points, z0, P, *params.as_tuple(), rtol, atol):
            return P, R * R
        R *= 0.5
    return P, 0.0


def capture_regions(params, orbits, linear=True):
    """(points, shapes, radii^2) of the stable orbits (a dict name: Orbit): each one's
    linear capture region (``capture_region``, excluding the others; R^2 = 0 for all
    when not ``linear``)."""
    att = np.array([o.z0 for o in orbits.values()], dtype=float).reshape(-1, 2)
    shapes, radii2 = np.zeros((len(att), 2, 2)), np.zeros(len(att))
    if linear:
        for i, o in enumerate(orbits.values()):
            shapes[i], radii2[i] = capture_region(params, o, exclude=np.delete(att, i, axis=0))
    return att, shapes, radii2


def basins(
    params,
    grid=128,
    theta_range=(-math.pi, math.pi),
    phi_range=(-math.pi, math.pi),
    max_periods=200,
    capture=1e-3,
    settle=1e-9,
    rtol=1e-7,
    atol=1e-9,
    chunks=16,
    progress=True,
    linear_capture=True,
    model=None,
):
    """Basins of the stable forward and backward orbits on a grid of (theta0, phi0): grid N
    (N x N) or (N_theta, N_phi).
    ``linear_capture``: capture inside each orbit's linear capture region too (module
    docstring); False: only within ``capture`` of it.  Raises RuntimeError where either
    symmetric orbit cannot be computed or its stability is marginal (never an answer
    without an attractor that may be there).  ``model``: a swimcore.Model, ModelSpec or
    model file (None: the paper's); any other model's basins are N-dimensional, over
    (theta0, phi_1_0) with the other joints straight (chain_basins.py)."""
    params = as_params(params)
    grid = validate.grid_shape("grid", grid)
    theta_range = validate.interval("theta_range", theta_range)
    phi_range = validate.interval("phi_range", phi_range)
    max_periods = validate.integer("max_periods", max_periods, 1, MAX_PERIODS)
    capture = validate.positive("capture", capture, math.pi)
    settle = validate.positive("settle", settle, math.pi)
    rtol, atol = validate.tolerances(rtol, atol)
    chunks = validate.integer("chunks", chunks, 1)
    linear_capture, progress = (
        validate.flag("linear_capture", linear_capture),
        validate.flag("progress", progress),
    )
    if model is not None:
        from ..dynamics.nlink import as_model

        model = as_model(model)
        if not model.is_paper:
            from .chain_basins import chain_basins

            return chain_basins(
                params,
                model,
                grid,
                theta_range,
                phi_range,
                max_periods,
                capture,
                settle,
                rtol,
                atol,
                progress,
                linear_capture,
            )
    orbits = stable_orbits(params, strict=True)
    names = list(orbits)
    att, shapes, radii2 = capture_regions(params, orbits, linear_capture)
    th = np.linspace(*theta_range, grid[0])
    ph = np.linspace(*phi_range, grid[1])
    TH, PH = np.meshgrid(th, ph)
    flat_t, flat_p = TH.ravel(), PH.ravel()
    labels = np.full(flat_t.size, NOT_CONVERGED, dtype=np.int64)  # never uninitialised
    periods = np.zeros(flat_t.size, dtype=np.int64)
    bounds = np.linspace(0, flat_t.size, min(chunks, flat_t.size) + 1).astype(int)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=flat_t.size, desc="basins", unit="traj", leave=False)
    for a, b in itertools.pairwise(bounds):
        _basin_chunk(
            flat_t[a:b],
            flat_p[a:b],
            *params.as_tuple(),
            att,
            shapes,
            radii2,
            max_periods,
            capture,
            settle,
            rtol,
            atol,
            labels[a:b],
            periods[a:b],
        )
        if bar is not None:
            bar.update(b - a)
    if bar is not None:
        bar.close()
    return Basins(params, th, ph, labels.reshape(TH.shape), names, att, periods.reshape(TH.shape))

"""Basins of attraction of a model of the family other than the paper's: the
initial conditions z0 = (theta0, phi_1_0, 0, ..., 0), on a grid of (theta0, phi_1_0), the
joints beyond the first straight (for N = 2 the paper's (theta0, phi0) plane), each
followed period by period (stroboscopically, N-dimensional: the model's compiled flow) as
basins.py follows the paper's: captured within ``capture`` of a stable symmetric orbit
(every component, theta modulo 2 pi) or inside its linear capture region, settled
elsewhere, or not converged within the period budget.

The linear capture region is basins.py's in N dimensions: the ellipsoid e^T P e < R^2 of
the Lyapunov function of the orbit's monodromy M (M^T P M - P = -I), R halved until the
nonlinear map decreases e^T P e from every point checked on it (the ends of its N
principal axes and the diagonals between each pair of them, on rings of 1, 3/4, 1/2 and
1/4 of R).  The trajectories are followed in Python, one compiled integration per period.
"""

import itertools
import math
from dataclasses import dataclass

import numpy as np

from ..dynamics import nlink
from .basin_result import NOT_CONVERGED, OTHER, REGION_AXIS, Basins

_RINGS = (1.0, 0.75, 0.5, 0.25)


def plane(model):
    """What the grid of initial conditions is, in words (the output says it)."""
    n = model.n_links
    if n == 2:
        return "(theta0, phi0): the whole state of two links"
    rest = "phi_2" if n == 3 else f"phi_2..phi_{n - 1}"
    return f"(theta0, phi_1_0) with {rest} = 0 (the other joints straight)"


@dataclass
class ChainBasins(Basins):
    """Basins of an N-link model: ``phi`` is phi_1's axis, the other joints start at 0
    (``plane``); ``attractors`` holds each stable orbit's N-vector z0."""

    model: object = None

    def to_dict(self):
        d = super().to_dict()
        d.update(
            model=self.model.name,
            model_hash=self.model.content_hash,
            n_links=self.model.n_links,
            state_names=list(self.model.state_names),
            plane=plane(self.model),
        )
        return d


def stable_orbits(params, model, strict=False):
    """The stable forward and backward orbits of ``model`` at params, by name (as
    basins.stable_orbits: ``strict`` raises RuntimeError where one is not converged or
    its stability is marginal)."""
    out = {}
    for branch in ("forward", "backward"):
        o = nlink.find_orbit(params, branch, model=model)
        if strict and o.stability in (None, "marginal"):
            why = (
                f"not converged: {o.message}"
                if not o.converged
                else (f"its stability is marginal, |rho - 1| within {o.stability_margin:.1e}")
            )
            at = ", ".join(f"{k} = {v:g}" for k, v in params.as_dict().items())
            raise RuntimeError(
                f"whether the {branch} orbit of model {model.name!r} at {at} "
                f"is an attractor is not known ({why}), so its basin cannot "
                f"be computed"
            )
        if o.converged and o.stable:
            out[branch] = o
    return out


def _period(model, params, z, rtol, atol):
    """z after one period (None where the integration fails)."""
    flow = model.package.flow
    try:
        y, _ = nlink._integrate(model, params, z, params.period, flow.STATE, rtol, atol, 100_000)
    except nlink.IntegrationError:
        return None
    return y[: model.n_links]


def _offset(z, a):
    d = np.asarray(z, float) - a
    d[0] = math.remainder(d[0], 2 * math.pi)
    return d


def lyapunov_shape(M):
    """P with M^T P M - P = -I (spectral radius of M < 1), its largest eigenvalue 1
    (basins.lyapunov_shape for any N)."""
    M = np.asarray(M, float)
    n = len(M)
    P = np.linalg.solve(np.kron(M.T, M.T) - np.eye(n * n), -np.eye(n).ravel()).reshape(n, n)
    P = 0.5 * (P + P.T)
    return P / np.linalg.eigvalsh(P).max()


def capture_region(model, params, orbit, exclude, rtol=1e-10, atol=1e-12, halvings=12):
    """(P, R^2) of the orbit's linear capture region (module docstring); R^2 = 0 where none
    is found.  The region reaches at most half way to each point of ``exclude``."""
    M = np.asarray(orbit.monodromy, float)
    if not (np.all(np.isfinite(M)) and orbit.spectral_radius < 1):
        return np.eye(len(M)), 0.0
    P = lyapunov_shape(M)
    lam, vec = np.linalg.eigh(P)
    if not np.all(lam > 0):
        return np.eye(len(M)), 0.0
    z0 = np.asarray(orbit.z0, float)
    R = REGION_AXIS * math.sqrt(lam.min())
    for other in exclude:
        d = _offset(other, z0)
        R = min(R, 0.5 * math.sqrt(float(d @ P @ d)))
    n = len(M)
    axes = [np.eye(n)[i] for i in range(n)]
    units = [s * u for u in axes for s in (1, -1)]
    units += [
        (s * a + t * b) / math.sqrt(2)
        for a, b in itertools.combinations(axes, 2)
        for s in (1, -1)
        for t in (1, -1)
    ]
    L_inv_T = vec / np.sqrt(lam)  # e = L^-T u has e^T P e = |u|^2
    for _ in range(halvings):
        good = True
        for ring in _RINGS:
            for u in units:
                e = L_inv_T @ (ring * R * u)
                end = _period(model, params, z0 + e, rtol, atol)
                if end is None:
                    good = False
                    break
                d = _offset(end, z0)
                if not d @ P @ d < e @ P @ e:
                    good = False
                    break
            if not good:
                break
        if good:
            return P, R * R
        R *= 0.5
    return P, 0.0


def _follow(model, params, z, att, shapes, radii2, max_periods, capture, settle, rtol, atol):
    """(label, periods) of the initial condition z (basins._follow_regions in N dims)."""
    prev = z
    for k in range(1, max_periods + 1):
        z = _period(model, params, z, rtol, atol)
        if z is None:
            return NOT_CONVERGED, k
        for a in range(len(att)):
            d = _offset(z, att[a])
            if np.max(np.abs(d)) < capture or d @ shapes[a] @ d < radii2[a]:
                return a, k
        if np.max(np.abs(_offset(z, prev))) < settle:
            return OTHER, k
        prev = z
    return NOT_CONVERGED, max_periods


def chain_basins(
    params,
    model,
    grid=(32, 32),
    theta_range=(-math.pi, math.pi),
    phi_range=(-math.pi, math.pi),
    max_periods=200,
    capture=1e-3,
    settle=1e-9,
    rtol=1e-7,
    atol=1e-9,
    progress=True,
    linear_capture=True,
):
    """Basins of the stable forward and backward orbits of ``model`` on a grid (N_theta,
    N_phi) of (theta0, phi_1_0), the other joints straight (``plane``); called by basins.basins with
    its arguments checked (params a Params, model a Model).  Raises RuntimeError where
    either orbit cannot be computed or its stability is marginal."""
    orbits = stable_orbits(params, model, strict=True)
    th = np.linspace(*theta_range, grid[0])
    ph = np.linspace(*phi_range, grid[1])
    labels, periods, att = labelled(
        params,
        model,
        orbits,
        th,
        ph,
        max_periods,
        capture,
        settle,
        rtol,
        atol,
        linear_capture,
        progress,
    )
    return ChainBasins(params, th, ph, labels, list(orbits), att, periods, model=model)


def labelled(
    params,
    model,
    orbits,
    th,
    ph,
    max_periods,
    capture,
    settle,
    rtol,
    atol,
    linear_capture=True,
    progress=False,
):
    """(labels, periods, attractors' z0) of the initial conditions (th[j], ph[i], 0, ...,
    0) (``plane``) followed towards ``orbits`` ({name: stable orbit}, label = its index)
    (``chain_basins``; the basin atlas's tiles, basin_tile)."""
    n = model.n_links
    att = np.array([o.z0 for o in orbits.values()], dtype=float).reshape(-1, n)
    shapes, radii2 = np.zeros((len(att), n, n)), np.zeros(len(att))
    if linear_capture:
        for i, o in enumerate(orbits.values()):
            shapes[i], radii2[i] = capture_region(model, params, o, np.delete(att, i, axis=0))
    labels = np.full((len(ph), len(th)), NOT_CONVERGED, dtype=np.int64)
    periods = np.zeros((len(ph), len(th)), dtype=np.int64)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=labels.size, desc="basins", unit="traj", leave=False)
    for i, p1 in enumerate(ph):
        for j, t0 in enumerate(th):
            z = np.zeros(n)
            z[0], z[1] = t0, p1
            labels[i, j], periods[i, j] = _follow(
                model, params, z, att, shapes, radii2, max_periods, capture, settle, rtol, atol
            )
        if bar is not None:
            bar.update(len(th))
    if bar is not None:
        bar.close()
    return labels, periods, att

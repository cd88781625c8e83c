"""Basins of attraction (Fig. 2(c)): a grid of initial conditions (theta0, phi0), each
followed period by period (stroboscopically) until it is within ``capture`` of a known
attractor (theta modulo 2 pi), or until it has settled elsewhere, or until the period
budget is spent.  The grid is computed in parallel over all cores (numba prange), in
chunks so that a progress bar can follow it."""
import math
from dataclasses import dataclass

import numba
import numpy as np

from . import validate
from .integrate import N_STATE, N_VAR, SUCCESS, integrate
from .orbits import find_orbit
from .params import Params

NOT_CONVERGED, OTHER = -1, -2
#: the largest period budget per trajectory
MAX_PERIODS = 100_000


@numba.njit(cache=True)
def _angle_distance(a, b):
    d = (a - b + math.pi) % (2 * math.pi) - math.pi
    return abs(d)


@numba.njit(cache=True)
def _follow(theta0, phi0, beta, gamma, omega, attractors, max_periods, capture, settle,
            rtol, atol):
    """Label of the attractor that (theta0, phi0) converges to, and the periods it took."""
    T = 2 * math.pi / omega
    y = np.zeros(N_STATE)
    y[0], y[1] = theta0, phi0
    none_t, none_rows = np.empty(0), np.empty((0, N_VAR))
    prev0, prev1 = theta0, phi0
    for k in range(1, max_periods + 1):
        y, status, _, _, _ = integrate(y, 0.0, T, beta, gamma, omega, False, rtol, atol,
                                       100000, none_t, none_rows)
        if status != SUCCESS:
            return NOT_CONVERGED, k
        for a in range(attractors.shape[0]):
            if (_angle_distance(y[0], attractors[a, 0]) < capture
                    and abs(y[1] - attractors[a, 1]) < capture):
                return a, k
        if _angle_distance(y[0], prev0) < settle and abs(y[1] - prev1) < settle:
            return OTHER, k
        prev0, prev1 = y[0], y[1]
        y[2] = y[3] = y[4] = y[5] = 0.0
    return NOT_CONVERGED, max_periods


@numba.njit(cache=True, parallel=True)
def _basin_chunk(thetas, phis, beta, gamma, omega, attractors, max_periods, capture, settle,
                 rtol, atol, labels, periods):
    n = thetas.shape[0]
    for i in numba.prange(n):
        labels[i], periods[i] = _follow(thetas[i], phis[i], beta, gamma, omega, attractors,
                                        max_periods, capture, settle, rtol, atol)


@dataclass
class Basins:
    params: Params
    theta: np.ndarray               # grid axes
    phi: np.ndarray
    labels: np.ndarray              # (len(phi), len(theta)): attractor index, -1 or -2
    attractor_names: list
    attractors: np.ndarray          # z0 of each attractor
    periods: np.ndarray

    def fractions(self):
        n = self.labels.size
        out = {name: float(np.count_nonzero(self.labels == i)) / n
               for i, name in enumerate(self.attractor_names)}
        out["other"] = float(np.count_nonzero(self.labels == OTHER)) / n
        out["not_converged"] = float(np.count_nonzero(self.labels == NOT_CONVERGED)) / n
        return out

    def to_dict(self):
        return {**self.params.as_dict(), "grid": [len(self.theta), len(self.phi)],
                "theta_range": [float(self.theta[0]), float(self.theta[-1])],
                "phi_range": [float(self.phi[0]), float(self.phi[-1])],
                "attractors": {n: z.tolist() for n, z in zip(self.attractor_names,
                                                              self.attractors)},
                "fractions": self.fractions(),
                "mean_periods": float(self.periods.mean())}


def stable_attractors(params):
    """The stable symmetric forward and backward orbits of params, by name."""
    params = validate.params(params)
    names, zs = [], []
    for branch in ("forward", "backward"):
        o = find_orbit(params, branch)
        if o.converged and o.stable:
            names.append(branch)
            zs.append(o.z0)
    return names, np.array(zs).reshape(-1, 2)


def basins(params, grid=128, theta_range=(-math.pi, math.pi), phi_range=(-math.pi, math.pi),
           max_periods=200, capture=1e-3, settle=1e-9, rtol=1e-7, atol=1e-9, chunks=16,
           progress=True):
    """Basins of the stable forward and backward orbits on a grid x grid of (theta0, phi0)."""
    params = validate.params(params)
    grid = validate.integer("grid", grid, 2, validate.MAX_GRID)
    theta_range = validate.interval("theta_range", theta_range)
    phi_range = validate.interval("phi_range", phi_range)
    max_periods = validate.integer("max_periods", max_periods, 1, MAX_PERIODS)
    capture = validate.positive("capture", capture, math.pi)
    settle = validate.positive("settle", settle, math.pi)
    rtol, atol = validate.tolerances(rtol, atol)
    chunks = validate.integer("chunks", chunks, 1)
    names, att = stable_attractors(params)
    th = np.linspace(*theta_range, grid)
    ph = np.linspace(*phi_range, grid)
    TH, PH = np.meshgrid(th, ph)
    flat_t, flat_p = TH.ravel(), PH.ravel()
    labels = np.full(flat_t.size, NOT_CONVERGED, dtype=np.int64)   # never uninitialised
    periods = np.zeros(flat_t.size, dtype=np.int64)
    bounds = np.linspace(0, flat_t.size, min(chunks, flat_t.size) + 1).astype(int)
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=flat_t.size, desc="basins", unit="traj", leave=False)
    for a, b in zip(bounds[:-1], bounds[1:]):
        _basin_chunk(flat_t[a:b], flat_p[a:b], *params.as_tuple(), att, max_periods, capture,
                     settle, rtol, atol, labels[a:b], periods[a:b])
        if bar is not None:
            bar.update(b - a)
    if bar is not None:
        bar.close()
    return Basins(params, th, ph, labels.reshape(grid, grid), names, att,
                  periods.reshape(grid, grid))

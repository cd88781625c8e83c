"""Trajectories of the full model (Eq. 4, Eq. 25) for plotting and convergence checks."""
from dataclasses import dataclass

import numpy as np

from .integrate import SUCCESS, run
from .params import Params


@dataclass
class Trajectory:
    t: np.ndarray
    theta: np.ndarray
    phi: np.ndarray
    x: np.ndarray
    y: np.ndarray
    success: bool
    message: str


def simulate(params, z0, periods, samples_per_period=200, rtol=1e-10, atol=1e-12,
             max_steps=2_000_000):
    """Integrate from z0 = (theta0, phi0), x = y = 0, over ``periods`` forcing periods.

    Samples fall at t = k T / samples_per_period exactly (steps are clipped to them).
    A failed integration is reported in ``success``/``message``; samples after the
    failure are NaN.
    """
    params = params if isinstance(params, Params) else Params(**params)
    if not (periods > 0):
        raise ValueError(f"periods must be > 0, got {periods!r}")
    if int(samples_per_period) < 1:
        raise ValueError(f"samples_per_period must be >= 1, got {samples_per_period!r}")
    t1 = periods * params.period
    n = int(round(periods * samples_per_period)) + 1
    ts = np.linspace(0.0, t1, n)
    r = run(params, np.asarray(z0, dtype=float), t1, rtol=rtol, atol=atol,
            max_steps=max_steps, t_samples=ts)
    s = r["samples"]
    return Trajectory(ts, s[:, 0], s[:, 1], s[:, 2], s[:, 3], r["status"] == SUCCESS,
                      r["message"])

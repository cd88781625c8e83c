"""Trajectories of the full model (Eq. 4, Eq. 25) for plotting and convergence checks, for
the paper's model (integrate.py's sampled run) and any model of the family (its package's
compiled flow, one call per sampling interval: nlink.py)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..common import validate
from ..model.model import ModelLike
from ..model.params import ParamsLike, as_params
from .integrate import SUCCESS, run

#: at most this many periods, and this many samples in all (a 21-column float64 array)
MAX_PERIODS = 1e6
MAX_SAMPLES = 1_000_000


@dataclass
class Trajectory:
    """Samples at ``t``: theta (the head's angle), phi (the first joint's), the head's centre
    (x, y) and ``z``, the whole state (theta, phi_1, ..., phi_{N-1}) as an (n, N) array."""

    t: NDArray[np.float64]
    theta: NDArray[np.float64]
    phi: NDArray[np.float64]
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    success: bool
    message: str
    z: NDArray[np.float64] | None = None


def simulate(
    params: ParamsLike,
    z0: ArrayLike,
    periods: float,
    samples_per_period: int = 200,
    rtol: float = 1e-10,
    atol: float = 1e-12,
    max_steps: int = 2_000_000,
    model: ModelLike | None = None,
) -> Trajectory:
    """Integrate from z0 = (theta0, phi0) (N values for an N-link model), x = y = 0, over
    ``periods`` forcing periods.

    Samples fall at t = k T / samples_per_period exactly (steps are clipped to them).
    A failed integration is reported in ``success``/``message``; samples after the
    failure are NaN.  ``model``: a swimcore.Model, ModelSpec or model file (None: the
    paper's); ``max_steps`` bounds the steps of the whole run for every model.
    """
    from .nlink import as_model

    params = as_params(params)
    model = None if model is None else as_model(model)
    n_links = 2 if model is None else model.n_links
    z0 = validate.point("z0", z0, n_links)
    periods = validate.positive("periods", periods, MAX_PERIODS)
    samples_per_period = validate.integer("samples_per_period", samples_per_period, 1, MAX_SAMPLES)
    rtol, atol = validate.tolerances(rtol, atol)
    max_steps = validate.integer("max_steps", max_steps, 1, validate.MAX_STEPS)
    n = max(1, int(round(periods * samples_per_period))) + 1  # always t = 0 and the end
    if n > MAX_SAMPLES:
        raise ValueError(
            f"periods * samples_per_period must be at most {MAX_SAMPLES}, got "
            f"{validate.show(periods * samples_per_period)}"
        )
    t1 = periods * params.period
    if not np.isfinite(t1):
        raise ValueError(f"periods * T = {validate.show(t1)} is not a finite time")
    ts = np.linspace(0.0, t1, n)
    if model is not None and not model.is_paper:
        from .nlink import sampled_run

        z, xy, success, message = sampled_run(model, params, z0, ts, rtol, atol, max_steps)
        return Trajectory(ts, z[:, 0], z[:, 1], xy[:, 0], xy[:, 1], success, message, z)
    r = run(params, z0, t1, rtol=rtol, atol=atol, max_steps=max_steps, t_samples=ts)
    s = r["samples"]
    return Trajectory(
        ts,
        s[:, 0],
        s[:, 1],
        s[:, 2],
        s[:, 3],
        r["status"] == SUCCESS,
        r["message"],
        s[:, :2].copy(),
    )

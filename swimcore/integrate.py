"""Adaptive DOP853 integration (8th order, embedded 5th/3rd-order error estimate, as
scipy's DOP853) of the full model and its variational equations, compiled with numba.

State without variations (``N_STATE`` = 6 entries): theta, phi, x, y, int theta dt,
int phi dt.  With variations (``N_VAR`` = 22): theta, phi, the monodromy Phi = dz/dz0
(2x2, row-major), the sensitivities S = dz/dp (2x3, p = (beta, gamma, omega)), then x,
y, int theta dt, int phi dt, dx/dz0 (2), dx/dp (3) and int tr J dt:

    Phi' = J Phi,  S' = J S + P,  (dx/dz0)' = Jx Phi,  (dx/dp)' = Jx S + Px,
    (log det Phi)' = tr J   (Liouville: det Phi = exp(int tr J dt), which stays
                             representable where det Phi itself underflows)

with J, P, Jx, Px from generated/variational.py.  The error norm covers every
integrated component (mixed rtol/atol), so the monodromy is as accurate as the state.
The components that the right-hand side reads come first (``N_FEEDBACK``); the others
are quadratures, whose intermediate Runge-Kutta stage values are never needed.
"""
import numba
import numpy as np

from generated.model import rhs
from generated.variational import rhs_variational

from generated.dop853 import C, N_STAGES, error_norm, solution, stage

N_STATE = 6
N_VAR = 22
N_FEEDBACK = {False: 2, True: 12}
#: where each quantity sits in the state with variations
I_PHI, I_S, I_X, I_MEAN, I_DXDZ, I_DXDP, I_LOGDET = 2, 6, 12, 14, 16, 18, 21

#: integration status codes
SUCCESS, MAX_STEPS, STEP_TOO_SMALL, NOT_FINITE = 0, 1, 2, 3
STATUS_MESSAGES = {SUCCESS: "integration succeeded",
                   MAX_STEPS: "integration stopped: maximum number of steps reached",
                   STEP_TOO_SMALL: "integration stopped: step size underflow",
                   NOT_FINITE: "integration stopped: the solution is not finite"}


@numba.njit(cache=True, error_model="numpy")
def derivative(t, y, beta, gamma, omega, out, row, variational):
    """Right-hand side of the augmented system into out[row] (only the first N_STATE
    entries if not variational).  A row index rather than a row view: no array view is
    created (and reference-counted) per evaluation."""
    if not variational:
        f = rhs(t, y[0], y[1], beta, gamma, omega)
        out[row, 0], out[row, 1], out[row, 2], out[row, 3] = f[0], f[1], f[2], f[3]
        out[row, 4], out[row, 5] = y[0], y[1]
        return
    r = rhs_variational(t, y[0], y[1], beta, gamma, omega)
    out[row, 0], out[row, 1] = r[0], r[1]
    out[row, 12], out[row, 13], out[row, 14], out[row, 15] = r[2], r[3], y[0], y[1]
    j00, j01, j10, j11, jx0, jx1 = r[4], r[5], r[6], r[7], r[8], r[9]
    out[row, 21] = j00 + j11
    # Phi' = J Phi, (dx/dz0)' = Jx Phi
    for k in range(2):
        p0, p1 = y[2 + k], y[4 + k]
        out[row, 2 + k] = j00 * p0 + j01 * p1
        out[row, 4 + k] = j10 * p0 + j11 * p1
        out[row, 16 + k] = jx0 * p0 + jx1 * p1
    # S' = J S + P, (dx/dp)' = Jx S + Px
    for k in range(3):
        s0, s1 = y[6 + k], y[9 + k]
        out[row, 6 + k] = j00 * s0 + j01 * s1 + r[10 + k]
        out[row, 9 + k] = j10 * s0 + j11 * s1 + r[13 + k]
        out[row, 18 + k] = jx0 * s0 + jx1 * s1 + r[16 + k]


@numba.njit(cache=True, error_model="numpy")
def integrate(y0, t0, t1, beta, gamma, omega, variational, rtol, atol, max_steps, t_samples,
              samples):
    """Integrate the augmented system from t0 to t1 (> t0).

    Steps are clipped to land on each of ``t_samples`` (increasing, inside [t0, t1]);
    the state there is written to the rows of ``samples``.  Returns
    (y(t1), status, accepted steps, rejected steps, right-hand-side evaluations).
    """
    # two specialisations, so that the dimensions are compile-time constants in each
    if variational:
        return _integrate(y0, t0, t1, beta, gamma, omega, True, N_VAR, 12, rtol, atol,
                          max_steps, t_samples, samples)
    return _integrate(y0, t0, t1, beta, gamma, omega, False, N_STATE, 2, rtol, atol,
                      max_steps, t_samples, samples)


@numba.njit(cache=True, error_model="numpy")
def _integrate(y0, t0, t1, beta, gamma, omega, variational, n, n_feedback, rtol, atol,
               max_steps, t_samples, samples):
    y = y0[:n].copy()
    K = np.empty((N_STAGES + 1, n))
    tmp = np.empty(n)             # stage input; after the last stage, the new solution
    t = t0
    derivative(t, y, beta, gamma, omega, K, 0, variational)
    nfev = 1
    # initial step (Hairer-Wanner's heuristic, simplified)
    d0, d1 = 0.0, 0.0
    for i in range(n):
        sc = atol + rtol * abs(y[i])
        d0 += (y[i] / sc) ** 2
        d1 += (K[0, i] / sc) ** 2
    d0, d1 = np.sqrt(d0 / n), np.sqrt(d1 / n)
    h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h = min(h, (t1 - t0) * 0.1)
    accepted, rejected = 0, 0
    next_sample = 0
    n_samples = t_samples.shape[0]
    while next_sample < n_samples and t_samples[next_sample] <= t:
        samples[next_sample, :n] = y
        next_sample += 1
    status = SUCCESS
    while t < t1:
        if accepted + rejected >= max_steps:
            status = MAX_STEPS
            break
        target = t1 if next_sample >= n_samples else min(t1, t_samples[next_sample])
        clipped = t + h >= target
        if clipped:
            h = target - t
        if h <= 1e-14 * max(1.0, abs(t)):
            status = STEP_TOO_SMALL
            break
        # one call site of the right-hand side for all stages (each call site is compiled
        # with the right-hand side inlined; twelve of them take half a minute to compile)
        for s in range(1, N_STAGES + 1):
            if s < N_STAGES:
                stage(s, y, h, K, tmp, n_feedback)
                ts = t + C[s] * h
            else:
                solution(y, h, K, tmp, n)
                ts = t + h
            derivative(ts, tmp, beta, gamma, omega, K, s, variational)
        nfev += N_STAGES
        err = error_norm(K, h, y, tmp, rtol, atol, n)
        if not np.isfinite(err):
            status = NOT_FINITE
            break
        if err <= 1.0:
            t = target if clipped else t + h
            for i in range(n):
                y[i] = tmp[i]
                K[0, i] = K[N_STAGES, i]            # first same as last
            accepted += 1
            if clipped and next_sample < n_samples and t >= t_samples[next_sample]:
                samples[next_sample, :n] = y
                next_sample += 1
            factor = 10.0 if err == 0.0 else min(10.0, 0.9 * err ** (-1.0 / 8.0))
        else:
            rejected += 1
            factor = max(0.2, 0.9 * err ** (-1.0 / 8.0))
        h = h * factor
    return y, status, accepted, rejected, nfev


def initial_state(z0, variational):
    """Augmented initial state for z0 = (theta0, phi0): x = y = 0, Phi = I, the rest 0."""
    y0 = np.zeros(N_VAR if variational else N_STATE)
    y0[0], y0[1] = z0
    if variational:
        y0[I_PHI] = y0[I_PHI + 3] = 1.0
    return y0


_NO_SAMPLES = np.empty(0)
_NO_SAMPLE_ROWS = np.empty((0, N_VAR))


def run(params, z0, t1, variational=False, rtol=1e-10, atol=1e-12, max_steps=200_000,
        t_samples=None, t0=0.0):
    """Integrate from t0 to t1 (forcing phase 0 at t = 0) and return a result dict."""
    if t_samples is None:
        ts, rows = _NO_SAMPLES, _NO_SAMPLE_ROWS
    else:
        ts = np.ascontiguousarray(t_samples, dtype=float)
        rows = np.full((ts.shape[0], N_VAR), np.nan)
    y, status, acc, rej, nfev = integrate(initial_state(z0, variational), float(t0), float(t1),
                                          *params.as_tuple(), variational, float(rtol),
                                          float(atol), int(max_steps), ts, rows)
    return {"y": y, "status": int(status), "message": STATUS_MESSAGES[int(status)],
            "accepted": int(acc), "rejected": int(rej), "nfev": int(nfev),
            "samples": rows[:, :N_STATE] if t_samples is not None else None}

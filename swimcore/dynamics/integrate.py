"""Adaptive DOP853 integration (8th order, embedded 5th/3rd-order error estimate, as
scipy's DOP853) of the full model and its variational equations, compiled with numba.

What is integrated is chosen by a ``level``; each level's state is a prefix of the
next, so a caller integrates only what it needs:

- ``STATE`` (``N_STATE`` = 6 entries): theta, phi, x, y, int theta dt, int phi dt
  (its own layout, without variations; ``REDUCED``: theta and phi alone);
- ``MONODROMY`` (7): theta, phi, the monodromy Phi = dz/dz0 (2x2, row-major) and
  int tr J dt (Newton on the shooting conditions, Floquet multipliers);
- ``QUADRATURES`` (11): + x, y, int theta dt, int phi dt (the converged orbit);
- ``SENSITIVITY`` (17): + the sensitivities S = dz/dp (2x3, p = (beta, gamma, omega))
  (continuation tangents, dG/dlam);
- ``FULL`` (``N_VAR`` = 22): + dx/dz0 (2), dx/dp (3):

    Phi' = J Phi,  S' = J S + P,  (dx/dz0)' = Jx Phi,  (dx/dp)' = Jx S + Px,
    (log det Phi)' = tr J   (Liouville: det Phi = exp(int tr J dt), which stays
                             representable where det Phi itself underflows)

with J, P, Jx, Px from generated/variational.py.  The error norm covers the first
``n_err`` components (mixed rtol/atol): the state and the monodromy (``N_ERR_MONODROMY``)
by default for the variational levels, never the quadratures (x, y, the means, int tr J),
whose errors follow the state's.  The components that the right-hand side reads come
first; the others are quadratures, whose intermediate Runge-Kutta stage values are never
needed.  One compiled kernel serves every level (the level is a run-time argument): one
specialisation, and one call site of each right-hand side, but for ``rhs_variational``'s
second at QUADRATURES (the converged orbit's evaluation, where the compiler drops the
derivatives of x and the sensitivities it does not use: a fifth of that evaluation).
"""

import numba
import numpy as np

from generated.dop853 import N_STAGES, C, error_norm, solution, stage
from generated.model import rhs
from generated.variational import rhs_monodromy, rhs_variational

#: levels: what is integrated (REDUCED: theta and phi alone, for basins)
STATE, MONODROMY, QUADRATURES, SENSITIVITY, FULL, REDUCED = 0, 1, 2, 3, 4, 5
#: entries of each level's state, and how many of them the right-hand side reads
N_LEVEL = (6, 7, 11, 17, 22, 2)
N_FEEDBACK_LEVEL = (2, 6, 6, 17, 17, 2)
N_STATE = 6
N_VAR = 22
#: where each quantity sits in the state with variations
I_PHI, I_LOGDET, I_X, I_MEAN, I_S, I_DXDZ, I_DXDP = 2, 6, 7, 9, 11, 17, 19
#: error norm over the state and the monodromy (a level without it: over N_LEVEL's entries)
N_ERR_MONODROMY = 6

#: integration status codes
SUCCESS, MAX_STEPS, STEP_TOO_SMALL, NOT_FINITE = 0, 1, 2, 3
STATUS_MESSAGES = {
    SUCCESS: "integration succeeded",
    MAX_STEPS: "integration stopped: maximum number of steps reached",
    STEP_TOO_SMALL: "integration stopped: step size underflow",
    NOT_FINITE: "integration stopped: the solution is not finite",
}


@numba.njit(cache=True, error_model="numpy", inline="always")
def _monodromy_derivative(y, out, row, f0, f1, j00, j01, j10, j11):
    """out[row, :7] = (f, J Phi, tr J): Phi' = J Phi, (log det Phi)' = tr J."""
    out[row, 0], out[row, 1] = f0, f1
    out[row, 6] = j00 + j11
    for k in range(2):
        p0, p1 = y[2 + k], y[4 + k]
        out[row, 2 + k] = j00 * p0 + j01 * p1
        out[row, 4 + k] = j10 * p0 + j11 * p1


# One specialisation of each kernel: numba compiles a callee again for every literal
# constant a compiled caller passes it (derivative(..., 0, level) and (..., s, level)
# would be two copies of the right-hand side), so the callers pass variables, e.g.
# ``level * 0`` rather than 0.  (Explicit signatures would do it too, but they compile,
# or load, at import: 0.6 s more for every command.)
@numba.njit(cache=True, error_model="numpy")
def derivative(t, y, beta, gamma, omega, out, row, level):
    """Right-hand side of the augmented system of ``level`` into out[row] (a row index
    rather than a row view: no array view is created, and reference-counted, per
    evaluation)."""
    if level == STATE or level == REDUCED:  # noqa: SIM109 (two integer compares in the kernel)
        f = rhs(t, y[0], y[1], beta, gamma, omega)
        out[row, 0], out[row, 1] = f[0], f[1]
        if level == STATE:
            out[row, 2], out[row, 3], out[row, 4], out[row, 5] = f[2], f[3], y[0], y[1]
    elif level == MONODROMY:
        m = rhs_monodromy(t, y[0], y[1], beta, gamma, omega)
        _monodromy_derivative(y, out, row, m[0], m[1], m[2], m[3], m[4], m[5])
    elif level == QUADRATURES:
        # a call site of its own: the compiler drops the outputs it does not use (the
        # derivatives of x and the sensitivities); the same operations on the rest, so
        # the same bits as the other variational levels
        r = rhs_variational(t, y[0], y[1], beta, gamma, omega)
        _monodromy_derivative(y, out, row, r[0], r[1], r[4], r[5], r[6], r[7])
        out[row, 7], out[row, 8], out[row, 9], out[row, 10] = r[2], r[3], y[0], y[1]
    else:
        r = rhs_variational(t, y[0], y[1], beta, gamma, omega)
        j00, j01, j10, j11, jx0, jx1 = r[4], r[5], r[6], r[7], r[8], r[9]
        _monodromy_derivative(y, out, row, r[0], r[1], j00, j01, j10, j11)
        out[row, 7], out[row, 8], out[row, 9], out[row, 10] = r[2], r[3], y[0], y[1]
        # S' = J S + P
        for k in range(3):
            s0, s1 = y[11 + k], y[14 + k]
            out[row, 11 + k] = j00 * s0 + j01 * s1 + r[10 + k]
            out[row, 14 + k] = j10 * s0 + j11 * s1 + r[13 + k]
        if level == FULL:
            # (dx/dz0)' = Jx Phi, (dx/dp)' = Jx S + Px
            for k in range(2):
                out[row, 17 + k] = jx0 * y[2 + k] + jx1 * y[4 + k]
            for k in range(3):
                out[row, 19 + k] = jx0 * y[11 + k] + jx1 * y[14 + k] + r[16 + k]


@numba.njit(cache=True, error_model="numpy")
def integrate(
    y0, t0, t1, beta, gamma, omega, variational, rtol, atol, max_steps, t_samples, samples
):
    """Integrate the STATE (``variational`` False) or FULL system from t0 to t1 (> t0),
    the error norm over every component (``integrate_level`` chooses both)."""
    level = FULL if variational else STATE
    return integrate_level(
        y0,
        t0,
        t1,
        beta,
        gamma,
        omega,
        level,
        N_LEVEL[level],
        rtol,
        atol,
        max_steps,
        t_samples,
        samples,
    )


@numba.njit(cache=True, error_model="numpy")
def integrate_level(
    y0, t0, t1, beta, gamma, omega, level, n_err, rtol, atol, max_steps, t_samples, samples
):
    """Integrate the augmented system of ``level`` from t0 to t1 (> t0), the error norm
    over its first ``n_err`` components.

    Steps are clipped to land on each of ``t_samples`` (increasing, inside [t0, t1]);
    the state there is written to the rows of ``samples``.  Returns
    (y(t1), status, accepted steps, rejected steps, right-hand-side evaluations).
    """
    n = N_LEVEL[level]
    n_feedback = N_FEEDBACK_LEVEL[level]
    n_err = min(max(n_err, 1), n)
    y = y0[:n].copy()
    K = np.empty((N_STAGES + 1, n))
    tmp = np.empty(n)  # stage input; after the last stage, the new solution
    t = t0
    first_row = level * 0  # not a literal: see derivative
    derivative(t, y, beta, gamma, omega, K, first_row, level)
    nfev = 1
    # initial step (Hairer-Wanner's heuristic, simplified)
    d0, d1 = 0.0, 0.0
    for i in range(n_err):
        sc = atol + rtol * abs(y[i])
        d0 += (y[i] / sc) ** 2
        d1 += (K[0, i] / sc) ** 2
    d0, d1 = np.sqrt(d0 / n_err), np.sqrt(d1 / n_err)
    h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h = min(h, (t1 - t0) * 0.1)
    accepted, rejected = 0, 0
    next_sample = 0
    n_samples = t_samples.shape[0]
    while next_sample < n_samples and t_samples[next_sample] <= t:
        for i in range(n):  # loops, not slices: no shape-checking code to compile
            samples[next_sample, i] = y[i]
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
            derivative(ts, tmp, beta, gamma, omega, K, s, level)
        nfev += N_STAGES
        err = error_norm(K, h, y, tmp, rtol, atol, n_err)
        if not np.isfinite(err):
            status = NOT_FINITE
            break
        if err <= 1.0:
            t = target if clipped else t + h
            for i in range(n):
                y[i] = tmp[i]
                K[0, i] = K[N_STAGES, i]  # first same as last
            accepted += 1
            if clipped and next_sample < n_samples and t >= t_samples[next_sample]:
                for i in range(n):
                    samples[next_sample, i] = y[i]
                next_sample += 1
            factor = 10.0 if err == 0.0 else min(10.0, 0.9 * err ** (-1.0 / 8.0))
        else:
            rejected += 1
            factor = max(0.2, 0.9 * err ** (-1.0 / 8.0))
        h = h * factor
    return y, status, accepted, rejected, nfev


def initial_state(z0, variational):
    """Augmented initial state for z0 = (theta0, phi0): x = y = 0, Phi = I, the rest 0.
    ``variational``: a level, or a bool (False: STATE, True: FULL)."""
    level = _level(variational)
    y0 = np.zeros(N_LEVEL[level])
    y0[0], y0[1] = z0
    if level != STATE and level != REDUCED:
        y0[I_PHI] = y0[I_PHI + 3] = 1.0
    return y0


def _level(variational):
    if isinstance(variational, (bool, np.bool_)):
        return FULL if variational else STATE
    return int(variational)


_NO_SAMPLES = np.empty(0)
_NO_SAMPLE_ROWS = np.empty((0, N_VAR))


def run(
    params,
    z0,
    t1,
    variational=False,
    rtol=1e-10,
    atol=1e-12,
    max_steps=200_000,
    t_samples=None,
    t0=0.0,
    n_err=None,
):
    """Integrate from t0 to t1 (forcing phase 0 at t = 0) and return a result dict.

    ``variational``: False (STATE), True (FULL) or a level; ``n_err``: the components in
    the error norm (by default every one for STATE, the state and the monodromy for the
    variational levels)."""
    level = _level(variational)
    if n_err is None:
        n_err = N_LEVEL[level] if level in (STATE, REDUCED) else N_ERR_MONODROMY
    if t_samples is None:
        ts, rows = _NO_SAMPLES, _NO_SAMPLE_ROWS
    else:
        ts = np.ascontiguousarray(t_samples, dtype=float)
        rows = np.full((ts.shape[0], N_VAR), np.nan)
    y, status, acc, rej, nfev = integrate_level(
        initial_state(z0, level),
        float(t0),
        float(t1),
        *params.as_tuple(),
        level,
        int(n_err),
        float(rtol),
        float(atol),
        int(max_steps),
        ts,
        rows,
    )
    return {
        "y": y,
        "status": int(status),
        "message": STATUS_MESSAGES[int(status)],
        "accepted": int(acc),
        "rejected": int(rej),
        "nfev": int(nfev),
        "samples": rows[:, :N_STATE] if t_samples is not None else None,
    }

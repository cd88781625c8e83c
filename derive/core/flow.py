"""The compiled flow of a model's package (``flow.py``): an adaptive DOP853
integration (generated/dop853.py's stage, solution and error helpers, which take the
number of components) of z = (theta, phi_1..phi_{N-1}), x, y, the means of z, the
monodromy Phi = dz/dz0 (N x N) with log det Phi (Liouville), and optionally
S = dz/d(beta, gamma, omega), dx/dz0 and dx/dp.

The integrator is compiled code that imports the model's right-hand sides at module level:
numba does not cache a function that takes another compiled function as an argument (a
cache miss in every process, measured), so each package carries its own kernel, rendered
here from one template.  The layout and the levels are those of
swimcore/dynamics/integrate.py for N = 2 (the paper's model); for N links

    z [0, N), Phi [N, N + N^2) row-major, log det Phi, x, y, int z dt (N), S (N x 3),
    dx/dz0 (N), dx/dp (3)

and each level's state is a prefix of the next (STATE has its own layout: z, x, y,
int z dt).  MODEL adds dz/dq (N x P, row-major) and dx/dq (P) after them, q the P model
parameters (family.model_parameter_names), from rhs_model_sensitivities:
(dz/dq)' = J dz/dq + dzdot/dq and (dx/dq)' = Jx dz/dq + dxdot/dq at fixed t1.

Every function takes q, a float64 array of the P model parameters, last: a parametric
package's right-hand sides read it (family.parametric_package: one package for every model
of N links), a model's own package has them compiled in as constants and ignores it.
"""

from string import Template

BODY = Template('''"""Adaptive DOP853 flow of the $n-link swimmer: z, x, y, the means, the monodromy with
log det (Liouville) and the sensitivities; the levels and layout of
swimcore/dynamics/integrate.py generalised to N = $n (derive/core/flow.py).  $how"""
import numba
import numpy as np

from generated.dop853 import C, N_STAGES, error_norm, solution, stage

from .model import rhs
from .sensitivities import rhs_model_sensitivities
from .variational import rhs_monodromy, rhs_variational

N = $n
#: the model parameters q (family.model_parameter_names)
P = $p
PARAMETRIC = $parametric
#: levels: what is integrated (REDUCED: z alone; MODEL: FULL and dz/dq, dx/dq)
STATE, MONODROMY, QUADRATURES, SENSITIVITY, FULL, REDUCED, MODEL = 0, 1, 2, 3, 4, 5, 6
#: where each quantity sits in the state with variations
I_PHI = N
I_LOGDET = N + N * N
I_X = I_LOGDET + 1
I_MEAN = I_X + 2
I_S = I_MEAN + N
I_DXDZ = I_S + 3 * N
I_DXDP = I_DXDZ + N
N_VAR = I_DXDP + 3
I_SQ = N_VAR
I_DXDQ = I_SQ + N * P
N_MODEL = I_DXDQ + P
N_STATE = 2 * N + 2
N_LEVEL = (N_STATE, I_LOGDET + 1, I_S, I_DXDZ, N_VAR, N, N_MODEL)
#: the leading components that feed back into the derivative (dx/dz0, dx/dp do not,
#: but sit before dz/dq, which does)
N_FEEDBACK_LEVEL = (N, I_LOGDET, I_LOGDET, I_DXDZ, I_DXDZ, N, I_DXDQ)
N_ERR_MONODROMY = I_LOGDET
#: where J = d zdot / dz, Jx = d xdot / dz, P = d zdot / dp and Px start in rhs_variational
_J, _JX = N + 2, N + 2 + N * N
_P = _JX + N
_PX = _P + 3 * N

SUCCESS, MAX_STEPS, STEP_TOO_SMALL, NOT_FINITE = 0, 1, 2, 3


@numba.njit(cache=True, error_model="numpy", inline="always")
def _rhs(t, y, beta, gamma, omega, q):
    return rhs(t, $z, beta, gamma, omega$q)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _monodromy(t, y, beta, gamma, omega, q):
    return rhs_monodromy(t, $z, beta, gamma, omega$q)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _variational(t, y, beta, gamma, omega, q):
    return rhs_variational(t, $z, beta, gamma, omega$q)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _model_sensitivities(t, y, beta, gamma, omega, q):
    return rhs_model_sensitivities(t, $z, beta, gamma, omega$q)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _phi_derivative(y, out, row, r, j0):
    """out[row] gets zdot, Phi' = J Phi and (log det Phi)' = tr J (J at r[j0:], row-major)."""
    trace = 0.0
    for i in range(N):
        out[row, i] = r[i]
        trace += r[j0 + i * N + i]
        for k in range(N):
            acc = 0.0
            for j in range(N):
                acc += r[j0 + i * N + j] * y[I_PHI + j * N + k]
            out[row, I_PHI + i * N + k] = acc
    out[row, I_LOGDET] = trace


@numba.njit(cache=True, error_model="numpy")
def derivative(t, y, beta, gamma, omega, out, row, level, q):
    """Right-hand side of the augmented system of ``level`` into out[row]."""
    if level == STATE or level == REDUCED:
        f = _rhs(t, y, beta, gamma, omega, q)
        for i in range(N):
            out[row, i] = f[i]
        if level == STATE:
            out[row, N], out[row, N + 1] = f[N], f[N + 1]
            for i in range(N):
                out[row, N + 2 + i] = y[i]
    elif level == MONODROMY:
        _phi_derivative(y, out, row, _monodromy(t, y, beta, gamma, omega, q), N)
    else:
        r = _variational(t, y, beta, gamma, omega, q)
        _phi_derivative(y, out, row, r, _J)
        out[row, I_X], out[row, I_X + 1] = r[N], r[N + 1]
        for i in range(N):
            out[row, I_MEAN + i] = y[i]
        if level != QUADRATURES:
            # S' = J S + P
            for i in range(N):
                for k in range(3):
                    acc = r[_P + 3 * i + k]
                    for j in range(N):
                        acc += r[_J + i * N + j] * y[I_S + 3 * j + k]
                    out[row, I_S + 3 * i + k] = acc
            if level == FULL or level == MODEL:
                # (dx/dz0)' = Jx Phi, (dx/dp)' = Jx S + Px
                for k in range(N):
                    acc = 0.0
                    for j in range(N):
                        acc += r[_JX + j] * y[I_PHI + j * N + k]
                    out[row, I_DXDZ + k] = acc
                for k in range(3):
                    acc = r[_PX + k]
                    for j in range(N):
                        acc += r[_JX + j] * y[I_S + 3 * j + k]
                    out[row, I_DXDP + k] = acc
            if level == MODEL:
                # (dz/dq)' = J dz/dq + dzdot/dq, (dx/dq)' = Jx dz/dq + dxdot/dq
                rq = _model_sensitivities(t, y, beta, gamma, omega, q)
                for i in range(N + 1):
                    j0 = _J + i * N if i < N else _JX
                    base = I_SQ + P * i if i < N else I_DXDQ
                    for k in range(P):
                        acc = rq[P * i + k]
                        for j in range(N):
                            acc += r[j0 + j] * y[I_SQ + P * j + k]
                        out[row, base + k] = acc


@numba.njit(cache=True, error_model="numpy")
def integrate_level(y0, t0, t1, beta, gamma, omega, level, n_err, rtol, atol, max_steps, q):
    """Integrate the augmented system of ``level`` from t0 to t1 (> t0), the error norm
    over its first ``n_err`` components, at the model parameters q.  Returns (y(t1), status, accepted steps,
    rejected steps, right-hand-side evaluations)."""
    n = N_LEVEL[level]
    n_feedback = N_FEEDBACK_LEVEL[level]
    n_err = min(max(n_err, 1), n)
    y = y0[:n].copy()
    K = np.empty((N_STAGES + 1, n))
    tmp = np.empty(n)
    t = t0
    first_row = level * 0                    # not a literal: one specialisation
    derivative(t, y, beta, gamma, omega, K, first_row, level, q)
    nfev = 1
    d0, d1 = 0.0, 0.0
    for i in range(n_err):
        sc = atol + rtol * abs(y[i])
        d0 += (y[i] / sc) ** 2
        d1 += (K[0, i] / sc) ** 2
    d0, d1 = np.sqrt(d0 / n_err), np.sqrt(d1 / n_err)
    h = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h = min(h, (t1 - t0) * 0.1)
    accepted, rejected = 0, 0
    status = SUCCESS
    while t < t1:
        if accepted + rejected >= max_steps:
            status = MAX_STEPS
            break
        clipped = t + h >= t1
        if clipped:
            h = t1 - t
        if h <= 1e-14 * max(1.0, abs(t)):
            status = STEP_TOO_SMALL
            break
        for s in range(1, N_STAGES + 1):
            if s < N_STAGES:
                stage(s, y, h, K, tmp, n_feedback)
                ts = t + C[s] * h
            else:
                solution(y, h, K, tmp, n)
                ts = t + h
            derivative(ts, tmp, beta, gamma, omega, K, s, level, q)
        nfev += N_STAGES
        err = error_norm(K, h, y, tmp, rtol, atol, n_err)
        if not np.isfinite(err):
            status = NOT_FINITE
            break
        if err <= 1.0:
            t = t1 if clipped else t + h
            for i in range(n):
                y[i] = tmp[i]
                K[0, i] = K[N_STAGES, i]
            accepted += 1
            factor = 10.0 if err == 0.0 else min(10.0, 0.9 * err ** (-1.0 / 8.0))
        else:
            rejected += 1
            factor = max(0.2, 0.9 * err ** (-1.0 / 8.0))
        h = h * factor
    return y, status, accepted, rejected, nfev
''')


def render(n, comments, parametric=False):
    """The text of a package's flow.py for N links after ``comments`` (codegen.comments);
    ``parametric``: the right-hand sides take the model parameters q[0..P-1]."""
    z = ", ".join(f"y[{i}]" for i in range(n))
    p = 4 * n - 1  # N - 1 lengths, N - 2 stiffnesses, 2 N magnetisations,
    q = "".join(f", q[{k}]" for k in range(p)) if parametric else ""  # drag, ellipticity
    how = (
        "The model parameters q are run-time arguments (a parametric package)."
        if parametric
        else "The model's parameters are compiled in as constants (q, "
        "every function's last argument, is not read)."
    )
    return comments + "\n" + BODY.substitute(n=n, z=z, p=p, q=q, parametric=parametric, how=how)

"""The compiled part of an orbit tile (``tiles.orbit_tile``): the walk over the tile's points
in one call (the first predictor of each, its Newton solve, its Floquet values and its
amplitudes, written into the dataset's arrays), and the amplitudes of one symmetric orbit.

The walk runs from a point of the tile's walk order (rows from large to small omega, each
from small to large beta) until it meets a point it does not take: one whose first
predictor is no neighbour combination (no converged neighbour: a cold start) or starts
from a neighbour solved by multiple shooting (whose nodes start the next solve), or whose
Newton solve from it does not give a converged orbit on one segment (within the residual
and growth bounds of ``shooting.solve``, with representable multipliers).  There the
tile's Python loop (``find_orbit`` and ``shooting.solve`` with all their fallbacks) takes
that one point, and the walk goes on after it.  For the points it takes, the walk computes
what the Python loop computes: the same kernel (``shooting._newton_kernel``) from the same
predictor, so bit for bit the same nodes; the multipliers as floquet.py forms them
(``orbit_values``, tested against ``orbits.orbit_from_shooting``); the same amplitudes
(``amplitudes``, which the Python loop calls too); the same distance to the equilibria
theta = +-pi/2 of gamma = 0 as find_orbit's guard where it matters (``orbit_distance``).
"""

import math

import numba
import numpy as np

from ..dynamics.integrate import N_LEVEL, N_STATE, REDUCED, STATE, SUCCESS, integrate_level
from ..dynamics.orbits import STABILITY_MARGIN
from ..dynamics.shooting.kernel import _CONVERGED, DECAY_WEIGHT, _newton_kernel, floquet_values

#: the largest integration step budget of an amplitude integration
AMPLITUDE_MAX_STEPS = 200_000
#: samples of the half period in the distance to theta = +-pi/2 (orbits.equilibrium_distance)
EQUILIBRIUM_SAMPLES = 512
#: the integration step budget of that distance (orbits.equilibrium_distance: run's default)
EQUILIBRIUM_MAX_STEPS = 200_000
#: where cos(theta amplitude) exceeds this the orbit keeps that far from theta = +-pi/2
#: (``orbit_distance``), 1e5 times orbits.EQUILIBRIUM_RESOLUTION, far beyond the
#: amplitude's error (its rtol 1e-9): find_orbit's sampled distance is needed only below
EQUILIBRIUM_SCREEN = 1e-3


@numba.njit(cache=True)
def linspace(a, b, n):
    """np.linspace(a, b, n) by numpy's own formula (i * step + a, the end exact), so the
    sample times are those of numpy to the bit."""
    out = np.empty(n)
    step = (b - a) / (n - 1)
    for i in range(n):
        out[i] = i * step + a
    out[n - 1] = b
    return out


@numba.njit(cache=True)
def _peak(y):
    """The maximum of samples y, refined by a parabola through the largest and its
    neighbours (when it is not at an end)."""
    k = np.argmax(y)
    if k == 0 or k == y.size - 1:
        return y[k]
    a, b, c = y[k - 1], y[k], y[k + 1]
    curv = a - 2 * b + c
    return b - (c - a) ** 2 / (8 * curv) if curv < 0 else b


@numba.njit(cache=True, error_model="numpy")
def amplitudes(z0, center, half, beta, gamma, omega, n, rtol, atol, max_steps):
    """max |theta - c| and max |phi| of the symmetric orbit from z0 (nan where an
    integration fails).

    On a symmetric orbit z(t + T/2) = S z(t), so |theta - c| and |phi| are T/2-periodic:
    the half period (``half``) is sampled at n points, then the interval of the two
    samples beside each maximum is integrated again with 16 samples, and a parabola
    through the largest of those and its neighbours gives the peak."""
    level = REDUCED + 0 * n  # not literal constants (integrate.derivative)
    n_err = 2 + 0 * n
    ts = linspace(0.0, half, n + 1)
    rows = np.full((n + 1, N_STATE), np.nan)
    y0 = np.empty(2)
    y0[0], y0[1] = z0[0], z0[1]
    if (
        integrate_level(
            y0, 0.0, half, beta, gamma, omega, level, n_err, rtol, atol, max_steps, ts, rows
        )[1]
        != SUCCESS
    ):
        return math.nan, math.nan
    h = half / n
    out = np.empty(2)
    fine = np.empty((17, N_STATE))
    y = np.empty(n)
    for col in range(2):
        c = center if col == 0 else 0.0
        for i in range(n):  # samples 1..n; sample n ~ sample 0
            y[i] = abs(rows[i + 1, col] - c)
        k = np.argmax(y) + 1  # index into rows, 1..n
        fine_t = linspace(ts[k] - h, ts[k] + h, 17)
        fine[:] = np.nan
        y0[0], y0[1] = rows[k - 1, 0], rows[k - 1, 1]
        if (
            integrate_level(
                y0,
                fine_t[0],
                fine_t[16],
                beta,
                gamma,
                omega,
                level,
                n_err,
                rtol,
                atol,
                max_steps,
                fine_t,
                fine,
            )[1]
            != SUCCESS
        ):
            return math.nan, math.nan
        out[col] = _peak(np.abs(fine[:, col] - c))
    return out[0], out[1]


@numba.njit(cache=True, error_model="numpy")
def equilibrium_distance(z0, half, beta, gamma, omega, rtol, atol, samples, max_steps):
    """min |cos theta(t)| over the symmetric orbit from z0, its distance to the exact
    equilibria theta = +-pi/2 of gamma = 0 (nan where an integration fails): what
    ``orbits.equilibrium_distance`` computes (the half period sampled at ``samples``
    points, then the two intervals beside the smallest sample 64 times again, each
    integration of the STATE level from x = y = 0, as ``integrate.run`` starts it), so
    that the atlas flags (``unresolved``) exactly the orbits that find_orbit flags
    (``Orbit.unresolved``: below orbits.EQUILIBRIUM_RESOLUTION)."""
    level = STATE + 0 * samples  # not literal constants (integrate.derivative)
    n_err = N_LEVEL[STATE] + 0 * samples
    max_steps = max_steps + 0 * samples  # the walk passes module constants (literals)
    ts = linspace(0.0, half, samples + 1)
    rows = np.full((samples + 1, N_STATE), np.nan)
    y0 = np.zeros(N_STATE)
    y0[0], y0[1] = z0[0], z0[1]
    if (
        integrate_level(
            y0, 0.0, half, beta, gamma, omega, level, n_err, rtol, atol, max_steps, ts, rows
        )[1]
        != SUCCESS
    ):
        return math.nan
    c = np.abs(np.cos(rows[:, 0]))
    k = np.argmin(c)
    a, b = ts[max(k - 1, 0)], ts[min(k + 1, samples)]
    best = c[k]
    if a > 0:
        fine_t = linspace(a, b, 65)
        fine = np.full((65, N_STATE), np.nan)
        y0[:] = 0.0
        y0[0], y0[1] = rows[k - 1, 0], rows[k - 1, 1]
        if (
            integrate_level(
                y0, a, b, beta, gamma, omega, level, n_err, rtol, atol, max_steps, fine_t, fine
            )[1]
            == SUCCESS
        ):
            best = min(best, np.min(np.abs(np.cos(fine[:, 0]))))
    return best


@numba.njit(cache=True, error_model="numpy")
def orbit_distance(z0, theta_amplitude, half, beta, gamma, omega, rtol, atol):
    """The atlas's distance of the symmetric orbit from z0 to theta = +-pi/2: while
    |theta - c| <= A < pi/2 (A the theta amplitude, c = 0 or pi) min |cos theta| =
    cos A, which is used where it exceeds EQUILIBRIUM_SCREEN (there the orbit is
    resolved, whatever the amplitude's error); closer, or where the orbit may reach pi/2,
    ``equilibrium_distance`` as find_orbit computes it (its cost, 512 clipped steps per
    half period, four times a tile's solves, is spent only there)."""
    if theta_amplitude < 0.5 * math.pi:
        est = math.cos(theta_amplitude)
        if est > EQUILIBRIUM_SCREEN:
            return est
    return equilibrium_distance(
        z0, half, beta, gamma, omega, rtol, atol, EQUILIBRIUM_SAMPLES, EQUILIBRIUM_MAX_STEPS
    )


@numba.njit(cache=True)
def _first_predictor(ok, jb, io, betas, omegas, coef, at):
    """The first predictor of ``tiles._predictors`` for point (jb, io) into coef and at
    (the guess is sum coef[m] * z[at[m]]); returns the number of terms (0: none)."""
    nb, no = ok.shape

    def good(j, i):
        return 0 <= j < nb and 0 <= i < no and ok[j, i]

    left, up = good(jb - 1, io), good(jb, io + 1)
    if left and up and good(jb - 1, io + 1):
        coef[0], coef[1], coef[2] = 1.0, 1.0, -1.0
        at[0, 0], at[0, 1], at[1, 0], at[1, 1], at[2, 0], at[2, 1] = (
            jb - 1,
            io,
            jb,
            io + 1,
            jb - 1,
            io + 1,
        )
        return 3
    if left and good(jb - 2, io):
        s = (betas[jb] - betas[jb - 1]) / (betas[jb - 1] - betas[jb - 2])
        coef[0], coef[1] = 1.0 + s, -s
        at[0, 0], at[0, 1], at[1, 0], at[1, 1] = jb - 1, io, jb - 2, io
        return 2
    if up and good(jb, io + 2):
        s = (omegas[io] - omegas[io + 1]) / (omegas[io + 1] - omegas[io + 2])
        coef[0], coef[1] = 1.0 + s, -s
        at[0, 0], at[0, 1], at[1, 0], at[1, 1] = jb, io + 1, jb, io + 2
        return 2
    coef[0] = 1.0
    for j, i in ((jb - 1, io), (jb, io + 1), (jb + 1, io + 1), (jb - 1, io + 1)):
        if good(j, i):
            at[0, 0], at[0, 1] = j, i
            return 1
    best = -1
    for j in range(nb):  # the nearest converged point, first in order
        for i in range(no):
            if ok[j, i]:
                d = (j - jb) ** 2 + (i - io) ** 2
                if best < 0 or d < best:
                    best = d
                    at[0, 0], at[0, 1] = j, i
    return 1 if best >= 0 else 0


@numba.njit(cache=True, error_model="numpy")
def orbit_values(node, end, jac, logdet, center, floor_k):
    """What ``orbits.orbit_from_shooting`` and ``tiles.floquet_signs`` make of a converged
    single-shooting symmetric result (node z_0, end z(T/2), M_half = jac, int tr J dt,
    the noise floor): (log spectral radius, log of the other modulus, stability code
    (1 stable, 0 marginal, -1 unstable, 2 multipliers not representable), fixed-point
    index, leading multiplier's sign).  M = M_half^2 in log form
    (``shooting.kernel.floquet_values``, as ``find_orbit`` forms it)."""
    log1, log2, lead_re, lead_im, _, _, _, _, _, _, _ = floquet_values(jac, logdet, True)
    if not math.isfinite(log1):
        return log1, log2, 2, 0, 0
    # the Floquet error (orbits._floquet_error, K = 1): noise floor + |J^-1 r|,
    # J = M_half + I (dS = -I), r = z(T/2) - S z_0
    r0, r1 = end[0] - (2.0 * center - node[0]), end[1] - (-node[1])
    j00, j01, j10, j11 = jac[0, 0] + 1.0, jac[0, 1], jac[1, 0], jac[1, 1] + 1.0
    dj = j00 * j11 - j01 * j10
    sc = abs(j00) + abs(j01) + abs(j10) + abs(j11)
    if sc == 0.0 or abs(dj) <= 1e-300 * sc * sc:
        offset = math.inf
    else:
        offset = max(abs((j11 * r0 - j01 * r1) / dj), abs((j00 * r1 - j10 * r0) / dj))
    margin = max(STABILITY_MARGIN, floor_k + offset)
    distance = math.expm1(log1)
    code = 0 if abs(distance) <= margin else (1 if distance < 0 else -1)
    # tiles.floquet_signs
    if lead_re != lead_re or (lead_re == 0.0 and lead_im == 0.0):
        return log1, log2, code, 1, 0
    if abs(math.sin(math.atan2(lead_im, lead_re))) > 1e-9:
        return log1, log2, code, 1, 0
    if lead_re < 0:
        return log1, log2, code, 1, -1
    return log1, log2, code, int(np.sign(log1) * np.sign(log2)), 1


@numba.njit(cache=True, error_model="numpy")
def walk(
    start,
    betas,
    omegas,
    gamma,
    symmetric,
    center,
    tol,
    max_iter,
    rtol,
    atol,
    max_steps,
    max_residual,
    max_strain,
    n_amp,
    amp_rtol,
    amp_atol,
    amp_max_steps,
    z,
    ok,
    multi,
    converged,
    stable,
    log_rho,
    V,
    X,
    amp_theta,
    amp_phi,
    theta0,
    phi0,
    index,
    sign,
    status,
    iters,
    eq_distance,
):
    """Solve the tile's points from walk position ``start`` on, each from its first
    predictor, into the dataset's arrays (``tiles.ORBIT_VARS``), marking each in z (its
    z0, theta wrapped about the centre) and ok; ``multi`` marks the points solved by
    multiple shooting.  Stops at the first point it does not take
    (the module's docstring) and returns its walk position (nb * no when done)."""
    nb, no = ok.shape
    coef, at = np.empty(3), np.empty((3, 2), dtype=np.int64)
    t = np.zeros(2)
    g = np.empty((1, 2))
    pos = start
    while pos < nb * no:
        io, jb = no - 1 - pos // nb, pos % nb
        terms = _first_predictor(ok, jb, io, betas, omegas, coef, at)
        if terms == 0 or multi[at[0, 0], at[0, 1]]:
            return pos
        g0 = g1 = 0.0  # sum(c * z) as Python sums it, from 0
        for m in range(terms):
            g0 += coef[m] * z[at[m, 0], at[m, 1], 0]
            g1 += coef[m] * z[at[m, 0], at[m, 1], 1]
        g[0, 0], g[0, 1] = g0, g1
        omega = omegas[io]
        period = 2 * math.pi / omega  # Params.period
        t[1] = 1.0 * (0.5 * period)  # node_times of the single mesh
        (oc, _, _, zz, ee, jj, ll, nr, it, _, fl, x, _, _) = _newton_kernel(
            g, t, symmetric, center, betas[jb], gamma, omega, tol, max_iter, rtol, atol, max_steps
        )
        if oc != _CONVERGED or not nr <= max_residual:
            return pos
        lg = math.log(
            math.sqrt(jj[0, 0, 0] ** 2 + jj[0, 0, 1] ** 2 + jj[0, 1, 0] ** 2 + jj[0, 1, 1] ** 2)
        )
        if (lg if lg >= 0 else lg * DECAY_WEIGHT) > max_strain:
            return pos  # shooting.strain: a mesh of more segments
        log1, _, code, idx, sg = orbit_values(zz[0], ee[0], jj[0], ll[0], center, fl)
        if code == 2:
            return pos
        theta = (zz[0, 0] - center + math.pi) % (2 * math.pi) - math.pi + center
        z[jb, io, 0], z[jb, io, 1] = theta, zz[0, 1]
        ok[jb, io] = converged[jb, io] = True
        stable[jb, io] = code == 1
        log_rho[jb, io] = log1
        X[jb, io] = 2.0 * x
        V[jb, io] = X[jb, io] / period
        theta0[jb, io], phi0[jb, io] = theta, zz[0, 1]
        index[jb, io], sign[jb, io], status[jb, io] = idx, sg, 0
        iters[jb, io] = min(it, 32767)
        amp_theta[jb, io], amp_phi[jb, io] = amplitudes(
            z[jb, io],
            center,
            t[1],
            betas[jb],
            gamma,
            omega,
            n_amp,
            amp_rtol,
            amp_atol,
            amp_max_steps,
        )
        eq_distance[jb, io] = orbit_distance(
            z[jb, io], amp_theta[jb, io], t[1], betas[jb], gamma, omega, rtol, atol
        )
        pos += 1
    return pos

"""The compiled part of an orbit tile (``tiles.orbit_tile``): the walk over the tile's points
with the first predictor of each, its Newton solve and its amplitudes in one call, and the
amplitudes of one symmetric orbit.

The walk runs from a point of the tile's walk order (rows from large to small omega, each
from small to large beta) until it meets a point it does not take: one whose predictor is
not a single-shooting neighbour combination (no converged neighbour: a cold start; or a
neighbour solved by multiple shooting, whose nodes start the next solve), or whose Newton
solve from the first predictor does not converge on one segment within the residual and
growth bounds of ``shooting.solve``.  There the tile's Python path (``find_orbit`` and
``shooting.solve`` with all their fallbacks) takes over for that one point, and the walk
goes on after it.  The walk computes what ``find_orbit`` computes for the points it takes
(the same kernel, ``shooting._newton_kernel``, from the same predictor: bit for bit the
same nodes); the Floquet multipliers and stability are then made from its outputs by
``orbits.orbit_from_shooting``, in Python, as for every other orbit.
"""
import math

import numba
import numpy as np

from ..dynamics.integrate import integrate_level, N_STATE, REDUCED, SUCCESS
from ..dynamics.shooting.kernel import _CONVERGED, _newton_kernel
from ..dynamics.shooting.segments import DECAY_TARGET, GROWTH_TARGET

#: the largest integration step budget of an amplitude integration
AMPLITUDE_MAX_STEPS = 200_000
#: shooting.strain's weight of a log decay
DECAY_WEIGHT = math.log(GROWTH_TARGET) / math.log(DECAY_TARGET)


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
    level = REDUCED + 0 * n                  # not literal constants (integrate.derivative)
    n_err = 2 + 0 * n
    ts = linspace(0.0, half, n + 1)
    rows = np.full((n + 1, N_STATE), np.nan)
    y0 = np.empty(2)
    y0[0], y0[1] = z0[0], z0[1]
    if integrate_level(y0, 0.0, half, beta, gamma, omega, level, n_err, rtol, atol,
                       max_steps, ts, rows)[1] != SUCCESS:
        return math.nan, math.nan
    h = half / n
    out = np.empty(2)
    fine = np.empty((17, N_STATE))
    y = np.empty(n)
    for col in range(2):
        c = center if col == 0 else 0.0
        for i in range(n):                   # samples 1..n; sample n ~ sample 0
            y[i] = abs(rows[i + 1, col] - c)
        k = np.argmax(y) + 1                 # index into rows, 1..n
        fine_t = linspace(ts[k] - h, ts[k] + h, 17)
        fine[:] = np.nan
        y0[0], y0[1] = rows[k - 1, 0], rows[k - 1, 1]
        if integrate_level(y0, fine_t[0], fine_t[16], beta, gamma, omega, level, n_err, rtol,
                           atol, max_steps, fine_t, fine)[1] != SUCCESS:
            return math.nan, math.nan
        out[col] = _peak(np.abs(fine[:, col] - c))
    return out[0], out[1]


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
        at[0, 0], at[0, 1], at[1, 0], at[1, 1], at[2, 0], at[2, 1] = (jb - 1, io, jb, io + 1,
                                                                      jb - 1, io + 1)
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
    for j in range(nb):                      # the nearest converged point, first in order
        for i in range(no):
            if ok[j, i]:
                d = (j - jb) ** 2 + (i - io) ** 2
                if best < 0 or d < best:
                    best = d
                    at[0, 0], at[0, 1] = j, i
    return 1 if best >= 0 else 0


@numba.njit(cache=True, error_model="numpy")
def walk(start, betas, omegas, gamma, symmetric, center, tol, max_iter, rtol, atol, max_steps,
         max_residual, max_strain, n_amp, amp_rtol, amp_atol, amp_max_steps, z, ok, multi,
         outcome, nodes, ends, jacs, logdets, norm, iters, nfev, floor, quads, amps):
    """Solve the tile's points from walk position ``start`` on, each from its first
    predictor, into the per-point outputs (the ``_newton_kernel`` outputs: outcome ...
    quads = (x, int theta, int phi); amps = the amplitudes), marking each in z (its z0,
    theta wrapped about the centre) and ok.  Stops at the first point it does not take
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
        g0 = g1 = 0.0                        # sum(c * z) as Python sums it, from 0
        for m in range(terms):
            g0 += coef[m] * z[at[m, 0], at[m, 1], 0]
            g1 += coef[m] * z[at[m, 0], at[m, 1], 1]
        g[0, 0], g[0, 1] = g0, g1
        omega = omegas[io]
        t[1] = 1.0 * (0.5 * (2 * math.pi / omega))      # node_times of the single mesh
        (oc, _, _, zz, ee, jj, ll, nr, it, nf, fl, x, ith, iph) = _newton_kernel(
            g, t, symmetric, center, betas[jb], gamma, omega, tol, max_iter, rtol, atol,
            max_steps)
        if oc != _CONVERGED or not nr <= max_residual:
            return pos
        lg = math.log(math.sqrt(jj[0, 0, 0] ** 2 + jj[0, 0, 1] ** 2 + jj[0, 1, 0] ** 2
                                + jj[0, 1, 1] ** 2))
        if (lg if lg >= 0 else lg * DECAY_WEIGHT) > max_strain:
            return pos                       # shooting.strain: a mesh of more segments
        outcome[jb, io], norm[jb, io], iters[jb, io], nfev[jb, io] = oc, nr, it, nf
        floor[jb, io] = fl
        nodes[jb, io] = zz[0]
        ends[jb, io] = ee[0]
        jacs[jb, io] = jj[0]
        logdets[jb, io] = ll[0]
        quads[jb, io, 0], quads[jb, io, 1], quads[jb, io, 2] = x, ith, iph
        theta = (zz[0, 0] - center + math.pi) % (2 * math.pi) - math.pi + center
        z[jb, io, 0], z[jb, io, 1] = theta, zz[0, 1]
        ok[jb, io] = True
        amps[jb, io, 0], amps[jb, io, 1] = amplitudes(
            z[jb, io], center, t[1], betas[jb], gamma, omega, n_amp, amp_rtol, amp_atol,
            amp_max_steps)
        pos += 1
    return pos

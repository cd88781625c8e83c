"""The fixed points of the stroboscopic map in a window and the stable manifolds of its
saddles, which are the boundaries of the basins of Fig. 2(c).

F(z0) = z(T) (Section 3.1).  A saddle z* of F (one multiplier inside the unit circle,
lambda_s, one outside) has a stable manifold W^s = {z : F^k(z) -> z*}, a curve through z*
tangent to the stable eigenvector v_s of the monodromy.  It is grown from its local piece
z* + s v_s, 0 <= |s| <= s_max, by one application of F^-1, which stretches it by about
1 / |lambda_s| (6000 at beta 10, gamma 1, omega 10) and contracts the error of the linear
piece, O(s^2), by the unstable multiplier.  s_max is doubled until the image of its end
leaves the window in phi, and points are inserted (bisection in s) until consecutive
images are at most ``spacing`` apart.

F^-1 integrates the ODE backwards over one period, from t = T to 0 (the forcing is
T-periodic), with scipy's solve_ivp (DOP853) on the generated right-hand side: swimcore's
integrator runs forward only (integrate_level needs t1 > t0).  A trajectory whose |phi|
passes ``phi_bound`` is stopped there (an event): backwards in time phi grows like
e^(12 |t|) off the manifold, and such a point is outside the window anyway.
"""

import math

import numpy as np
from scipy.integrate import solve_ivp

from generated.model import rhs

from ..common import validate
from ..dynamics.orbits import Orbit, checked_orbit, find_orbit, wrap_angle
from ..model.params import as_params

#: points of W^s per side at most (bisections included); the side's ``stop`` says when
#: it was reached
MAX_POINTS = 20_000
#: largest local piece |s| (linear in s: its error, O(s^2), is contracted by F^-1)
S_LIMIT = 0.05
#: the finest spacing of W^s's points (a window 2 pi wide then holds ~6000 per side:
#: each is one backward integration, so a finer one would take minutes)
MIN_SPACING = 1e-3


def fixed_points(
    params,
    theta_range=(-math.pi, math.pi),
    phi_range=(-math.pi, math.pi),
    guesses=(16, 12),
    seeds=(),
    tol_same=1e-6,
):
    """Every fixed point of F that Newton (full-period shooting, ``find_orbit`` with
    method "periodic") finds from ``seeds`` and from a ``guesses`` = (n_theta, n_phi) grid
    of starts in the window, each once (theta modulo 2 pi): converged Orbits, stable
    first.  (Newton's basins of the saddles are small: a coarse grid can miss them.)"""
    params = as_params(params)
    theta_range = validate.interval("theta_range", theta_range)
    phi_range = validate.interval("phi_range", phi_range)
    try:
        n_theta, n_phi = guesses
    except (TypeError, ValueError):
        raise ValueError(
            f"guesses must be two grid sizes (n_theta, n_phi), got {validate.show(guesses)}"
        ) from None
    guesses = (
        validate.integer("guesses[0]", n_theta, 1, 256),
        validate.integer("guesses[1]", n_phi, 1, 256),
    )
    if isinstance(seeds, (str, bytes)) or not hasattr(seeds, "__iter__"):
        raise validate.invalid("seeds", "a sequence of (theta, phi) points", seeds)
    seeds = [validate.point("seeds[i]", z) for z in seeds]
    tol_same = validate.positive("tol_same", tol_same)
    starts = seeds + [
        np.array([th, ph])
        for th in np.linspace(*theta_range, guesses[0], endpoint=False)
        for ph in np.linspace(*phi_range, guesses[1])
    ]
    found = []
    for z in starts:
        for branch in ("backward", "forward"):  # the label follows theta_mean
            o = find_orbit(params, branch, guess=z, method="periodic", homotopy_steps=0)
            if o.converged:
                break
        if o.converged and not any(
            abs(wrap_angle(o.z0[0] - f.z0[0])) < tol_same and abs(o.z0[1] - f.z0[1]) < tol_same
            for f in found
        ):
            found.append(o)
    return sorted(found, key=lambda o: (not o.stable, o.theta_mean))


def is_saddle(orbit):
    """One Floquet multiplier inside the unit circle and one outside, both real."""
    orbit = checked_orbit("orbit", orbit)
    m = np.abs(np.asarray(orbit.multipliers))
    return bool(orbit.converged and np.all(np.isreal(orbit.multipliers)) and m.min() < 1 < m.max())


def inverse_map(params, z, rtol=1e-10, atol=1e-12, phi_bound=2 * math.pi):
    """F^-1(z): the state at t = 0 of the solution through z at t = T (solve_ivp backwards);
    None where |phi| passed ``phi_bound`` on the way or the integration failed."""
    params = as_params(params)
    z = validate.point("z", z)
    rtol, atol = validate.tolerances(rtol, atol)
    phi_bound = validate.positive("phi_bound", phi_bound)
    args = params.as_tuple()

    def f(t, y):
        r = rhs(t, y[0], y[1], *args)
        return (r[0], r[1])

    def leaves(t, y):
        return phi_bound - abs(y[1])

    leaves.terminal = True
    sol = solve_ivp(
        f,
        (params.period, 0.0),
        np.asarray(z, float),
        method="DOP853",
        rtol=rtol,
        atol=atol,
        events=leaves,
    )
    return sol.y[:, -1].copy() if sol.status == 0 else None


def stable_manifold(
    params,
    orbit,
    spacing,
    phi_range=(-math.pi, math.pi),
    phi_bound=2 * math.pi,
    rtol=1e-10,
    atol=1e-12,
):
    """The two sides of the stable manifold of the saddle ``orbit`` (module docstring):
    a list of (points, stop), points an (N, 2) array of (theta, phi) from the saddle
    outwards (theta continuous, not wrapped), stop why the side ended."""
    params = as_params(params)
    spacing = validate.positive("spacing", spacing, maximum=2 * math.pi, minimum=MIN_SPACING)
    phi_range = validate.interval("phi_range", phi_range)
    phi_bound = validate.positive("phi_bound", phi_bound)
    rtol, atol = validate.tolerances(rtol, atol)
    if not (isinstance(orbit, Orbit) and is_saddle(orbit)):
        raise validate.invalid(
            "orbit",
            "a converged saddle Orbit (one real multiplier inside the unit circle, one outside)",
            orbit,
        )
    checked_orbit("orbit", orbit, params)
    M = np.asarray(orbit.monodromy, float)
    lam, vec = np.linalg.eig(M)
    k = int(np.argmin(np.abs(lam)))
    v = np.real(vec[:, k]) / np.linalg.norm(np.real(vec[:, k]))
    z0 = np.asarray(orbit.z0, float)
    sides = []
    for sign in (1.0, -1.0):
        image = {0.0: z0.copy()}  # F^-1(z*) = z*

        def at(s, image=image, sign=sign):
            if s not in image:
                image[s] = inverse_map(params, z0 + sign * s * v, rtol, atol, phi_bound)
            return image[s]

        def outside(z):
            return z is None or not phi_range[0] <= z[1] <= phi_range[1]

        s_max = 1e-3
        while not outside(at(s_max)) and 2 * s_max <= S_LIMIT:
            s_max *= 2
        reach = (
            "left the window in phi"
            if outside(at(s_max))
            else f"still inside the window at the largest local piece |s| = {s_max:g}"
        )
        s = list(np.linspace(0.0, s_max, 9))
        stop = f"{reach} (local piece |s| <= {s_max:.3g}, lambda_s = {lam[k].real:.4g})"
        while True:
            zs = [at(x) for x in s]
            new = []
            for a, b, za, zb in zip(s[:-1], s[1:], zs[:-1], zs[1:]):
                if outside(za) and outside(zb):
                    continue
                if (
                    za is None or zb is None or np.hypot(*(za - zb)) > spacing
                ) and b - a > 1e-15 * s_max:
                    new.append(0.5 * (a + b))
            if not new:
                break
            if len(s) + len(new) > MAX_POINTS:
                stop += f"; spacing not reached: {MAX_POINTS} points"
                break
            s = sorted(s + new)
        pts = [z for z in (at(x) for x in s) if not outside(z)]
        sides.append((np.array(pts).reshape(-1, 2), stop))
    return sides


def _grid_index(axis, values, periodic):
    """The nearest node of ``axis`` (equally spaced) to each value (theta modulo 2 pi when
    ``periodic``), and whether it lies on the grid."""
    lo, d, n = axis[0], axis[1] - axis[0], len(axis)
    if periodic:
        values = lo + np.mod(values - lo, 2 * math.pi)
    i = np.rint((values - lo) / d).astype(int)
    ok = (i >= 0) & (i < n)
    if periodic:
        i, ok = np.mod(i, n - 1), np.ones_like(ok)  # node n - 1 is node 0
    return i, ok


def _periodic_theta(b):
    return abs(b.theta[-1] - b.theta[0] - 2 * math.pi) < 1e-12


def manifold_on_boundary_fraction(b, points, reach=1):
    """The fraction of ``points`` (theta, phi) inside the basin grid ``b`` whose grid
    neighbourhood (the nearest node and the nodes within ``reach`` of it, a
    (2 reach + 1)^2 block) holds the labels of two different attractors."""
    per = _periodic_theta(b)
    n_th = len(b.theta) - (1 if per else 0)
    i, ok_i = _grid_index(b.theta, points[:, 0], per)
    j, ok_j = _grid_index(b.phi, points[:, 1], False)
    hits, total = 0, 0
    for ii, jj in zip(i[ok_i & ok_j], j[ok_i & ok_j]):
        rows = np.clip(np.arange(jj - reach, jj + reach + 1), 0, len(b.phi) - 1)
        cols = np.arange(ii - reach, ii + reach + 1)
        cols = np.mod(cols, n_th) if per else np.clip(cols, 0, n_th - 1)
        block = b.labels[np.ix_(rows, cols)]
        total += 1
        hits += len(set(block[block >= 0].tolist())) >= 2
    return hits / total if total else math.nan


def boundary_near_manifold_fraction(b, points, reach=1.5):
    """The converse: the fraction of boundary nodes of the basin grid ``b`` (a node with a
    4-neighbour of another attractor) within ``reach`` grid cells of one of ``points``."""
    from scipy.spatial import cKDTree

    per = _periodic_theta(b)
    L = b.labels[:, :-1] if per else b.labels
    th = b.theta[:-1] if per else b.theta
    edge = np.zeros(L.shape, bool)
    for axis, periodic in ((0, False), (1, per)):
        other = np.roll(L, 1, axis=axis)
        diff = (L >= 0) & (other >= 0) & (other != L)
        if not periodic:
            (diff[0, :] if axis == 0 else diff[:, 0])[...] = False
        edge |= diff | np.roll(diff, -1, axis=axis)
    if not edge.any() or len(points) == 0:
        return math.nan
    cell = np.array([th[1] - th[0], b.phi[1] - b.phi[0]])
    jj, ii = np.nonzero(edge)
    nodes = np.column_stack([th[ii], b.phi[jj]]) / cell
    p = np.column_stack(
        [th[0] + np.mod(points[:, 0] - th[0], 2 * math.pi) if per else points[:, 0], points[:, 1]]
    )
    shifts = (-2 * math.pi, 0.0, 2 * math.pi) if per else (0.0,)  # across the seam
    pts = np.vstack([p + np.array([sh, 0.0]) for sh in shifts]) / cell
    return float(np.mean(cKDTree(pts).query(nodes)[0] <= reach))

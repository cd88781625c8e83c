"""The maps that swimcore.attractors classifies: the protocol of a stroboscopic map of the
cylinder (theta modulo 2 pi, phi) (``StroboscopicMap``), the paper's swimmer
(``SwimmerMap``), any two-link model of the family (``ModelMap``: the rotating field is
``Model(ellipticity=1.0)``), and the two computations on any such map: Newton on F^k
(``newton_periodic``) and the largest Lyapunov exponent (``lyapunov_exponent``).
"""

import math

import numba
import numpy as np

from ..common import validate
from ..dynamics import nlink, shooting
from ..dynamics.integrate import MONODROMY, N_VAR, REDUCED, SUCCESS, integrate_level, run
from ..dynamics.orbits import find_orbit, wrap_angle
from ..model.params import as_params

TWO_PI = 2 * math.pi
#: blocks of the Lyapunov estimate (its standard error is that of their means)
LYAPUNOV_BLOCKS = 10


class StroboscopicMap:
    """A map F of the cylinder (theta modulo 2 pi, phi) to classify.  Subclasses give

    - ``paths(Z, n)``: (n + 1, m, 2) array of z, F(z), ..., F^n(z) of each of the m rows of
      Z, theta unwrapped (continuous); NaN after an iterate that failed;
    - ``linear(z)``: (F(z), DF(z), log |det DF(z)|) at one point (IntegrationError or
      ArithmeticError where it cannot be computed);

    and may give ``branch_orbits()``: {branch: (z0, symmetric)} of the forward and backward
    orbits (a period-1 attractor at one of them is that branch's), and ``describe()``: a
    dict."""

    def paths(self, Z, n):
        raise NotImplementedError

    def linear(self, z):
        raise NotImplementedError

    def branch_orbits(self):
        return {}

    def describe(self):
        return {"map": type(self).__name__}


@numba.njit(cache=True)
def _path(z, n, beta, gamma, omega, rtol, atol, out, i):
    """out[:, i] = z, F(z), ..., F^n(z) (theta and phi alone); NaN from a failed period."""
    T = 2 * math.pi / omega
    y = np.zeros(2)
    y[0], y[1] = z[0], z[1]
    none_t, none_rows = np.empty(0), np.empty((0, N_VAR))
    zero = 0 * n  # no literal constants as arguments (integrate.derivative)
    level, n_err, max_steps = REDUCED + zero, 2 + zero, 100000 + zero
    out[0, i, 0], out[0, i, 1] = y[0], y[1]
    for k in range(1, n + 1):
        y, status, _, _, _ = integrate_level(
            y, 0.0, T, beta, gamma, omega, level, n_err, rtol, atol, max_steps, none_t, none_rows
        )
        if status != SUCCESS:
            for j in range(k, n + 1):
                out[j, i, 0], out[j, i, 1] = np.nan, np.nan
            return
        out[k, i, 0], out[k, i, 1] = y[0], y[1]


@numba.njit(cache=True, parallel=True)
def _paths_parallel(Z, n, beta, gamma, omega, rtol, atol, out):
    for i in numba.prange(Z.shape[0]):
        _path(Z[i], n, beta, gamma, omega, rtol, atol, out, i)


@numba.njit(cache=True)
def _paths_serial(Z, n, beta, gamma, omega, rtol, atol, out):
    for i in range(Z.shape[0]):
        _path(Z[i], n, beta, gamma, omega, rtol, atol, out, i)


class SwimmerMap(StroboscopicMap):
    """F of the paper's swimmer at ``params``: the grid's trajectories at (rtol, atol) as
    basins.basins integrates them (theta and phi alone), ``linear`` with the monodromy and
    int tr J (Liouville) at (newton_rtol, newton_atol).  ``parallel``: the trajectories
    on all cores (numba prange); False in one thread (the atlas's tiles)."""

    def __init__(
        self, params, rtol=1e-7, atol=1e-9, newton_rtol=1e-11, newton_atol=1e-13, parallel=True
    ):
        self.params = as_params(params)
        self.rtol, self.atol = validate.tolerances(rtol, atol)
        self.newton_rtol, self.newton_atol = validate.tolerances(newton_rtol, newton_atol)
        self.parallel = validate.flag("parallel", parallel)
        self._symmetric = None

    def paths(self, Z, n):
        Z = np.ascontiguousarray(Z, dtype=float).reshape(-1, 2)
        out = np.empty((n + 1, Z.shape[0], 2))
        kernel = _paths_parallel if self.parallel else _paths_serial
        kernel(Z, int(n), *self.params.as_tuple(), self.rtol, self.atol, out)
        return out

    def linear(self, z):
        r = run(
            self.params,
            np.asarray(z, float),
            self.params.period,
            variational=MONODROMY,
            rtol=self.newton_rtol,
            atol=self.newton_atol,
        )
        if r["status"] != SUCCESS:
            raise shooting.IntegrationError(f"{r['message']} (z0 = {list(z)}, {self.params})")
        y = r["y"]
        return y[0:2].copy(), y[2:6].reshape(2, 2).copy(), float(y[6])

    def branch_orbits(self):
        """The converged symmetric forward and backward orbits (find_orbit), by branch."""
        if self._symmetric is None:
            self._symmetric = {}
            for branch in ("forward", "backward"):
                o = find_orbit(self.params, branch)
                if o.converged:
                    self._symmetric[branch] = o
        return {b: (o.z0, True) for b, o in self._symmetric.items()}

    def describe(self):
        return {
            "map": "swimmer stroboscopic map",
            **self.params.as_dict(),
            "rtol": self.rtol,
            "atol": self.atol,
            "newton_rtol": self.newton_rtol,
        }


class ModelMap(StroboscopicMap):
    """F of a two-link model of the family (nlink.py: its compiled flow) at ``params``:
    the grid's trajectories at (rtol, atol), theta and phi alone (the flow's REDUCED
    level), one period at a time; ``linear`` with the monodromy and its log det by
    Liouville at (newton_rtol, newton_atol).  Its branch orbits are nlink.find_orbit's."""

    def __init__(self, params, model, rtol=1e-7, atol=1e-9, newton_rtol=1e-11, newton_atol=1e-13):
        self.model = nlink.as_model(model)
        if self.model.n_links != 2:
            raise validate.ArgumentError(
                "model",
                f"must have two links (the map of the "
                f"cylinder (theta, phi)), "
                f"{self.model.name!r} has "
                f"{self.model.n_links}",
            )
        self.params = as_params(params)
        self.rtol, self.atol = validate.tolerances(rtol, atol)
        self.newton_rtol, self.newton_atol = validate.tolerances(newton_rtol, newton_atol)
        self._branches = None

    def paths(self, Z, n):
        Z = np.asarray(Z, dtype=float).reshape(-1, 2)
        flow = self.model.package.flow
        out = np.full((n + 1, Z.shape[0], 2), np.nan)
        out[0] = Z
        T, level = self.params.period, flow.REDUCED
        for i, z in enumerate(Z):
            y = z.copy()
            for k in range(1, n + 1):
                y, status, _, _, _ = flow.integrate_level(
                    y,
                    0.0,
                    T,
                    *self.params.as_tuple(),
                    level,
                    2,
                    self.rtol,
                    self.atol,
                    100000,
                    self.model.q,
                )
                if status != flow.SUCCESS:
                    break
                out[k, i] = y[:2]
        return out

    def linear(self, z):
        m = nlink.flow_map(
            self.params,
            np.asarray(z, float),
            self.params.period,
            self.newton_rtol,
            self.newton_atol,
            model=self.model,
            sensitivities=False,
        )
        return m.z.copy(), m.monodromy.copy(), m.log_det

    def branch_orbits(self):
        """The converged forward and backward orbits (nlink.find_orbit: symmetric where the
        model has the symmetry, else followed from the static equilibria), by branch."""
        if self._branches is None:
            self._branches = {}
            for branch in ("forward", "backward"):
                o = nlink.find_orbit(self.params, branch, model=self.model)
                if o.converged:
                    self._branches[branch] = (o.z0, o.method == "symmetric")
        return dict(self._branches)

    def describe(self):
        return {
            "map": f"stroboscopic map of model {self.model.name!r}",
            "model": self.model.name,
            "model_hash": self.model.content_hash,
            **self.params.as_dict(),
            "rtol": self.rtol,
            "atol": self.atol,
            "newton_rtol": self.newton_rtol,
        }


def newton_periodic(fmap, nodes, tol=1e-9, max_iter=30):
    """Newton on F^k from k nodes (one per period): F(z_j) = z_{j+1}, F(z_{k-1}) = z_0 +
    (2 pi m, 0) for the m that the nodes' advance gives (the theta components compared
    modulo 2 pi).  Returns (nodes, jacobians, log dets, residual, iterations, converged)."""
    z = np.array(nodes, float).reshape(-1, 2)
    k = z.shape[0]
    res, it = math.inf, 0
    for it in range(max_iter + 1):
        lin = [fmap.linear(zj) for zj in z]
        F = np.array([f for f, _, _ in lin])
        J = np.array([j for _, j, _ in lin])
        r = F - np.roll(z, -1, axis=0)
        r[:, 0] = wrap_angle(r[:, 0])
        res = float(np.max(np.abs(r)))
        if not np.all(np.isfinite(r)):
            break
        if res <= tol:
            return z, J, np.array([d for _, _, d in lin]), res, it, True
        if it == max_iter:
            break
        d, ok = shooting.solve_cyclic(J, -1.0, -r.ravel())
        if not ok:
            break
        step = d.reshape(k, 2)
        z = z + step
    return z, None, None, res, it, False


def lyapunov_exponent(fmap, z0, periods=2000, blocks=LYAPUNOV_BLOCKS):
    """The largest Lyapunov exponent of F per period along the orbit of z0, from the
    variational equations (Benettin: v <- DF v, renormalised every period; the first
    periods // 10 only align v with the leading direction and are not counted), and its
    standard error from ``blocks`` blocks: (exponent, error, last point)."""
    z = np.asarray(z0, float).copy()
    v = np.array([1.0, 1.0]) / math.sqrt(2.0)
    align = periods // 10
    logs = np.empty(align + periods)
    for n in range(align + periods):
        z, J, _ = fmap.linear(z)
        v = J @ v
        g = math.hypot(v[0], v[1])
        if not (math.isfinite(g) and g > 0):
            raise ArithmeticError("the tangent vector of the Lyapunov estimate is not finite")
        logs[n] = math.log(g)
        v /= g
    logs = logs[align:]
    means = logs[: periods - periods % blocks].reshape(blocks, -1).mean(axis=1)
    return float(logs.mean()), float(means.std(ddof=1) / math.sqrt(blocks)), z

"""The problems ``optimize`` solves (bifurcations/optimize.py): the objective and
the stability constraint on the unit box of the parameters optimised, with the orbits
behind them, each continued from the nearest one solved.  ``_Problem``: the paper's model
on its own path (multiple shooting, dynamics/sensitivity.py's derivatives); ``_ChainProblem``:
any model in N dimensions, over its own parameters too (dynamics/nlink.py, each point a
parametric model: Model.with_values)."""

import math
from dataclasses import dataclass

import numpy as np

from ..dynamics import nlink, shooting
from ..dynamics.orbits import CENTERS, find_orbit, orbit_from_shooting
from ..dynamics.power import lighthill_efficiency, lighthill_gradient
from ..dynamics.sensitivity import orbit_derivatives
from ..dynamics.shooting import IntegrationError
from ..model.params import Params
from ..model.registry import PARAMETERS, parameters

#: the central difference step of the constraint's gradient, in the unit box
FD_STEP = 1e-5


def objective_value(derivatives, objective):
    """(value, d value / d(beta, gamma, omega)) of ``objective`` from an orbit's
    ``sensitivity.orbit_derivatives`` (with its power for "efficiency"): |V|, |X| or
    eta = 2 V^2 / <P> (power.lighthill_efficiency)."""
    d = derivatives
    if objective == "efficiency":
        return (
            lighthill_efficiency(d.V, d.power),
            lighthill_gradient(d.V, d.dV_dp, d.power, d.dpower_dp),
        )
    q, dq = (d.V, d.dV_dp) if objective == "speed" else (d.X, d.dX_dp)
    return abs(q), math.copysign(1.0, q) * dq


@dataclass
class _Point:
    params: Params
    orbit: object
    derivatives: object = None
    model: object = None  # a _ChainProblem's: the model at the point's values


class _Problem:
    """The objective and the constraint on the unit box, with the orbits behind them."""

    known = PARAMETERS

    def __init__(self, objective, over, lo, hi, fixed, branch, stable, margin, integ):
        self.objective, self.over, self.lo, self.hi = objective, over, lo, hi
        self.fixed, self.branch, self.stable, self.margin = fixed, branch, stable, margin
        self.integ = integ
        self.columns = [self.known[n].index for n in over]
        self.scale = np.ones(len(self.known))  # distances between points in the unit box
        self.scale[self.columns] = hi - lo
        self.points, self.where, self.cache, self.solved = [], [], {}, 0

    def coordinates(self, pt):
        """The point's parameters in the order of the sensitivities' columns."""
        return np.array(pt.params.as_tuple())

    def add(self, pt):
        self.points.append(pt)
        self.where.append(self.coordinates(pt) / self.scale)

    def values(self, pt):
        """{name: value} of the point's parameters (the result's ``params``)."""
        return pt.params.as_dict()

    def efficiency(self, pt):
        d = orbit_derivatives(
            pt.orbit, power=True, rtol=self.integ["rtol"], atol=self.integ["atol"]
        )
        return lighthill_efficiency(d.V, d.power)

    def params_at(self, x, clip=True):
        """Params at x of the unit box (``clip``: held inside it, its ends exact)."""
        x = np.asarray(x, float)
        p = self.lo + x * (self.hi - self.lo)
        if clip:
            p = np.where(x <= 0, self.lo, np.where(x >= 1, self.hi, p))
        return Params(**self.fixed, **{n: float(v) for n, v in zip(self.over, p)})

    def point(self, x):
        """The orbit at x, continued from the nearest solved point (cached)."""
        return self.point_at(self.params_at(x))

    def point_at(self, params):
        key = params.as_tuple()
        if key in self.cache:
            return self.cache[key]
        pt = _Point(params, self._solve(params))
        if not pt.orbit.converged:
            raise IntegrationError(f"no {self.branch} orbit at {params} ({pt.orbit.message})")
        self.cache[key] = pt
        self.add(pt)
        return pt

    def _solve(self, params):
        p = np.array(params.as_tuple())
        near = None
        if self.points:
            d = np.sum((np.array(self.where) - p / self.scale) ** 2, axis=1)
            near = self.points[int(np.argmin(d))]
        center, s = CENTERS[self.branch], self.integ
        if near is not None:
            res = near.orbit.shooting
            nodes = res.nodes
            if near.derivatives is not None:  # the first-order predictor
                nodes = nodes + near.derivatives.dnodes_dp @ (p - near.params.as_tuple())
            self.solved += 1
            try:
                o = orbit_from_shooting(
                    params,
                    self.branch,
                    "symmetric",
                    shooting.solve(params, nodes, "symmetric", center, mesh=res.mesh, **s),
                )
                if o.converged:
                    return o
            except IntegrationError:
                pass
        self.solved += 1
        return find_orbit(params, self.branch, **s)

    def derivatives(self, pt):
        if pt.derivatives is None:
            pt.derivatives = orbit_derivatives(
                pt.orbit,
                power=self.objective == "efficiency",
                rtol=self.integ["rtol"],
                atol=self.integ["atol"],
            )
        return pt.derivatives

    def value(self, pt, gradient=False):
        """The objective at a point (and its gradient in the unit box)."""
        if not gradient and self.objective != "efficiency":
            return abs(pt.orbit.V if self.objective == "speed" else pt.orbit.X)
        v, g = objective_value(self.derivatives(pt), self.objective)
        return (v, g[self.columns] * (self.hi - self.lo)) if gradient else v

    def log_rho(self, x):
        return self.point(x).orbit.log_spectral_radius

    def log_rho_gradient(self, x):
        """d log rho / dx by central differences of step FD_STEP (less where the domain
        ends), each neighbour continued from the orbit at x."""
        x = np.asarray(x, float)
        center = self.point(x)
        self.derivatives(center)  # the neighbours' predictor
        g = np.empty(x.size)
        for i, name in enumerate(self.over):
            width = self.hi[i] - self.lo[i]
            p_i = self.lo[i] + x[i] * width
            h = min(FD_STEP, 0.5 * (p_i - self.known[name].lower) / width)
            up, down = x.copy(), x.copy()
            up[i] += h
            down[i] -= h
            g[i] = (self._log_rho_outside(up) - self._log_rho_outside(down)) / (2 * h)
        return g

    def _log_rho_outside(self, x):
        """log rho at x, which may lie just outside the box (a difference quotient)."""
        return self.point_at(self.params_at(x, clip=False)).orbit.log_spectral_radius

    def grid(self, n):
        """The points of an n^d grid of the box (geometric where hi / lo >= 10 > 0) and
        their indices on it, in an order in which each is next to the one before (so
        that each orbit continues the previous one)."""
        axes = []
        for lo, hi in zip(self.lo, self.hi):
            u = np.geomspace(lo, hi, n) if lo > 0 and hi / lo >= 10 else np.linspace(lo, hi, n)
            axes.append((u - lo) / (hi - lo))
        index = [[]]
        for _ in axes:  # snake order: every other row reversed
            index = [
                [*q, k]
                for j, q in enumerate(index)
                for k in (range(n) if j % 2 == 0 else range(n - 1, -1, -1))
            ]
        index = np.array(index)
        return np.array([[a[k] for a, k in zip(axes, row)] for row in index]), index


class _ChainProblem(_Problem):
    """The problem for a model in N dimensions (the module docstring): a point is the
    field's Params and the model at the point's values; orbits by nlink."""

    def __init__(self, model, *args):
        self.model = model
        self.known = parameters(model)
        super().__init__(*args)
        self.model_over = [(i, n) for i, n in enumerate(self.over) if n not in PARAMETERS]

    def coordinates(self, pt):
        return np.concatenate([pt.params.as_tuple(), pt.model.q])

    def values(self, pt):
        return {**pt.params.as_dict(), **{n: pt.model.value(n) for _, n in self.model_over}}

    def efficiency(self, pt):
        return math.nan

    def params_at(self, x, clip=True):
        """(Params, the model) at x of the unit box."""
        x = np.asarray(x, float)
        p = self.lo + x * (self.hi - self.lo)
        if clip:
            p = np.where(x <= 0, self.lo, np.where(x >= 1, self.hi, p))
        field = {n: float(v) for n, v in zip(self.over, p) if n in PARAMETERS}
        model = (
            self.model.with_values({n: float(p[i]) for i, n in self.model_over})
            if self.model_over
            else self.model
        )
        return Params(**self.fixed, **field), model

    def point_at(self, at):
        params, model = at
        key = params.as_tuple() + tuple(model.q)
        if key in self.cache:
            return self.cache[key]
        pt = _Point(params, self._solve(params, model))
        pt.model = model
        if not pt.orbit.converged:
            raise IntegrationError(
                f"no {self.branch} orbit at {params}, {self.values(pt)} ({pt.orbit.message})"
            )
        self.cache[key] = pt
        self.add(pt)
        return pt

    def _solve(self, params, model):
        """The orbit continued from the nearest solved one (its z0 moved by dz0/dp where
        known), else found as find_orbit does."""
        v = np.concatenate([params.as_tuple(), model.q])
        s = {"rtol": self.integ["rtol"], "atol": self.integ["atol"]}
        if self.integ["tol"] is not None:
            s["tol"] = self.integ["tol"]
        if self.points:
            near = self.points[
                int(np.argmin(np.sum((np.array(self.where) - v / self.scale) ** 2, axis=1)))
            ]
            guess = near.orbit.z0
            if near.derivatives is not None:  # the first-order predictor
                guess = guess + near.derivatives.dz0 @ (v - self.coordinates(near))
            self.solved += 1
            try:
                o = nlink.find_orbit(params, self.branch, guess=guess, model=model, **s)
                if o.converged:
                    return o
            except IntegrationError:
                pass
        self.solved += 1
        return nlink.find_orbit(params, self.branch, model=model, **s)

    def derivatives(self, pt):
        if pt.derivatives is None:
            pt.derivatives = nlink.orbit_derivatives(
                pt.orbit, **{k: self.integ[k] for k in ("rtol", "atol")}
            )
        return pt.derivatives

    def value(self, pt, gradient=False):
        q = pt.orbit.V if self.objective == "speed" else pt.orbit.X
        if not gradient:
            return abs(q)
        d = self.derivatives(pt)
        g = math.copysign(1.0, q) * (d.dV if self.objective == "speed" else d.dX)
        return abs(q), g[self.columns] * (self.hi - self.lo)

"""Every attractor of the stroboscopic map F (Section 3.1) from a grid of initial
conditions (theta0, phi0), with its basin share (docs/attractors.md).

Each initial condition is followed period by period, ``block`` periods at a time, for at
most ``transient`` periods.  It has *settled* once it recurs: the smallest k <= k_max
with |F^k(z) - z| < tol (theta modulo 2 pi) at two consecutive iterates.  The advance of
the unwrapped theta over those k periods, 2 pi m, gives the winding number m / k (turns
of theta per period).  Every distinct recurrent orbit is then confirmed by Newton on
F^k (k shooting nodes, one per period, r_j = F(z_j) - z_{j+1}, the last one closing on
z_0 modulo 2 pi in theta; the block-cyclic system solved by shooting.solve_cyclic), and
its multipliers are those of the product of the k period Jacobians (floquet.py, in log
form).  It is reported as

- ``period-1`` (k = 1, m = 0), with its ``branch`` forward or backward where it is the
  orbit find_orbit gives for that branch (the orbit born from the branch's static
  equilibrium) and None otherwise, and ``symmetric`` where that orbit is symmetric
  (half-period condition z(T/2) = S z(0), docs/design.md 'Symmetry': a model without the
  symmetry has branches of asymmetric orbits);
- ``period-k`` (k > 1, m = 0);
- ``tumbling`` (m != 0: theta advances by 2 pi m every k periods);

an orbit that Newton does not confirm as a stable fixed point of F^k is not classified.
A trajectory that has not settled after the transient is followed ``record`` periods
more.  It is the stable orbit that Newton on F^k (k <= k_max) from its last k points
finds, where it approaches that orbit (a weakly contracting trajectory, multiplier near
1); it is still drifting, not classified, where the two halves of its record have
different centroids.  The others on one attractor visit the same cells of the window
(their clouds of points overlap), which groups them, and each group's largest Lyapunov
exponent per period, lambda = lim (1/n) log |DF^n v|, is computed from the variational
equations along a representative (Benettin: v renormalised every period), with its
standard error from ``LYAPUNOV_BLOCKS`` blocks:

- ``chaotic``: lambda > 3 error + ``zero_band`` (with ``exponent``);
- ``quasi-periodic``: |lambda| within that band (with ``exponent`` and ``winding``);
- contracting (lambda below the band) without a stable orbit of period <= k_max: not
  classified (period above k_max or the transient too short).

The map is any :class:`StroboscopicMap` (``paths`` and ``linear``); :class:`SwimmerMap` is
the paper's swimmer, whose grid trajectories integrate theta and phi alone
(``integrate.REDUCED``, the basins' integration) and whose Newton and Lyapunov steps
integrate the monodromy (``integrate.MONODROMY``) (strobe.py); :class:`ModelMap` is a
two-link model of the family (``attractors(params, model=...)``; the rotating field's
step-out: stepout.py).

Following, confirming and classifying are one pipeline over the same grid state, which
reads best whole.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from ..common import validate
from ..dynamics import nlink, shooting
from ..dynamics.floquet import LogMonodromy, multipliers
from ..dynamics.orbits import wrap_angle
from ..model.model import ModelLike
from ..model.params import ParamsLike
from .strobe import (
    LYAPUNOV_BLOCKS,
    TWO_PI,
    ModelMap,
    StroboscopicMap,
    SwimmerMap,
    lyapunov_exponent,
    newton_periodic,
)

__all__ = [
    "TYPES",
    "Attractor",
    "Attractors",
    "ModelMap",
    "Search",
    "StroboscopicMap",
    "SwimmerMap",
    "attractors",
    "classify",
    "lyapunov_exponent",
    "newton_periodic",
    "search_dict",
    "search_settings",
]

#: the attractor types (the JSON's ``type``)
TYPES = ("period-1", "period-k", "tumbling", "quasi-periodic", "chaotic")
#: the cells per axis of the window in which non-periodic trajectories are compared
CELLS = 64
#: a trajectory's cloud of points is on a group's attractor when this share of its cells
#: is among the group's cells or their neighbours
OVERLAP = 0.5
#: a record whose halves' centroids are further apart than this share of its extent is
#: still drifting (a chaotic cloud's sampling noise is about 1 / sqrt(record / 2))
DRIFT = 0.25
#: a multiplier's log modulus below this is below double precision over one period: the
#: grid's initial conditions collapse onto the orbit within one period (the guard)
LOG_EPSILON = math.log(np.finfo(float).eps)


def _distance(a, b):
    """max(|theta_a - theta_b| modulo 2 pi, |phi_a - phi_b|), broadcast."""
    return np.maximum(np.abs(wrap_angle(a[..., 0] - b[..., 0])), np.abs(a[..., 1] - b[..., 1]))


@dataclass(frozen=True)
class Search:
    """What is searched (the coverage the result states)."""

    grid: tuple = (24, 24)  # (n_theta, n_phi) initial conditions
    theta_range: tuple = (-math.pi, math.pi)  # both ends included (basins.basins' grid)
    phi_range: tuple = (-math.pi, math.pi)
    transient: int = 400  # most periods before a trajectory settles
    k_max: int = 8  # periods of period-k orbits searched
    tol: float = 1e-8  # recurrence |F^k z - z|
    record: int = 400  # periods recorded of unsettled ones
    lyapunov_periods: int = 2000  # periods of the Lyapunov estimate
    zero_band: float = 5e-3  # |lambda| below this (+ 3 error): zero
    newton_tol: float = 1e-9  # Newton residual on F^k


def search_settings(names=None, **kwargs):
    """The checked Search (errors name the API's arguments, or ``names``' flags)."""
    names = names or {}

    def name(k):
        return names.get(k, k)

    known = [f.name for f in Search.__dataclass_fields__.values()]
    for k in kwargs:
        if k not in known:
            raise ValueError(
                f"{k} is not a setting of attractors (its settings: {', '.join(known)})"
            )
    s = Search(**kwargs)
    grid = validate.grid_shape(name("grid"), s.grid)
    return Search(
        grid=grid,
        theta_range=validate.interval(name("theta_range"), s.theta_range),
        phi_range=validate.interval(name("phi_range"), s.phi_range),
        transient=validate.integer(name("transient"), s.transient, 1, 1_000_000),
        k_max=validate.integer(name("k_max"), s.k_max, 1, 64),
        tol=validate.positive(name("tol"), s.tol, 1e-3),
        record=validate.integer(name("record"), s.record, 10, 1_000_000),
        lyapunov_periods=validate.integer(
            name("lyapunov_periods"), s.lyapunov_periods, 10 * LYAPUNOV_BLOCKS, 10_000_000
        ),
        zero_band=validate.positive(name("zero_band"), s.zero_band),
        newton_tol=validate.positive(name("newton_tol"), s.newton_tol, 1e-3),
    )


@dataclass
class Attractor:
    """One attractor: its type, k and winding (periodic ones), its points (the k points of
    a periodic orbit, or the recorded cloud), multipliers of F^k or Lyapunov exponent, and
    how many of the grid's initial conditions reach it."""

    type: str
    count: int = 0
    k: int | None = None
    winding: float | None = None
    points: np.ndarray | None = None
    multipliers: np.ndarray | None = None
    log_multipliers: np.ndarray | None = None
    exponent: float | None = None
    exponent_error: float | None = None
    symmetric: bool | None = None
    branch: str | None = None
    residual: float | None = None
    iterations: int | None = None
    cells: frozenset | None = field(default=None, repr=False)

    def to_dict(self, total):
        d = {"type": self.type, "basin_share": self.count / total, "count": self.count}
        if self.k is not None:
            d["k"] = self.k
        if self.winding is not None:
            d["winding"] = self.winding
        if self.type in ("period-1", "period-k", "tumbling"):
            center = math.pi if self.branch == "backward" else 0.0  # about its mean
            d["points"] = [[float(wrap_angle(p[0], center)), float(p[1])] for p in self.points]
            d["multipliers"] = (
                [[float(m.real), float(m.imag)] for m in self.multipliers]
                if np.all(np.isfinite(self.multipliers))
                else None
            )
            d["log_multipliers"] = [float(v) for v in self.log_multipliers]
            d["newton_residual"], d["newton_iterations"] = self.residual, self.iterations
            if self.log_multipliers[0] < LOG_EPSILON * self.k:
                d["below_double_precision"] = True
        d["branch"], d["symmetric"] = self.branch, bool(self.symmetric)
        if self.exponent is not None:
            d["exponent"], d["exponent_error"] = self.exponent, self.exponent_error
        return d


@dataclass
class Attractors:
    """The classification of one parameter point (``to_dict``: the JSON)."""

    attractors: list[Attractor]
    coverage: dict[str, Any]
    map: dict[str, Any]
    seconds: float

    def shares(self):
        """{type: basin share} summed over the attractors of each type."""
        total = self.coverage["initial_conditions"]
        out = {t: 0.0 for t in TYPES}
        for a in self.attractors:
            out[a.type] += a.count / total
        return out

    def to_dict(self):
        total = self.coverage["initial_conditions"]
        types = sorted({a.type for a in self.attractors})
        return {
            **self.map,
            "attractors": [a.to_dict(total) for a in self.attractors],
            "shares": self.shares(),
            "coverage": self.coverage,
            "summary": _summary(types, self.coverage),
            "seconds": self.seconds,
        }


def _summary(types, coverage):
    cov = (
        f"{coverage['initial_conditions']} initial conditions on a "
        f"{coverage['grid'][0]} x {coverage['grid'][1]} grid, transient "
        f"{coverage['transient']} periods, periods k <= {coverage['k_max']}"
    )
    left = coverage["not_classified_share"]
    tail = f"; {100 * left:.2f} % not classified" if left else "; every one classified"
    if types == ["period-1"]:
        return f"only period-1 attractors ({cov}{tail})"
    return f"attractors of type {', '.join(types) or 'none'} ({cov}{tail})"


def _grid_points(s):
    th = np.linspace(*s.theta_range, s.grid[0])
    ph = np.linspace(*s.phi_range, s.grid[1])
    TH, PH = np.meshgrid(th, ph)
    return np.stack([TH.ravel(), PH.ravel()], axis=1)


def _recurrence(P, k_max, tol):
    """For each column of paths P (n + 1, m, 2): the smallest k <= k_max with
    |P[-1] - P[-1-k]| and |P[-2] - P[-2-k]| below tol (0 for none), and the unwrapped
    theta advance over those k periods."""
    m = P.shape[1]
    ks, adv = np.zeros(m, int), np.zeros(m)
    with np.errstate(invalid="ignore"):
        for k in range(k_max, 0, -1):  # the smallest k is the one kept
            hit = (_distance(P[-1], P[-1 - k]) < tol) & (_distance(P[-2], P[-2 - k]) < tol)
            ks[hit] = k
            adv[hit] = P[-1, hit, 0] - P[-1 - k, hit, 0]
    return ks, adv


def _confirm(fmap, k, m, nodes, s, branches):
    """An Attractor from Newton on F^k, or None where Newton fails or the orbit is not
    stable (a recurrent orbit that is not an attractor is not classified)."""
    try:
        z, J, logdet, res, it, ok = newton_periodic(fmap, nodes, s.newton_tol)
    except (shooting.IntegrationError, ArithmeticError, np.linalg.LinAlgError):
        return None
    if not ok:
        return None
    d = _minimal_period(z, max(s.tol, 10 * s.newton_tol, SAME_POINT))
    if d < k:  # Newton on F^k found an orbit of period d | k: solve that
        return _confirm(fmap, d, m * d // k, z[:d], s, branches) if (m * d) % k == 0 else None
    mult = multipliers(LogMonodromy.product(J, float(np.sum(logdet))))
    if not mult.log_spectral_radius < 0:
        return None
    kind = "tumbling" if m else ("period-1" if k == 1 else "period-k")
    a = Attractor(
        kind,
        k=int(k),
        winding=float(m / k),
        points=z,
        multipliers=mult.values,
        log_multipliers=mult.log_moduli,
        residual=res,
        iterations=int(it),
    )
    if kind == "period-1":
        a.symmetric, a.branch = False, None
        for name, (z0, symmetric) in branches.items():
            if _distance(z[0], np.asarray(z0)) < 1e-6:
                a.symmetric, a.branch = symmetric, name
    return a


#: two points of an orbit Newton converged on F^k closer than this are one point (rounding
#: separates them by ~1e-15; a recurrence tol below it found one fixed point as "period 5")
SAME_POINT = 1e-10


def _minimal_period(z, tol):
    """The smallest d dividing k = len(z) with z_{j+d} = z_j (theta modulo 2 pi) for all j."""
    k = len(z)
    for d in range(1, k):
        if k % d == 0 and np.all(_distance(z, np.roll(z, -d, axis=0)) < tol):
            return d
    return k


def _drifting(path):
    """Whether the centroids of the two halves of ``path`` (theta on the circle: the
    points as (cos theta, sin theta, phi)) are more than DRIFT of its extent apart."""
    E = np.stack([np.cos(path[:, 0]), np.sin(path[:, 0]), path[:, 1]], axis=1)
    half = len(E) // 2
    shift = np.linalg.norm(E[:half].mean(axis=0) - E[half:].mean(axis=0))
    return bool(shift > DRIFT * np.linalg.norm(np.ptp(E, axis=0)))


def _known(found, a):
    """The periodic attractor of ``found`` that ``a`` is (same k and winding, its first
    point within 1e-6 of one of theirs), else ``a``, appended to found."""
    for x in found:
        if x.k == a.k and x.winding == a.winding and _on(x, a.points[:1], 1e-6)[0]:
            return x
    found.append(a)
    return a


def _on(a, finals, tol):
    """Which of ``finals`` lie within tol of one of the periodic attractor's points."""
    return np.min(_distance(finals[:, None, :], a.points[None, :, :]), axis=1) < tol


def _cells(points, lo, hi):
    """The occupied cells (CELLS x CELLS over theta in [-pi, pi), phi in [lo, hi])."""
    i = np.clip(((wrap_angle(points[:, 0]) + math.pi) / TWO_PI * CELLS).astype(int), 0, CELLS - 1)
    j = np.clip(((points[:, 1] - lo) / max(hi - lo, 1e-300) * CELLS).astype(int), 0, CELLS - 1)
    return frozenset((i * CELLS + j).tolist())


def _dilated(cells):
    """The cells and their 8 neighbours (theta periodic)."""
    out = set()
    for c in cells:
        i, j = divmod(c, CELLS)
        out.update(
            ((i + di) % CELLS) * CELLS + j + dj
            for di in (-1, 0, 1)
            for dj in (-1, 0, 1)
            if 0 <= j + dj < CELLS
        )
    return frozenset(out)


def attractors(
    params: ParamsLike | None = None,
    fmap: StroboscopicMap | None = None,
    *,
    model: ModelLike | None = None,
    **search: Any,
) -> Attractors:
    """Classify the long-time behaviour of the stroboscopic map from a grid of initial
    conditions (module docstring): period-1 (symmetric or asymmetric), period-k (k <=
    k_max, each confirmed by Newton on F^k with its multipliers), tumbling (with its
    winding number), quasi-periodic and chaotic (with the largest Lyapunov exponent per
    period), each with its basin share; the coverage says what was searched and what was
    not classified.  ``params``: the swimmer's (beta, gamma, omega), of ``model`` where
    given (a two-link swimcore.Model, ModelSpec or model file: its ModelMap; None, the
    paper's); or ``fmap``, any StroboscopicMap (then params and model are None).
    ``search``: the fields of :class:`Search`.
    Returns an :class:`Attractors` (``to_dict()``: the JSON)."""
    if (params is None) == (fmap is None):
        raise ValueError(
            "attractors needs params (the swimmer's) or fmap (a StroboscopicMap), one of them"
        )
    if fmap is not None and model is not None:
        raise validate.ArgumentError(
            "model", "is the model of params: with fmap (a StroboscopicMap) give neither", ["fmap"]
        )
    if fmap is None:
        model = None if model is None else nlink.as_model(model)
        fmap = SwimmerMap(params) if model is None or model.is_paper else ModelMap(params, model)
    elif not isinstance(fmap, StroboscopicMap):
        raise validate.invalid("fmap", "a StroboscopicMap", fmap)
    s = search_settings(**search)
    return classify(fmap, s)


def classify(fmap, s):
    """attractors() on a checked Search ``s`` (search_settings)."""
    t0 = time.perf_counter()
    Z0 = _grid_points(s)
    n = Z0.shape[0]
    z = Z0.copy()
    block = s.k_max + 2  # the recurrence test needs k_max + 2 iterates
    settled_k, settled_m = np.zeros(n, int), np.zeros(n, int)
    tails = {}  # index -> its last k + 1 points (unwrapped)
    failed = np.zeros(n, bool)
    active = np.ones(n, bool)
    periods = 0
    while active.any() and periods < s.transient:
        idx = np.nonzero(active)[0]
        P = fmap.paths(z[idx], block)
        periods += block
        bad = ~np.all(np.isfinite(P[-1]), axis=1)
        failed[idx[bad]], active[idx[bad]] = True, False
        ks, adv = _recurrence(P, s.k_max, s.tol)
        for c in np.nonzero((ks > 0) & ~bad)[0]:
            i = idx[c]
            settled_k[i], settled_m[i] = ks[c], int(round(adv[c] / TWO_PI))
            tails[i] = P[-1 - ks[c] : -1, c].copy()
            active[i] = False
        last = P[-1].copy()
        last[:, 0] = wrap_angle(last[:, 0])
        z[idx[~bad]] = last[~bad]
    found, reasons = [], {}
    branches = fmap.branch_orbits()

    def note(why, count):
        reasons[why] = reasons.get(why, 0) + int(count)

    # the recurrent trajectories: one Newton per distinct orbit
    todo = [i for i in np.nonzero(settled_k)[0]]
    finals = z
    pending = np.zeros(n, bool)
    pending[todo] = True
    for i in todo:
        if not pending[i]:
            continue
        k, m = settled_k[i], settled_m[i]
        same = pending & (settled_k == k) & (settled_m == m)
        a = _confirm(fmap, k, m, tails[i], s, branches)
        if a is None:
            near = same & (_distance(finals, finals[i]) < 1e-4)
            near[i] = True
            note(
                f"recurrent with period {k} but not confirmed by Newton on F^{k} as a stable orbit",
                near.sum(),
            )
            pending &= ~near
            continue
        a = _known(found, a)
        mine = same & _on(a, finals, 1e-5)
        mine[i] = True
        a.count += int(mine.sum())
        pending &= ~mine
    # those still moving after the transient: first those at a periodic attractor found
    rest = np.nonzero(active)[0]
    for a in found:
        if rest.size:
            hit = _on(a, finals[rest], 1e-5)
            a.count += int(hit.sum())
            rest = rest[~hit]
    if rest.size:
        _non_periodic(fmap, s, rest, finals, found, note, branches)
    note("an integration failed", failed.sum())
    reasons = {k: v for k, v in reasons.items() if v}
    classified = sum(a.count for a in found)
    coverage = {
        "grid": list(s.grid),
        "theta_range": list(s.theta_range),
        "phi_range": list(s.phi_range),
        "initial_conditions": n,
        "transient": s.transient,
        "block": block,
        "k_max": s.k_max,
        "recurrence_tol": s.tol,
        "record": s.record,
        "lyapunov_periods": s.lyapunov_periods,
        "zero_band": s.zero_band,
        "settled_within_transient": int(np.count_nonzero(settled_k)),
        "not_classified_share": (n - classified) / n,
        "not_classified": {k: v / n for k, v in reasons.items()},
        "searched": list(TYPES),
    }
    return Attractors(found, coverage, fmap.describe(), time.perf_counter() - t0)


def _non_periodic(fmap, s, rest, finals, found, note, branches):
    """Record the trajectories still moving; those approaching a stable periodic orbit
    (``_approached``) are its; group the others by the cells they visit and give each
    group its Lyapunov exponent and type (module docstring)."""
    P = fmap.paths(finals[rest], s.record)
    ok = np.all(np.isfinite(P[-1]), axis=1)
    note("an integration failed", (~ok).sum())
    rest, P = rest[ok], P[:, ok]
    moving = []
    for c in range(rest.size):
        a = _approached(fmap, s, P[:, c], branches)
        if a is None:
            moving.append(c)
        else:
            _known(found, a).count += 1
    # a trajectory on an attractor is stationary: the two halves of its record have one
    # centroid (within DRIFT of the cloud's extent); a slow transient, drifting still, has
    # not (its largest exponent may be within the zero band: a multiplier near 1)
    drifting = [c for c in moving if _drifting(P[:, c])]
    note(
        f"still drifting after {s.transient} + {s.record} periods (a slow transient: "
        "longer transient or record)",
        len(drifting),
    )
    moving = [c for c in moving if c not in drifting]
    if not moving:
        return
    P = P[:, moving]
    lo, hi = float(np.min(P[..., 1])), float(np.max(P[..., 1]))
    cells = [_cells(P[:, c], lo, hi) for c in range(P.shape[1])]
    winding = (P[-1, :, 0] - P[0, :, 0]) / (TWO_PI * s.record)
    group = -np.ones(P.shape[1], int)
    reps, union = [], []  # a representative and the cells of each group
    for c in range(P.shape[1]):
        for g, u in enumerate(union):
            if len(cells[c] & u) >= OVERLAP * len(cells[c]):
                group[c] = g
                union[g] = u | _dilated(cells[c])
                break
        else:
            group[c] = len(reps)
            reps.append(c)
            union.append(_dilated(cells[c]))
    for g, r in enumerate(reps):
        members = int(np.count_nonzero(group == g))
        try:
            lam, err, _ = lyapunov_exponent(fmap, P[-1, r], s.lyapunov_periods)
        except (shooting.IntegrationError, ArithmeticError):
            note("the Lyapunov exponent could not be computed", members)
            continue
        band = s.zero_band + 3 * err
        if lam < -band:
            note(
                f"contracting (Lyapunov exponent {lam:.3g}) without a stable orbit of "
                f"period <= {s.k_max}: the transient is too short or the period above "
                "the bound",
                members,
            )
            continue
        found.append(
            Attractor(
                "chaotic" if lam > band else "quasi-periodic",
                count=members,
                winding=float(winding[r]),
                points=P[:, r].copy(),
                exponent=lam,
                exponent_error=err,
                cells=cells[r],
            )
        )


def _approached(fmap, s, path, branches):
    """The stable periodic orbit (k <= k_max) that a trajectory still moving approaches:
    Newton on F^k from its last k points, accepted where its last point is nearer the
    orbit than the point k_max + 1 periods before (or within tol of it).  A weakly
    contracting trajectory (largest exponent within the zero band) is so told from an
    invariant circle, which has no stable orbit to approach."""
    for k in range(1, s.k_max + 1):
        m = int(round((path[-1, 0] - path[-1 - k, 0]) / TWO_PI))
        a = _confirm(fmap, k, m, path[-k:], s, branches)
        if a is None:
            continue
        before, last = (
            float(np.min(_distance(p[None, :], a.points))) for p in (path[-s.k_max - 2], path[-1])
        )
        if last < before or last < s.tol:
            return a
    return None


def search_dict(s):
    """The Search as plain JSON values (the atlas's settings)."""
    return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(s).items()}

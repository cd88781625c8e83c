"""The stability atlas: the symmetric forward and backward orbits over a (beta, omega)
grid, for one or several gamma, as an xarray Dataset (NetCDF), on all local cores or on
a dask.distributed cluster.

The grid is cut into tiles (fixed by the grid and the tile shape alone, never by the
number of workers, so that every way of running gives the same numbers).  A tile is a
continuation, not a set of cold solves: it starts with one cold ``find_orbit`` at its
easiest corner (largest omega, smallest beta) and walks its rows from large to small
omega, each row from small to large beta, each point started from a predictor built
from the converged neighbours already solved (bilinear from left, upper and upper-left,
else a secant along beta or omega, else the nearest neighbour).  A point that cannot be
solved is recorded as not converged, with a status code saying why (the CF flag
convention: ``flag_values`` / ``flag_meanings``), and NaN in every value.

Tiles are checkpointed as they finish (one ``.npz`` each, written atomically, beside the
output), so ``resume=True`` recomputes only what is missing; tiles lost with a dying
worker are submitted again.  The same machinery runs the basin-share atlas
(:func:`basin_atlas`): per grid point, the share of a grid of initial conditions that
each stable symmetric orbit attracts.
"""
import ast
import cmath
import contextlib
import dataclasses
import functools
import hashlib
import json
import math
import os
import re
import sys
import time
import warnings
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from ..common import outputs, validate
from ..dynamics.orbits import find_orbit
from ..model.params import Params

BRANCHES = ("forward", "backward")
CENTERS = {"forward": 0.0, "backward": math.pi}

#: why a point is (not) converged: the values of ``{branch}_status``
STATUS = ("converged", "newton_no_convergence", "line_search_failed", "integration_failed",
          "singular_jacobian", "other_failure", "not_attempted")
_STATUS_PATTERNS = (("no convergence in", 1), ("line search failed", 2),
                    ("integration stopped", 3), ("not finite", 3), ("singular", 4))
NOT_ATTEMPTED = STATUS.index("not_attempted")

#: how ``asymmetric_exist`` is decided (stored in the dataset's attributes)
ASYMMETRIC_DETECTION = (
    "Lefschetz fixed-point index. Each hyperbolic fixed point z* of the stroboscopic map F "
    "has index sign det(I - M) (M its monodromy). F is the time-T map of a flow on the "
    "(theta mod 2 pi, phi) cylinder, homotopic to the identity, and maps a compact annulus "
    "(|phi| bounded by the spring) into itself, so the indices of all its fixed points sum "
    "to the Euler characteristic of the annulus, 0. If index(forward) + index(backward) != 0 "
    "further period-T orbits must exist; they are the asymmetric orbits (they come in pairs "
    "exchanged by the symmetry S, of equal index; at the subcritical pitchfork of the "
    "backward orbit the pair of saddles, index -1 each, balances the stable backward orbit). "
    "Values: 1 exist (forced by the index), 0 not forced (index sum 0: none need exist, "
    "pairs of opposite index are not excluded), -1 unknown (a symmetric orbit did not "
    "converge).")

AMPLITUDE = ("half the peak-to-peak of theta(t) (resp. phi(t)) over one period, i.e. "
             "max |theta - c| (max |phi|) for the symmetric orbit: sampled at "
             "{n} points per half period (the half period suffices by the symmetry), the "
             "interval beside the largest sample integrated again with 16 samples, and a "
             "parabola through the largest of those and its neighbours")


@dataclass(frozen=True)
class Settings:
    """Solver settings of an atlas (all of them go into the dataset's attributes)."""
    tol: float = None                  # shooting tolerance; None: find_orbit's default,
    #                                    max(1e-10, the integration's noise floor)
    rtol: float = 1e-11                # integration tolerances
    atol: float = 1e-13
    max_iter: int = 30                 # Newton iterations (find_orbit's default)
    max_guesses: int = 3               # predictors tried per point before a cold start
    cold_starts: int = 3               # cold find_orbit calls per tile and branch, plus
    cold_fraction: float = 0.02        # this share of the tile's points
    amplitude_samples: int = 32        # samples per half period for the amplitudes
    amplitude_rtol: float = 1e-9


@dataclass(frozen=True)
class Grid:
    """The (gamma, beta, omega) grid and its cutting into tiles."""
    gammas: tuple
    beta: tuple                        # (lo, hi)
    omega: tuple
    shape: tuple                       # (n_beta, n_omega)
    log: tuple = ()                    # names of the axes with logarithmic spacing
    tile: tuple = (20, 20)             # (n_beta, n_omega) of a tile

    def __post_init__(self):
        # plain tuples of floats and ints (the checks are in _grid, before a Grid is made)
        object.__setattr__(self, "gammas", tuple(float(g) for g in np.atleast_1d(self.gammas)))
        for name in ("beta", "omega"):
            object.__setattr__(self, name, tuple(float(v) for v in getattr(self, name)))
        object.__setattr__(self, "shape", tuple(int(n) for n in self.shape))
        object.__setattr__(self, "tile", tuple(int(n) for n in self.tile))
        object.__setattr__(self, "log", tuple(sorted(set(self.log))))

    def axis(self, name):
        lo, hi = getattr(self, name)
        n = self.shape[0 if name == "beta" else 1]
        return np.geomspace(lo, hi, n) if name in self.log else np.linspace(lo, hi, n)

    def tiles(self):
        """(gamma index, beta slice, omega slice) of every tile, cheapest last."""
        out = []
        nb, no = self.shape
        tb, to = self.tile
        for g in range(len(self.gammas)):
            for b0 in range(0, nb, tb):
                for o0 in range(0, no, to):
                    out.append((g, slice(b0, min(b0 + tb, nb)), slice(o0, min(o0 + to, no))))
        # small omega (long periods, very unstable backward orbits) costs most: submit the
        # expensive tiles first, so that the last ones to finish are short
        return sorted(out, key=lambda t: (t[2].start, t[1].start, t[0]))


def tile_name(t):
    g, bs, os_ = t
    return f"g{g}-b{bs.start}-o{os_.start}"


# -- the arguments: one set of checks for the API and the command line ----------------

#: the most points an atlas holds, all gammas together: the orbit atlas keeps 127 bytes a
#: point (26 variables), about four times over while its tiles are gathered, assembled
#: and written, so about 2 GB at the limit (the 200 x 200 default is 40,000 points)
MAX_POINTS = 4_000_000
#: the most tiles (each is a task, a checkpoint file and a step of the progress bar)
MAX_TILES = 100_000
#: the most local worker processes
MAX_WORKERS = 256
#: how long a dask run waits for a worker while its cluster has none; then it gives up
#: (the finished tiles stay checkpointed, so that a resumed run goes on from them)
NO_WORKER_TIMEOUT_S = 120.0

#: the command line's flag for each argument: its errors name the flag, the API's the
#: argument
CLI_NAMES = {"gamma": "--gamma", "beta": "--beta", "omega": "--omega", "grid": "--grid",
             "log": "--log", "tile": "--tile", "out": "--out", "plot": "--plot",
             "scheduler": "--scheduler", "workers": "--workers", "resume": "--resume",
             "basin_grid": "--basins"}


def _pair(name, value, minimum):
    """Two integers in [minimum, MAX_POINTS] (a grid or tile shape)."""
    what = f"{name} must be two integers >= {minimum}, got {validate.show(value)}"
    if isinstance(value, (str, bytes, dict)):
        raise ValueError(what)
    try:
        items = list(value)
    except TypeError:
        raise ValueError(what) from None
    if len(items) != 2:
        raise ValueError(what)
    return tuple(validate.integer(name, v, minimum, MAX_POINTS) for v in items)


def _gammas(name, gamma):
    """One finite number or a list of distinct ones."""
    try:
        ndim = np.ndim(gamma)
    except (TypeError, ValueError):
        ndim = -1
    if ndim not in (0, 1) or isinstance(gamma, (str, bytes)):
        raise ValueError(f"{name} must be a number or a list of numbers, got "
                         f"{validate.show(gamma)}")
    values = tuple(validate.number(name, g) for g in ([gamma] if ndim == 0 else list(gamma)))
    if not values:
        raise ValueError(f"{name} needs at least one value")
    if len(set(values)) < len(values):
        raise ValueError(f"{name} lists a value twice, got {validate.show(values)}")
    return values


def _grid(names, gamma, beta, omega, grid, log, tile):
    """The checked Grid; sizes bounded by MAX_POINTS and MAX_TILES."""
    name = {k: names.get(k, k) for k in ("gamma", "beta", "omega", "grid", "log", "tile")}
    gammas = _gammas(name["gamma"], gamma)
    beta = validate.interval(name["beta"], beta)
    omega = validate.interval(name["omega"], omega)
    if omega[0] <= 0:
        raise ValueError(f"{name['omega']} must be two finite numbers 0 < lo < hi, got "
                         f"{validate.show(omega)}")
    logs = (log,) if isinstance(log, str) else log
    try:
        logs = tuple(validate.choice(name["log"], a, ("beta", "omega")) for a in logs)
    except TypeError:
        raise ValueError(f"{name['log']} must be 'beta', 'omega' or a list of them, got "
                         f"{validate.show(log)}") from None
    for axis in logs:
        if (beta, omega)[axis == "omega"][0] <= 0:
            raise ValueError(f"{name['log']} {axis} needs {names.get(axis, axis)} > 0, got "
                             f"{validate.show((beta, omega)[axis == 'omega'])}")
    nb, no = _pair(name["grid"], grid, 2)
    tb, to = _pair(name["tile"], tile, 1)
    points = len(gammas) * nb * no
    if points > MAX_POINTS:
        raise ValueError(f"{name['grid']} {nb} x {no}"
                         + (f" at {len(gammas)} gammas" if len(gammas) > 1 else "")
                         + f" is {points:,} points; an atlas holds at most {MAX_POINTS:,} "
                           "(127 bytes a point, held about 4 times over: 2 GB)")
    tiles = len(gammas) * -(-nb // tb) * -(-no // to)
    if tiles > MAX_TILES:
        raise ValueError(f"{name['tile']} {tb} x {to} cuts the grid into {tiles:,} tiles; at "
                         f"most {MAX_TILES:,} (each is a task and a checkpoint file): give "
                         "larger tiles")
    return Grid(gammas, beta, omega, (nb, no), logs, (tb, to))


@dataclass(frozen=True)
class _Run:
    """How an atlas runs and what it writes (checked)."""
    out: Path = None                   # the .nc file
    plot: Path = None                  # the regime map
    folder: Path = None                # the checkpoint (tiles) folder
    scheduler: object = None           # a dask address or Client
    workers: int = None
    resume: bool = False
    progress: bool = True
    keep_tiles: bool = False


def _run(names, out, plot, checkpoint, scheduler, workers, resume, progress, keep_tiles):
    """The checked _Run: every output checked before anything is computed (the file's
    folder exists, the tiles folder is ours or new, outputs.py)."""
    def name(k):
        return names.get(k, k)
    resume, progress, keep_tiles = (validate.boolean(name(k), v) for k, v in (
        ("resume", resume), ("progress", progress), ("keep_tiles", keep_tiles)))
    out = None if out is None else validate.output_file(name("out"), out, (".nc",))
    plot = None if plot is None else validate.output_file(name("plot"), plot,
                                                          (".png", ".pdf", ".svg"))
    folder = None
    if checkpoint is not None:
        folder = outputs.output_folder(name("checkpoint"), checkpoint, "atlas", _foreign)
    elif out is not None:
        folder = outputs.output_folder(f"{name('out')} {out}: its tiles folder",
                                       Path(f"{out}.tiles"), "atlas", _foreign)
    if resume and folder is None:
        raise ValueError(f"{name('resume')} needs {name('out')} or checkpoint (where the tiles "
                         "are)")
    if scheduler is not None and not hasattr(scheduler, "submit") and (
            not isinstance(scheduler, str) or not scheduler.strip()):
        raise ValueError(f"{name('scheduler')} must be a dask.distributed address "
                         f"(tcp://HOST:PORT) or Client, got {validate.show(scheduler)}")
    if workers is not None:
        workers = validate.integer(name("workers"), workers, 0, MAX_WORKERS)
    if scheduler is None and ((os.cpu_count() or 1) if workers is None else workers) > 1:
        _check_spawn(name("workers"), workers)
    return _Run(out, plot, folder, scheduler, workers, resume, progress, keep_tiles)


def _check_spawn(name, workers):
    """Local worker processes are started by multiprocessing's spawn, which runs the main
    script again in each of them (as ``__mp_main__``): a script that calls the atlas
    outside an ``if __name__ == "__main__":`` block would start it again in every worker,
    which multiprocessing refuses.  A script with no such block is refused here."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    if spec is not None:
        if spec.name.rpartition(".")[2] == "__main__":   # python -m package: not run again
            return
        path = spec.origin
    else:
        path = getattr(main, "__file__", None)
    if not path:                                         # interactive, python -c
        return
    try:
        tree = ast.parse(Path(path).read_text())
    except (OSError, SyntaxError, ValueError):
        return
    guards = ("__name__ == '__main__'", "'__main__' == __name__")
    if any(isinstance(n, ast.Compare) and ast.unparse(n) in guards for n in ast.walk(tree)):
        return
    shown = "all cores" if workers is None else workers
    raise ValueError(f"{name} {shown}: worker processes run {path} again (multiprocessing's "
                     "spawn), so it needs its work under 'if __name__ == \"__main__\":' "
                     f"(or {name} 1, in this process)")


def _orbit_settings(settings):
    """The checked Settings of the orbit atlas, as a dict."""
    known = [f.name for f in dataclasses.fields(Settings)]
    for k in settings:
        if k not in known:
            raise ValueError(f"{k} is not an argument of atlas (its settings: "
                             f"{', '.join(known)})")
    s = asdict(Settings(**settings))
    s["rtol"], s["atol"] = validate.tolerances(s["rtol"], s["atol"])
    if s["tol"] is not None:
        s["tol"] = validate.tolerances(s["rtol"], s["atol"], s["tol"])[2]
    for k, lo, hi in (("max_iter", 1, 1000), ("max_guesses", 0, 100),
                      ("cold_starts", 0, MAX_POINTS), ("amplitude_samples", 2, 100_000)):
        s[k] = validate.integer(k, s[k], lo, hi)
    if validate.nonnegative("cold_fraction", s["cold_fraction"]) > 1:
        raise ValueError(f"cold_fraction must be a share in [0, 1], got "
                         f"{validate.show(s['cold_fraction'])}")
    s["cold_fraction"] = float(s["cold_fraction"])
    s["amplitude_rtol"] = validate.positive("amplitude_rtol", s["amplitude_rtol"],
                                            validate.MAX_RTOL, validate.MIN_RTOL)
    return s


def _basin_settings(names, basin_grid, max_periods, capture, rtol):
    """The checked settings of the basin-share atlas: as basins.basins checks them."""
    from .basins import MAX_PERIODS
    return {"basin_grid": validate.integer(names.get("basin_grid", "basin_grid"), basin_grid,
                                           2, validate.MAX_GRID),
            "max_periods": validate.integer("max_periods", max_periods, 1, MAX_PERIODS),
            "capture": validate.positive("capture", capture, math.pi),
            "rtol": validate.positive("rtol", rtol, validate.MAX_RTOL, validate.MIN_RTOL)}


# -- one tile of the orbit atlas -------------------------------------------------------

#: per-point variables of the orbit atlas (name: dtype); each is prefixed by the branch
ORBIT_VARS = {"converged": bool, "stable": bool, "log_spectral_radius": float, "V": float,
              "X": float, "theta_amplitude": float, "phi_amplitude": float,
              "theta0": float, "phi0": float, "fixed_point_index": np.int8,
              "leading_multiplier_sign": np.int8, "status": np.int8, "iterations": np.int16}


_MSG_NUMBERS = re.compile(r"\s*\([^)]*\)")


def status_code(message):
    if message.startswith("converged"):
        return 0
    low = message.lower()
    for pattern, code in _STATUS_PATTERNS:
        if pattern in low:
            return code
    return STATUS.index("other_failure")


def log_spectral_radius(orbit):
    """The orbit's own value when it has one (the robust solver), else log of rho."""
    v = getattr(orbit, "log_spectral_radius", None)
    if v is not None:
        return float(v)
    rho = float(orbit.spectral_radius)
    return math.log(rho) if rho > 0 else -math.inf


def floquet_signs(orbit):
    """(sign of the leading Floquet multiplier, fixed-point index sign det(I - M)) of a
    converged orbit, from its multipliers in log form (floquet.py), so that they are
    defined however large or small the multipliers (a modulus below 1e-308 is NaN in
    ``multipliers``; its log is finite).  0 where a value is not determined: the index
    when the log moduli are not finite, the sign when the leading modulus underflows.

    det M > 0 (Liouville), so a real pair has one sign; then 1 - mu > 0 for mu < 0, and
    1 - e^l has the sign of -l for mu = e^l > 0.  A complex pair gives |1 - mu|^2 > 0."""
    lead = complex(orbit.multipliers[0])
    logs = np.asarray(orbit.log_multipliers, dtype=float)
    if np.isnan(logs).any():
        return 0, 0
    if math.isnan(lead.real) or lead == 0:  # |mu| < 1e-308 for both: 1 - mu > 0
        return 0, 1
    if abs(math.sin(cmath.phase(lead))) > 1e-9:   # a complex pair (of any modulus)
        return 0, 1
    if lead.real < 0:
        return -1, 1
    return 1, int(np.sign(logs[0]) * np.sign(logs[1]))


def _amplitudes(params, z0, center, settings):
    """max |theta - c| and max |phi| of the symmetric orbit from z0.

    On a symmetric orbit z(t + T/2) = S z(t), so |theta - c| and |phi| are T/2-periodic:
    the half period is sampled at ``amplitude_samples`` points, then the interval of the
    two samples beside each maximum is integrated again with 16 samples, and a parabola
    through the largest of those and its neighbours gives the peak."""
    from ..dynamics.integrate import N_STATE, SUCCESS
    n = settings.amplitude_samples
    half = 0.5 * params.period
    rt, at = settings.amplitude_rtol, settings.amplitude_rtol * 1e-2
    ts = np.linspace(0.0, half, n + 1)
    rows = np.full((n + 1, N_STATE), np.nan)
    integ = _state_integrator()
    if integ(np.array([z0[0], z0[1], 0, 0, 0, 0], float), 0.0, half, params, rt, at, ts,
             rows) != SUCCESS:
        return math.nan, math.nan
    out = []
    h = half / n
    for col, c in ((0, center), (1, 0.0)):
        y = np.abs(rows[1:, col] - c)              # samples 1..n; sample n ~ sample 0
        k = int(np.argmax(y)) + 1                  # index into rows, 1..n
        fine_t = np.linspace(ts[k] - h, ts[k] + h, 17)
        fine = np.full((17, N_STATE), np.nan)
        if integ(rows[k - 1].copy(), fine_t[0], fine_t[-1], params, rt, at, fine_t,
                 fine) != SUCCESS:
            return math.nan, math.nan
        out.append(_peak(np.abs(fine[:, col] - c)))
    return out[0], out[1]


@functools.lru_cache(maxsize=None)
def _state_integrator():
    """integrate(y0, t0, t1, params, rtol, atol, t_samples, samples) -> status, of theta
    and phi alone where integrate.py has that level (REDUCED), else of its state."""
    from ..dynamics import integrate as I
    if hasattr(I, "integrate_level") and hasattr(I, "REDUCED"):
        def run(y0, t0, t1, p, rtol, atol, ts, rows):
            return I.integrate_level(y0[:2].copy(), t0, t1, *p.as_tuple(), I.REDUCED, 2, rtol,
                                     atol, 200_000, ts, rows)[1]
    else:
        def run(y0, t0, t1, p, rtol, atol, ts, rows):
            return I.integrate(y0, t0, t1, *p.as_tuple(), False, rtol, atol, 200_000, ts,
                               rows)[1]
    return run


def _peak(y):
    """The maximum of samples y, refined by a parabola through the largest and its
    neighbours (when it is not at an end)."""
    k = int(np.argmax(y))
    if k == 0 or k == y.size - 1:
        return float(y[k])
    a, b, c = y[k - 1], y[k], y[k + 1]
    curv = a - 2 * b + c
    return float(b - (c - a) ** 2 / (8 * curv)) if curv < 0 else float(b)


def _predictors(ok, jb, io, betas, omegas):
    """Predictors for point (jb, io) from its solved neighbours, best first (a generator
    of [(coefficient, (j, i)), ...]: the guess is the sum of coefficient * solution).

    Rows are walked from large to small omega (io descending), each from small to large
    beta (jb ascending): left (jb-1) and upper (io+1) neighbours are already solved."""
    nb, no = ok.shape

    def good(j, i):
        return 0 <= j < nb and 0 <= i < no and ok[j, i]
    left, up = good(jb - 1, io), good(jb, io + 1)
    if left and up and good(jb - 1, io + 1):
        yield [(1.0, (jb - 1, io)), (1.0, (jb, io + 1)), (-1.0, (jb - 1, io + 1))]
    if left and good(jb - 2, io):
        s = (betas[jb] - betas[jb - 1]) / (betas[jb - 1] - betas[jb - 2])
        yield [(1.0 + s, (jb - 1, io)), (-s, (jb - 2, io))]
    if up and good(jb, io + 2):
        s = (omegas[io] - omegas[io + 1]) / (omegas[io + 1] - omegas[io + 2])
        yield [(1.0 + s, (jb, io + 1)), (-s, (jb, io + 2))]
    found = False
    for j, i in ((jb - 1, io), (jb, io + 1), (jb + 1, io + 1), (jb - 1, io + 1)):
        if good(j, i):
            found = True
            yield [(1.0, (j, i))]
    if not found and ok.any():
        # nothing next to it: the nearest converged point of the tile
        jj, ii = np.nonzero(ok)
        k = int(np.argmin((jj - jb) ** 2 + (ii - io) ** 2))
        yield [(1.0, (int(jj[k]), int(ii[k])))]


def _guesses(z, shots, ok, jb, io, betas, omegas, n):
    """The first n distinct guesses: (z0, multiple-shooting nodes and mesh or None)."""
    out = []
    for combo in _predictors(ok, jb, io, betas, omegas):
        g = sum(c * z[ji] for c, ji in combo)
        if any(abs(g[0] - u[0]) + abs(g[1] - u[1]) <= 1e-12 for u, _ in out):
            continue
        out.append((g, _node_guess(combo, shots)))
        if len(out) == n:
            break
    return out


def _node_guess(combo, shots):
    """The same combination of the neighbours' shooting nodes, when they were solved by
    multiple shooting on one mesh; the nearest neighbour's nodes and mesh otherwise."""
    first = shots.get(combo[0][1])
    if first is None or getattr(first, "nodes", None) is None or len(first.nodes) < 2:
        return None
    mesh = first.mesh
    parts = [shots.get(ji) for _, ji in combo]
    if all(p is not None and p.mesh == mesh for p in parts):
        return sum(c * p.nodes for (c, _), p in zip(combo, parts)), mesh
    return first.nodes.copy(), mesh


def _solve_warm(p, branch, guess, s):
    """find_orbit from the guess; with multiple-shooting nodes, Newton starts from all the
    nodes (the robust solver's own routine), since z0 alone is a poor start where the
    orbit is very unstable (the other nodes follow from it through the unstable flow)."""
    z0, nodes = guess
    if nodes is not None:
        try:
            from ..dynamics import orbits, shooting
            res = shooting.solve(p, nodes[0], "symmetric", CENTERS[branch], mesh=nodes[1],
                                 tol=s.tol, max_iter=s.max_iter, rtol=s.rtol, atol=s.atol)
            o = orbits.orbit_from_shooting(p, branch, "symmetric", res)
            if o.converged:
                return o
        except (ImportError, AttributeError, TypeError, RuntimeError, ValueError,
                np.linalg.LinAlgError):
            pass
    return find_orbit(p, branch, guess=z0, tol=s.tol, max_iter=s.max_iter, rtol=s.rtol,
                      atol=s.atol)


def orbit_tile(task):
    """Solve one tile: task = (gamma, betas, omegas, settings dict).  Returns a dict of
    (n_beta, n_omega) arrays named like the dataset's variables, and 'stats'."""
    gamma, betas, omegas, sdict = task
    s = Settings(**sdict)
    betas, omegas = np.asarray(betas, float), np.asarray(omegas, float)
    nb, no = betas.size, omegas.size
    out = {}
    t0, c0 = time.perf_counter(), time.process_time()
    stats = {"solves": 0, "cold": 0, "points": 0}
    slow = []
    messages = {}
    for branch in BRANCHES:
        center = CENTERS[branch]
        arr = {k: np.zeros((nb, no), dtype=dt) if dt is not float
               else np.full((nb, no), np.nan) for k, dt in ORBIT_VARS.items()}
        arr["status"][:] = NOT_ATTEMPTED
        z = np.full((nb, no, 2), np.nan)
        ok = np.zeros((nb, no), dtype=bool)
        shots = {}
        cold_left = s.cold_starts + int(s.cold_fraction * nb * no)
        for io in range(no - 1, -1, -1):
            for jb in range(nb):
                p = Params(betas[jb], gamma, omegas[io])
                tp = time.perf_counter()
                guesses = _guesses(z, shots, ok, jb, io, betas, omegas, s.max_guesses)
                orbit = None
                for g in guesses:
                    stats["solves"] += 1
                    orbit = _solve_warm(p, branch, g, s)
                    if orbit.converged:
                        break
                if (orbit is None or not orbit.converged) and cold_left > 0:
                    # no neighbour to start from, or none that worked: a cold start
                    # (find_orbit's own strategy: from (c, 0), then following beta up)
                    cold_left -= 1
                    stats["cold"] += 1
                    stats["solves"] += 1
                    orbit = find_orbit(p, branch, tol=s.tol, rtol=s.rtol, atol=s.atol)
                stats["points"] += 1
                slow.append((time.perf_counter() - tp, branch, float(p.beta), float(p.omega),
                             len(guesses), orbit.message[:60] if orbit is not None else ""))
                if orbit is None:
                    continue
                code = status_code(orbit.message) if not orbit.converged else 0
                arr["status"][jb, io] = code
                arr["iterations"][jb, io] = min(int(orbit.iterations), 32767)
                if not orbit.converged:
                    key = _MSG_NUMBERS.sub("", orbit.message).strip()[:80]
                    messages[key] = messages.get(key, 0) + 1
                    continue
                z[jb, io] = orbit.z0
                ok[jb, io] = True
                shots[jb, io] = getattr(orbit, "shooting", None)
                arr["converged"][jb, io] = True
                arr["stable"][jb, io] = bool(orbit.stable)
                arr["log_spectral_radius"][jb, io] = log_spectral_radius(orbit)
                arr["V"][jb, io] = orbit.V
                arr["X"][jb, io] = orbit.X
                arr["theta0"][jb, io], arr["phi0"][jb, io] = orbit.z0
                (arr["leading_multiplier_sign"][jb, io],
                 arr["fixed_point_index"][jb, io]) = floquet_signs(orbit)
                arr["theta_amplitude"][jb, io], arr["phi_amplitude"][jb, io] = _amplitudes(
                    p, orbit.z0, center, s)
        for k, v in arr.items():
            out[f"{branch}_{k}"] = v
    fi, bi = out["forward_fixed_point_index"], out["backward_fixed_point_index"]
    known = out["forward_converged"] & out["backward_converged"] & (fi != 0) & (bi != 0)
    idx = fi.astype(int) + bi
    out["asymmetric_exist"] = np.where(known, (idx != 0).astype(np.int8), -1).astype(np.int8)
    stats["seconds"] = time.perf_counter() - t0
    stats["cpu_seconds"] = time.process_time() - c0
    stats["pid"] = os.getpid()
    stats["messages"] = messages
    stats["slowest"] = sorted(slow, reverse=True)[:5]
    out["stats"] = stats
    return out


# -- one tile of the basin-share atlas ---------------------------------------------------

BASIN_VARS = {"share_forward": float, "share_backward": float, "share_other": float,
              "share_not_converged": float, "forward_stable": bool, "backward_stable": bool}


def basin_tile(task):
    """Basin shares at each point of a tile: task = (gamma, betas, omegas, settings).
    Each initial condition is followed as ``basins.basins`` follows it (captured inside a
    stable orbit's linear capture region where basins.py has them), serially: one tile
    per worker process, and numba's parallel layer is not to be entered from several dask
    threads at once."""
    from . import basins as B
    gamma, betas, omegas, sd = task
    n = int(sd["basin_grid"])
    th = np.linspace(-math.pi, math.pi, n, endpoint=False)
    ph = np.linspace(-math.pi, math.pi, n)
    TH, PH = (a.ravel() for a in np.meshgrid(th, ph))
    nb, no = len(betas), len(omegas)
    out = {k: np.zeros((nb, no), dtype=dt) for k, dt in BASIN_VARS.items()}
    t0, c0 = time.perf_counter(), time.process_time()
    regions = hasattr(B, "_follow_regions") and hasattr(B, "stable_orbits")
    rtol, atol = sd["rtol"], sd["rtol"] * 1e-2
    for jb in range(nb):
        for io in range(no):
            p = Params(betas[jb], gamma, omegas[io])
            if regions:
                orbits = B.stable_orbits(p)
                names = list(orbits)
                att = np.array([o.z0 for o in orbits.values()]).reshape(-1, 2)
                shapes, radii2 = np.zeros((len(names), 2, 2)), np.zeros(len(names))
                for i, o in enumerate(orbits.values()):
                    shapes[i], radii2[i] = B.capture_region(p, o)

                def follow(t, f):
                    return B._follow_regions(t, f, *p.as_tuple(), att, shapes, radii2,
                                             int(sd["max_periods"]), sd["capture"], 1e-9,
                                             rtol, atol)[0]
            else:
                names, att = B.stable_attractors(p)

                def follow(t, f):
                    return B._follow(t, f, *p.as_tuple(), att, int(sd["max_periods"]),
                                     sd["capture"], 1e-9, rtol, atol)[0]
            counts = {}
            for t, f in zip(TH, PH):
                lab = int(follow(t, f))
                counts[lab] = counts.get(lab, 0) + 1
            total = TH.size
            for i, name in enumerate(names):
                out[f"share_{name}"][jb, io] = counts.get(i, 0) / total
                out[f"{name}_stable"][jb, io] = True
            out["share_other"][jb, io] = counts.get(B.OTHER, 0) / total
            out["share_not_converged"][jb, io] = counts.get(B.NOT_CONVERGED, 0) / total
    out["stats"] = {"seconds": time.perf_counter() - t0, "points": nb * no,
                    "cpu_seconds": time.process_time() - c0, "pid": os.getpid()}
    return out


TILE_FUNCTIONS = {"orbits": orbit_tile, "basins": basin_tile}


# -- running the tiles: local processes or a dask.distributed cluster --------------------

def _tasks(grid, settings):
    betas, omegas = grid.axis("beta"), grid.axis("omega")
    return {tile_name(t): (t, (grid.gammas[t[0]], betas[t[1]], omegas[t[2]], settings))
            for t in grid.tiles()}


#: the marker of a checkpoint folder (the grid and settings its tiles belong to)
SPEC = "atlas.json"
#: the files of a checkpoint folder: its marker, tiles, and their parts being written
_OURS = re.compile(r"atlas\.json|g\d+-b\d+-o\d+\.npz|\.(atlas\.json|g\d+-b\d+-o\d+)\.\d+\.part")


def _spec_key(folder):
    """The fingerprint key in ``folder``'s atlas.json; ValueError naming the file when it
    cannot be read or is not a checkpoint's."""
    path = Path(folder) / SPEC
    try:
        spec = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise ValueError(f"{path} cannot be read ({' '.join(str(exc).split())}): not a "
                         "checkpoint of the atlas") from None
    if not isinstance(spec, dict) or not isinstance(spec.get("fingerprint"), str):
        raise ValueError(f"{path} holds no fingerprint: not a checkpoint of the atlas")
    return spec["fingerprint"]


def _foreign(folder):
    """Why ``folder`` is not an atlas checkpoint (None when it is): an atlas.json that
    says so, and nothing but tiles beside it (outputs.py)."""
    if not (folder / SPEC).exists():
        return f"no {SPEC}"
    try:
        _spec_key(folder)
    except ValueError as exc:
        return str(exc)
    return outputs.unlisted(folder, _OURS.fullmatch)


def _clear(folder):
    """Remove a checkpoint's files from ``folder`` (and nothing else)."""
    for f in Path(folder).iterdir():
        if _OURS.fullmatch(f.name):
            f.unlink()


def _replace(path, write):
    """write(file object) to a part file beside ``path``, then renamed onto it."""
    tmp = path.with_name(f".{path.name[:-4] if path.suffix == '.npz' else path.name}"
                         f".{os.getpid()}.part")
    with open(tmp, "wb") as f:                # a file object: no .npz appended
        write(f)
    os.replace(tmp, path)


class Checkpoint:
    """Tiles as .npz files in a folder, with the grid and settings they belong to
    (atlas.json).  Made when the first tile is saved, so that a run that fails before
    leaves no folder; a folder that is not a checkpoint is refused before (_run)."""

    def __init__(self, folder, fingerprint, resume):
        self.folder = Path(folder)
        self.fingerprint = fingerprint
        self.folder.mkdir(parents=True, exist_ok=True)
        spec = self.folder / SPEC
        if resume and spec.exists():
            if _spec_key(self.folder) != fingerprint["key"]:
                raise ValueError(f"cannot resume: the tiles in {self.folder} belong to another "
                                 "grid or other settings (remove the folder, or do not resume)")
        else:
            _clear(self.folder)
            text = json.dumps({"fingerprint": fingerprint["key"], "spec": fingerprint["spec"]},
                              indent=1)
            _replace(spec, lambda f: f.write(text.encode()))

    def load(self, name):
        path = self.folder / f"{name}.npz"
        if not path.exists():
            return None
        try:
            with np.load(path, allow_pickle=False) as f:
                res = {k: f[k] for k in f.files if k != "stats"}
                res["stats"] = json.loads(str(f["stats"]))
            return res
        except Exception:             # a torn or foreign file: compute the tile again
            return None

    def save(self, name, result):
        arrays = {k: v for k, v in result.items() if k != "stats"}
        _replace(self.folder / f"{name}.npz", lambda f: np.savez(
            f, stats=np.array(json.dumps(result["stats"])), **arrays))


def _progress(total, initial, enabled, desc):
    if not enabled:
        return None
    from tqdm import tqdm
    return tqdm(total=total, initial=initial, desc=desc, unit="tile", leave=False)


def run_tiles(fn, tasks, done, on_result, client=None, workers=None, progress=True,
              desc="atlas", max_retries=3):
    """Run fn over the tasks not in ``done``; on_result(name, result) as each finishes.

    client None: ``workers`` local processes (default all cores; 0 or 1 runs in this
    process).  client a distributed.Client: its cluster.  Tiles whose worker died are
    submitted again (up to ``max_retries`` times each)."""
    todo = [n for n in tasks if n not in done]
    bar = _progress(len(tasks), len(tasks) - len(todo), progress, desc)
    workers = (os.cpu_count() or 1) if workers is None else workers
    try:
        if client is not None:
            _run_dask(fn, tasks, todo, on_result, client, bar, max_retries)
        elif workers <= 1 or len(todo) <= 1:
            for n in todo:
                on_result(n, fn(tasks[n][1]))
                if bar is not None:
                    bar.update(1)
        else:
            _run_local(fn, tasks, todo, on_result, workers, bar, max_retries)
    finally:
        if bar is not None:
            bar.close()


def _run_local(fn, tasks, todo, on_result, workers, bar, max_retries):
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool
    remaining = list(todo)
    broken = 0
    ctx = mp.get_context("spawn")       # no fork of a process that may hold threads
    while remaining:
        pool = ProcessPoolExecutor(max_workers=min(workers, len(remaining)), mp_context=ctx)
        try:
            pending = {pool.submit(fn, tasks[n][1]): n for n in remaining}
            while pending:
                finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in finished:
                    n = pending.pop(fut)
                    try:
                        res = fut.result()
                    except BrokenProcessPool:
                        continue
                    on_result(n, res)
                    remaining.remove(n)
                    if bar is not None:
                        bar.update(1)
        except BrokenProcessPool:
            pass
        except BaseException:
            pool.shutdown(wait=False, cancel_futures=True)
            raise
        pool.shutdown(wait=True, cancel_futures=True)
        if remaining:
            broken += 1                 # a worker process died: a new pool for the rest
            if broken > max_retries:
                raise RuntimeError(
                    f"local worker processes died {broken} times; {len(remaining)} tiles left "
                    "undone (from a script, the workers run it again: it needs its work under "
                    "'if __name__ == \"__main__\":')")


def _run_dask(fn, tasks, todo, on_result, client, bar, max_retries):
    from distributed import as_completed
    tries = {n: 0 for n in todo}
    futures = {}

    def submit(n):
        fut = client.submit(fn, tasks[n][1], key=f"atlas-{n}-{tries[n]}-{os.urandom(4).hex()}",
                            pure=False, retries=max_retries)
        futures[fut.key] = fut, n
        return fut
    ac = as_completed([submit(n) for n in todo])
    alone = None                        # since when the cluster has had no worker
    try:
        while not ac.is_empty():
            if not ac.has_ready():
                alone = _no_worker_since(client, alone)
                time.sleep(0.25)
                continue
            fut = next(ac)
            _, n = futures[fut.key]
            try:
                res = fut.result(timeout=5.0)
            except TimeoutError:
                # finished, but its result is on a worker that died: the client computes
                # it again, and this loop goes on watching the workers meanwhile
                alone = _no_worker_since(client, alone)
                ac.add(fut)
                continue
            except Exception as exc:
                # KilledWorker (the tile's workers kept dying) or a lost connection:
                # compute the tile again, a bounded number of times; a genuine error in
                # the tile function is raised after the retries
                del futures[fut.key]
                tries[n] += 1
                if tries[n] > max_retries:
                    raise RuntimeError(f"tile {n} failed {tries[n]} times: {exc!r}") from exc
                ac.add(submit(n))
                continue
            del futures[fut.key]
            on_result(n, res)
            if bar is not None:
                bar.update(1)
    finally:
        if futures:                     # given up or interrupted: nothing left running
            client.cancel([f for f, _ in futures.values()])


def _no_worker_since(client, since):
    """When (time.monotonic) the cluster was last seen losing its last worker; None while
    it has one.  Warns as it happens; RuntimeError after NO_WORKER_TIMEOUT_S without one."""
    if client.nthreads():
        return None
    now = time.monotonic()
    if since is None:
        warnings.warn(f"the dask cluster has no worker (the last one died or left): waiting "
                      f"{NO_WORKER_TIMEOUT_S:g} s for one, then giving up", RuntimeWarning,
                      stacklevel=2)
        return now
    if now - since > NO_WORKER_TIMEOUT_S:
        raise RuntimeError(f"the dask cluster had no worker for {NO_WORKER_TIMEOUT_S:g} s: "
                           "gave up (the finished tiles are checkpointed; resume goes on from "
                           "them)")
    return since


@contextlib.contextmanager
def _client(name, scheduler):
    """A distributed.Client for ``scheduler`` (an address, connected here and closed after,
    or a Client), None for None; ValueError naming ``name`` when it cannot connect."""
    if scheduler is None or hasattr(scheduler, "submit"):
        yield scheduler
        return
    try:
        from distributed import Client
    except ImportError:
        raise ValueError(f"{name} needs dask.distributed (pip install distributed)") from None
    try:
        client = Client(scheduler)
    except (OSError, TimeoutError, ValueError, TypeError) as exc:
        raise ValueError(f"{name} {scheduler}: cannot connect "
                         f"({' '.join(str(exc).split())})") from None
    try:
        yield client
    finally:
        client.close()


# -- the atlas ---------------------------------------------------------------------------

def _software_version():
    try:
        from importlib.metadata import version
        v = version("swimmer")
    except Exception:
        v = "unknown"
    try:
        import subprocess
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=5, cwd=Path(__file__).parent).stdout.strip()
    except Exception:
        head = ""
    return f"swimmer {v}" + (f" (git {head})" if head else "")


def _fingerprint(kind, grid, settings):
    spec = {"kind": kind, "grid": {**asdict(grid)}, "settings": settings}
    text = json.dumps(spec, sort_keys=True, default=list)
    return {"key": hashlib.sha256(text.encode()).hexdigest()[:16], "spec": json.loads(text)}


def _compute(kind, names, grid, settings, run):
    """The tiles of the atlas: those of the checkpoint when resuming, the others computed
    (and checkpointed as they finish).  Returns (tasks, results, fingerprint, info)."""
    fn = TILE_FUNCTIONS[kind]
    tasks = _tasks(grid, settings)
    fp = _fingerprint(kind, grid, settings)
    store = None
    if run.resume and (run.folder / SPEC).exists():
        if _spec_key(run.folder) != fp["key"]:
            raise ValueError(f"cannot resume: the tiles in {run.folder} belong to another grid "
                             f"or other settings (remove the folder, or drop "
                             f"{names.get('resume', 'resume')})")
        store = Checkpoint(run.folder, fp, resume=True)
    results = {}
    for n in tasks if store is not None else ():
        r = store.load(n)
        if r is not None:
            results[n] = r
    reused = len(results)
    resumed = set(results)

    def on_result(n, r):
        nonlocal store
        if run.folder is not None:
            if store is None:             # the first tile: the checkpoint folder now
                store = Checkpoint(run.folder, fp, run.resume)
            store.save(n, r)
        results[n] = r
    t0 = time.perf_counter()
    with _client(names.get("scheduler", "scheduler"), run.scheduler) as client:
        run_tiles(fn, tasks, set(results), on_result, client, run.workers, run.progress,
                  desc=f"{kind} atlas")
    info = {"seconds": time.perf_counter() - t0, "tiles": len(tasks), "tiles_reused": reused,
            "tiles_computed": len(tasks) - reused,
            "tile_seconds": sum(r["stats"].get("seconds", 0.0) for r in results.values())}
    per_worker = {}
    for n in tasks:
        if n in results and n not in resumed:
            st = results[n]["stats"]
            per_worker[st.get("pid", 0)] = per_worker.get(st.get("pid", 0), 0.0) + \
                st.get("cpu_seconds", 0.0)
    info["worker_cpu_seconds"] = sorted(per_worker.values(), reverse=True)
    return tasks, results, fp, info


def _assemble(grid, tasks, results, varspec, dims_extra=()):
    ng = len(grid.gammas)
    nb, no = grid.shape
    data = {}
    for name, dt in varspec.items():
        fill = np.nan if dt is float else 0
        data[name] = np.full((ng, nb, no), fill, dtype=dt)
    for n, (t, _) in tasks.items():
        g, bs, os_ = t
        for name in varspec:
            data[name][g, bs, os_] = results[n][name]
    return data


def _dataset(grid, data, attrs, var_attrs):
    import xarray as xr
    coords = {"beta": ("beta", grid.axis("beta"), {"long_name": "beta = b h / k"}),
              "omega": ("omega", grid.axis("omega"), {"long_name": "omega = Omega t_k"})}
    several = len(grid.gammas) > 1
    if several:
        coords["gamma"] = ("gamma", np.array(grid.gammas), {"long_name": "gamma = c h / k"})
        dims = ("gamma", "beta", "omega")
    else:
        coords["gamma"] = ((), grid.gammas[0], {"long_name": "gamma = c h / k"})
        dims = ("beta", "omega")
    variables = {}
    for name, arr in data.items():
        variables[name] = (dims, arr if several else arr[0], var_attrs.get(name, {}))
    return xr.Dataset(variables, coords=coords, attrs=attrs)


def _orbit_var_attrs(settings):
    flag = {"flag_values": np.arange(len(STATUS), dtype=np.int8),
            "flag_meanings": " ".join(STATUS)}
    desc = {"converged": "the shooting converged (residual below tol at the final "
                         "integration tolerance)",
            "stable": "converged and every Floquet multiplier has modulus < 1",
            "log_spectral_radius": "natural log of max |Floquet multiplier|; NaN where not "
                                   "converged",
            "V": "mean speed (x(T) - x(0)) / T", "X": "net displacement x(T) - x(0)",
            "theta_amplitude": AMPLITUDE.format(n=settings["amplitude_samples"]),
            "phi_amplitude": AMPLITUDE.format(n=settings["amplitude_samples"]),
            "theta0": "theta(0) of the orbit (modulo 2 pi about its mean)",
            "phi0": "phi(0) of the orbit",
            "fixed_point_index": "sign det(I - M): +1 node/focus/flip, -1 saddle",
            "leading_multiplier_sign": "sign of the largest multiplier: +1 real positive "
                                       "(loses stability through a pitchfork or fold), -1 real "
                                       "negative (period doubling), 0 complex pair",
            "status": "why the point did (not) converge", "iterations": "Newton iterations"}
    out = {}
    for b in BRANCHES:
        for k, text in desc.items():
            out[f"{b}_{k}"] = {"description": f"{b} orbit: {text}",
                               **(flag if k == "status" else {})}
    out["asymmetric_exist"] = {"description": "whether asymmetric period-T orbits exist",
                               "flag_values": np.array([-1, 0, 1], dtype=np.int8),
                               "flag_meanings": "unknown not_forced exist",
                               "detection": ASYMMETRIC_DETECTION}
    return out


def _common_attrs(kind, grid, settings, fp, info, scheduler):
    attrs = {"title": f"swimmer {kind} atlas", "software_version": _software_version(),
             "gammas": np.array(grid.gammas), "beta_range": np.array(grid.beta),
             "omega_range": np.array(grid.omega), "grid": np.array(grid.shape, dtype=np.int32),
             "log_axes": ",".join(grid.log) or "none",
             "tile": np.array(grid.tile, dtype=np.int32), "fingerprint": fp["key"],
             "settings": json.dumps(settings, sort_keys=True),
             "run_on": "dask.distributed" if scheduler is not None else "local processes",
             "seconds": float(info["seconds"]), "tiles": int(info["tiles"]),
             "tiles_reused": int(info["tiles_reused"]),
             "tile_seconds": float(info["tile_seconds"]),
             "worker_cpu_seconds": np.array(info["worker_cpu_seconds"] or [0.0]),
             "conventions_note": "docs/design.md of the swimmer project ('Conventions'): "
                                 "beta = bh/k, gamma = ch/k, omega = Omega t_k; forward orbit "
                                 "theta mean 0, backward pi"}
    for k, v in settings.items():
        attrs[f"setting_{k}"] = ("solver default: max(1e-10, the integration's noise floor)"
                                 if v is None else v)
    return attrs


def atlas(gamma, beta=(0.5, 6.0), omega=(0.5, 20.0), grid=(200, 200), log=(), out=None,
          scheduler=None, workers=None, resume=False, tile=(20, 20), progress=True,
          checkpoint=None, keep_tiles=False, plot=None, **settings):
    """The stability atlas of the symmetric forward and backward orbits.

    gamma: a number or a list; beta, omega: (lo, hi); grid: (n_beta, n_omega), at most
    MAX_POINTS points in all; log: names of axes spaced logarithmically.  out: a .nc file
    to write (scipy engine), with its tiles checkpointed in ``out + '.tiles'`` (or
    ``checkpoint``) while it runs; resume: reuse the tiles already there.  A tiles folder
    must be new, empty or an atlas's checkpoint.  scheduler: a dask.distributed address
    (tcp://HOST:PORT) or Client; else ``workers`` local processes (default all cores; 1:
    in this process; more, from a script, need its work under ``if __name__ ==
    "__main__":``).  plot: the regime map's file (.png, .pdf, .svg).  settings: fields of
    :class:`Settings`.  Every argument is checked, and every output path, before anything
    is computed.  Returns an xarray.Dataset.
    """
    return _orbit_atlas(**locals())       # the arguments, checked and named as here


def _orbit_atlas(gamma, beta, omega, grid, log, out, scheduler, workers, resume, tile,
                 progress, checkpoint, keep_tiles, plot, settings, names=None):
    names = names or {}
    g = _grid(names, gamma, beta, omega, grid, log, tile)
    s = _orbit_settings(settings)
    run = _run(names, out, plot, checkpoint, scheduler, workers, resume, progress, keep_tiles)
    tasks, results, fp, info = _compute("orbits", names, g, s, run)
    varspec = {f"{b}_{k}": dt for b in BRANCHES for k, dt in ORBIT_VARS.items()}
    varspec["asymmetric_exist"] = np.int8
    data = _assemble(g, tasks, results, varspec)
    attrs = _common_attrs("orbits", g, s, fp, info, run.scheduler)
    for b in BRANCHES:
        conv = data[f"{b}_converged"]
        attrs[f"{b}_converged_fraction"] = float(conv.mean())
    msgs = {}
    for r in results.values():
        for m, c in r["stats"].get("messages", {}).items():
            msgs[m] = msgs.get(m, 0) + c
    attrs["failure_messages"] = json.dumps(dict(sorted(msgs.items(), key=lambda kv: -kv[1])[:20]))
    attrs["solves"] = int(sum(r["stats"].get("solves", 0) for r in results.values()))
    attrs["cold_starts"] = int(sum(r["stats"].get("cold", 0) for r in results.values()))
    attrs["log_spectral_radius_source"] = (
        "Orbit.log_spectral_radius" if _orbit_has_log_rho() else
        "log(Orbit.spectral_radius) (the solver has no log_spectral_radius yet)")
    attrs["asymmetric_detection"] = ASYMMETRIC_DETECTION
    ds = _dataset(g, data, attrs, _orbit_var_attrs(s))
    _finish(ds, run)
    if run.plot is not None:
        import matplotlib.pyplot as plt

        from .atlas_plot import regime_map
        with validate.atomic_file(run.plot) as tmp:
            fig, _ = regime_map(ds, tmp)
        plt.close(fig)
    return ds


def _orbit_has_log_rho():
    from ..dynamics.orbits import Orbit
    names = {f.name for f in dataclasses.fields(Orbit)}
    return "log_spectral_radius" in names or hasattr(Orbit, "log_spectral_radius")


def _finish(ds, run):
    """Write the dataset (atomically), then remove the checkpoint's files unless kept."""
    if run.out is None:
        return
    with validate.atomic_file(run.out) as tmp:
        ds.to_netcdf(tmp, engine="scipy")
    if run.folder is not None and run.folder.is_dir() and not run.keep_tiles:
        _clear(run.folder)
        with contextlib.suppress(OSError):
            run.folder.rmdir()


def basin_atlas(gamma, beta=(0.5, 6.0), omega=(0.5, 20.0), grid=(12, 12), basin_grid=32,
                log=(), out=None, scheduler=None, workers=None, resume=False, tile=(1, 1),
                progress=True, checkpoint=None, keep_tiles=False, max_periods=200,
                capture=1e-3, rtol=1e-7):
    """The share of a basin_grid x basin_grid grid of initial conditions (theta0, phi0)
    in [-pi, pi)^2 attracted to each stable symmetric orbit, at each (beta, omega) of a
    coarse grid, through the same tiles, checkpoints and schedulers as :func:`atlas`.
    basin_grid, max_periods, capture and rtol are checked as ``basins.basins`` checks
    them (basin_grid at most validate.MAX_GRID), the rest as :func:`atlas` checks them."""
    return _basin_atlas(**locals())       # the arguments, checked and named as here


def _basin_atlas(gamma, beta, omega, grid, basin_grid, log, out, scheduler, workers, resume,
                 tile, progress, checkpoint, keep_tiles, max_periods, capture, rtol,
                 names=None):
    names = names or {}
    g = _grid(names, gamma, beta, omega, grid, log, tile)
    s = _basin_settings(names, basin_grid, max_periods, capture, rtol)
    run = _run(names, out, None, checkpoint, scheduler, workers, resume, progress, keep_tiles)
    tasks, results, fp, info = _compute("basins", names, g, s, run)
    data = _assemble(g, tasks, results, BASIN_VARS)
    attrs = _common_attrs("basins", g, s, fp, info, run.scheduler)
    var_attrs = {k: {"description": f"share of the initial conditions attracted to the "
                                    f"{k[6:]} orbit" if k.startswith("share_f") or
                                    k.startswith("share_b") else k.replace("_", " ")}
                 for k in BASIN_VARS}
    ds = _dataset(g, data, attrs, var_attrs)
    _finish(ds, run)
    return ds


# -- the command line: python -m swimcore atlas ... --------------------------------------

def add_parser(sub):
    """The ``atlas`` subcommand (added to the parser of cli.py)."""
    p = sub.add_parser("atlas", help="stability atlas over (beta, omega) [and gamma], to NetCDF")
    p.add_argument("--gamma", type=float, nargs="+", required=True, metavar="G")
    p.add_argument("--beta", type=float, nargs=2, default=(0.5, 6.0), metavar=("A", "B"))
    p.add_argument("--omega", type=float, nargs=2, default=(0.5, 20.0), metavar=("A", "B"))
    p.add_argument("--grid", type=int, nargs=2, default=(200, 200), metavar=("NB", "NO"),
                   help=f"grid points in beta and omega (at most {MAX_POINTS:,} in all)")
    p.add_argument("--log", choices=["beta", "omega"], action="append", default=[],
                   help="logarithmic spacing of that axis (may be repeated)")
    p.add_argument("--tile", type=int, nargs=2, default=None, metavar=("TB", "TO"),
                   help="grid points per tile, the unit of work and of checkpoints "
                        "(default 20 20; 1 1 with --basins)")
    p.add_argument("--out", required=True, help="the NetCDF file (.nc) to write")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run the tiles on this dask.distributed scheduler (tcp://HOST:PORT); "
                        f"without a worker for {NO_WORKER_TIMEOUT_S:g} s the run gives up "
                        "(exit 1; --resume goes on)")
    p.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default: all cores; 1: in this process)")
    p.add_argument("--resume", action="store_true",
                   help="reuse the tiles already checkpointed in OUT.tiles/")
    p.add_argument("--plot", metavar="PNG", help="also draw the regime map here (.png, .pdf, "
                                                 ".svg; not with --basins)")
    p.add_argument("--basins", type=int, metavar="N", default=None,
                   help="basin-share atlas instead: an N x N grid of initial conditions "
                        f"per point, N at most {validate.MAX_GRID} (use a coarse --grid)")
    p.add_argument("--json", action="store_true", help="print a JSON summary")
    p.set_defaults(func=cmd_atlas)
    return p


@contextlib.contextmanager
def _warnings_on_stderr(prog):
    """Warnings as one line each on stderr, as they happen."""
    def show(message, category, filename, lineno, file=None, line=None):
        print(f"{prog}: warning: {message}", file=sys.stderr, flush=True)
    with warnings.catch_warnings():
        warnings.showwarning = show
        yield


def cmd_atlas(args):
    if args.basins is not None and args.plot is not None:
        raise ValueError("--plot draws the regime map of the orbit atlas; the basin-share "
                         "atlas (--basins) has none")
    common = dict(gamma=args.gamma, beta=tuple(args.beta), omega=tuple(args.omega),
                  grid=tuple(args.grid), log=tuple(args.log), out=args.out,
                  scheduler=args.scheduler, workers=args.workers, resume=args.resume,
                  progress=not args.json, checkpoint=None, keep_tiles=False, names=CLI_NAMES)
    with _warnings_on_stderr("python -m swimcore atlas"):
        if args.basins is not None:
            ds = _basin_atlas(basin_grid=args.basins, tile=tuple(args.tile or (1, 1)),
                              max_periods=200, capture=1e-3, rtol=1e-7, **common)
        else:
            ds = _orbit_atlas(tile=tuple(args.tile or (20, 20)), plot=args.plot, settings={},
                              **common)
    summary = {"out": args.out, "kind": "orbits" if args.basins is None else "basins",
               "seconds": ds.attrs["seconds"], "tiles": ds.attrs["tiles"],
               "tiles_reused": ds.attrs["tiles_reused"]}
    for b in BRANCHES:
        if f"{b}_converged_fraction" in ds.attrs:
            summary[f"{b}_converged_fraction"] = ds.attrs[f"{b}_converged_fraction"]
    if args.plot:
        summary["plot"] = args.plot
    if args.json:
        print(json.dumps(summary))
    else:
        extra = "".join(f", {k.split('_')[0]} converged at {100 * v:.2f} %"
                        for k, v in summary.items() if k.endswith("converged_fraction"))
        print(f"wrote {args.out}: {summary['tiles']} tiles ({summary['tiles_reused']} reused) "
              f"in {summary['seconds']:.1f} s{extra}")
        if args.plot:
            print(f"wrote {args.plot}")
    return 0

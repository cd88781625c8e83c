"""The atlas's grid and settings: the (gamma, beta, omega) points, their tiles, the bounds on
sizes, the status codes of a point, and the checks of the atlas's arguments (one layer for
the API and the command line: errors name the Python argument, or the flag in CLI_NAMES).
"""

import dataclasses
import json
import math
import re
from dataclasses import asdict, dataclass

import numpy as np

from ..common import validate

BRANCHES = ("forward", "backward")


CENTERS = {"forward": 0.0, "backward": math.pi}


#: why a point is (not) converged: the values of ``{branch}_status``
STATUS = (
    "converged",
    "newton_no_convergence",
    "line_search_failed",
    "integration_failed",
    "singular_jacobian",
    "other_failure",
    "not_attempted",
)


_STATUS_PATTERNS = (
    ("no convergence in", 1),
    ("line search failed", 2),
    ("integration stopped", 3),
    ("not finite", 3),
    ("singular", 4),
)


NOT_ATTEMPTED = STATUS.index("not_attempted")


@dataclass(frozen=True)
class Settings:
    """Solver settings of an atlas (all of them go into the dataset's attributes)."""

    tol: float | None = None  # shooting tolerance; None: find_orbit's default,
    #                                    max(1e-10, the integration's noise floor)
    rtol: float = 1e-11  # integration tolerances
    atol: float = 1e-13
    max_iter: int = 30  # Newton iterations (find_orbit's default)
    max_guesses: int = 3  # predictors tried per point before a cold start
    cold_starts: int = 3  # cold find_orbit calls per tile and branch, plus
    cold_fraction: float = 0.02  # this share of the tile's points
    amplitude_samples: int = 32  # samples per half period for the amplitudes
    amplitude_rtol: float = 1e-9


@dataclass(frozen=True)
class Grid:
    """The (gamma, beta, omega) grid and its cutting into tiles."""

    gammas: tuple
    beta: tuple  # (lo, hi)
    omega: tuple
    shape: tuple  # (n_beta, n_omega)
    log: tuple = ()  # names of the axes with logarithmic spacing
    tile: tuple = (20, 20)  # (n_beta, n_omega) of a tile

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


#: the most points an atlas holds, all gammas together: the orbit atlas keeps 145 bytes a
#: point (30 variables), about four times over while its tiles are gathered, assembled
#: and written, so about 2.3 GB at the limit (the 200 x 200 default is 40,000 points)
MAX_POINTS = 4_000_000


#: the most tiles (each is a task, a checkpoint file and a step of the progress bar)
MAX_TILES = 100_000


#: the most local worker processes
MAX_WORKERS = 256


#: the command line's flag for each argument: its errors name the flag, the API's the
#: argument
CLI_NAMES = {
    "gamma": "--gamma",
    "beta": "--beta",
    "omega": "--omega",
    "grid": "--grid",
    "log": "--log",
    "tile": "--tile",
    "out": "--out",
    "plot": "--plot",
    "scheduler": "--scheduler",
    "workers": "--workers",
    "resume": "--resume",
    "basin_grid": "--basins",
}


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
        raise ValueError(
            f"{name} must be a number or a list of numbers, got {validate.show(gamma)}"
        )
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
        raise ValueError(
            f"{name['omega']} must be two finite numbers 0 < lo < hi, got {validate.show(omega)}"
        )
    logs = (log,) if isinstance(log, str) else log
    try:
        logs = tuple(validate.choice(name["log"], a, ("beta", "omega")) for a in logs)
    except TypeError:
        raise ValueError(
            f"{name['log']} must be 'beta', 'omega' or a list of them, got {validate.show(log)}"
        ) from None
    for axis in logs:
        if (beta, omega)[axis == "omega"][0] <= 0:
            raise ValueError(
                f"{name['log']} {axis} needs {names.get(axis, axis)} > 0, got "
                f"{validate.show((beta, omega)[axis == 'omega'])}"
            )
    nb, no = validate.grid_shape(name["grid"], grid, 2, MAX_POINTS)
    tb, to = _pair(name["tile"], tile, 1)
    points = len(gammas) * nb * no
    if points > MAX_POINTS:
        raise ValueError(
            f"{name['grid']} {nb} x {no}"
            + (f" at {len(gammas)} gammas" if len(gammas) > 1 else "")
            + f" is {points:,} points; an atlas holds at most {MAX_POINTS:,} "
            "(145 bytes a point, held about 4 times over: 2.3 GB)"
        )
    tiles = len(gammas) * -(-nb // tb) * -(-no // to)
    if tiles > MAX_TILES:
        raise ValueError(
            f"{name['tile']} {tb} x {to} cuts the grid into {tiles:,} tiles; at "
            f"most {MAX_TILES:,} (each is a task and a checkpoint file): give "
            "larger tiles"
        )
    return Grid(gammas, beta, omega, (nb, no), logs, (tb, to))


def _orbit_settings(settings):
    """The checked Settings of the orbit atlas, as a dict."""
    known = [f.name for f in dataclasses.fields(Settings)]
    for k in settings:
        if k not in known:
            raise ValueError(f"{k} is not an argument of atlas (its settings: {', '.join(known)})")
    s = asdict(Settings(**settings))
    s["rtol"], s["atol"] = validate.tolerances(s["rtol"], s["atol"])
    if s["tol"] is not None:
        s["tol"] = validate.tolerances(s["rtol"], s["atol"], s["tol"])[2]
    for k, lo, hi in (
        ("max_iter", 1, 1000),
        ("max_guesses", 0, 100),
        ("cold_starts", 0, MAX_POINTS),
        ("amplitude_samples", 2, 100_000),
    ):
        s[k] = validate.integer(k, s[k], lo, hi)
    if validate.nonnegative("cold_fraction", s["cold_fraction"]) > 1:
        raise ValueError(
            f"cold_fraction must be a share in [0, 1], got {validate.show(s['cold_fraction'])}"
        )
    s["cold_fraction"] = float(s["cold_fraction"])
    s["amplitude_rtol"] = validate.positive(
        "amplitude_rtol", s["amplitude_rtol"], validate.MAX_RTOL, validate.MIN_RTOL
    )
    return s


def _basin_settings(names, basin_grid, max_periods, capture, rtol):
    """The checked settings of the basin-share atlas: as basins.basins checks them."""
    from .basins import MAX_PERIODS

    return {
        "basin_grid": validate.integer(
            names.get("basin_grid", "basin_grid"), basin_grid, 2, validate.MAX_GRID
        ),
        "max_periods": validate.integer("max_periods", max_periods, 1, MAX_PERIODS),
        "capture": validate.positive("capture", capture, math.pi),
        "rtol": validate.positive("rtol", rtol, validate.MAX_RTOL, validate.MIN_RTOL),
    }


_MSG_NUMBERS = re.compile(r"\s*\([^)]*\)")


def status_code(message):
    if message.startswith("converged"):
        return 0
    low = message.lower()
    for pattern, code in _STATUS_PATTERNS:
        if pattern in low:
            return code
    return STATUS.index("other_failure")


def record_failure(arr, jb, io, orbit, messages):
    """A point whose orbit did not converge: its status and iterations in the tile's
    arrays, its message (numbers stripped) counted in ``messages``."""
    arr["status"][jb, io] = status_code(orbit.message)
    arr["iterations"][jb, io] = min(int(orbit.iterations), 32767)
    key = _MSG_NUMBERS.sub("", orbit.message).strip()[:80]
    messages[key] = messages.get(key, 0) + 1


def run_attrs(results):
    """What the tiles' statistics add to an atlas's attributes: the 20 commonest failure
    messages (JSON), the orbits solved and the cold starts."""
    msgs = {}
    for r in results.values():
        for m, c in r["stats"].get("messages", {}).items():
            msgs[m] = msgs.get(m, 0) + c
    return {
        "failure_messages": json.dumps(dict(sorted(msgs.items(), key=lambda kv: -kv[1])[:20])),
        "solves": int(sum(r["stats"].get("solves", 0) for r in results.values())),
        "cold_starts": int(sum(r["stats"].get("cold", 0) for r in results.values())),
    }

"""One tile of the atlas: its orbits solved as a continuation from converged neighbours
(predictors, warm Newton, amplitudes, Floquet signs), or its basin shares.
"""

import cmath
import json
import math
import os
import time

import numpy as np

from ..dynamics import shooting
from ..dynamics.orbits import EQUILIBRIUM_RESOLUTION, MAX_RESIDUAL, find_orbit
from ..model.params import Params
from . import walk
from .attractors import TYPES as ATTRACTOR_TYPES
from .grid import BRANCHES, CENTERS, NOT_ATTEMPTED, Settings, record_failure, tile_name

#: per-point variables of the orbit atlas (name: dtype); each is prefixed by the branch
ORBIT_VARS = {
    "converged": bool,
    "stable": bool,
    "log_spectral_radius": float,
    "V": float,
    "X": float,
    "theta_amplitude": float,
    "phi_amplitude": float,
    "theta0": float,
    "phi0": float,
    "fixed_point_index": np.int8,
    "leading_multiplier_sign": np.int8,
    "status": np.int8,
    "iterations": np.int16,
    "equilibrium_distance": float,
    "unresolved": bool,
}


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
    if abs(math.sin(cmath.phase(lead))) > 1e-9:  # a complex pair (of any modulus)
        return 0, 1
    if lead.real < 0:
        return -1, 1
    return 1, int(np.sign(logs[0]) * np.sign(logs[1]))


def _amplitudes(params, z0, center, settings):
    """max |theta - c| and max |phi| of the symmetric orbit from z0 (``walk.amplitudes``)."""
    rt = settings.amplitude_rtol
    return walk.amplitudes(
        np.asarray(z0, dtype=float),
        float(center),
        0.5 * params.period,
        *params.as_tuple(),
        int(settings.amplitude_samples),
        rt,
        rt * 1e-2,
        walk.AMPLITUDE_MAX_STEPS,
    )


def _equilibrium_distance(params, z0, theta_amplitude, settings):
    """min |cos theta| over the symmetric orbit from z0 (``walk.orbit_distance``: as
    find_orbit's guard computes it, at the atlas's integration tolerances, where the
    orbit comes near theta = +-pi/2)."""
    return walk.orbit_distance(
        np.asarray(z0, dtype=float),
        float(theta_amplitude),
        0.5 * params.period,
        *params.as_tuple(),
        float(settings.rtol),
        float(settings.atol),
    )


def unresolved(distance):
    """Where the orbits are not resolved in double precision (orbits.unresolved_reason's
    rule, elementwise: closer than EQUILIBRIUM_RESOLUTION to theta = +-pi/2; NaN, no
    distance, is not flagged)."""
    return np.asarray(distance) < EQUILIBRIUM_RESOLUTION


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

            res = shooting.solve(
                p,
                nodes[0],
                "symmetric",
                CENTERS[branch],
                mesh=nodes[1],
                tol=s.tol,
                max_iter=s.max_iter,
                rtol=s.rtol,
                atol=s.atol,
            )
            o = orbits.orbit_from_shooting(p, branch, "symmetric", res)
            if o.converged:
                return o
        except (
            ImportError,
            AttributeError,
            TypeError,
            RuntimeError,
            ValueError,
            np.linalg.LinAlgError,
        ):
            pass
    return find_orbit(p, branch, guess=z0, tol=s.tol, max_iter=s.max_iter, rtol=s.rtol, atol=s.atol)


#: the integration step budget of a tile's Newton solves (find_orbit's default)
WALK_MAX_STEPS = 200_000


def orbit_tile(task, compiled=True):
    """Solve one tile: task = (gamma, betas, omegas, settings dict).  Returns a dict of
    (n_beta, n_omega) arrays named like the dataset's variables, and 'stats'.

    The points are walked in order (``_predictors``); ``compiled``: the compiled walk
    (``walk.walk``) solves the points that it takes in one call, each from its first
    predictor, and the Python loop here the others (cold starts, multiple shooting, a
    first predictor that fails), with ``find_orbit`` from each predictor in turn.
    Without it every point takes the Python loop (the reference of the tests): the same
    numbers."""
    gamma, betas, omegas, sdict = task
    s = Settings(**sdict)
    betas, omegas = np.asarray(betas, float), np.asarray(omegas, float)
    nb, no = betas.size, omegas.size
    order = [(jb, io) for io in range(no - 1, -1, -1) for jb in range(nb)]
    out = {}
    t0, c0 = time.perf_counter(), time.process_time()
    stats = {"solves": 0, "cold": 0, "points": 0, "walked": 0}
    slow = []
    messages = {}
    for branch in BRANCHES:
        center = CENTERS[branch]
        arr = {
            k: np.zeros((nb, no), dtype=dt) if dt is not float else np.full((nb, no), np.nan)
            for k, dt in ORBIT_VARS.items()
        }
        arr["status"][:] = NOT_ATTEMPTED
        z = np.full((nb, no, 2), np.nan)
        ok = np.zeros((nb, no), dtype=bool)
        multi = np.zeros((nb, no), dtype=bool)  # solved by multiple shooting
        shots = {}
        cold_left = s.cold_starts + int(s.cold_fraction * nb * no)
        pos = 0
        while pos < len(order):
            if compiled:
                stop = walk.walk(
                    pos,
                    betas,
                    omegas,
                    float(gamma),
                    True,
                    float(center),
                    math.nan if s.tol is None else float(s.tol),
                    int(s.max_iter),
                    float(s.rtol),
                    float(s.atol),
                    WALK_MAX_STEPS,
                    MAX_RESIDUAL if s.tol is None else math.inf,
                    math.log(shooting.GROWTH_MAX),
                    int(s.amplitude_samples),
                    float(s.amplitude_rtol),
                    float(s.amplitude_rtol) * 1e-2,
                    walk.AMPLITUDE_MAX_STEPS,
                    z,
                    ok,
                    multi,
                    *(
                        arr[k]
                        for k in (
                            "converged",
                            "stable",
                            "log_spectral_radius",
                            "V",
                            "X",
                            "theta_amplitude",
                            "phi_amplitude",
                            "theta0",
                            "phi0",
                            "fixed_point_index",
                            "leading_multiplier_sign",
                            "status",
                            "iterations",
                            "equilibrium_distance",
                        )
                    ),
                )
                stats["walked"] += stop - pos
                stats["solves"] += stop - pos
                stats["points"] += stop - pos
                pos = stop
                if pos == len(order):
                    break
            jb, io = order[pos]
            pos += 1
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
            slow.append(
                (
                    time.perf_counter() - tp,
                    branch,
                    float(p.beta),
                    float(p.omega),
                    len(guesses),
                    orbit.message[:60] if orbit is not None else "",
                )
            )
            if orbit is None:
                continue
            if not orbit.converged:
                record_failure(arr, jb, io, orbit, messages)
                continue
            z[jb, io] = orbit.z0
            ok[jb, io] = True
            shots[jb, io] = getattr(orbit, "shooting", None)
            multi[jb, io] = shots[jb, io] is not None and len(shots[jb, io].nodes) >= 2
            _record(arr, jb, io, orbit, _amplitudes(p, orbit.z0, center, s))
            arr["equilibrium_distance"][jb, io] = _equilibrium_distance(
                p, orbit.z0, arr["theta_amplitude"][jb, io], s
            )
        arr["unresolved"] = unresolved(arr["equilibrium_distance"])
        for k, v in arr.items():
            out[f"{branch}_{k}"] = v
    out["asymmetric_exist"] = asymmetric_exist(out)
    stats["seconds"] = time.perf_counter() - t0
    stats["cpu_seconds"] = time.process_time() - c0
    stats["pid"] = os.getpid()
    stats["messages"] = messages
    stats["slowest"] = sorted(slow, reverse=True)[:5]
    out["stats"] = stats
    return out


def asymmetric_exist(out):
    """Whether asymmetric period-T orbits exist (dataset.ASYMMETRIC_DETECTION: 1 forced by
    the fixed-point indices of the symmetric forward and backward orbits, 0 not forced,
    -1 unknown) from a tile's ``{branch}_converged`` and ``{branch}_fixed_point_index``."""
    fi, bi = out["forward_fixed_point_index"], out["backward_fixed_point_index"]
    known = out["forward_converged"] & out["backward_converged"] & (fi != 0) & (bi != 0)
    idx = fi.astype(int) + bi
    return np.where(known, (idx != 0).astype(np.int8), -1).astype(np.int8)


def _record(arr, jb, io, orbit, amplitudes):
    """The dataset's values of a converged orbit at point (jb, io)."""
    arr["status"][jb, io] = 0
    arr["iterations"][jb, io] = min(int(orbit.iterations), 32767)
    arr["converged"][jb, io] = True
    arr["stable"][jb, io] = bool(orbit.stable)
    arr["log_spectral_radius"][jb, io] = log_spectral_radius(orbit)
    arr["V"][jb, io] = orbit.V
    arr["X"][jb, io] = orbit.X
    arr["theta0"][jb, io], arr["phi0"][jb, io] = orbit.z0
    (arr["leading_multiplier_sign"][jb, io], arr["fixed_point_index"][jb, io]) = floquet_signs(
        orbit
    )
    arr["theta_amplitude"][jb, io], arr["phi_amplitude"][jb, io] = amplitudes


BASIN_VARS = {
    "share_forward": float,
    "share_backward": float,
    "share_other": float,
    "share_not_converged": float,
    "forward_stable": bool,
    "backward_stable": bool,
}


def tile_model(settings):
    """The Model of a tile's settings (chain_atlas.model_settings)."""
    from ..model import Model

    return Model(**json.loads(settings["model"]))


def initial_conditions(n):
    """The basin atlas's n x n grid of initial conditions: (theta0 axis, phi0 axis), theta
    over [-pi, pi) (its ends are one point of the cylinder), phi over [-pi, pi]."""
    return (np.linspace(-math.pi, math.pi, n, endpoint=False), np.linspace(-math.pi, math.pi, n))


def _shares(out, jb, io, names, labels):
    """The shares of a point's labels (basin_result: the index of names, OTHER,
    NOT_CONVERGED) into the tile's BASIN_VARS; each named orbit is marked stable."""
    from .basin_result import NOT_CONVERGED, OTHER

    counts = {}
    for lab in np.asarray(labels).ravel():
        counts[int(lab)] = counts.get(int(lab), 0) + 1
    total = np.size(labels)
    for i, name in enumerate(names):
        out[f"share_{name}"][jb, io] = counts.get(i, 0) / total
        out[f"{name}_stable"][jb, io] = True
    out["share_other"][jb, io] = counts.get(OTHER, 0) / total
    out["share_not_converged"][jb, io] = counts.get(NOT_CONVERGED, 0) / total


def basin_tile(task):
    """Basin shares at each point of a tile: task = (gamma, betas, omegas, settings).
    Each initial condition is followed as ``basins.basins`` follows it (captured inside a
    stable orbit's linear capture region where basins.py has them), serially: one tile
    per worker process, and numba's parallel layer is not to be entered from several dask
    threads at once.  With a model in the settings (chain_atlas.model_settings), as
    chain_basins.chain_basins follows it, over (theta0, phi_1_0) with the other joints
    straight (chain_basins.plane)."""
    from . import basins as B

    gamma, betas, omegas, sd = task
    th, ph = initial_conditions(int(sd["basin_grid"]))
    TH, PH = (a.ravel() for a in np.meshgrid(th, ph))
    nb, no = len(betas), len(omegas)
    out = {k: np.zeros((nb, no), dtype=dt) for k, dt in BASIN_VARS.items()}
    t0, c0 = time.perf_counter(), time.process_time()
    rtol, atol = sd["rtol"], sd["rtol"] * 1e-2
    model = None
    if "model" in sd:
        from . import chain_basins

        model = tile_model(sd)
    for jb in range(nb):
        for io in range(no):
            p = Params(betas[jb], gamma, omegas[io])
            if model is not None:
                orbits = chain_basins.stable_orbits(p, model)
                labels = chain_basins.labelled(
                    p,
                    model,
                    orbits,
                    th,
                    ph,
                    int(sd["max_periods"]),
                    sd["capture"],
                    1e-9,
                    rtol,
                    atol,
                )[0]
                _shares(out, jb, io, list(orbits), labels)
                continue
            orbits = B.stable_orbits(p)
            att, shapes, radii2 = B.capture_regions(p, orbits)
            labels = [
                B._follow_regions(
                    t,
                    f,
                    *p.as_tuple(),
                    att,
                    shapes,
                    radii2,
                    int(sd["max_periods"]),
                    sd["capture"],
                    1e-9,
                    rtol,
                    atol,
                )[0]
                for t, f in zip(TH, PH)
            ]
            _shares(out, jb, io, list(orbits), labels)
    out["stats"] = {
        "seconds": time.perf_counter() - t0,
        "points": nb * no,
        "cpu_seconds": time.process_time() - c0,
        "pid": os.getpid(),
    }
    return out


#: per-point variables of the attractor atlas: how many attractors of each type, the
#: share of the initial conditions each type attracts, the symmetric orbits' shares
ATTRACTOR_VARS = {
    "n_attractors": np.int16,
    "largest_k": np.int16,
    **{f"n_{t.replace('-', '_')}": np.int16 for t in ATTRACTOR_TYPES},
    **{f"share_{t.replace('-', '_')}": float for t in ATTRACTOR_TYPES},
    "share_forward": float,
    "share_backward": float,
    "share_asymmetric_period_1": float,
    "share_not_classified": float,
}


def attractor_tile(task):
    """The attractors at each point of a tile (attractors.classify, its trajectories in
    this thread alone, as basin_tile's): task = (gamma, betas, omegas, search dict); with
    a model in it (chain_atlas.model_settings), of that two-link model's map
    (strobe.ModelMap, as attractors(params, model=) classifies it)."""
    from .attractors import SwimmerMap, classify, search_settings
    from .strobe import ModelMap

    gamma, betas, omegas, sd = task
    model = None
    if "model" in sd:  # a model of the family (chain_atlas.model_settings)
        model = tile_model(sd)
        sd = {k: v for k, v in sd.items() if k not in ("model", "model_hash")}
    s = search_settings(**sd)
    nb, no = len(betas), len(omegas)
    out = {k: np.zeros((nb, no), dtype=dt) for k, dt in ATTRACTOR_VARS.items()}
    t0, c0 = time.perf_counter(), time.process_time()
    for jb in range(nb):
        for io in range(no):
            p = Params(betas[jb], gamma, omegas[io])
            r = classify(SwimmerMap(p, parallel=False) if model is None else ModelMap(p, model), s)
            total = r.coverage["initial_conditions"]
            out["n_attractors"][jb, io] = len(r.attractors)
            out["largest_k"][jb, io] = max([a.k or 0 for a in r.attractors] + [0])
            for t, share in r.shares().items():
                key = t.replace("-", "_")
                out[f"share_{key}"][jb, io] = share
                out[f"n_{key}"][jb, io] = sum(a.type == t for a in r.attractors)
            for a in r.attractors:
                name = (
                    a.branch
                    if a.branch
                    else ("asymmetric_period_1" if a.type == "period-1" else None)
                )
                if name is not None:
                    out[f"share_{name}"][jb, io] += a.count / total
            out["share_not_classified"][jb, io] = r.coverage["not_classified_share"]
    out["stats"] = {
        "seconds": time.perf_counter() - t0,
        "points": nb * no,
        "cpu_seconds": time.process_time() - c0,
        "pid": os.getpid(),
    }
    return out


TILE_FUNCTIONS = {"orbits": orbit_tile, "basins": basin_tile, "attractors": attractor_tile}


def _tasks(grid, settings):
    betas, omegas = grid.axis("beta"), grid.axis("omega")
    return {
        tile_name(t): (t, (grid.gammas[t[0]], betas[t[1]], omegas[t[2]], settings))
        for t in grid.tiles()
    }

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

The parts: ``grid`` (points, tiles, bounds, argument checks), ``tiles`` (one tile's
orbits or basin shares), ``checkpoint``, ``runner`` (in-process, local pool, dask),
``dataset`` (the xarray Dataset and its attributes); this module runs them.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..common import outputs, validate
from ..model.model import ModelLike
from .checkpoint import SPEC, Checkpoint, _clear, _foreign, _spec_key
from .dataset import (
    ASYMMETRIC_DETECTION,
    UNRESOLVED,
    _assemble,
    _common_attrs,
    _dataset,
    _fingerprint,
    _orbit_var_attrs,
)
from .grid import BRANCHES, MAX_WORKERS, _basin_settings, _grid, _orbit_settings, run_attrs
from .runner import _check_spawn, _client, run_tiles
from .tiles import ATTRACTOR_VARS, BASIN_VARS, ORBIT_VARS, TILE_FUNCTIONS, _tasks

if TYPE_CHECKING:
    import xarray
    from distributed import Client

#: a parameter of an atlas: a (lo, hi) range where it is an axis of the grid, else a
#: number or a list of them
Axis = float | Sequence[float]


@dataclass(frozen=True)
class _Run:
    """How an atlas runs and what it writes (checked)."""

    out: Path | None = None  # the .nc file
    plot: Path | None = None  # the regime map
    folder: Path | None = None  # the checkpoint (tiles) folder
    scheduler: object = None  # a dask address or Client
    workers: int | None = None
    resume: bool = False
    progress: bool = True
    keep_tiles: bool = False
    #: what names the checkpoint folder in a message (the argument, or the output's tiles)
    folder_label: str = "checkpoint"


def _run(names, out, plot, checkpoint, scheduler, workers, resume, progress, keep_tiles):
    """The checked _Run: every output checked before anything is computed (the file's
    folder exists, the tiles folder is ours or new, outputs.py)."""

    def name(k):
        return names.get(k, k)

    resume, progress, keep_tiles = (
        validate.boolean(name(k), v)
        for k, v in (("resume", resume), ("progress", progress), ("keep_tiles", keep_tiles))
    )
    out = None if out is None else validate.output_file(name("out"), out, (".nc",))
    plot = (
        None if plot is None else validate.output_file(name("plot"), plot, (".png", ".pdf", ".svg"))
    )
    folder, label = None, name("checkpoint")
    if checkpoint is not None:
        folder = outputs.output_folder(label, checkpoint, "atlas", _foreign)
    elif out is not None:
        label = f"{name('out')} {out}: its tiles folder"
        folder = outputs.output_folder(label, Path(f"{out}.tiles"), "atlas", _foreign)
    if resume and folder is None:
        raise ValueError(
            f"{name('resume')} needs {name('out')} or checkpoint (where the tiles are)"
        )
    if (
        scheduler is not None
        and not hasattr(scheduler, "submit")
        and (not isinstance(scheduler, str) or not scheduler.strip())
    ):
        raise ValueError(
            f"{name('scheduler')} must be a dask.distributed address "
            f"(tcp://HOST:PORT) or Client, got {validate.show(scheduler)}"
        )
    if workers is not None:
        workers = validate.integer(name("workers"), workers, 0, MAX_WORKERS)
    if scheduler is None and ((os.cpu_count() or 1) if workers is None else workers) > 1:
        _check_spawn(name("workers"), workers)
    return _Run(out, plot, folder, scheduler, workers, resume, progress, keep_tiles, label)


def _compute(kind, names, grid, settings, run, fn=None):
    """The tiles of the atlas: those of the checkpoint when resuming, the others computed
    (and checkpointed as they finish) by ``fn`` (default: the kind's tile function).
    Returns (tasks, results, fingerprint, info)."""
    fn = TILE_FUNCTIONS[kind] if fn is None else fn
    tasks = _tasks(grid, settings)
    fp = _fingerprint(kind, grid, settings)
    store = None
    if (
        not run.resume
        and run.folder is not None
        and (run.folder / SPEC).exists()
        and _spec_key(run.folder) != fp["key"]
    ):
        # only a run's own checkpoint (the same grid and settings) is ever cleared
        raise ValueError(
            f"{run.folder_label} {run.folder} holds the checkpoint of another atlas run "
            f"(another grid or other settings), left alone: resume that run with its own "
            f"settings, remove the folder, or name another {names.get('out', 'out')}"
        )
    if run.resume and (run.folder / SPEC).exists():
        if _spec_key(run.folder) != fp["key"]:
            raise ValueError(
                f"cannot resume: the tiles in {run.folder} belong to another grid "
                f"or other settings (remove the folder, or drop "
                f"{names.get('resume', 'resume')})"
            )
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
            if store is None:  # the first tile: the checkpoint folder now
                store = Checkpoint(run.folder, fp, run.resume)
            store.save(n, r)
        results[n] = r

    t0 = time.perf_counter()
    with _client(names.get("scheduler", "scheduler"), run.scheduler) as client:
        run_tiles(
            fn,
            tasks,
            set(results),
            on_result,
            client,
            run.workers,
            run.progress,
            desc=f"{kind} atlas",
        )
    info = {
        "seconds": time.perf_counter() - t0,
        "tiles": len(tasks),
        "tiles_reused": reused,
        "tiles_computed": len(tasks) - reused,
        "tile_seconds": sum(r["stats"].get("seconds", 0.0) for r in results.values()),
    }
    per_worker = {}
    for n in tasks:
        if n in results and n not in resumed:
            st = results[n]["stats"]
            per_worker[st.get("pid", 0)] = per_worker.get(st.get("pid", 0), 0.0) + st.get(
                "cpu_seconds", 0.0
            )
    info["worker_cpu_seconds"] = sorted(per_worker.values(), reverse=True)
    return tasks, results, fp, info


def atlas(
    gamma: Axis,
    beta: Axis = (0.5, 6.0),
    omega: Axis = (0.5, 20.0),
    grid: Sequence[int] = (200, 200),
    log: str | Sequence[str] = (),
    out: outputs.PathLike | None = None,
    scheduler: str | Client | None = None,
    workers: int | None = None,
    resume: bool = False,
    tile: Sequence[int] = (20, 20),
    progress: bool = True,
    checkpoint: outputs.PathLike | None = None,
    keep_tiles: bool = False,
    plot: outputs.PathLike | None = None,
    model: ModelLike | None = None,
    axes: tuple[str, str] = ("beta", "omega"),
    **settings: Any,
) -> xarray.Dataset:
    """The stability atlas of the symmetric forward and backward orbits.

    gamma: a number or a list; beta, omega: (lo, hi); grid: (n_beta, n_omega), at most
    MAX_POINTS points in all; log: names of axes spaced logarithmically.  out: a .nc file
    to write (scipy engine), with its tiles checkpointed in ``out + '.tiles'`` (or
    ``checkpoint``) while it runs; resume: reuse the tiles already there.  A tiles folder
    must be new, empty or an atlas's checkpoint.  scheduler: a dask.distributed address
    (tcp://HOST:PORT) or Client; else ``workers`` local processes (default all cores; 1:
    in this process; more, from a script, need its work under ``if __name__ ==
    "__main__":``).  plot: the regime map's file (.png, .pdf, .svg).  settings: fields of
    :class:`Settings`.  model: a swimcore.Model, ModelSpec or model file (None: the
    paper's, by its compiled walk); any other model's orbits are solved in N dimensions
    (chain_atlas.py: N log multipliers, z0, amplitudes and means of every joint angle per
    point, asymmetric_exist where the model has the symmetry, the model in the
    attributes).
    axes: the two parameters of the grid, any two of beta, gamma, omega, each a (lo, hi)
    range, the third a number or a list (another dimension); grid, log and tile in the
    order of the dataset's dimensions (omega last where it is an axis, else beta; gamma
    first).  Axes other than (beta, omega) run the N-dimensional tiles, for the paper's
    model too (its compiled walk is over (beta, omega)).
    Every argument is checked, and every output path, before anything is computed.
    Returns an xarray.Dataset.
    """
    return _orbit_atlas(**locals())  # the arguments, checked and named as here


def _orbit_atlas(
    gamma,
    beta,
    omega,
    grid,
    log,
    out,
    scheduler,
    workers,
    resume,
    tile,
    progress,
    checkpoint,
    keep_tiles,
    plot,
    settings,
    names=None,
    model=None,
    axes=("beta", "omega"),
):
    names = names or {}
    if model is not None or axes != ("beta", "omega"):
        from ..dynamics.nlink import as_model
        from .chain_atlas import slot_grid, slots

        model = as_model(model, names.get("model", "model"))
        order = slots(names, axes)
        if order != ("beta", "omega", "gamma") or not model.is_paper:
            g = slot_grid(
                names, axes, {"beta": beta, "gamma": gamma, "omega": omega}, grid, log, tile
            )
            return _chain_atlas(
                names,
                g,
                settings,
                model,
                order,
                _run(
                    names, out, plot, checkpoint, scheduler, workers, resume, progress, keep_tiles
                ),
            )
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
        attrs[f"{b}_unresolved_points"] = int(data[f"{b}_unresolved"].sum())
    attrs["unresolved"] = (
        f"{{branch}}_unresolved: {UNRESOLVED}; the regime map marks those points with a cross"
    )
    attrs.update(run_attrs(results))
    attrs["log_spectral_radius_source"] = (
        "Orbit.log_spectral_radius"
        if _orbit_has_log_rho()
        else "log(Orbit.spectral_radius) (the solver has no log_spectral_radius yet)"
    )
    attrs["asymmetric_detection"] = ASYMMETRIC_DETECTION
    ds = _dataset(g, data, attrs, _orbit_var_attrs(s))
    _finish(ds, run)
    if run.plot is not None:
        import matplotlib.pyplot as plt

        from .atlas_plot import regime_map

        with outputs.atomic_file(run.plot) as tmp:
            fig, _ = regime_map(ds, tmp)
        plt.close(fig)
    return ds


def _chain_atlas(names, g, settings, model, axes, run):
    """The atlas of a model other than the paper's, or over other axes: its tiles by
    chain_atlas.py's continuation in N dimensions, through the same checkpoints and
    schedulers; ``axes`` the parameters of the grid's (beta, omega, gamma) slots."""
    from . import chain_atlas

    s = chain_atlas.chain_settings(settings, model, axes)
    tasks, results, fp, info = _compute(
        chain_atlas.KIND, names, g, s, run, fn=chain_atlas.chain_orbit_tile
    )
    ds = chain_atlas.chain_dataset(g, s, fp, info, run.scheduler, tasks, results, model)
    _finish(ds, run)
    if run.plot is not None:
        import matplotlib.pyplot as plt

        fig = chain_atlas.stability_map([ds])
        with outputs.atomic_file(run.plot) as tmp:
            fig.savefig(tmp, dpi=130, format=run.plot.suffix[1:].lower())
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
    with outputs.atomic_file(run.out) as tmp:
        ds.to_netcdf(tmp, engine="scipy")
    if run.folder is not None and run.folder.is_dir() and not run.keep_tiles:
        _clear(run.folder)
        with contextlib.suppress(OSError):
            run.folder.rmdir()


def basin_atlas(
    gamma: Axis,
    beta: Axis = (0.5, 6.0),
    omega: Axis = (0.5, 20.0),
    grid: Sequence[int] = (12, 12),
    basin_grid: int = 32,
    log: str | Sequence[str] = (),
    out: outputs.PathLike | None = None,
    scheduler: str | Client | None = None,
    workers: int | None = None,
    resume: bool = False,
    tile: Sequence[int] = (1, 1),
    progress: bool = True,
    checkpoint: outputs.PathLike | None = None,
    keep_tiles: bool = False,
    max_periods: int = 200,
    capture: float = 1e-3,
    rtol: float = 1e-7,
    model: ModelLike | None = None,
) -> xarray.Dataset:
    """The share of a basin_grid x basin_grid grid of initial conditions (theta0, phi0)
    in [-pi, pi) x [-pi, pi] attracted to each stable symmetric orbit, at each (beta,
    omega) of a coarse grid, through the same tiles, checkpoints and schedulers as
    :func:`atlas`.  model: a swimcore.Model, ModelSpec or model file (None: the paper's);
    any other model's initial conditions are (theta0, phi_1_0) with the other joints
    straight (chain_basins.py; the dataset's ``initial_conditions`` attribute says it).
    basin_grid, max_periods, capture and rtol are checked as ``basins.basins`` checks
    them (basin_grid at most validate.MAX_GRID), the rest as :func:`atlas` checks them."""
    return _basin_atlas(**locals())  # the arguments, checked and named as here


def _model(names, model):
    """The checked model of an atlas, or None for the paper's (its own tiles)."""
    if model is None:
        return None
    from ..dynamics.nlink import as_model

    model = as_model(model, names.get("model", "model"))
    return None if model.is_paper else model


def _model_attrs(model, attrs):
    """The attributes that say which swimmer an atlas maps (none for the paper's)."""
    if model is not None:
        from .chain_atlas import model_attrs

        attrs.update(model_attrs(model))
        attrs["title"] += f" of model {model.name!r} ({model.n_links} links)"


def _basin_atlas(
    gamma,
    beta,
    omega,
    grid,
    basin_grid,
    log,
    out,
    scheduler,
    workers,
    resume,
    tile,
    progress,
    checkpoint,
    keep_tiles,
    max_periods,
    capture,
    rtol,
    names=None,
    model=None,
):
    names = names or {}
    model = _model(names, model)
    g = _grid(names, gamma, beta, omega, grid, log, tile)
    s = _basin_settings(names, basin_grid, max_periods, capture, rtol)
    if model is not None:
        from .chain_atlas import model_settings

        s.update(model_settings(model))
    run = _run(names, out, None, checkpoint, scheduler, workers, resume, progress, keep_tiles)
    tasks, results, fp, info = _compute("basins", names, g, s, run)
    data = _assemble(g, tasks, results, BASIN_VARS)
    attrs = _common_attrs("basins", g, s, fp, info, run.scheduler)
    _model_attrs(model, attrs)
    from .chain_basins import plane

    attrs["initial_conditions"] = (
        f"{s['basin_grid']} x {s['basin_grid']} of "
        f"{plane(model) if model else '(theta0, phi0)'}, theta0 in "
        "[-pi, pi), the first joint's angle in [-pi, pi]"
    )
    var_attrs = {
        k: {
            "description": f"share of the initial conditions attracted to the {k[6:]} orbit"
            if k.startswith("share_f") or k.startswith("share_b")
            else k.replace("_", " ")
        }
        for k in BASIN_VARS
    }
    ds = _dataset(g, data, attrs, var_attrs)
    _finish(ds, run)
    return ds


def attractor_atlas(
    gamma: Axis,
    beta: Axis = (0.5, 6.0),
    omega: Axis = (0.5, 20.0),
    grid: Sequence[int] = (4, 4),
    log: str | Sequence[str] = (),
    out: outputs.PathLike | None = None,
    scheduler: str | Client | None = None,
    workers: int | None = None,
    resume: bool = False,
    tile: Sequence[int] = (1, 1),
    progress: bool = True,
    checkpoint: outputs.PathLike | None = None,
    keep_tiles: bool = False,
    basin_grid: Sequence[int] = (12, 12),
    model: ModelLike | None = None,
    **search: Any,
) -> xarray.Dataset:
    """Which attractors exist where: at each (beta, omega) of a coarse grid, the
    attractors of the stroboscopic map (attractors.attractors) from a basin_grid =
    (n_theta, n_phi) grid of initial conditions, as counts per type and basin shares (per
    type, of the symmetric forward and backward orbits, of the asymmetric period-1 ones,
    and not classified), through the same tiles, checkpoints and schedulers as
    :func:`atlas`.  search: the fields of
    attractors.Search (checked as attractors() checks them), the rest as :func:`atlas`
    checks them.  model: a two-link swimcore.Model, ModelSpec or model file (None: the
    paper's), classified as attractors(params, model=) does (strobe.ModelMap).  The
    dataset's ``search`` attribute states the coverage."""
    return _attractor_atlas(**locals())  # the arguments, checked and named as here


def _attractor_atlas(
    gamma,
    beta,
    omega,
    grid,
    log,
    out,
    scheduler,
    workers,
    resume,
    tile,
    progress,
    checkpoint,
    keep_tiles,
    basin_grid,
    search,
    names=None,
    model=None,
):
    from .attractors import TYPES as ATTRACTOR_TYPES
    from .attractors import search_dict, search_settings

    names = {"grid_of_initial_conditions": "basin_grid", **(names or {})}
    model = _model(names, model)
    g = _grid(names, gamma, beta, omega, grid, log, tile)
    if model is not None:  # its map's checks (two links), before computing
        from ..model.params import Params
        from .strobe import ModelMap

        ModelMap(Params(g.beta[0], g.gammas[0], g.omega[0]), model)
    if "grid" in search:
        raise ValueError(
            "the grid of initial conditions is basin_grid here (grid is the (beta, omega) grid)"
        )
    # the search's grid is the grid of initial conditions (names' "grid" is the atlas's)
    s = search_dict(
        search_settings(
            {**names, "grid": names["grid_of_initial_conditions"]}, grid=basin_grid, **search
        )
    )
    search_only = dict(s)
    if model is not None:
        from .chain_atlas import model_settings

        s.update(model_settings(model))
    run = _run(names, out, None, checkpoint, scheduler, workers, resume, progress, keep_tiles)
    tasks, results, fp, info = _compute("attractors", names, g, s, run)
    data = _assemble(g, tasks, results, ATTRACTOR_VARS)
    attrs = _common_attrs("attractors", g, s, fp, info, run.scheduler)
    _model_attrs(model, attrs)
    attrs["search"] = json.dumps(search_only)
    found = [t for t in ATTRACTOR_TYPES if np.any(data[f"n_{t.replace('-', '_')}"] > 0)]
    attrs["types_found"] = ",".join(found) or "none"
    attrs["not_classified_largest_share"] = float(np.max(data["share_not_classified"]))
    points = int(np.size(data["n_attractors"]))
    kinds = (
        "only period-1 attractors"
        if found == ["period-1"]
        else f"attractors of type {', '.join(found) or 'none'}"
    )
    attrs["summary"] = (
        f"{kinds} at the {points} points; search per point: {s['grid'][0]} x "
        f"{s['grid'][1]} initial conditions, transient {s['transient']} "
        f"periods, k <= {s['k_max']}; at most "
        f"{100 * attrs['not_classified_largest_share']:.2f} % not classified"
    )
    var_attrs = {
        k: {
            "description": (
                "number of attractors of type "
                if k.startswith("n_")
                else "share of the initial conditions attracted to "
            )
            + k.split("_", 1)[1].replace("_", " ")
        }
        for k in ATTRACTOR_VARS
    }
    ds = _dataset(g, data, attrs, var_attrs)
    _finish(ds, run)
    return ds

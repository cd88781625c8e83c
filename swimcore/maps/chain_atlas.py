"""The stability atlas of a model of the family other than the paper's: the
forward and backward orbits of an N-link chain over a (beta, omega) grid, for one or
several gamma, or over any two of beta, gamma, omega (``axes``: the parameters put in the
grid's beta, omega and gamma slots, ``slots``), through the same grid, tiles,
checkpoints, schedulers and Dataset as the paper's atlas (atlas.py; the paper's model
keeps its compiled walk, walk.py, over (beta, omega)).

A tile is walked in the paper's tile order (rows from large to small omega, each from
small to large beta), each point started from the predictors of ``tiles._predictors``
(bilinear, secant, nearest converged neighbour), each solved by nlink.find_orbit with
that guess (N-dimensional single shooting: half-period symmetric where the model has the
symmetry, full-period otherwise); where none converges, a cold nlink.find_orbit (from the
branch's static equilibrium, following beta up).  Per point and branch the dataset holds
the N log Floquet multipliers, the spectral radius's log, the stability, V, X, and z0,
the amplitude and the mean of every component of the model's state (theta, phi_1, ...,
phi_{N-1}); where the model has the symmetry, ``asymmetric_exist`` by the paper's index
rule (tiles.asymmetric_exist); the model itself (its TOML and content hash) is in the
attributes, so that a dataset says which swimmer it maps.  The basin and attractor
atlases of a model run the paper's tile functions with the model in their settings
(``model_settings``; tiles.basin_tile, tiles.attractor_tile).
"""

import json
import os
import time

import numpy as np

from ..common import validate
from ..dynamics import nlink
from ..model.params import Params
from . import walk
from .grid import (
    BRANCHES,
    NOT_ATTEMPTED,
    _grid,
    _orbit_settings,
    record_failure,
    run_attrs,
)
from .tiles import _predictors, asymmetric_exist, tile_model

KIND = "chain_orbits"

#: per-point variables of every branch (name: dtype), before the model's N-sized ones
CHAIN_VARS = {
    "converged": bool,
    "stable": bool,
    "log_spectral_radius": float,
    "V": float,
    "X": float,
    "fixed_point_index": np.int8,
    "leading_multiplier_sign": np.int8,
    "status": np.int8,
    "iterations": np.int16,
}


def chain_vars(n):
    """The per-branch variables of an N-link atlas: CHAIN_VARS, z0, the amplitude and the
    mean by state component (``_0`` theta, ``_j`` phi_j) and the N log multipliers,
    largest first."""
    return {
        **CHAIN_VARS,
        **{f"{v}_{k}": float for v in ("z0", "amplitude", "mean") for k in range(n)},
        **{f"log_multiplier_{k}": float for k in range(n)},
    }


def _sampled(model, params, z, ts, rtol, atol):
    """The state at the times ts (increasing, from ts[0] where it is z), one compiled
    integration between each two (nlink._integrate); NaN rows after one that fails."""
    flow = model.package.flow
    rows = np.full((len(ts), model.n_links), np.nan)
    rows[0] = z
    for i in range(1, len(ts)):
        try:
            y, _ = nlink._integrate(
                model,
                params,
                rows[i - 1],
                ts[i],
                flow.STATE,
                rtol,
                atol,
                walk.AMPLITUDE_MAX_STEPS,
                t0=ts[i - 1],
            )
        except nlink.IntegrationError:
            break
        rows[i] = y[: model.n_links]
    return rows


def amplitudes(model, params, orbit, n, rtol):
    """Half the peak-to-peak of every state component over the orbit (theta, phi_1, ...,
    phi_{N-1}; NaN where an integration fails), as walk.amplitudes gets the paper's:
    sampled at n points per shooting interval (the half period of a symmetric orbit, then
    max |z_k - s_k| with s = (theta_c, 0, ..., 0) the fixed point of S, since z(t + T/2) =
    S z(t); the period otherwise), the two intervals beside each extreme integrated again
    with 16 samples and a parabola through the extreme of those and its neighbours
    (walk._peak).  For N = 2 and a symmetric orbit these are the paper's atlas's
    theta_amplitude and phi_amplitude."""
    symmetric = orbit.method == "symmetric"
    ref = np.zeros(model.n_links)
    if symmetric:
        ref[0] = orbit.theta_mean  # theta_c exactly (a tilted chain's turned by its tilt)
    end = params.period * (0.5 if symmetric else 1.0)
    atol = rtol * 1e-2
    ts = walk.linspace(0.0, end, n + 1)
    rows = _sampled(model, params, np.asarray(orbit.z0, float), ts, rtol, atol) - ref
    h = end / n
    out = np.full(model.n_links, np.nan)
    if np.isnan(rows).any():
        return out
    for k in range(model.n_links):
        ext = []
        for sign in (1.0, -1.0):  # the maximum and the minimum
            i = int(np.argmax(sign * rows[1:, k])) + 1  # samples 1..n; sample n ~ 0
            fine_t = walk.linspace(ts[i] - h, ts[i] + h, 17)
            fine = _sampled(model, params, rows[i - 1] + ref, fine_t, rtol, atol) - ref
            if np.isnan(fine).any():
                return np.full(model.n_links, np.nan)
            ext.append(sign * walk._peak(sign * fine[:, k]))
        top, bottom = ext
        out[k] = max(top, -bottom) if symmetric else 0.5 * (top - bottom)
    return out


#: the parameters an atlas can be over
PARAMETERS = ("beta", "gamma", "omega")
#: the grid's slots (grid.Grid: its beta and omega axes, its gammas)
SLOTS = ("beta", "omega", "gamma")
LONG_NAMES = {"beta": "beta = b h / k", "gamma": "gamma = c h / k", "omega": "omega = Omega t_k"}


def slots(names, axes):
    """(parameter in the grid's beta slot, in its omega slot, the fixed one) of an atlas
    over ``axes`` (two of PARAMETERS, any order): omega in the omega slot where it is an
    axis, else beta (grid._grid checks that slot's range for lo > 0), gamma in the beta
    slot where it is an axis (any sign)."""
    name = names.get("axes", "axes")
    if isinstance(axes, str):
        axes = (axes,)
    try:
        axes = tuple(axes)
    except TypeError:
        raise validate.ArgumentError(
            name, f"must be two of {', '.join(PARAMETERS)}, got {validate.show(axes)}"
        ) from None
    if len(axes) != 2 or len(set(axes)) != 2 or not set(axes) <= set(PARAMETERS):
        raise validate.ArgumentError(
            name, f"must be two of {', '.join(PARAMETERS)}, got {validate.show(axes)}"
        )
    second = "omega" if "omega" in axes else "beta"
    first = next(a for a in axes if a != second)
    return first, second, next(p for p in PARAMETERS if p not in axes)


def slot_grid(names, axes, values, grid, log, tile):
    """The checked Grid of an atlas over ``axes``: grid._grid on the slots (``values``:
    each parameter's range, or the fixed one's value or list), its errors naming the
    parameters; ``grid`` and ``tile`` in the order of the slots."""
    first, second, fixed = slots(names, axes)
    logs = (log,) if isinstance(log, str) else tuple(log)
    for a in logs:
        validate.choice(names.get("log", "log"), a, (first, second))
    to_slot = {first: "beta", second: "omega"}
    slot_names = {
        **names,
        "beta": names.get(first, first),
        "omega": names.get(second, second),
        "gamma": names.get(fixed, fixed),
    }
    if fixed == "omega":
        for w in np.atleast_1d(values["omega"]):
            validate.positive(names.get("omega", "omega"), w)
    return _grid(
        slot_names,
        values[fixed],
        values[first],
        values[second],
        grid,
        tuple(to_slot[a] for a in logs),
        tile,
    )


def model_settings(model):
    """What an atlas's settings hold of its model: its file text and content hash, so that
    the fingerprint (and a resumed checkpoint) is the model's (tiles.tile_model reads it)."""
    return {
        "model": json.dumps(model.spec.as_dict(), sort_keys=True),
        "model_hash": model.content_hash,
    }


def model_attrs(model):
    """The dataset attributes that say which swimmer an atlas maps."""
    return {
        "model": model.name,
        "model_hash": model.content_hash,
        "n_links": model.n_links,
        "model_toml": model.spec.to_toml(),
        "state_names": ",".join(model.state_names),
    }


def chain_settings(settings, model, axes=SLOTS):
    """The checked orbit settings (grid._orbit_settings) with the model written in
    (``model_settings``); ``axes``: the parameters of the grid's (beta, omega, gamma)
    slots (``slots``)."""
    s = _orbit_settings(settings)
    s.update(model_settings(model))
    s["axes"] = ",".join(axes)
    return s


def _params(slot_values, axes):
    """Params from the values of the (beta, omega, gamma) slots, ``axes`` naming them."""
    return Params(**dict(zip(axes.split(","), slot_values)))


def signs(multipliers):
    """(sign of the leading multiplier: +1 real positive, -1 real negative, 0 complex;
    fixed-point index sign det(I - M) = sign prod (1 - mu_i)).  A modulus that
    underflows (nan in nlink.log_floquet) is 0 there: 1 - mu > 0."""
    mu = np.where(np.isnan(multipliers), 0.0, multipliers)
    lead = complex(mu[0])
    sign = 0 if abs(lead.imag) > 1e-9 * abs(lead) or lead == 0 else (1 if lead.real > 0 else -1)
    return sign, int(np.sign(np.prod(1.0 - mu).real))


def _record(arr, jb, io, orbit, amp):
    arr["status"][jb, io] = 0
    arr["iterations"][jb, io] = min(int(orbit.iterations), 32767)
    arr["converged"][jb, io] = True
    arr["stable"][jb, io] = bool(orbit.stable)
    arr["log_spectral_radius"][jb, io] = float(orbit.log_multipliers[0])
    arr["V"][jb, io], arr["X"][jb, io] = orbit.V, orbit.X
    for k, v in enumerate(orbit.z0):
        arr[f"z0_{k}"][jb, io] = v
    for k, v in enumerate(orbit.log_multipliers):
        arr[f"log_multiplier_{k}"][jb, io] = v
    for k in range(len(orbit.z0)):
        arr[f"amplitude_{k}"][jb, io] = amp[k]
        arr[f"mean_{k}"][jb, io] = orbit.z_mean[k]
    arr["leading_multiplier_sign"][jb, io], arr["fixed_point_index"][jb, io] = signs(
        orbit.multipliers
    )


def chain_orbit_tile(task):
    """One tile of an N-link atlas: task = (gamma, betas, omegas, settings dict with the
    model).  Returns (n_beta, n_omega) arrays named like the dataset's variables, and
    'stats' (as tiles.orbit_tile)."""
    gamma, betas, omegas, sd = task
    model = tile_model(sd)
    n = model.n_links
    varspec = chain_vars(n)
    betas, omegas = np.asarray(betas, float), np.asarray(omegas, float)
    nb, no = betas.size, omegas.size
    order = [(jb, io) for io in range(no - 1, -1, -1) for jb in range(nb)]
    solve = dict(
        tol=sd["tol"], max_iter=sd["max_iter"], rtol=sd["rtol"], atol=sd["atol"], model=model
    )
    out, messages = {}, {}
    stats = {"solves": 0, "cold": 0, "points": 0}
    t0, c0 = time.perf_counter(), time.process_time()
    for branch in BRANCHES:
        arr = {
            k: np.zeros((nb, no), dtype=dt) if dt is not float else np.full((nb, no), np.nan)
            for k, dt in varspec.items()
        }
        arr["status"][:] = NOT_ATTEMPTED
        z = np.full((nb, no, n), np.nan)
        ok = np.zeros((nb, no), dtype=bool)
        cold_left = sd["cold_starts"] + int(sd["cold_fraction"] * nb * no)
        for jb, io in order:
            p = _params((betas[jb], omegas[io], gamma), sd["axes"])
            orbit, tried = None, []
            for combo in _predictors(ok, jb, io, betas, omegas):
                g = sum(c * z[ji] for c, ji in combo)
                if any(np.max(np.abs(g - u)) <= 1e-12 for u in tried):
                    continue
                tried.append(g)
                stats["solves"] += 1
                orbit = nlink.find_orbit(p, branch, guess=g, **solve)
                if orbit.converged or len(tried) == sd["max_guesses"]:
                    break
            if (orbit is None or not orbit.converged) and cold_left > 0:
                cold_left -= 1
                stats["cold"] += 1
                stats["solves"] += 1
                orbit = nlink.find_orbit(p, branch, **solve)
            stats["points"] += 1
            if orbit is None:
                continue
            if not orbit.converged:
                record_failure(arr, jb, io, orbit, messages)
                continue
            z[jb, io], ok[jb, io] = orbit.z0, True
            _record(
                arr,
                jb,
                io,
                orbit,
                amplitudes(model, p, orbit, sd["amplitude_samples"], sd["amplitude_rtol"]),
            )
        for k, v in arr.items():
            out[f"{branch}_{k}"] = v
    if model.has_symmetry:
        out["asymmetric_exist"] = asymmetric_exist(out)
    stats.update(
        seconds=time.perf_counter() - t0,
        cpu_seconds=time.process_time() - c0,
        pid=os.getpid(),
        messages=messages,
    )
    out["stats"] = stats
    return out


#: the asymmetric orbits of an N-link model with the symmetry: the paper's index argument
ASYMMETRIC_N = (
    "For N links the same argument on the (theta mod 2 pi, phi_1, ..., "
    "phi_{N-1}) cylinder S^1 x R^(N-1) (a compact S^1 x ball mapped into itself, "
    "Euler characteristic 0), the index sign det(I - M) = sign prod (1 - mu_i) "
    "over the N multipliers."
)

#: why a model without the symmetry has no asymmetric_exist
NO_SYMMETRY = (
    "not computed: the model has no half-period symmetry S (a magnetisation off "
    "its link's axis, or an elliptic field), so its forward and backward orbits "
    "are periodic orbits of full-period shooting, not symmetric ones, and no "
    "period-T orbit is 'asymmetric'"
)


def _var_attrs(model, settings):
    from .dataset import _orbit_var_attrs

    paper = _orbit_var_attrs(settings)
    names = model.state_names
    out = {}
    for b in BRANCHES:
        for k in CHAIN_VARS:
            out[f"{b}_{k}"] = paper[f"{b}_{k}"]
        out[f"{b}_fixed_point_index"] = {
            "description": f"{b} orbit: sign det(I - M) = sign prod (1 - mu_i)"
        }
        for k, name in enumerate(names):
            out[f"{b}_z0_{k}"] = {
                "description": f"{b} orbit: {name}(0)"
                + (" (modulo 2 pi about its mean)" if k == 0 else "")
            }
            out[f"{b}_log_multiplier_{k}"] = {
                "description": f"{b} orbit: natural log of the modulus of Floquet multiplier "
                f"{k + 1} of {model.n_links}, largest first (the smallest "
                "by Liouville)"
            }
            out[f"{b}_amplitude_{k}"] = {
                "description": f"{b} orbit: half the peak-to-peak of {name}(t) over one "
                "period (amplitudes(): sampled at "
                f"{settings['amplitude_samples']} points per shooting "
                "interval, each extreme refined by 16 samples and a "
                "parabola)"
            }
            out[f"{b}_mean_{k}"] = {
                "description": f"{b} orbit: the mean of {name}(t) over one period"
            }
    if model.has_symmetry:
        a = paper["asymmetric_exist"]
        out["asymmetric_exist"] = {**a, "detection": f"{a['detection']} {ASYMMETRIC_N}"}
    return out


def chain_dataset(g, s, fp, info, scheduler, tasks, results, model):
    """The N-link atlas's xarray Dataset from its tiles (atlas._chain_atlas runs them)."""
    from .dataset import _assemble, _common_attrs, _dataset

    varspec = {f"{b}_{k}": dt for b in BRANCHES for k, dt in chain_vars(model.n_links).items()}
    if model.has_symmetry:
        varspec["asymmetric_exist"] = np.int8
    data = _assemble(g, tasks, results, varspec)
    attrs = _common_attrs(KIND, g, s, fp, info, scheduler)
    attrs.update(
        title=f"swimmer orbit atlas of model {model.name!r} ({model.n_links} links)",
        **model_attrs(model),
        shooting=("symmetric (half period)" if model.has_symmetry else "periodic (full period)"),
        asymmetric_exist=(
            "the variable asymmetric_exist (its detection attribute)"
            if model.has_symmetry
            else NO_SYMMETRY
        ),
        not_computed="the distance to theta = +-pi/2 and unresolved of the paper's "
        "atlas: a chain's equilibria at gamma = 0 depend on "
        "its magnetisations (nlink.ChainOrbit.equilibrium_distance)",
    )
    for b in BRANCHES:
        attrs[f"{b}_converged_fraction"] = float(data[f"{b}_converged"].mean())
    attrs.update(run_attrs(results))
    ds = _dataset(g, data, attrs, _var_attrs(model, s))
    return _renamed(ds, s["axes"].split(","), g)


def _renamed(ds, axes, g):
    """The dataset's slot coordinates (beta, omega, gamma) named by the parameters they
    hold, and the ranges in the attributes with them."""
    if tuple(axes) == SLOTS:
        return ds
    ds = ds.rename({k: f"_{k}" for k in SLOTS if k in ds.variables})
    ds = ds.rename({f"_{k}": a for k, a in zip(SLOTS, axes) if f"_{k}" in ds.variables})
    for a in axes:
        ds[a].attrs["long_name"] = LONG_NAMES[a]
    for k in ("gammas", "beta_range", "omega_range"):
        ds.attrs.pop(k)
    ds.attrs.update(
        {
            f"{axes[0]}_range": np.array(g.beta),
            f"{axes[1]}_range": np.array(g.omega),
            f"{axes[2]}_values": np.array(g.gammas),
            "axes": f"{axes[0]},{axes[1]}",
            "log_axes": ",".join({"beta": axes[0], "omega": axes[1]}[a] for a in g.log) or "none",
        }
    )
    return ds


def _edges(values, log):
    """The cell edges of grid points (midway between them, in log where ``log``)."""
    v = np.log(values) if log else np.asarray(values, float)
    step = np.diff(v) if v.size > 1 else np.ones(1)
    e = np.concatenate([[v[0] - step[0] / 2], (v[1:] + v[:-1]) / 2, [v[-1] + step[-1] / 2]])
    return np.exp(e) if log else e


def stability_map(datasets, branch="backward", titles=None):
    """Panels, one per atlas (the paper's or a chain's, one value of the fixed parameter
    each): where ``branch``'s orbit is stable (blue), unstable (white), not converged
    (grey), over the atlas's two axes, logarithmic where the atlas's are."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    from .atlas_plot import readable_log_ticks

    fig, axes = plt.subplots(
        1, len(datasets), figsize=(max(4.6 * len(datasets), 6.4), 4), squeeze=False, sharey=True
    )
    cmap = ListedColormap(["#ffffff", "#9cc3e6", "#bdbdbd"])
    for k, (ax, ds) in enumerate(zip(axes[0], datasets)):
        conv, stab = ds[f"{branch}_converged"], ds[f"{branch}_stable"].values
        xname, yname = conv.dims[-2:]
        fixed = next(c for c in ("beta", "gamma", "omega") if c not in (xname, yname))
        code = np.where(conv.values, stab.astype(int), 2).T
        log_axes = str(ds.attrs.get("log_axes", "")).split(",")
        ax.pcolormesh(
            _edges(ds[xname].values, xname in log_axes),
            _edges(ds[yname].values, yname in log_axes),
            code,
            cmap=cmap,
            vmin=-0.5,
            vmax=2.5,
        )
        for name, axis, scale in (
            (yname, ax.yaxis, ax.set_yscale),
            (xname, ax.xaxis, ax.set_xscale),
        ):
            if name in log_axes:
                scale("log")
                readable_log_ticks(axis)
        ax.set_xlabel(xname)
        ax.set_ylabel(yname)
        n = int(ds.attrs.get("n_links", 2))
        ax.set_title(
            titles[k]
            if titles
            else f"{ds.attrs.get('model', 'paper')} ({n} links), {fixed} = {float(ds[fixed]):g}"
        )
    from matplotlib.patches import Patch

    fig.legend(
        [Patch(color=c, ec="k", lw=0.3) for c in ("#9cc3e6", "#ffffff", "#bdbdbd")],
        [f"{branch} stable", f"{branch} unstable", "not converged"],
        loc="lower center",
        ncol=3,
        frameon=False,
    )
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    return fig

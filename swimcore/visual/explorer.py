"""The explorer page of a stability atlas: its regime map over (beta, omega) per gamma
(which orbits are stable, ln rho, V), each cell's numbers on hover, and on a click the
orbits of the nearest point of a sub-grid computed ahead (theta(t), phi_j(t) over a period
and the swimmer's shape at a few phases), all in one HTML file that works offline
(page.py: Plotly's JavaScript inlined).

``page_data`` reads the atlas (any model's: its model from the attributes) and samples the
sub-grid's orbits from the atlas's z0 by ``simulate``; ``explorer`` writes the page
atomically; ``default_atlas`` computes the coarse atlas shown without one."""

import tomllib
from pathlib import Path

import numpy as np

from ..common import outputs, validate
from ..dynamics.nlink import as_model
from ..dynamics.simulate import simulate
from ..model import Model
from ..model.params import Params
from ..model.spec import ModelSpec
from . import geometry

#: the coarse atlas computed where none is given (at most two minutes on two cores): of the
#: paper's model by its compiled walk; of any other model (N-dimensional tiles, several
#: times slower a point) on the coarser CHAIN_GRID in larger tiles
DEFAULT_ATLAS = {
    "gamma": [0.1, 1.0],
    "beta": (0.5, 10.0),
    "omega": (0.5, 20.0),
    "grid": (30, 30),
    "log": ("omega",),
    "tile": (5, 5),
}
CHAIN_GRID = {"grid": (16, 16), "tile": (8, 8)}
#: the sub-grid whose orbits the page holds: at most this many points along each axis
ORBIT_POINTS = 12
#: samples of one period of each orbit, and the phases at which its shape is drawn
SAMPLES = 48
PHASES = 4
#: the regimes (maps.atlas_plot's) and their colours
REGIMES = (
    "forward stable only",
    "both stable",
    "backward stable only",
    "neither stable",
    "not converged",
)
COLOURS = ("#f4b6b6", "#b9a3d9", "#9cc3e6", "#ffffff", "#bdbdbd")
BRANCHES = ("forward", "backward")
NEEDED = ("converged", "stable", "log_spectral_radius", "V")


def read_atlas(name, path):
    """The atlas in the NetCDF file ``path`` (loaded); ValueError naming ``name`` when it
    cannot be read or is no orbit atlas over (beta, omega)."""
    import xarray as xr

    p = Path(path)
    if not p.is_file():
        raise ValueError(f"{name} {path}: no such file")
    try:
        with xr.open_dataset(p, engine="scipy") as ds:
            ds = ds.load()
    except Exception as exc:
        raise ValueError(
            f"{name} {path}: not a NetCDF atlas ({' '.join(str(exc).split())})"
        ) from None
    check_atlas(name, ds, path)
    return ds


def check_atlas(name, ds, path="the atlas"):
    """ValueError unless ``ds`` is an orbit atlas over (beta, omega) [and gamma]."""
    missing = [f"{b}_{v}" for b in BRANCHES for v in NEEDED if f"{b}_{v}" not in ds]
    if missing:
        raise ValueError(
            f"{name} {path}: not an orbit atlas (no {', '.join(missing[:3])}; the atlas "
            "command without --basins or --attractors writes one)"
        )
    dims = set(ds[f"forward_{NEEDED[0]}"].dims)
    if not {"beta", "omega"} <= dims or not dims <= {"beta", "omega", "gamma"}:
        raise ValueError(
            f"{name} {path}: its grid is over {', '.join(sorted(dims))}; the explorer maps "
            "(beta, omega) [and gamma]"
        )


def atlas_model(ds):
    """The model an atlas maps: that of its attributes (``model_toml``), else the paper's."""
    toml = ds.attrs.get("model_toml")
    if not toml:
        return Model(None)
    return Model(ModelSpec.from_dict(tomllib.loads(toml)))


def default_atlas(model=None, progress=True, workers=None):
    """The coarse atlas of ``model`` (None: the paper's) at DEFAULT_ATLAS's settings
    (CHAIN_GRID's grid and tiles for a model other than the paper's)."""
    from ..maps.atlas import atlas

    model = as_model(model)
    settings = DEFAULT_ATLAS if model.is_paper else {**DEFAULT_ATLAS, **CHAIN_GRID}
    return atlas(model=model, progress=progress, workers=workers, **settings)


def _slices(ds):
    if "gamma" in ds.dims:
        return [(float(g), ds.sel(gamma=g)) for g in ds.gamma.values]
    return [(float(ds.gamma), ds)]


def _values(a, digits=6):
    """A 2-D array as nested lists, NaN as None, floats to ``digits`` significant digits."""
    a = np.asarray(a, dtype=float)
    return [[None if not np.isfinite(v) else float(f"{v:.{digits}g}") for v in row] for row in a]


def regimes(sl):
    """Regime code per (beta, omega) point: an index into REGIMES."""
    f = sl.forward_stable.values.astype(bool)
    b = sl.backward_stable.values.astype(bool)
    known = sl.forward_converged.values.astype(bool) & sl.backward_converged.values.astype(bool)
    code = np.select([f & ~b, f & b, ~f & b], [0, 1, 2], 3)
    return np.where(known, code, 4)


def sub_grid(n, points=ORBIT_POINTS):
    """The indices of at most ``points`` of ``n`` grid values, both ends included."""
    return sorted({round(v) for v in np.linspace(0, n - 1, min(n, points))})


def z0_of(sl, branch, ib, io, n_links):
    """The orbit's initial state at grid point (ib, io) from the atlas's variables."""
    if f"{branch}_theta0" in sl:
        names = [f"{branch}_theta0", f"{branch}_phi0"]
    else:
        names = [f"{branch}_z0_{k}" for k in range(n_links)]
    return np.array([float(sl[v].values[ib, io]) for v in names])


def orbit_sample(model, params, branch, z0, samples=SAMPLES, phases=PHASES):
    """One period of the orbit from ``z0``: t/T, every state component (theta wrapped about
    the branch's mean) and the chain's shape (its links' ends) at ``phases`` phases."""
    tr = simulate(params, z0, 1, samples_per_period=samples, model=model)
    if not tr.success:
        return None
    z = np.array(tr.z, dtype=float)
    z[:, 0] = geometry.wrap(z[:, 0], 0.0 if branch == "forward" else np.pi)
    pts = geometry.chain_points(model.spec.lengths, tr.z, tr.x, tr.y)
    at = [k * samples // phases for k in range(phases)]
    return {
        "t": [round(v / params.period, 6) for v in tr.t],
        "z": _values(z.T),
        "shapes": [_values(pts[j]) for j in at],
        "phases": [round(tr.t[j] / params.period, 6) for j in at],
    }


def page_data(ds, orbit_points=ORBIT_POINTS, samples=SAMPLES, phases=PHASES, progress=True):
    """Everything the page shows, as JSON-ready data: the grid, per gamma the regimes and
    both branches' converged, stable, ln rho and V, and the sub-grid's orbits."""
    from tqdm import tqdm

    check_atlas("atlas", ds)
    model = atlas_model(ds)
    beta, omega = ds.beta.values, ds.omega.values
    sb, so = sub_grid(len(beta), orbit_points), sub_grid(len(omega), orbit_points)
    slices = _slices(ds)
    data = {
        "title": ds.attrs.get("title", "stability atlas"),
        "model": model.name,
        "n_links": model.n_links,
        "state_names": list(model.state_names),
        "lengths": list(model.spec.lengths),
        "beta": [float(v) for v in beta],
        "omega": [float(v) for v in omega],
        "log_omega": "omega" in str(ds.attrs.get("log_axes", "")).split(","),
        "gammas": [g for g, _ in slices],
        "regimes": list(REGIMES),
        "colours": list(COLOURS),
        "orbit_beta_index": sb,
        "orbit_omega_index": so,
        "slices": [],
    }
    bar = tqdm(
        total=len(slices) * len(sb) * len(so),
        desc="explorer orbits",
        unit="point",
        disable=not progress,
    )
    for gamma, sl in slices:
        entry = {"gamma": gamma, "regime": regimes(sl).tolist()}
        for b in BRANCHES:
            entry[b] = {
                "converged": sl[f"{b}_converged"].values.astype(bool).tolist(),
                "stable": sl[f"{b}_stable"].values.astype(bool).tolist(),
                "log_rho": _values(sl[f"{b}_log_spectral_radius"].values),
                "V": _values(sl[f"{b}_V"].values),
            }
        orbits = []
        for ib in sb:
            row = []
            for io in so:
                p = Params(float(beta[ib]), gamma, float(omega[io]))
                cell = {}
                for b in BRANCHES:
                    ok = bool(sl[f"{b}_converged"].values[ib, io])
                    z0 = z0_of(sl, b, ib, io, model.n_links) if ok else None
                    good = ok and np.isfinite(z0).all()
                    cell[b] = orbit_sample(model, p, b, z0, samples, phases) if good else None
                row.append(cell)
                bar.update()
            orbits.append(row)
        entry["orbits"] = orbits
        data["slices"].append(entry)
    bar.close()
    return data


def output(name, out):
    """``out`` as a Path the page can be written to (.html, its folder existing)."""
    return validate.output_file(name, out, (".html",))


def explorer(atlas=None, out="explore.html", model=None, progress=True, workers=None):
    """Write the explorer page of ``atlas`` (an xarray Dataset or a NetCDF file; None: the
    coarse DEFAULT_ATLAS of ``model``, the paper's where None) to ``out`` (.html),
    atomically.  Every argument is checked before anything is computed.  Returns
    (the path, the page's data)."""
    out = output("out", out)
    progress = validate.boolean("progress", progress)
    if atlas is None:
        ds = default_atlas(as_model(model), progress, workers)
    else:
        ds = read_atlas("atlas", atlas) if isinstance(atlas, (str, Path)) else atlas
        check_atlas("atlas", ds)
        if model is not None and as_model(model).content_hash != atlas_model(ds).content_hash:
            raise ValueError(
                f"model {as_model(model).name!r} is not the model the atlas maps "
                f"({atlas_model(ds).name!r}); leave model out with an atlas"
            )
    data = page_data(ds, progress=progress)
    from .page import html

    with outputs.atomic_file(out) as tmp:
        tmp.write_text(html(data), encoding="utf-8")
    return out, data

"""The atlas and the basins of models of the family other than the paper's
(swimcore/maps/chain_atlas.py and chain_basins.py), against a second method: every atlas
point is a cold nlink.find_orbit at that point (the tile reaches it by continuation from
its neighbours), the dataset read back from NetCDF with xarray says which model it maps;
a basin's attractor is where the flow itself goes (followed for many periods by
nlink.flow_map, not by the basin code's integration); the paper's model keeps its own
path (the same numbers with model= as without)."""

import math
import tomllib

import numpy as np
import pytest
import xarray as xr

from swimcore.common import validate
from swimcore.dynamics import nlink
from swimcore.maps.atlas import atlas
from swimcore.maps.basins import basins
from swimcore.model import Model
from swimcore.model.params import Params
from tests.test_nlink import ASYMMETRIC, THREE_LINK, VARIANTS, _angles_close

#: a model with the symmetry (half-period shooting) and one without (full period: the
#: head tilted, the tail magnetised along itself), and the beta and omega ranges of each
#: atlas: at beta = 2.5, omega = 4 or 6 the model without the symmetry has two backward
#: orbits 0.7 apart in theta0, the walk's from its neighbour at beta = 1 and the
#: branch's (find_orbit's, continued from the static equilibrium; continue_branch from
#: beta = 0.05 agrees), so a cold solve is no reference for the walk's coarse steps there
MODELS = {
    "three_link": (THREE_LINK, (1.0, 4.0), (2.0, 12.0)),
    "tilted": (ASYMMETRIC, (1.0, 2.0), (4.0, 12.0)),
}


@pytest.mark.parametrize("name", MODELS)
def test_atlas_points_are_cold_orbits(name, tmp_path):
    spec, beta, omega = MODELS[name]
    model = Model(**spec) if isinstance(spec, dict) else Model(spec)
    out = tmp_path / "a.nc"
    atlas(
        0.1,
        beta=beta,
        omega=omega,
        grid=(3, 3),
        log="omega",
        tile=(3, 3),
        workers=1,
        progress=False,
        out=out,
        model=model,
    )
    ds = xr.open_dataset(out)
    assert ds.attrs["model_hash"] == model.content_hash and ds.attrs["n_links"] == model.n_links
    assert Model(**tomllib.loads(ds.attrs["model_toml"])) == model
    assert ds.attrs["shooting"].startswith("symmetric" if model.has_symmetry else "periodic")
    n = model.n_links
    assert ds.attrs["cold_starts"] < 2 * ds.beta.size * ds.omega.size  # continuation ran
    checked = 0
    for branch in ("forward", "backward"):
        for jb in range(3):
            for io in range(3):
                p = Params(float(ds.beta[jb]), 0.1, float(ds.omega[io]))
                cold = nlink.find_orbit(p, branch, model=model)
                assert bool(ds[f"{branch}_converged"][jb, io]) == cold.converged, (branch, p)
                if not cold.converged:
                    continue
                checked += 1
                z = [float(ds[f"{branch}_z0_{k}"][jb, io]) for k in range(n)]
                close, d = _angles_close(z, cold.z0, 1e-8)
                assert close, (branch, p, d)
                logs = [float(ds[f"{branch}_log_multiplier_{k}"][jb, io]) for k in range(n)]
                assert np.allclose(logs, cold.log_multipliers, rtol=1e-6, atol=1e-7)
                assert float(ds[f"{branch}_log_spectral_radius"][jb, io]) == pytest.approx(
                    math.log(cold.spectral_radius), abs=1e-7
                )
                assert float(ds[f"{branch}_V"][jb, io]) == pytest.approx(cold.V, abs=1e-9)
                assert bool(ds[f"{branch}_stable"][jb, io]) == bool(cold.stable)
    assert checked >= 12


def test_paper_model_keeps_its_path():
    kw = dict(
        beta=(1.0, 3.0), omega=(4.0, 8.0), grid=(2, 2), tile=(2, 2), workers=1, progress=False
    )
    a, b = atlas(1.0, **kw), atlas(1.0, model=Model(), **kw)
    assert "model" not in b.attrs and b.attrs["title"] == a.attrs["title"]
    xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())


def test_resume_refuses_another_models_tiles(tmp_path):
    kw = dict(
        beta=(1.0, 2.0),
        omega=(4.0, 8.0),
        grid=(2, 2),
        tile=(1, 2),
        workers=1,
        progress=False,
        out=tmp_path / "a.nc",
        keep_tiles=True,
    )
    atlas(0.1, model=THREE_LINK, **kw)
    again = atlas(0.1, model=THREE_LINK, resume=True, **kw)
    assert again.attrs["tiles_reused"] == again.attrs["tiles"]
    with pytest.raises(ValueError, match="cannot resume"):
        atlas(0.1, model=Model(**VARIANTS["three_links"]), resume=True, **kw)


def test_atlas_on_dask_equals_local():
    distributed = pytest.importorskip("distributed")
    kw = dict(
        beta=(1.0, 2.0),
        omega=(4.0, 8.0),
        grid=(2, 2),
        tile=(1, 2),
        progress=False,
        model=THREE_LINK,
    )
    local = atlas(0.1, workers=1, **kw)
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = atlas(0.1, scheduler=client, **kw)
    assert remote.attrs["run_on"] == "dask.distributed"
    xr.testing.assert_identical(local.drop_attrs(), remote.drop_attrs())


def test_model_errors_name_the_argument():
    with pytest.raises(validate.ArgumentError, match=r"^model"):
        atlas(0.1, grid=(2, 2), model=42)
    with pytest.raises(validate.ArgumentError, match=r"^model"):
        basins(Params(3, 0.1, 3), 4, model=42)


def test_three_link_basins_reach_the_orbits_find_orbit_finds():
    p = Params(3.0, 0.1, 3.0)
    model = Model(THREE_LINK)
    b = basins(p, 8, model=model, progress=False)
    d = b.to_dict()
    assert d["plane"] == "(theta0, phi_1_0) with phi_2 = 0 (the other joints straight)"
    assert d["n_links"] == 3 and b.attractors.shape == (2, 3)
    assert sum(b.fractions().values()) == pytest.approx(1.0)
    assert b.fractions()["other"] == 0 and b.fractions()["not_converged"] == 0
    for i, name in enumerate(b.attractor_names):
        cold = nlink.find_orbit(p, name, model=model)
        assert cold.stable
        assert _angles_close(b.attractors[i], cold.z0, 1e-12)[0]
        # an initial condition of its basin, followed 120 periods by the flow itself
        row, col = np.argwhere(b.labels == i)[0]
        z = np.array([b.theta[col], b.phi[row], 0.0])
        for _ in range(120):
            z = nlink.flow_map(p, z, p.period, model=model, sensitivities=False).z
        close, delta = _angles_close(z, cold.z0, 1e-7)
        assert close, (name, delta)


@pytest.mark.slow
def test_two_link_variant_basins_over_the_whole_state():
    model = Model(**VARIANTS["long_magnetised_tail_drag_1.5"])
    b = basins(Params(3.0, 0.1, 3.0), 6, model=model, progress=False)
    assert b.to_dict()["plane"].startswith("(theta0, phi0)")
    assert b.attractors.shape[1] == 2 and sum(b.fractions().values()) == pytest.approx(1.0)


def test_paper_basins_keep_their_path():
    p = Params(3.0, 0.1, 3.0)
    a, b = basins(p, 6, progress=False), basins(p, 6, progress=False, model=Model())
    assert type(a) is type(b) and np.array_equal(a.labels, b.labels)


@pytest.mark.slow
def test_cli_atlas_and_basins_take_a_model(tmp_path):
    from tests.test_nlink import _cli

    out = tmp_path / "a.nc"
    r = _cli(
        "atlas",
        "--model",
        THREE_LINK,
        "--gamma",
        "0.1",
        "--beta",
        "1",
        "2",
        "--omega",
        "4",
        "8",
        "--grid",
        "2",
        "2",
        "--tile",
        "2",
        "2",
        "--workers",
        "1",
        "--out",
        str(out),
        "--json",
    )
    assert r.returncode == 0, r.stderr
    summary = __import__("json").loads(r.stdout)
    assert summary["model"] == "three_link" and summary["n_links"] == 3
    ds = xr.open_dataset(out)
    p = Params(2.0, 0.1, 4.0)
    cold = nlink.find_orbit(p, "backward", model=THREE_LINK)
    assert _angles_close(
        [float(ds[f"backward_z0_{k}"].sel(beta=2.0, omega=4.0)) for k in range(3)], cold.z0, 1e-8
    )[0]
    r = _cli(
        "basins",
        "--model",
        THREE_LINK,
        "--beta",
        "3",
        "--gamma",
        "0.1",
        "--omega",
        "3",
        "--grid",
        "4",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    d = __import__("json").loads(r.stdout)
    assert d["n_links"] == 3 and "other joints straight" in d["plane"]
    assert len(d["attractors"]["backward"]) == 3
    r = _cli(
        "atlas",
        "--model",
        THREE_LINK,
        "--gamma",
        "0.1",
        "--grid",
        "2",
        "2",
        "--attractors",
        "4",
        "--out",
        str(tmp_path / "b.nc"),
    )
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "--model" in lines[0], r.stderr
    r = _cli(
        "basins",
        "--model",
        str(tmp_path / "none.toml"),
        "--beta",
        "3",
        "--gamma",
        "0.1",
        "--omega",
        "3",
    )
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "--model" in lines[0], r.stderr


@pytest.mark.parametrize(
    "axes, ranges, fixed",
    [
        (("beta", "gamma"), dict(beta=(1.0, 4.0), gamma=(-0.5, 1.0)), dict(omega=5.0)),
        (("gamma", "omega"), dict(gamma=(0.1, 1.0), omega=(2.0, 10.0)), dict(beta=3.0)),
    ],
)
@pytest.mark.parametrize("model", [THREE_LINK, None])
def test_atlas_over_other_axes_points_are_cold_orbits(axes, ranges, fixed, model):
    from swimcore.dynamics.family import find_orbit

    ds = atlas(
        **ranges,
        **fixed,
        axes=axes,
        grid=(2, 2),
        tile=(2, 2),
        workers=1,
        progress=False,
        model=model,
    )
    first, second = ("gamma", "omega") if "omega" in axes else ("gamma", "beta")
    assert ds.backward_converged.dims == (first, second)
    assert (
        ds.attrs["axes"] == f"{first},{second}"
        and ds.attrs[f"{first}_range"][0] == ranges[first][0]
    )
    ((name, value),) = fixed.items()
    assert float(ds[name]) == value
    n = 3 if model else 2
    for i in range(2):
        for j in range(2):
            p = Params(**{name: value, first: float(ds[first][i]), second: float(ds[second][j])})
            cold = find_orbit(p, "backward", model=model)
            assert bool(ds.backward_converged[i, j]) == cold.converged
            if cold.converged:
                z = [float(ds[f"backward_z0_{k}"][i, j]) for k in range(n)]
                assert _angles_close(z, cold.z0, 1e-8)[0], (p, z, cold.z0)
                assert float(ds.backward_V[i, j]) == pytest.approx(cold.V, abs=1e-9)


def test_axes_errors_name_the_argument():
    for bad in (("beta",), ("beta", "beta"), ("beta", "speed"), 3):
        with pytest.raises(validate.ArgumentError, match=r"^axes"):
            atlas(0.1, axes=bad, grid=(2, 2))
    with pytest.raises(validate.ArgumentError, match=r"^gamma"):  # an axis: a range
        atlas(0.1, beta=(1, 2), omega=3.0, axes=("beta", "gamma"), grid=(2, 2))
    with pytest.raises(validate.ArgumentError, match=r"^log"):  # not an axis
        atlas((0, 1), beta=(1, 2), omega=3.0, axes=("beta", "gamma"), log="omega", grid=(2, 2))

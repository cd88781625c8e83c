"""The atlas of a model of the family computes what the paper's does (amplitudes
and means of every joint angle, asymmetric_exist where the model has the symmetry),
against second methods: cold nlink.find_orbit at each point (its z_mean, its fixed-point
indices), a scipy integration of the independent formulation (tests/test_chain) for the
amplitudes, and the paper's own atlas (its compiled walk) for the paper's model."""

import math

import numpy as np
import pytest
import xarray as xr
from scipy.integrate import solve_ivp

from swimcore.dynamics import nlink
from swimcore.maps import chain_atlas
from swimcore.maps.atlas import atlas
from swimcore.model import Model
from swimcore.model.params import Params
from tests.test_chain import reference_rhs
from tests.test_nlink import ASYMMETRIC, THREE_LINK


def _scipy_amplitudes(model, params, z0):
    """Half the peak-to-peak of each component over one period, by solve_ivp's dense
    output of the independent formulation sampled finely."""
    n = model.n_links
    sol = solve_ivp(
        lambda t, y: reference_rhs(model.spec, t, y, *params.as_tuple())[:n],
        (0.0, params.period),
        np.asarray(z0, float),
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        dense_output=True,
    )
    assert sol.success
    z = sol.sol(np.linspace(0.0, params.period, 40001))
    return 0.5 * (z.max(axis=1) - z.min(axis=1))


def test_three_link_atlas_amplitudes_means_and_asymmetric(tmp_path):
    model = Model(THREE_LINK)
    out = tmp_path / "a.nc"
    atlas(
        0.1,
        beta=(1.0, 4.0),
        omega=(4.0, 8.0),
        grid=(2, 2),
        tile=(2, 2),
        workers=1,
        progress=False,
        out=out,
        model=model,
    )
    ds = xr.open_dataset(out)
    assert "asymmetric_exist" in ds and "variable" in ds.attrs["asymmetric_exist"]
    checked = 0
    for jb, beta in enumerate(ds.beta.values):
        for io, omega in enumerate(ds.omega.values):
            p = Params(beta, 0.1, omega)
            index = {}
            for b in ("forward", "backward"):
                cold = nlink.find_orbit(p, b, model=model)
                assert cold.converged

                def got(v):
                    return np.array([float(ds[f"{b}_{v}_{k}"][jb, io]) for k in range(3)])

                np.testing.assert_allclose(got("mean"), cold.z_mean, atol=1e-8)
                amp = got("amplitude")
                np.testing.assert_allclose(
                    amp, chain_atlas.amplitudes(model, p, cold, 32, 1e-9), atol=1e-8
                )
                if checked == 0:  # one point: the scipy integration
                    np.testing.assert_allclose(
                        amp, _scipy_amplitudes(model, p, cold.z0), rtol=1e-6, atol=1e-9
                    )
                checked += 1
                index[b] = int(np.sign(np.prod(1.0 - cold.multipliers).real))
            forced = int(index["forward"] + index["backward"] != 0)
            assert int(ds.asymmetric_exist[jb, io]) == forced
    assert checked == 8


def test_paper_model_through_the_chain_tiles_gives_the_paper_atlas():
    # the paper's model over (beta, gamma) runs the N-dimensional tiles: its amplitudes
    # and asymmetric_exist are those of the paper's compiled walk at the same points
    kw = dict(beta=(9.0, 11.0), grid=(2, 2), tile=(2, 2), workers=1, progress=False)
    chain = atlas((1.0, 1.5), omega=10.0, axes=("beta", "gamma"), **kw)
    paper = atlas([1.0, 1.5], omega=(10.0, 11.0), **kw).sel(omega=10.0)
    for b in ("forward", "backward"):
        for k, name in enumerate(("theta", "phi")):
            c = chain[f"{b}_amplitude_{k}"]
            np.testing.assert_allclose(
                c.values, paper[f"{b}_{name}_amplitude"].transpose(*c.dims).values, rtol=1e-7
            )
        np.testing.assert_allclose(
            chain[f"{b}_mean_0"].values,
            np.full((2, 2), 0.0 if b == "forward" else math.pi),
            atol=1e-8,
        )
    a = chain.asymmetric_exist
    np.testing.assert_array_equal(a.values, paper.asymmetric_exist.transpose(*a.dims).values)


def test_model_without_the_symmetry_says_why_no_asymmetric_exist():
    model = Model(**ASYMMETRIC)
    ds = atlas(
        0.1,
        beta=(1.0, 2.0),
        omega=(6.0, 8.0),
        grid=(2, 2),
        tile=(2, 2),
        workers=1,
        progress=False,
        model=model,
    )
    assert "asymmetric_exist" not in ds
    assert ds.attrs["asymmetric_exist"] == chain_atlas.NO_SYMMETRY
    p = Params(1.0, 0.1, 6.0)
    cold = nlink.find_orbit(p, "forward", model=model)
    np.testing.assert_allclose(
        [float(ds[f"forward_amplitude_{k}"].sel(beta=1.0, omega=6.0)) for k in range(2)],
        _scipy_amplitudes(model, p, cold.z0),
        rtol=1e-6,
        atol=1e-9,
    )


def test_three_link_basin_atlas_is_basins_at_each_point(tmp_path):
    from swimcore.maps.atlas import basin_atlas
    from swimcore.maps.basins import basins

    model = Model(THREE_LINK)
    n = 4
    out = tmp_path / "b.nc"
    basin_atlas(
        0.1,
        beta=(2.0, 3.0),
        omega=(6.0, 8.0),
        grid=(2, 2),
        basin_grid=n,
        workers=1,
        progress=False,
        out=out,
        model=model,
        max_periods=60,
    )
    ds = xr.open_dataset(out)
    assert ds.attrs["model_hash"] == model.content_hash
    assert "phi_2 = 0" in ds.attrs["initial_conditions"]
    for beta in ds.beta.values:
        for omega in ds.omega.values:
            p = Params(beta, 0.1, omega)
            # basins() on the same grid of initial conditions (theta over [-pi, pi))
            ref = basins(
                p,
                grid=n,
                theta_range=(-math.pi, math.pi - 2 * math.pi / n),
                model=model,
                progress=False,
                max_periods=60,
            ).fractions()
            at = ds.sel(beta=beta, omega=omega)
            for name in ("forward", "backward"):
                assert float(at[f"share_{name}"]) == pytest.approx(ref.get(name, 0.0))
                assert bool(at[f"{name}_stable"]) == (name in ref)
            assert float(at.share_other) == pytest.approx(ref["other"])
            assert float(at.share_not_converged) == pytest.approx(ref["not_converged"])


@pytest.mark.slow
def test_two_link_model_attractor_atlas_is_attractors_at_each_point(tmp_path):
    from swimcore.maps.atlas import attractor_atlas
    from swimcore.maps.attractors import attractors

    model = Model(lengths=[1.0, 1.5], drag_ratio=1.5)
    out = tmp_path / "c.nc"
    attractor_atlas(
        1.0,
        beta=(2.0, 3.0),
        omega=(4.0, 8.0),
        grid=(2, 2),
        basin_grid=(4, 4),
        workers=1,
        progress=False,
        out=out,
        model=model,
        transient=200,
    )
    ds = xr.open_dataset(out)
    assert ds.attrs["model_hash"] == model.content_hash
    for beta in ds.beta.values:
        for omega in ds.omega.values:
            r = attractors(Params(beta, 1.0, omega), model=model, grid=(4, 4), transient=200)
            at = ds.sel(beta=beta, omega=omega)
            assert int(at.n_attractors) == len(r.attractors)
            for t, share in r.shares().items():
                assert float(at[f"share_{t.replace('-', '_')}"]) == pytest.approx(share)
            for b in ("forward", "backward"):
                mine = sum(a.count for a in r.attractors if a.branch == b)
                assert float(at[f"share_{b}"]) == pytest.approx(
                    mine / r.coverage["initial_conditions"]
                )
    assert float(ds.share_forward.max()) > 0


def test_attractor_atlas_refuses_a_three_link_model_before_computing(tmp_path):
    from swimcore.common import validate
    from swimcore.maps.atlas import attractor_atlas

    with pytest.raises(validate.ArgumentError, match=r"^model must have two links"):
        attractor_atlas(
            0.1, grid=(2, 2), model=THREE_LINK, workers=1, progress=False, out=tmp_path / "x.nc"
        )
    assert not (tmp_path / "x.nc.tiles").exists()


@pytest.mark.slow
def test_cli_atlas_basins_and_attractors_take_a_model(tmp_path):
    import json

    from tests.test_nlink import _cli

    out = tmp_path / "b.nc"
    r = _cli(
        "atlas",
        "--model",
        THREE_LINK,
        "--gamma",
        "0.1",
        "--beta",
        "2",
        "3",
        "--omega",
        "6",
        "8",
        "--grid",
        "2",
        "2",
        "--basins",
        "3",
        "--workers",
        "1",
        "--out",
        str(out),
        "--json",
    )
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["model"] == "three_link"
    ds = xr.open_dataset(out)
    assert ds.attrs["n_links"] == 3 and "phi_2 = 0" in ds.attrs["initial_conditions"]
    two = tmp_path / "two.toml"
    two.write_text("lengths = [1.0, 1.5]\ndrag_ratio = 1.5\n")
    r = _cli(
        "attractors",
        "--model",
        str(two),
        "--beta",
        "2",
        "--gamma",
        "1",
        "--omega",
        "4",
        "--grid",
        "3",
        "3",
        "--transient",
        "200",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    from swimcore.maps.attractors import attractors

    ref = attractors(Params(2.0, 1.0, 4.0), model=str(two), grid=(3, 3), transient=200)
    assert [a["basin_share"] for a in json.loads(r.stdout)["attractors"]] == pytest.approx(
        [a["basin_share"] for a in ref.to_dict()["attractors"]]
    )
    r = _cli("attractors", "--model", THREE_LINK, "--beta", "2", "--gamma", "1", "--omega", "4")
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "--model" in lines[0], r.stderr


def test_model_basin_atlas_on_dask_equals_local():
    distributed = pytest.importorskip("distributed")
    from swimcore.maps.atlas import basin_atlas

    kw = dict(
        beta=(2.0, 3.0),
        omega=(6.0, 8.0),
        grid=(2, 2),
        basin_grid=3,
        tile=(1, 2),
        progress=False,
        model=THREE_LINK,
        max_periods=40,
    )
    local = basin_atlas(0.1, workers=1, **kw)
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0"
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = basin_atlas(0.1, scheduler=client, **kw)
    assert remote.attrs["run_on"] == "dask.distributed"
    xr.testing.assert_identical(local.drop_attrs(), remote.drop_attrs())
    assert (
        local.attrs["fingerprint"]
        != basin_atlas(0.1, workers=1, **{**kw, "model": None}).attrs["fingerprint"]
    )  # the checkpoint is the model's

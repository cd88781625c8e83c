"""The atlas flags the orbits that sit on the exact equilibria theta = +-pi/2 of
gamma = 0 (``{branch}_unresolved``), exactly where find_orbit flags them
(``Orbit.unresolved``), and its distance to them is find_orbit's."""

import numpy as np

from swimcore.dynamics.orbits import find_orbit
from swimcore.maps.atlas import atlas
from swimcore.model.params import Params


def test_atlas_flags_exactly_what_find_orbit_flags(tmp_path):
    # beta / omega from 1 to 60 at gamma = 0: the closest approach to pi/2 falls from 0.6
    # to below 1e-9 (orbits.EQUILIBRIUM_RESOLUTION is 1e-8)
    plot = tmp_path / "map.png"
    ds = atlas(
        0.0,
        beta=(2.0, 12.0),
        omega=(0.2, 2.0),
        grid=(4, 4),
        log=("beta", "omega"),
        workers=1,
        progress=False,
        plot=plot,
    )
    assert plot.stat().st_size > 0
    flagged = 0
    for b in ("forward", "backward"):
        assert ds[f"{b}_converged"].all()
        for beta in ds.beta.values:
            for omega in ds.omega.values:
                o = find_orbit(Params(beta, 0.0, omega), b)  # cold, per point
                at = ds.sel(beta=beta, omega=omega)
                assert bool(at[f"{b}_unresolved"]) == (o.unresolved is not None), (b, beta, omega)
                d = float(at[f"{b}_equilibrium_distance"])
                if o.unresolved is None:  # resolved: one distance (z0 from another start)
                    np.testing.assert_allclose(d, o.equilibrium_distance, rtol=1e-5)
                flagged += o.unresolved is not None
        assert ds.attrs[f"{b}_unresolved_points"] == int(ds[f"{b}_unresolved"].sum())
    assert 0 < flagged < 32  # both kinds of point are in the test
    assert (
        "unresolved" in ds.attrs["unresolved"]
        and "unresolved" in ds.forward_unresolved.attrs["description"]
    )


def test_no_point_flagged_away_from_the_equilibria():
    # gamma > 0 keeps the orbit about gamma / beta away from pi/2: nothing flagged, and
    # the distances are find_orbit's (cos of the theta amplitude there, walk.orbit_distance;
    # find_orbit's is a sampled minimum, above the true one by ~1e-7)
    ds = atlas(1.0, beta=(9.0, 11.0), omega=(9.0, 11.0), grid=(2, 2), workers=1, progress=False)
    assert not ds.forward_unresolved.any() and not ds.backward_unresolved.any()
    for b in ("forward", "backward"):
        o = find_orbit(Params(9.0, 1.0, 9.0), b)
        np.testing.assert_allclose(
            float(ds[f"{b}_equilibrium_distance"].sel(beta=9.0, omega=9.0)),
            o.equilibrium_distance,
            rtol=1e-6,
        )

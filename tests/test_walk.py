"""The atlas's compiled walk (swimcore/maps/walk.py) against the Python loop of a tile
(find_orbit from each predictor, orbit_from_shooting, tiles.floquet_signs): the same
numbers on tiles that the walk takes whole and on tiles where it hands points back (cold
starts, multiple shooting), and its Floquet values on monodromies of every kind."""

import dataclasses
import math

import numpy as np
import pytest

from swimcore.dynamics import orbits, shooting
from swimcore.maps import tiles as T
from swimcore.maps import walk
from swimcore.model.params import Params

SETTINGS = dataclasses.asdict(T.Settings())


def _tiles_agree(task, atol=1e-12):
    fast, slow = T.orbit_tile(task), T.orbit_tile(task, compiled=False)
    for k, x in slow.items():
        if k == "stats":
            continue
        y = fast[k]
        if x.dtype.kind == "f":
            assert np.array_equal(np.isnan(x), np.isnan(y)), k
            np.testing.assert_allclose(
                y[~np.isnan(y)], x[~np.isnan(x)], rtol=0, atol=atol, err_msg=k
            )
        else:
            np.testing.assert_array_equal(y, x, err_msg=k)
    assert fast["stats"]["solves"] == slow["stats"]["solves"]
    return fast["stats"]


@pytest.mark.parametrize(
    "gamma, betas, omegas",
    [
        (0.1, np.linspace(0.6, 2.2, 6), np.linspace(2.0, 12.0, 5)),  # Fig. 3(a)'s window
        (1.0, np.linspace(9.0, 11.0, 4), np.linspace(9.0, 11.0, 4)),  # Fig. 2(b)
    ],
)
def test_walk_gives_the_python_loops_numbers(gamma, betas, omegas):
    st = _tiles_agree((gamma, betas, omegas, SETTINGS))
    assert st["walked"] >= st["points"] - 4  # the walk took all but the cold starts


def test_walk_hands_back_multiple_shooting_points():
    # small omega: the backward orbit needs multiple shooting (and its neighbours start
    # from its nodes), the forward one not everywhere
    st = _tiles_agree((0.06, np.linspace(9.0, 10.0, 3), np.linspace(0.3, 0.4, 3), SETTINGS))
    assert 0 < st["walked"] < st["points"]


def _cases():
    """(jac, logdet, center) of single-shooting results: real multipliers of both signs,
    a complex pair, a saddle, strongly stable ones (whose multipliers underflow), one
    singular J = M + I."""
    rng = np.random.default_rng(3)
    out = []
    for _ in range(40):
        m = rng.normal(size=(2, 2)) * 10.0 ** rng.uniform(-3, 3)
        d = np.linalg.det(m)
        if d > 0:
            out.append((m, math.log(d) / 2 if rng.random() < 0.5 else math.log(d)))
    out += [
        (np.array([[1e-200, 0.0], [0.0, 1e-201]]), -401 * math.log(10.0)),
        (np.array([[-3.0, 1.0], [0.5, -0.4]]), math.log(0.7)),
        (np.array([[0.0, 1.0], [-1.0, 0.0]]), 0.0),
        (np.array([[-1.0, 0.0], [0.0, -1.0]]), 0.0),
    ]
    return out


def test_orbit_values_match_orbit_from_shooting():
    p = Params(10.0, 1.0, 10.0)
    for k, (jac, logdet) in enumerate(_cases()):
        for branch, c in orbits.CENTERS.items():
            node = np.array([c + 0.3, -0.2])
            end = np.array([2 * c - node[0] + 1e-11 * (k % 3), -node[1] - 2e-11])
            seg = shooting.Segments(
                end[None],
                jac[None],
                None,
                0.1,
                math.nan,
                math.nan,
                logdet,
                0,
                shooting.SINGLE,
                np.array([logdet]),
            )
            floor = shooting.noise_floor(seg, node[None], 1e-11, 1e-13)
            res = shooting.ShootingResult(
                node[None], shooting.SINGLE, seg, 1e-11, 3, True, "converged", 0, floor
            )
            o = orbits.orbit_from_shooting(p, branch, "symmetric", res)
            log1, log2, code, index, sign = walk.orbit_values(node, end, jac, logdet, c, floor)
            if not o.converged:
                assert code == 2
                continue
            np.testing.assert_allclose([log1, log2], o.log_multipliers, rtol=1e-13, atol=0)
            assert code == {"stable": 1, "marginal": 0, "unstable": -1}[o.stability]
            assert (sign, index) == T.floquet_signs(o)

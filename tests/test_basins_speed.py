"""Basins of attraction (Fig. 2(c)), speed optima (Fig. 5) and the reproduction check."""

import json
import math

import numpy as np
import pytest

from swimcore import Params, find_orbit, flow_map
from swimcore.bifurcations.branches import continue_branch
from swimcore.bifurcations.speed import optimum
from swimcore.maps.basins import NOT_CONVERGED, basins
from swimcore.paper.reproduce import FIGURES, check

FIG2B = Params(10.0, 1.0, 10.0)


def test_basin_labels_match_long_simulations():
    b = basins(FIG2B, 12, progress=False)
    fr = b.fractions()
    assert sum(fr.values()) == pytest.approx(1.0)
    assert fr["forward"] > 0.3 and fr["backward"] > 0.2 and fr["not_converged"] == 0
    rng = np.random.default_rng(5)
    for _ in range(10):
        i, j = rng.integers(0, 12, size=2)
        z = np.array([b.theta[j], b.phi[i]])
        for _ in range(60):  # 60 periods at tight tolerance
            z = flow_map(FIG2B, z, FIG2B.period, rtol=1e-10, atol=1e-12).z
        label = b.labels[i, j]
        assert label != NOT_CONVERGED
        target = b.attractors[label]
        d = math.remainder(z[0] - target[0], 2 * math.pi)
        assert abs(d) < 1e-6 and abs(z[1] - target[1]) < 1e-6


def test_basins_reject_bad_grid():
    with pytest.raises(ValueError, match="grid"):
        basins(FIG2B, 1, progress=False)


def test_speed_optimum_is_a_maximum():
    br = continue_branch(Params(1.0, 0.06, 0.7), "omega", 10.0, "forward", step_max=0.5)
    o = optimum(br, "V")
    assert o["interior"] and o["converged"] and o["stable"]
    V = lambda w: find_orbit(Params(1.0, 0.06, w), "forward").V  # noqa: E731
    h = 1e-3
    assert V(o["value"]) >= V(o["value"] - h) and V(o["value"]) >= V(o["value"] + h)
    # the optimiser's value agrees with the branch's own sampling
    assert abs(o["V"] - br.V.max()) < 1e-3 * abs(o["V"])


def test_reproduction_check_finds_missing_files_and_changed_verdicts(tmp_path):
    (tmp_path / "verdicts.json").write_text(json.dumps({"a": "supported", "b": "supported"}))
    expected = tmp_path / "expected.json"
    expected.write_text(json.dumps({"a": "supported", "b": "not supported"}))
    problems = check(tmp_path, expected)
    assert any("claim b" in p for p in problems)
    assert sum("missing" in p for p in problems) == 2 * len(FIGURES) + 1


@pytest.mark.parametrize(
    "params,why",
    [
        (Params(10.0, 1.0, 1e-3), "not converged"),  # the backward orbit is not found
        (Params(1.0, 0.06, 12.4251439845), "marginal"),  # the backward orbit at its pitchfork
    ],
)
@pytest.mark.slow
def test_basins_without_a_known_attractor_fail(params, why):
    """An attractor that cannot be computed is a failure, never an empty answer: at
    beta 10, gamma 1, omega 1e-3 basins returned no attractors and 'other: 100 %'."""
    with pytest.raises(RuntimeError, match=why):
        basins(params, grid=4, progress=False)


def test_basins_command_exits_1_without_its_attractors():
    import subprocess
    import sys

    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "basins",
            "--beta",
            "1",
            "--gamma",
            "0.06",
            "--omega",
            "12.4251439840",
            "--grid",
            "8",
            "--json",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 1 and r.stdout == "" and len(r.stderr.splitlines()) == 1
    assert "is an attractor is not known" in r.stderr and "marginal" in r.stderr

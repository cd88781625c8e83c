"""The project's speed figures as a pytest-benchmark suite: timed, stored and compared.

    python -m pytest benchmarks/test_speed.py                       # a table, per group
    python -m pytest benchmarks/test_speed.py --benchmark-autosave  # store it (.benchmarks/)
    python -m pytest benchmarks/test_speed.py --benchmark-compare   # against the last stored
    pytest-benchmark compare --group-by=group --columns=median      # stored runs side by side

Each group holds swimcore and its peer measured in the same run (the scipy formulation of
the same model, swimcore.dynamics.reference, or the paper's model beside another model),
so the ratio in the table's parentheses is a ratio measured on one machine at one time;
a comparison against a stored run shows what a commit changed (on the same machine).
Medians are the figures to quote (the machines are shared and noisy).
"""

import numpy as np
import pytest

import swimcore
from swimcore.dynamics import reference as ref
from swimcore.maps.atlas import atlas
from swimcore.maps.basins import basins

FIG2 = {"Fig. 2(a)": swimcore.Params(1.1, 1.0, 2.5), "Fig. 2(b)": swimcore.Params(10.0, 1.0, 10.0)}
THREE_LINK = swimcore.Model("models/three_link.toml")
TAIL = swimcore.Model(lengths=[1.0, 1.5])  # derived into the model cache on first use


@pytest.fixture(scope="module", params=sorted(FIG2))
def case(request):
    """(label, params, the backward orbit, a guess 0.05 off it)."""
    p = FIG2[request.param]
    orbit = swimcore.find_orbit(p, "backward")
    return request.param, p, orbit, orbit.z0 + 0.05


@pytest.mark.parametrize("who", ["swimcore", "scipy"])
def test_orbit_from_a_guess(benchmark, case, who):
    """One periodic orbit from the same guess to |F(z) - z| < 1e-10: swimcore's Newton
    with the variational monodromy against fsolve on scipy's DOP853 map."""
    label, p, orbit, guess = case
    benchmark.group = f"orbit {label}"
    if who == "swimcore":
        z = benchmark(lambda: swimcore.find_orbit(p, "backward", guess=guess)).z0
    else:
        z = benchmark.pedantic(lambda: ref.find_orbit(guess, *p.as_tuple(), xtol=1e-13), rounds=3)[
            0
        ]
    assert np.allclose(z, orbit.z0, atol=1e-8)


@pytest.mark.parametrize("label", ["paper", "tail 1.5", "three links"])
def test_stroboscopic_map(benchmark, label):
    """F(z0) with its monodromy and parameter sensitivities over one period."""
    model = {"paper": None, "tail 1.5": TAIL, "three links": THREE_LINK}[label]
    p = FIG2["Fig. 2(b)"]
    z0 = np.zeros(2 if model is None else model.n_links) + 0.1
    benchmark.group = "stroboscopic map, Fig. 2(b)"
    z = benchmark(lambda: swimcore.stroboscopic_map(p, z0, model=model))[0]
    assert np.all(np.isfinite(z))


@pytest.mark.parametrize("label", ["paper", "tail 1.5", "three links"])
def test_warm_orbit_of_a_model(benchmark, label):
    """A warm find_orbit (no guess) of the backward orbit at Fig. 2(b)'s parameters."""
    model = {"paper": None, "tail 1.5": TAIL, "three links": THREE_LINK}[label]
    benchmark.group = "find_orbit, Fig. 2(b), no guess"
    orbit = benchmark(lambda: swimcore.find_orbit(FIG2["Fig. 2(b)"], "backward", model=model))
    assert orbit.converged


def test_atlas(benchmark):
    """A 16 x 16 stability atlas of the paper's model (both branches, one gamma)."""
    benchmark.group = "maps"
    ds = benchmark.pedantic(
        lambda: atlas(0.1, beta=(0.5, 10), omega=(0.5, 20), grid=(16, 16), progress=False),
        rounds=3,
        warmup_rounds=1,
    )
    assert bool(ds["backward_converged"].any())


def test_basins(benchmark):
    """A 48 x 48 basin map at Fig. 2(b)."""
    benchmark.group = "maps"
    result = benchmark.pedantic(
        lambda: basins(FIG2["Fig. 2(b)"], 48, progress=False), rounds=3, warmup_rounds=1
    )
    assert result.labels.shape == (48, 48)

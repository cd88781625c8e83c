"""The harmonic balance of models of the family (approximations/hbchain.py)
against N-link shooting (nlink.find_orbit): at small beta the balance's z0 and V converge
to the shooting orbit's spectrally in the number of harmonics; at N = 2 the N-dimensional
balance (on the model package's flow) is hbnum's Eq. 4 balance (on generated/)."""

import numpy as np
import pytest

from swimcore.approximations.hbchain import ChainHarmonicSolution, chain_harmonic_balance
from swimcore.approximations.hbnum import HarmonicSolution, harmonic_balance_orbit
from swimcore.dynamics import nlink
from swimcore.model import Model
from swimcore.model.params import Params
from tests.test_nlink import ASYMMETRIC, THREE_LINK, _angles_close

#: a model with the symmetry and one without (as tests/test_chain_maps.py's)
MODELS = {
    "three_link": (THREE_LINK, "backward"),
    "tilted": (ASYMMETRIC, "forward"),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", MODELS)
def test_balance_converges_to_shooting_at_small_beta(name):
    spec, branch = MODELS[name]
    model = Model(**spec) if isinstance(spec, dict) else Model(spec)
    p = Params(0.5, 1.0, 10.0)
    shot = nlink.find_orbit(p, branch, model=model)
    assert shot.converged
    errors = []
    for h in (2, 4, 8):
        s = chain_harmonic_balance(p, h, branch, model)
        assert s.converged and s.coefficients.shape == (model.n_links, 2 * h + 1)
        errors.append(np.max(np.abs(_angles_close(s.z0, shot.z0, np.inf)[1])))
    assert errors[0] > 10 * errors[1] > 100 * errors[2], errors
    assert errors[2] < 1e-9
    assert pytest.approx(shot.V, abs=1e-12) == s.V


def test_two_link_balance_is_the_papers_eq4():
    p = Params(2.0, 1.0, 10.0)
    chain = chain_harmonic_balance(p, 6, "backward", Model())  # the model's own flow
    paper = harmonic_balance_orbit(p, 6, "backward", model="eq4")  # generated/
    assert chain.converged and paper.converged
    assert np.allclose(chain.coefficients, paper.coefficients, rtol=0, atol=1e-10)


def test_model_argument_dispatches():
    p = Params(0.5, 1.0, 10.0)
    s = harmonic_balance_orbit(p, 3, "backward", model=THREE_LINK)
    assert isinstance(s, ChainHarmonicSolution) and s.to_dict()["n_links"] == 3
    a, b = (harmonic_balance_orbit(p, 3, "backward", model=m) for m in ("eq4", Model()))
    assert type(b) is HarmonicSolution and np.array_equal(a.coefficients, b.coefficients)
    with pytest.raises(ValueError, match=r"^model"):
        harmonic_balance_orbit(p, 3, model=42)


def test_cli_hb_with_a_model():
    import json

    from tests.test_nlink import _cli

    r = _cli(
        "hb",
        "--model",
        THREE_LINK,
        "--beta",
        "0.5",
        "--gamma",
        "1",
        "--omega",
        "10",
        "--harmonics",
        "8",
        "--json",
    )
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["n_links"] == 3 and d["converged"] and d["max_z0_difference"] < 1e-9
    r = _cli("hb", "--beta", "0.5", "--gamma", "1", "--omega", "10", "--harmonics", "0")
    lines = r.stderr.strip().splitlines()
    assert r.returncode == 2 and len(lines) == 1 and "--harmonics" in lines[0], r.stderr

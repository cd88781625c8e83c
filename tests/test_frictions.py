"""A newcomer's frictions: ``orbit --guess`` of a model of N links, ``optimize --along``
one of the model's own parameters."""

import contextlib
import io
import json
from pathlib import Path

import numpy as np
import pytest

from swimcore import Params, find_orbit
from swimcore.cli import main
from swimcore.model import Model

ROOT = Path(__file__).resolve().parents[1]
THREE_LINK = str(ROOT / "models" / "three_link.toml")


def cli(*argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


ORBIT = ["orbit", "--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "backward"]


@pytest.mark.parametrize("shift", [0.0, 0.05])
def test_orbit_guess_of_three_values_for_three_links(shift):
    """--guess took (theta, phi) only: a model of three links was refused."""
    want = find_orbit(Params(10, 1, 10), "backward", model=THREE_LINK)
    guess = want.z0 + shift
    code, out, err = cli(
        *ORBIT, "--model", THREE_LINK, "--guess", *map(repr, guess.tolist()), "--json"
    )
    assert code == 0, err
    d = json.loads(out)
    assert d["n_links"] == 3 and d["converged"]
    assert np.allclose(d["z0"], want.z0, atol=1e-8)
    code, out, err = cli(*ORBIT, "--model", THREE_LINK, "--guess", "3", "0", "0", "0")
    assert code == 2 and "--guess takes the 3 values (theta, phi_1, phi_2)" in err


def test_orbit_guess_of_two_values_for_the_papers_model():
    want = find_orbit(Params(10, 1, 10), "backward")
    code, out, _ = cli(*ORBIT, "--guess", *map(repr, (want.z0 + 0.01).tolist()), "--json")
    assert code == 0 and np.allclose(json.loads(out)["z0"], want.z0, atol=1e-9)


@pytest.mark.slow
def test_optimize_along_a_model_parameter_against_a_scan():
    """--along took beta, gamma, omega only.  Each optimum over omega at tail length L is
    checked against a scan of orbits of the model at L (the scan's best never beats it;
    the optimum lies within the scan's spacing of the scan's best)."""
    lengths = (0.9, 1.1)
    code, out, err = cli(
        *("optimize", "--objective", "speed", "--over", "omega", "--bounds", "0.7", "20"),
        *("--beta", "1", "--gamma", "0.1", "--branch", "backward", "--grid", "4"),
        *("--starts", "1", "--along", "lengths[1]", *map(str, lengths), "--points", "2"),
        "--json",
    )
    assert code == 0, err
    d = json.loads(out)
    assert d["along"] == "lengths[1]" and d["values"] == list(lengths)
    for L, opt in zip(lengths, d["optima"]):
        model = Model().with_values({"lengths[1]": L})
        omegas = np.linspace(1.5, 4.5, 13)
        speeds = [abs(find_orbit(Params(1, 0.1, w), "backward", model=model).V) for w in omegas]
        best = int(np.argmax(speeds))
        assert 0 < best < len(omegas) - 1  # the optimum is inside the scan
        assert opt["value"] >= max(speeds) - 1e-9
        assert abs(opt["params"]["omega"] - omegas[best]) <= omegas[1] - omegas[0]


def test_optimize_along_a_model_parameter_refuses_a_value_outside_its_domain():
    code, out, err = cli(
        *("optimize", "--objective", "speed", "--over", "omega", "--bounds", "0.7", "20"),
        *("--beta", "1", "--gamma", "0.1", "--branch", "backward"),
        *("--along", "lengths[1]", "-1", "1", "--points", "2"),
    )
    assert code == 2 and out == "" and "lengths[1]" in err, (code, out, err)
    code, _, err = cli(
        *("optimize", "--objective", "speed", "--over", "omega", "--bounds", "0.7", "20"),
        *("--beta", "1", "--gamma", "0.1", "--branch", "backward"),
        *("--along", "lengths[7]", "1", "2"),
    )
    assert code == 2 and "--along: unknown parameter 'lengths[7]'" in err

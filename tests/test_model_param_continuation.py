"""Continuation in a model's own parameter (the tail's length, a stiffness
ratio; swimcore/bifurcations/chain.py's ChainProblem), each against a second method: the
branch's points against cold find_orbit on the model at that value (Model.with_values),
dG/dlam (the flow's model sensitivities) against central differences of the residual, a
pitchfork in the tail's length against brentq on find_orbit's leading multiplier, and the
command line's one-line errors."""

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from swimcore.bifurcations import chain
from swimcore.bifurcations.branches import Branch, continue_branch, transition_numeric
from swimcore.cli import main
from swimcore.dynamics import nlink, nshooting
from swimcore.model import Model
from swimcore.model.params import Params

ROOT = Path(__file__).resolve().parents[1]
THREE_LINK = str(ROOT / "models" / "three_link.toml")
#: the backward orbit of the two-link swimmer whose tail is varied
FIELD = Params(1.0, 0.1, 3.0)


def test_branch_in_tail_length_agrees_with_cold_orbits(tmp_path):
    """Each point of the branch in lengths[1] (1 -> 2) is the orbit find_orbit finds, from
    the static equilibrium, on the model with that tail (z0, V, log multipliers)."""
    b = continue_branch(FIELD, "lengths[1]", 2.0, "backward", model=Model())
    assert b.stop_reason == "end of the parameter range reached" and b.values[-1] == 2.0
    assert b.vary == "lengths[1]" and b.fixed == FIELD.as_dict()
    assert b.model["model_hash"] == Model().content_hash and b.params(3) == FIELD
    worst = np.zeros(3)
    for i, tail in enumerate(b.values):
        o = nlink.find_orbit(FIELD, "backward", model=Model().with_values({"lengths[1]": tail}))
        assert o.converged
        worst = np.maximum(
            worst,
            [
                np.max(np.abs(b.z0[i] - o.z0)),
                abs(b.V[i] - o.V),
                np.max(np.abs(b.log_multipliers[i] - o.log_multipliers)),
            ],
        )
    assert np.all(worst < 1e-8), worst
    b.save(tmp_path / "b.json")
    back = Branch.load(tmp_path / "b.json")
    assert back.vary == "lengths[1]" and np.array_equal(back.values, b.values)


@pytest.mark.parametrize(
    "name,vary,lam,kind",
    [
        ("paper", "lengths[1]", 1.3, "symmetric"),
        ("paper", "drag_ratio", 1.7, "symmetric"),
        ("paper", "magnetization[1]", 0.2, "symmetric"),
        ("three", "stiffness[1]", 2.0, "periodic"),
    ],
)
def test_residual_derivative_in_model_parameter_against_central_difference(name, vary, lam, kind):
    """dG/dlam of ChainProblem (dF_k/dq integrated by the flow) against (G(lam + h) -
    G(lam - h)) / 2h at fixed nodes, on two segments (the second's from t_1 > 0)."""
    model = Model() if name == "paper" else Model(THREE_LINK)
    p = Params(2.0, 0.5, 4.0)
    integ = chain._integ(1e-12, 1e-14)
    mesh = nshooting.Mesh((0.0, 0.4, 1.0))
    problem = chain.ChainProblem(model, p, vary, kind, "backward", 3.0, integ, mesh)
    rng = np.random.default_rng(1)
    u = rng.normal(size=2 * model.n_links) * 0.3 + np.tile(
        np.r_[3.0, np.zeros(model.n_links - 1)], 2
    )
    _, _, dlam, _ = problem.residual(u, lam)
    h = 1e-5
    fd = (problem.residual(u, lam + h)[0] - problem.residual(u, lam - h)[0]) / (2 * h)
    assert np.max(np.abs(dlam)) > 1e-3
    assert np.max(np.abs(dlam - fd)) < 1e-7 * max(1.0, np.max(np.abs(fd)))


def test_pitchfork_in_tail_length_agrees_with_bracketed_multiplier():
    """transition_numeric in lengths[1] against brentq on the leading log multiplier of the
    orbits find_orbit gives on the model at fixed tails (no continuation)."""
    r = transition_numeric(FIELD, "lengths[1]", 0.9, "backward", window=0.1, model=Model())
    assert r["type"] == "pitchfork" and r["crossing"]["multiplier"] == "+1"
    assert r["branch"].vary == "lengths[1]"

    def lead(tail):
        o = nlink.find_orbit(FIELD, "backward", model=Model().with_values({"lengths[1]": tail}))
        assert o.converged
        return o.log_multipliers[0]

    direct = brentq(lead, 0.85, 0.95, xtol=1e-12)
    assert abs(r["value"] - direct) < 1e-7, (r["value"], direct)
    sp = r["special_point"]
    assert sp["stable_side"] == "above"  # the longer tail keeps it stable


def test_three_link_pitchfork_in_stiffness_ratio_agrees_with_bracketed_multiplier():
    """The three-link backward orbit at beta = 5.3, gamma = 1, omega = 10 is stable for a
    softer second joint: its pitchfork in stiffness[1] against brentq as above."""
    three = Model(THREE_LINK)
    field = Params(5.3, 1.0, 10.0)
    r = transition_numeric(field, "stiffness[1]", 0.97, "backward", window=0.05, model=three)
    assert r["type"] == "pitchfork" and r["branch"].model["n_links"] == 3

    def lead(k2):
        o = nlink.find_orbit(field, "backward", model=three.with_values({"stiffness[1]": k2}))
        assert o.converged
        return o.log_multipliers[0]

    direct = brentq(lead, 0.93, 1.0, xtol=1e-12)
    assert abs(r["value"] - direct) < 1e-7, (r["value"], direct)
    assert r["special_point"]["stable_side"] == "below"


def test_cli_continue_in_model_parameter(capsys):
    """`continue --vary 'lengths[1]'` in process: the branch (its pitchfork that of the
    API), and one-line errors (exit 2) naming --vary, --from and --to."""

    def cli(*args):
        rc = main(list(args))
        out, err = capsys.readouterr()
        return rc, out, err

    fixed = ["--beta", "1", "--gamma", "0.1", "--omega", "3", "--branch", "backward"]
    rc, out, err = cli(
        "continue", "--vary", "lengths[1]", "--from", "1", "--to", "0.85", *fixed, "--json"
    )
    assert rc == 0, err
    d = json.loads(out)
    api = continue_branch(FIELD, "lengths[1]", 0.85, "backward", model=Model())
    assert d["vary"] == "lengths[1]" and d["points"][0]["lengths[1]"] == 1.0
    (sp,), (ref,) = d["special_points"], api.special_points
    assert sp["type"] == "pitchfork" and abs(sp["value"] - ref["value"]) < 1e-12
    for args, flag in (
        (("--vary", "lengths[2]", "--from", "1", "--to", "2"), "--vary"),
        (("--vary", "lengths[0]", "--from", "1", "--to", "2"), "--vary"),
        (("--vary", "stiffness[1]", "--from", "1", "--to", "2"), "--vary"),
        (("--vary", "lengths[1]", "--from", "-1", "--to", "2"), "--from"),
        (("--vary", "lengths[1]", "--from", "1", "--to", "0"), "--to"),
        (("--vary", "drag_ratio", "--from", "2", "--to", "-1"), "--to"),
        (("--model", THREE_LINK, "--vary", "stiffness[2]", "--from", "1", "--to", "2"), "--vary"),
    ):
        rc, out, err = cli("continue", *args, *fixed)
        assert rc == 2 and err.count("\n") == 1 and flag in err, err

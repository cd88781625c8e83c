"""The command line at N-link pitchforks and in model parameters: `continue
--switch` for a model of the family (in beta and in a stiffness ratio), `transition` and
`curve` with a model parameter as --vary / --over, each against a second method (cold
full-period shooting from the switched points; one-parameter transitions located by
transition_numeric at the curve's ends), and their one-line errors naming the flag."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from swimcore.bifurcations.branches import transition_numeric
from swimcore.cli import main
from swimcore.dynamics import nshooting
from swimcore.model import Model
from swimcore.model.params import Params

THREE_LINK = str(Path(__file__).resolve().parents[1] / "models" / "three_link.toml")
FIELD = ["--beta", "5.3", "--gamma", "1", "--omega", "10"]


@pytest.fixture(scope="module")
def three():
    return Model(THREE_LINK)


@pytest.fixture
def cli(capsys):
    def run(*args):
        rc = main(list(args))
        out, err = capsys.readouterr()
        return rc, out, err

    return run


def _check_switched(d, model_at, params_at, vary):
    """The asymmetric branches of `continue --switch --json` start at the pitchfork
    (marginal), and a middle point of each is a full-period orbit of cold shooting from
    near it, off the symmetric orbit's theta mean pi, as its mirror's is on the other
    side; the pitchfork has the normal form's criticality, which the side agrees with."""
    (sp,) = d["special_points"]
    assert sp["type"] == "pitchfork"
    assert sp["criticality"] == sp["normal_form_criticality"] == "subcritical"
    assert sp["criticality_coefficient_error"] < 0.01 * abs(sp["criticality_coefficient"])
    means = []
    for br in d["asymmetric_branches"]:
        assert br["model"]["n_links"] == 3 and br["kind"] == "periodic"
        pts = br["points"]
        assert pts[0][vary] == sp["value"] and pts[0]["stability"] == "marginal"
        pt = pts[len(pts) // 2]
        o = nshooting.find_orbit(
            params_at(pt[vary]),
            "backward",
            guess=np.array(pt["z0"]) + 1e-3,
            method="periodic",
            model=model_at(pt[vary]),
        )
        assert o.converged and np.allclose(o.z0, pt["z0"], atol=1e-8)
        assert abs(o.theta_mean - pt["theta_mean"]) < 1e-8
        means.append(pts[1]["theta_mean"] - math.pi)
    assert means[0] * means[1] < 0 and abs(means[0] + means[1]) < 1e-7


def test_continue_switch_in_beta_for_three_links(cli, three):
    rc, out, err = cli(
        "continue",
        "--model",
        THREE_LINK,
        "--vary",
        "beta",
        "--gamma",
        "1",
        "--omega",
        "10",
        "--from",
        "5.2",
        "--to",
        "5.4",
        "--branch",
        "backward",
        "--switch",
        "--json",
    )
    assert rc == 0, err
    d = json.loads(out)
    assert abs(d["special_points"][0]["value"] - 5.3127285806) < 1e-8
    _check_switched(d, lambda v: three, lambda v: Params(v, 1.0, 10.0), "beta")


@pytest.mark.slow
def test_continue_switch_in_stiffness_ratio_for_three_links(cli, three):
    rc, out, err = cli(
        "continue",
        "--model",
        THREE_LINK,
        "--vary",
        "stiffness[1]",
        *FIELD,
        "--from",
        "1",
        "--to",
        "0.9",
        "--branch",
        "backward",
        "--switch",
        "--json",
    )
    assert rc == 0, err
    d = json.loads(out)
    _check_switched(
        d,
        lambda v: three.with_values({"stiffness[1]": v}),
        lambda v: Params(5.3, 1.0, 10.0),
        "stiffness[1]",
    )


@pytest.mark.parametrize(
    "model,vary,near,fixed",
    [
        (THREE_LINK, "stiffness[1]", 0.97, FIELD),
        (None, "lengths[1]", 0.9, ["--beta", "1", "--gamma", "0.1", "--omega", "3"]),
    ],
)
@pytest.mark.slow
def test_transition_in_model_parameter(cli, model, vary, near, fixed):
    """`transition --vary <model parameter>` is transition_numeric's (brentq-checked in
    test_model_param_continuation), with the criticality of its pitchfork."""
    rc, out, err = cli(
        "transition",
        *(["--model", model] if model else []),
        "--vary",
        vary,
        *fixed,
        "--near",
        str(near),
        "--method",
        "numeric",
        "--json",
    )
    assert rc == 0, err
    d = json.loads(out)
    p = Params(*(float(v) for v in fixed[1::2]))
    api = transition_numeric(p, vary, near, "backward", model=model or Model())
    assert d["converged"] and d["type"] == "pitchfork" and d["vary"] == vary
    assert abs(d["value"] - api["value"]) < 1e-9
    assert d["normal_form_criticality"] in ("subcritical", "supercritical")


@pytest.mark.slow
def test_curve_over_model_parameter_agrees_with_one_parameter_transitions(cli, three):
    """The three-link pitchfork curve in (stiffness[1], beta) ends at stiffness[1] = 1.05
    where transition_numeric in beta on the model with that stiffness finds it."""
    rc, out, err = cli(
        "curve",
        "--model",
        THREE_LINK,
        "--vary",
        "beta",
        "--over",
        "stiffness[1]",
        "--gamma",
        "1",
        "--omega",
        "10",
        "--from",
        "1",
        "--to",
        "1.05",
        "--near",
        "5.3",
        "--json",
    )
    assert rc == 0, err
    d = json.loads(out)
    assert d["stop_reason"] == "end of the parameter range reached"
    end = d["points"][-1]
    assert end["stiffness[1]"] == 1.05 and len(end["z0"]) == 3
    r = transition_numeric(
        Params(end["beta"], 1.0, 10.0),
        "beta",
        end["beta"],
        "backward",
        window=0.02,
        model=three.with_values({"stiffness[1]": 1.05}),
    )
    assert r["type"] == "pitchfork" and abs(r["value"] - end["beta"]) < 1e-7


@pytest.mark.slow
def test_curve_of_model_parameter_agrees_with_one_parameter_transitions(cli):
    """The paper model's pitchfork curve in (beta, lengths[1]) at beta = 1.05 against
    transition_numeric in lengths[1] there."""
    rc, out, err = cli(
        "curve",
        "--vary",
        "lengths[1]",
        "--over",
        "beta",
        "--gamma",
        "0.1",
        "--omega",
        "3",
        "--from",
        "1",
        "--to",
        "1.05",
        "--near",
        "0.9",
        "--json",
    )
    assert rc == 0, err
    end = json.loads(out)["points"][-1]
    assert end["beta"] == 1.05
    r = transition_numeric(
        Params(1.05, 0.1, 3.0),
        "lengths[1]",
        end["lengths[1]"],
        "backward",
        window=0.02,
        model=Model(),
    )
    assert r["type"] == "pitchfork" and abs(r["value"] - end["lengths[1]"]) < 1e-7


@pytest.mark.parametrize(
    "args,flag",
    [
        (
            (
                "transition",
                "--model",
                THREE_LINK,
                "--vary",
                "stiffness[2]",
                *FIELD,
                "--near",
                "1",
                "--method",
                "numeric",
            ),
            "--vary",
        ),
        (
            ("transition", "--vary", "lengths[1]", *FIELD, "--near", "-1", "--method", "numeric"),
            "--near",
        ),
        (
            ("transition", "--vary", "lengths[1]", *FIELD, "--near", "0.9", "--method", "hb"),
            "--method",
        ),
        (
            (
                "transition",
                "--vary",
                "lengths[1]",
                "--beta",
                "1",
                "--gamma",
                "0.1",
                "--near",
                "0.9",
                "--method",
                "numeric",
            ),
            "--omega",
        ),
        (
            (
                "curve",
                "--vary",
                "lengths[9]",
                "--over",
                "beta",
                "--gamma",
                "1",
                "--omega",
                "3",
                "--from",
                "1",
                "--to",
                "2",
                "--near",
                "1",
            ),
            "--vary",
        ),
        (
            (
                "curve",
                "--model",
                THREE_LINK,
                "--vary",
                "beta",
                "--over",
                "stiffnes[1]",
                "--gamma",
                "1",
                "--omega",
                "10",
                "--from",
                "1",
                "--to",
                "1.05",
                "--near",
                "5.3",
            ),
            "--over",
        ),
        (
            (
                "curve",
                "--model",
                THREE_LINK,
                "--vary",
                "beta",
                "--over",
                "stiffness[1]",
                "--gamma",
                "1",
                "--omega",
                "10",
                "--from",
                "0",
                "--to",
                "1.05",
                "--near",
                "5.3",
            ),
            "--from",
        ),
        (
            (
                "curve",
                "--model",
                THREE_LINK,
                "--vary",
                "beta",
                "--over",
                "stiffness[1]",
                "--gamma",
                "1",
                "--omega",
                "10",
                "--from",
                "1",
                "--to",
                "-1",
                "--near",
                "5.3",
            ),
            "--to",
        ),
        (
            (
                "curve",
                "--vary",
                "lengths[1]",
                "--over",
                "beta",
                "--gamma",
                "1",
                "--omega",
                "3",
                "--from",
                "1",
                "--to",
                "2",
                "--near",
                "-2",
            ),
            "--near",
        ),
        (
            (
                "curve",
                "--vary",
                "drag_ratio",
                "--over",
                "drag_ratio",
                *FIELD,
                "--from",
                "1",
                "--to",
                "2",
                "--near",
                "2",
            ),
            "--over",
        ),
    ],
)
def test_model_parameter_errors_are_one_line_naming_the_flag(cli, args, flag):
    rc, out, err = cli(*args)
    assert rc == 2 and err.count("\n") == 1 and flag in err and not out, err

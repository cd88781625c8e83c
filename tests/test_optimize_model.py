"""optimize over a model's own parameters: exact gradients (the implicit
function theorem, nlink.orbit_derivatives) against central differences at random points,
the tail-length design optimisation of docs/models.md against a grid of orbits, the CLI
and its one-line errors."""

import json

import numpy as np
import pytest

import swimcore
from swimcore.bifurcations import optimize as O
from swimcore.cli import main
from swimcore.model import Model

#: the design optimisation of docs/models.md: the two-link swimmer's tail length and omega
DESIGN = {
    "over": ["lengths[1]", "omega"],
    "bounds": [(0.5, 3.0), (0.7, 20.0)],
    "fixed": {"beta": 1.0, "gamma": 0.1},
    "branch": "backward",
}


@pytest.mark.parametrize("objective", ["speed", "displacement"])
def test_gradients_over_model_parameters_match_central_differences(objective):
    """At random points of (lengths[1], magnetization[1], drag_ratio, gamma, omega), both
    branches, the exact gradient in the unit box agrees with central differences of the
    objective of orbits found at x +- h (each continued from the orbit at x) to 1e-6 of
    its largest entry."""
    over = ["lengths[1]", "magnetization[1]", "drag_ratio", "gamma", "omega"]
    lo, hi = np.array([0.5, -0.5, 1.2, 0.02, 1.0]), np.array([3.0, 0.5, 3.0, 1.0, 10.0])
    rng = np.random.default_rng(19 + (objective == "speed"))
    for k in range(4):
        branch = ("forward", "backward")[k % 2]
        prob = O._ChainProblem(
            Model(),
            objective,
            over,
            lo,
            hi,
            {"beta": 1.5},
            branch,
            False,
            O.MARGIN,
            {"tol": None, "rtol": 1e-12, "atol": 1e-14},
        )
        x = rng.uniform(0.1, 0.9, len(over))
        _, g = prob.value(prob.point(x), gradient=True)
        h = 1e-5
        fd = np.array(
            [
                (prob.value(prob.point(x + h * e)) - prob.value(prob.point(x - h * e))) / (2 * h)
                for e in np.eye(len(over))
            ]
        )
        assert np.max(np.abs(g - fd)) < 1e-6 * np.max(np.abs(fd)), (x, branch, g, fd)


def _grid_best(stable, n=12):
    """The largest |V| on an n x n grid of the design box (stable orbits only where
    ``stable``), each orbit found by find_orbit continued along the grid's rows."""
    best = 0.0
    for length in np.linspace(0.5, 3.0, n):
        model, guess = Model().with_values({"lengths[1]": float(length)}), None
        for omega in np.geomspace(0.7, 20.0, n):
            o = swimcore.find_orbit(
                swimcore.Params(1.0, 0.1, float(omega)), "backward", guess=guess, model=model
            )
            if not o.converged:
                o = swimcore.find_orbit(
                    swimcore.Params(1.0, 0.1, float(omega)), "backward", model=model
                )
            guess = o.z0 if o.converged else None
            if o.converged and (not stable or o.log_spectral_radius <= -O.MARGIN):
                best = max(best, abs(o.V))
    return best


def test_tail_length_design_optimisation():
    """The stable optimum sits on the stability boundary (constraint active, a positive
    multiplier) and beats every stable orbit of a 12 x 12 grid; unconstrained, the optimum
    is faster, unstable, and beats every orbit of the grid."""
    stable = swimcore.optimize("speed", **DESIGN, stable=True)
    free = swimcore.optimize("speed", **DESIGN, stable=False)
    assert stable.converged and free.converged
    assert stable.active == ["stability"] and stable.stability_multiplier > 0
    assert abs(stable.orbit.log_spectral_radius + O.MARGIN) < 1e-6
    assert set(stable.params) == {"beta", "gamma", "omega", "lengths[1]"}
    assert stable.orbit.model.parametric
    assert free.value > stable.value and free.orbit.log_spectral_radius > 0
    assert stable.value >= _grid_best(stable=True)
    assert free.value >= _grid_best(stable=False)
    # on the boundary: the bifurcation located by N-link continuation in the parameter
    # along which log rho changes fastest, where the margin puts it, and the orbit there
    # has a multiplier on the unit circle (a cold find_orbit: the second method)
    b = stable.boundary
    assert b["agrees"] and b["located_type"] in ("pitchfork", "fold"), b
    at = dict(stable.params, **{b["vary"]: b["located"]})
    model = Model().with_values({"lengths[1]": at.pop("lengths[1]")})
    o = swimcore.find_orbit(swimcore.Params(**at), "backward", model=model)
    assert o.converged and abs(o.log_spectral_radius) < 1e-6


def test_cli_json_over_a_model_parameter(capsys):
    rc = main(
        [
            "optimize",
            "--objective",
            "speed",
            "--over",
            "lengths[1]",
            "--bounds",
            "0.5",
            "3",
            "--beta",
            "1",
            "--gamma",
            "0.1",
            "--omega",
            "3",
            "--branch",
            "backward",
            "--model",
            "models/paper.toml",
            "--json",
        ]
    )
    d = json.loads(capsys.readouterr().out)
    assert rc == 0 and d["orbit"]["converged"] and d["orbit"]["n_links"] == 2
    assert set(d["params"]) == {"beta", "gamma", "omega", "lengths[1]"}
    assert d["value"] == pytest.approx(abs(d["orbit"]["V"]))


@pytest.mark.parametrize(
    "argv, words",
    [
        (
            ["--over", "tail", "omega"],
            "--over: unknown parameter 'tail' (known: beta, gamma, omega, lengths[1]",
        ),
        (["--over", "lengths[0]", "omega"], "--over: unknown parameter 'lengths[0]'"),
        (["--bounds", "0", "3", "0.7", "20"], "--bounds of lengths[1] must lie above 0"),
        (["--bounds", "-1", "3", "0.7", "20"], "--bounds of lengths[1] must lie above 0"),
        (
            ["--over", "drag_ratio", "omega", "--bounds", "-1", "3", "0.7", "20"],
            "--bounds of drag_ratio must lie above 0",
        ),
        (["--objective", "efficiency"], "objective 'efficiency' needs the field's power"),
        (["--model", "nowhere.toml"], "model file nowhere.toml: no such file"),
    ],
)
def test_cli_bad_model_parameter_input_exits_2_with_one_line(capsys, argv, words):
    base = {
        "--objective": ["speed"],
        "--over": ["lengths[1]", "omega"],
        "--bounds": ["0.5", "3", "0.7", "20"],
        "--beta": ["1"],
        "--gamma": ["0.1"],
        "--branch": ["backward"],
    }
    for k in [a for a in argv if a.startswith("--")]:
        base.pop(k, None)
    rc = main(["optimize", *[x for k, v in base.items() for x in (k, *v)], *argv])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and words in err and "\n" not in err and "Traceback" not in err

"""The half-period symmetry decided from the model and from the values along a path:
ModelSpec.symmetry_angle against the reflection identity integrated by scipy; a head (or
every magnetised link) tilted by alpha is the untilted chain turned by -alpha (the
exact identity z0 -> z0 - (alpha, 0), V -> V0 cos alpha, the same multipliers) for orbits,
continuations, transitions, curves and attractors; paths that leave the symmetric set
(an ellipticity, the tilt of one of two magnetised links, a magnetisation at another
tilt) are shot on the full period, say so, and their points are orbits (scipy's residual
over the period); the branches of a model without the symmetry are the orbits continued
from their static equilibria."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from swimcore.bifurcations.branches import Branch, continue_branch, transition_numeric
from swimcore.bifurcations.optimize import optimize
from swimcore.dynamics import nlink
from swimcore.maps.attractors import attractors
from swimcore.model import Model
from swimcore.model.params import Params
from swimcore.model.spec import ModelSpec

#: the paper's model through the parametric package (so that every variation below runs
#: the same code as the untilted reference)
PAPER = Model().with_values({})
#: a model without the symmetry: the head tilted by 1 rad, the tail magnetised along itself
ASYMMETRIC = {"magnetization[1]": 0.3, "magnetization_angle[0]": 1.0}


def tilted(model, alpha, link=0):
    return model.with_values({f"magnetization_angle[{link}]": alpha})


def flow(model, params, z0, t0, t1):
    """z(t1) from z0 at t0 by scipy's DOP853 on the model's right-hand side."""
    n = model.n_links

    def f(t, z):
        return np.asarray(model.rhs(t, *z, *params.as_tuple()))[:n]

    r = solve_ivp(f, (t0, t1), np.asarray(z0, float), "DOP853", rtol=1e-12, atol=1e-13)
    assert r.success
    return r.y[:, -1]


def reflect(z, center):
    out = -np.asarray(z, float)
    out[0] += 2 * center
    return out


@pytest.mark.parametrize(
    ("keys", "angle"),
    [
        ({}, 0.0),
        ({"magnetization_angle": [0.7, 0.0]}, 0.7),
        ({"magnetization_angle": [0.0, 0.7]}, 0.0),  # the tail is not magnetised
        ({"magnetization": [1.0, 0.5], "magnetization_angle": [0.4, 0.4 + math.pi]}, 0.4),
        ({"magnetization": [1.0, 0.5], "magnetization_angle": [0.4, 0.0]}, None),
        ({"ellipticity": 0.1}, None),
    ],
)
def test_symmetry_angle_is_the_reflection_that_maps_solutions_to_solutions(keys, angle):
    """Where symmetry_angle is a, the flow from T/2 to T of S z0 (S theta = 2 theta_c -
    theta, theta_c = -a) is S of the flow from 0 to T/2 of z0 (scipy); where it is None,
    no magnetised link's -alpha_i as theta_c makes it so."""
    spec = ModelSpec(**keys)
    assert spec.symmetry_angle == (None if angle is None else pytest.approx(angle, abs=1e-15))
    assert spec.has_symmetry == (angle is not None)
    model = Model().replace(**{k: v for k, v in spec.as_dict().items() if k != "name"})
    p, z0 = Params(3.0, 1.0, 4.0), np.array([0.3, 0.9])
    first = flow(model, p, z0, 0.0, p.period / 2)
    tilts = [a for m, a in zip(spec.magnetization, spec.magnetization_angle) if m != 0.0]
    candidates = [-spec.symmetry_angle] if angle is not None else [-a for a in tilts]
    gaps = [
        np.max(np.abs(flow(model, p, reflect(z0, c), p.period / 2, p.period) - reflect(first, c)))
        for c in candidates
    ]
    assert (min(gaps) < 1e-9) == (angle is not None)


@pytest.mark.parametrize(
    ("params", "branch", "alpha"),
    [
        (Params(5.0, 1.0, 10.0), "backward", 1.0),  # the point
        (Params(10.0, 1.0, 10.0), "backward", 0.5),
        (Params(2.0, 0.5, 3.0), "forward", -0.8),
    ],
)
def test_a_tilted_head_is_the_papers_orbit_turned(params, branch, alpha):
    """The exact identity: z0 - (alpha, 0), V0 cos alpha, the same multipliers; the orbit
    symmetric, stable where the paper's is."""
    ref = nlink.find_orbit(params, branch, model=PAPER)
    o = nlink.find_orbit(params, branch, model=tilted(PAPER, alpha))
    assert o.converged and o.method == "symmetric"
    assert abs(math.remainder(o.z0[0] - (ref.z0[0] - alpha), 2 * math.pi)) < 1e-10
    assert abs(o.z0[1] - ref.z0[1]) < 1e-10
    assert abs(o.V - ref.V * math.cos(alpha)) < 1e-10
    assert np.max(np.abs(o.log_multipliers - ref.log_multipliers)) < 1e-9
    assert o.stable == ref.stable


def test_the_tilted_backward_orbit_is_where_the_static_equilibrium_settles():
    """The issue's model (head at 1 rad) at (5, 1, 10): the stable backward orbit (V =
    -0.1487, the paper's -0.27522 cos 1), which a simulation from the backward static
    equilibrium (scipy) settles onto."""
    model, p = tilted(PAPER, 1.0), Params(5.0, 1.0, 10.0)
    o = nlink.find_orbit(p, "backward", model=model)
    assert o.stable and abs(o.V - (-0.1487)) < 1e-4
    z = flow(model, p, nlink.static_equilibrium(model, p.gamma, "backward"), 0.0, 150 * p.period)
    assert abs(math.remainder(z[0] - o.z0[0], 2 * math.pi)) < 1e-6
    assert abs(z[1] - o.z0[1]) < 1e-6


def test_continuing_the_heads_tilt_turns_the_orbit():
    """continue in magnetization_angle[0] from 0 to 1 at (10, 1, 10): no bifurcation, the
    half period throughout (theta_c turning with the tilt), V = V0 cos alpha and the
    multipliers unchanged at every point."""
    p = Params(10.0, 1.0, 10.0)
    b = continue_branch(p, "magnetization_angle[0]", 1.0, "backward", model=PAPER)
    assert b.special_points == [] and b.formulation_switch is None and b.kind == "symmetric"
    assert b.values[-1] == pytest.approx(1.0)
    assert np.max(np.abs(b.V - b.V[0] * np.cos(b.values))) < 1e-10
    assert np.max(np.abs(b.log_multipliers - b.log_multipliers[0])) < 1e-9
    assert np.max(np.abs(b.theta_mean - (math.pi - b.values))) < 1e-12


def test_continuing_the_tilt_down_on_another_model():
    """The same identity on another model (a longer tail), tilting the other way, at
    other parameters: the turned orbit at each point against the untilted one."""
    model = PAPER.with_values({"lengths[1]": 1.5})
    p = Params(3.0, 0.5, 5.0)
    ref = nlink.find_orbit(p, "forward", model=model)
    b = continue_branch(p, "magnetization_angle[0]", -0.6, "forward", model=model, step_max=0.2)
    assert b.special_points == [] and b.formulation_switch is None
    assert np.max(np.abs(b.V - ref.V * np.cos(b.values))) < 1e-10
    assert np.max(np.abs(b.z0[:, 1] - ref.z0[1])) < 1e-10


def test_continuing_the_tilt_through_zero():
    """From -0.5 to 0.5 through the untilted model: the symmetry throughout (the centre
    turning), no bifurcation at 0, V = V0 cos alpha."""
    p = Params(10.0, 1.0, 10.0)
    ref = nlink.find_orbit(p, "backward", model=PAPER)
    b = continue_branch(p, "magnetization_angle[0]", 0.5, "backward", model=tilted(PAPER, -0.5))
    assert b.special_points == [] and b.kind == "symmetric" and b.values[0] == -0.5
    assert np.min(np.abs(b.values)) < 0.1
    assert np.max(np.abs(b.V - ref.V * np.cos(b.values))) < 1e-10


def assert_orbits(branch, model_at, params, count=3):
    """Points of a full-period branch are orbits: |z(T) - z0| by scipy's integration."""
    for i in np.linspace(0, len(branch) - 1, count).astype(int):
        m = model_at(branch.values[i])
        z0 = branch.z0[i]
        end = flow(m, params, z0, 0.0, params.period)
        gap = end - z0
        gap[0] = math.remainder(gap[0], 2 * math.pi)
        assert np.max(np.abs(gap)) < 1e-8


@pytest.mark.parametrize(
    ("base", "vary", "to"),
    [
        ({}, "ellipticity", 0.03),
        ({"magnetization[1]": 0.5}, "magnetization_angle[0]", 0.4),
        ({"magnetization_angle[1]": 0.7}, "magnetization[1]", 0.3),  # a magnetisation from 0
        ({}, "ellipticity", -0.03),
    ],
)
def test_a_path_that_leaves_the_symmetric_set_is_shot_on_the_full_period(base, vary, to):
    """From a symmetric start into values without the symmetry: the full period from the
    start on, the switch in its own field (not a special point), no pitchfork, the start
    the symmetric orbit and every point an orbit."""
    model = PAPER.with_values(base)
    p = Params(10.0, 1.0, 10.0)
    sym = nlink.find_orbit(p, "backward", model=model)
    assert sym.method == "symmetric"
    b = continue_branch(p, vary, to, "backward", model=model, max_points=15)
    assert b.kind == "periodic"
    assert b.formulation_switch["from"] == "symmetric" and b.formulation_switch["at"] == 0.0
    assert vary.split("[")[0] in b.formulation_switch["reason"]
    assert all(sp["type"] != "pitchfork" for sp in b.special_points)
    assert abs(b.V[0] - sym.V) < 1e-10
    assert_orbits(b, lambda v: model.with_values({vary: float(v)}), p)
    d = b.to_dict()
    assert d["formulation_switch"] == b.formulation_switch
    assert all("formulation" not in sp["type"] for sp in d["special_points"])


def test_formulation_switch_survives_a_round_trip(tmp_path):
    p = Params(10.0, 1.0, 10.0)
    b = continue_branch(p, "ellipticity", 0.01, "backward", model=PAPER, max_points=4)
    for suffix in (".json", ".npz"):
        b.save(tmp_path / f"b{suffix}")
        assert Branch.load(tmp_path / f"b{suffix}").formulation_switch == b.formulation_switch


def test_transition_of_the_tilted_head_is_the_papers_pitchfork():
    """transition in beta near 5 of the issue's model: the paper's model's pitchfork
    (4.5074; the same code untilted), the turned orbit's."""
    p = Params(5.0, 1.0, 10.0)
    ref = transition_numeric(p, "beta", 5.0, "backward", model=PAPER)
    r = transition_numeric(p, "beta", 5.0, "backward", model=tilted(PAPER, 1.0))
    assert r["type"] == ref["type"] == "pitchfork"
    assert abs(r["value"] - 4.5074) < 1e-4
    assert abs(r["value"] - ref["value"]) < 1e-8
    assert r["crossing"]["normal_form_criticality"] == ref["crossing"]["normal_form_criticality"]


@pytest.mark.parametrize("beta", [8.0, 10.0])
def test_a_branch_without_the_symmetry_is_the_orbit_from_its_static_equilibrium(beta):
    """find_orbit's backward orbit of a model without the symmetry is the one continued
    in beta from the static equilibrium (pseudo-arclength continuation from beta = 0.2,
    continue_branch), not the orbit Newton finds from the equilibrium at the full beta."""
    model = PAPER.with_values(ASYMMETRIC)
    assert not model.has_symmetry
    p = Params(beta, 1.0, 10.0)
    o = nlink.find_orbit(p, "backward", model=model)
    assert o.converged and o.method == "periodic"
    b = continue_branch(Params(0.2, 1.0, 10.0), "beta", beta, "backward", model=model)
    assert b.values[-1] == pytest.approx(beta)
    assert abs(b.V[-1] - o.V) < 1e-9
    assert abs(math.remainder(b.z0[-1, 0] - o.z0[0], 2 * math.pi)) < 1e-8


@pytest.mark.slow
def test_optimize_over_a_model_without_the_symmetry_stays_on_the_branch():
    """The fastest backward gait over the tail's magnetisation of a model without the
    symmetry at (10, 1, 10): its orbit is the branch's (continue_branch in beta from
    0.2 at the optimum's model reaches the same orbit), not an orbit Newton finds from
    the static equilibrium at the full beta."""
    model = PAPER.with_values(ASYMMETRIC)
    fixed = {"beta": 10.0, "gamma": 1.0, "omega": 10.0}
    r = optimize(
        "speed",
        ["magnetization[1]"],
        [(0.2, 0.4)],
        fixed,
        "backward",
        grid=3,
        starts=1,
        check_boundary=False,
        model=model,
    )
    b = continue_branch(Params(0.2, 1.0, 10.0), "beta", 10.0, "backward", model=r.orbit.model)
    assert b.values[-1] == pytest.approx(10.0)
    assert abs(b.V[-1] - r.orbit.V) < 1e-9
    assert abs(math.remainder(b.z0[-1, 0] - r.orbit.z0[0], 2 * math.pi)) < 1e-8


def test_attractors_are_labelled_by_their_branch():
    """The tilted head at (5, 1, 10): both attractors are its branches' symmetric orbits
    (not 'asymmetric'); the model without the symmetry: its stable forward orbit is the
    forward branch's, asymmetric.  Every attractor carries branch and symmetric."""
    p = Params(5.0, 1.0, 10.0)
    found = {}
    for name, model in (("tilted", tilted(PAPER, 1.0)), ("asym", PAPER.with_values(ASYMMETRIC))):
        d = attractors(p, grid=(5, 5), model=model).to_dict()
        assert all("branch" in a and "symmetric" in a for a in d["attractors"])
        found[name] = {(a["branch"], a["symmetric"]) for a in d["attractors"]}
    assert found["tilted"] == {("forward", True), ("backward", True)}
    assert ("forward", False) in found["asym"]


def test_a_pitchfork_curve_that_leaves_the_symmetry_is_refused():
    """curve --kind pitchfork over the ellipticity: one line, exit 2, naming why."""
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "curve",
            "--vary",
            "beta",
            "--over",
            "ellipticity",
            "--near",
            "4.5",
            "--from",
            "0",
            "--to",
            "0.1",
            "--gamma",
            "1",
            "--omega",
            "10",
            "--kind",
            "pitchfork",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 2
    assert "ellipticity" in r.stderr and len(r.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_the_pitchfork_curve_in_the_heads_tilt_is_flat():
    """curve --vary beta --over magnetization_angle[0]: the pitchfork stays at the
    paper's beta (the rotation), the curve's z0 turned with the tilt."""
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "curve",
            "--vary",
            "beta",
            "--over",
            "magnetization_angle[0]",
            "--near",
            "4.5",
            "--from",
            "0",
            "--to",
            "0.6",
            "--gamma",
            "1",
            "--omega",
            "10",
            "--json",
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    beta = np.array([q["beta"] for q in d["points"]])
    alpha = np.array([q["magnetization_angle[0]"] for q in d["points"]])
    theta = np.array([q["z0"][0] for q in d["points"]])
    assert alpha[-1] == pytest.approx(0.6) and d["formulation_switch"] is None
    assert np.max(np.abs(beta - 4.5073545)) < 1e-6
    assert np.max(np.abs(theta + alpha - theta[0])) < 1e-9

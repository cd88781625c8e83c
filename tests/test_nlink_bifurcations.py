"""Continuation, bifurcations and multiple shooting for models of the family in N dimensions
(swimcore/bifurcations/chain.py, swimcore/dynamics/nshooting.py), each
against a second method: a pitchfork located by continuation against the multiplier
bracketed by find_orbit at fixed parameters; the paper's model sent down the N-link path
against the paper's own; multiple shooting against single shooting and against another
mesh; the test functions against determinants of the monodromy."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from swimcore.bifurcations import chain
from swimcore.bifurcations.asymmetric import switch_branches
from swimcore.bifurcations.branches import Branch, _make_branch, continue_branch, transition_numeric
from swimcore.bifurcations.curves import transition_curve
from swimcore.cli import main
from swimcore.dynamics import nlink, nshooting
from swimcore.model import Model
from swimcore.model.params import Params

ROOT = Path(__file__).resolve().parents[1]
THREE_LINK = str(ROOT / "models" / "three_link.toml")


@pytest.fixture(scope="module")
def three():
    return Model(THREE_LINK)


def test_three_link_pitchfork_agrees_with_bracketed_multiplier(three):
    """transition_numeric(model=) against brentq on the leading log multiplier of the
    orbits find_orbit gives at fixed beta (single shooting, no continuation)."""
    r = transition_numeric(Params(5.0, 1.0, 10.0), "beta", 5.0, "backward", window=0.1, model=three)
    assert r["type"] == "pitchfork" and r["crossing"]["multiplier"] == "+1"
    assert r["branch"].model["n_links"] == 3 and r["branch"].z0.shape[1] == 3

    def lead(beta):
        o = nlink.find_orbit(Params(beta, 1.0, 10.0), "backward", model=three)
        assert o.converged
        return o.log_multipliers[0]

    direct = brentq(lead, 4.9, 5.6, xtol=1e-12)
    assert abs(r["value"] - direct) < 1e-7
    with pytest.raises(ValueError, match="paper's model's only"):
        switch_branches(r["branch"], r["special_point"])


def test_paper_model_through_the_chain_path_agrees():
    """The paper's Model forced down chain.continue_branch (N = 2 in the generated flow)
    finds the paper path's pitchfork, and the same orbits along the branch."""
    p = Params(4.3, 1.0, 10.0)
    paper = continue_branch(p, "beta", 4.7, "backward", step_max=0.05)
    forced = chain.continue_branch(
        p,
        "beta",
        4.7,
        "backward",
        "symmetric",
        None,
        0.02,
        1e-6,
        0.05,
        500,
        1e-11,
        1e-13,
        None,
        None,
        _make_branch,
        model=Model(),
    )
    (a,), (b,) = paper.special_points, forced.special_points
    assert a["type"] == b["type"] == "pitchfork"
    assert abs(a["value"] - b["value"]) < 1e-8
    end = continue_branch(p.replace(beta=4.7), "beta", 4.75, "backward")
    assert np.allclose(forced.z0[-1], end.z0[0], atol=1e-8)
    assert np.allclose(forced.log_multipliers[-1], end.log_multipliers[0], atol=1e-7)
    assert abs(forced.V[-1] - end.V[0]) < 1e-9


def test_test_functions_against_determinants():
    """The multipliers of a product of K factors (the periodic Schur form, K > 1) are
    the eigenvalues of the formed product; the scaled products vanish with
    det(M - sigma I) and have its sign; the bialternate product is det M - 1's sign
    for N = 2."""
    rng = np.random.default_rng(7)
    for n in (2, 3, 4):
        for K in (1, 3, 1, 3, 1, 3, 1, 3, 1, 3):
            factors = rng.normal(size=(K, n, n)) * rng.uniform(0.3, 2)
            M = np.linalg.multi_dot([*factors[::-1], np.eye(n)])
            seg = nshooting.ChainSegments(
                nshooting.Mesh.uniform(K),
                np.zeros((K, n)),
                factors,
                np.log(np.abs(np.linalg.det(factors))),
                0,
            )
            phase, logs = seg.floquet()
            mu = np.linalg.eigvals(M)
            assert np.allclose(np.sort(logs), np.sort(np.log(np.abs(mu))), atol=1e-8)
            assert np.allclose(
                np.sort_complex(np.round(phase * np.exp(logs), 8)),
                np.sort_complex(np.round(mu, 8)),
                atol=1e-6,
            )
            for sigma in (1.0, -1.0):
                d = np.linalg.det(M - sigma * np.eye(n))
                assert np.sign(chain._shift(phase, logs, sigma)) == np.sign(d)
            i, j = np.triu_indices(n, 1)
            want = np.real(np.prod(mu[i] * mu[j] - 1))
            assert np.sign(chain._bialternate(phase, logs)) == np.sign(want)
            if n == 2:
                assert np.sign(want) == np.sign(np.linalg.det(M) - 1)


def test_multiple_shooting_agrees_with_single_shooting(three):
    p = Params(10.0, 1.0, 10.0)
    single = nlink.find_orbit(p, "backward", model=three)
    multi = nshooting.find_orbit(p, "backward", guess=single.z0, segments=5, model=three)
    assert single.converged and multi.converged and multi.segments == 5
    assert np.allclose(single.z0, multi.z0, atol=1e-9)
    assert np.allclose(single.log_multipliers, multi.log_multipliers, atol=1e-8)
    assert abs(single.V - multi.V) < 1e-10


@pytest.mark.slow
def test_multiple_shooting_where_single_shooting_fails(three):
    """At beta = 30, omega = 1 single shooting's half-period map amplifies its own error
    beyond the residual bound (not converged, also from the orbit itself); multiple
    shooting converges, and a uniform mesh of another K gives the same orbit."""
    p = Params(30.0, 1.0, 1.0)
    o = nshooting.find_orbit(p, "backward", model=three)
    assert o.converged and o.segments > 1
    assert not nlink.find_orbit(p, "backward", model=three).converged
    assert not nlink.find_orbit(p, "backward", guess=o.z0, model=three).converged
    integ = chain._integ(1e-11, 1e-13)
    center, mesh = math.pi, nshooting.Mesh.uniform(o.segments + 20)
    nodes = nshooting.sample_nodes(
        three, p, o.shooting.nodes, "symmetric", o.shooting.mesh, mesh, integ
    )
    nodes, _, _its, ok, _ = nshooting.newton(three, p, nodes, "symmetric", center, mesh, integ)
    assert ok
    other = nshooting.orbit(three, p, "backward", "symmetric", center, nodes, mesh, integ)
    assert other.converged and other.segments == o.segments + 20
    assert np.allclose(o.z0, other.z0, atol=1e-7)
    assert np.allclose(o.log_multipliers, other.log_multipliers, rtol=1e-6, atol=1e-6)
    assert abs(o.V - other.V) < 1e-8


def test_branch_round_trip_and_continuation_in_omega(three, tmp_path):
    """A three-link branch in omega (the node times move with omega: the sensitivity
    carries f dt/domega) lands on find_orbit's orbit at its end, and reads back."""
    b = continue_branch(Params(5.0, 1.0, 10.0), "omega", 8.0, "backward", model=three)
    assert b.stop_reason == "end of the parameter range reached"
    o = nlink.find_orbit(Params(5.0, 1.0, 8.0), "backward", model=three)
    assert np.allclose(b.z0[-1], o.z0, atol=1e-8) and abs(b.V[-1] - o.V) < 1e-10
    for name in ("b.json", "b.npz"):
        b.save(tmp_path / name)
        back = Branch.load(tmp_path / name)
        assert back.z0.shape == (len(b), 3) and np.allclose(back.log_multipliers, b.log_multipliers)


def test_cli_continue_transition_and_curve_take_model(capsys):
    """The commands in process (main: their exit codes and output, as a run prints them)."""

    def cli(*args):
        rc = main(list(args))
        out, err = capsys.readouterr()
        return rc, out, err

    common = ["--model", THREE_LINK, "--vary", "beta", "--gamma", "1", "--omega", "10"]
    rc, out, err = cli("transition", *common, "--near", "5.3", "--method", "numeric", "--json")
    assert rc == 0, err
    api = transition_numeric(Params(5.3, 1.0, 10.0), "beta", 5.3, "backward", model=THREE_LINK)
    assert abs(json.loads(out)["value"] - api["value"]) < 1e-9
    rc, out, err = cli(
        "curve",
        "--model",
        THREE_LINK,
        "--vary",
        "beta",
        "--over",
        "omega",
        "--gamma",
        "1",
        "--from",
        "10",
        "--to",
        "10.5",
        "--near",
        "5.3",
        "--json",
    )
    assert rc == 0, err
    assert json.loads(out)["points"][0]["beta"] == pytest.approx(api["value"], abs=1e-8)
    rc, out, err = cli(
        "continue", *common, "--from", "5", "--to", "5.5", "--branch", "backward", "--json"
    )
    assert rc == 0, err
    d = json.loads(out)
    assert d["model"]["n_links"] == 3 and len(d["points"][0]["z0"]) == 3
    assert [sp["type"] for sp in d["special_points"]] == ["pitchfork"]
    for args, flag in ((("transition", *common, "--near", "5", "--method", "hb"), "--method"),):
        rc, out, err = cli(*args)
        assert rc == 2 and err.count("\n") == 1 and flag in err, err


@pytest.mark.slow
def test_three_link_pitchfork_curve_agrees_with_one_parameter_transitions(three):
    """The pitchfork curve in (omega, beta) crosses omega = 11 where transition_numeric
    finds the pitchfork at omega = 11 (a continuation in beta alone)."""
    c = transition_curve(Params(5.3, 1.0, 10.0), "beta", "omega", 11.5, near=5.3, model=three)
    assert c.stop_reason == "end of the parameter range reached"
    assert c.to_dict()["model"]["n_links"] == 3 and len(c.points[0]["z0"]) == 3
    (beta,) = c.values_at(11.0)
    r = transition_numeric(
        Params(beta, 1.0, 11.0), "beta", beta, "backward", window=0.05, model=three
    )
    assert r["type"] == "pitchfork" and abs(r["value"] - beta) < 1e-7
    with pytest.raises(ValueError, match="near"):
        transition_curve(Params(5.3, 1.0, 10.0), "beta", "omega", 11.5, model=three)


def test_model_without_symmetry_continues_its_full_period_orbit():
    """A tilted magnetisation in an elliptic field (no half-period symmetry): the branch
    is full-period shooting and ends on find_orbit's orbit."""
    m = Model(magnetization_angle=[0.4, 0.0], ellipticity=0.5)
    b = continue_branch(Params(3.0, 1.0, 10.0), "gamma", 1.5, "backward", model=m)
    assert b.kind == "periodic" and b.stop_reason == "end of the parameter range reached"
    o = nlink.find_orbit(Params(3.0, 1.5, 10.0), "backward", model=m)
    assert o.method == "periodic"
    assert np.allclose(b.z0[-1], o.z0, atol=1e-8) and abs(b.V[-1] - o.V) < 1e-10

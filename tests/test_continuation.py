"""Continuation, bifurcations of the backward orbit (Fig. 3, Fig. 4) and harmonic balance."""

import itertools
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from swimcore import Params, find_orbit, flow_map
from swimcore.approximations.harmonic import (
    hb1_asymmetric,
    hb1_symmetric,
    transition_asymptotic,
    transition_hb,
)
from swimcore.approximations.hbnum import harmonic_balance_orbit
from swimcore.bifurcations.asymmetric import switch_branches
from swimcore.bifurcations.branches import Branch, continue_branch, transition_numeric
from swimcore.bifurcations.curves import transition_curve

# the three settings of Fig. 4: (fixed params, varied, start, end, expected transition)
FIG4 = {
    "beta": (Params(0.5, 0.1, 2.0), "beta", 0.5, 2.0),
    "gamma": (Params(1.0, 0.02, 10.0), "gamma", 0.02, 0.12),
    "omega": (Params(1.0, 0.06, 6.0), "omega", 6.0, 20.0),
}


@pytest.fixture(scope="module", params=sorted(FIG4))
def fig4(request):
    params, vary, start, end = FIG4[request.param]
    b = continue_branch(params, vary, end, "backward", step_max=(end - start) / 40)
    pitchforks = [sp for sp in b.special_points if sp["type"] == "pitchfork"]
    plus, minus, crit = switch_branches(b, pitchforks[0])
    return params, vary, b, pitchforks, plus, minus, crit


def test_fig4_backward_branch_has_one_subcritical_pitchfork(fig4):
    params, vary, b, pitchforks, _plus, _minus, crit = fig4
    assert b.stop_reason == "end of the parameter range reached"
    assert len(pitchforks) == 1 and crit == "subcritical"
    # the cubic normal-form coefficient says the same as the side the branches lie on
    assert pitchforks[0]["normal_form_criticality"] == crit
    assert pitchforks[0]["criticality_method"] == "asymmetric branches"
    assert pitchforks[0]["criticality_agrees"] is True
    assert (
        pitchforks[0]["criticality_coefficient"] < -pitchforks[0]["criticality_coefficient_error"]
    )
    assert not [sp for sp in b.special_points if sp["type"] != "pitchfork"]
    lam = pitchforks[0]["value"]
    # stability changes exactly there
    below, above = b.stable[b.values < lam], b.stable[b.values > lam]
    assert below.all() != above.all() and (below.all() or above.all())
    # the located point is a pitchfork: M_half has the eigenvalue +1 there
    p = params.replace(**{vary: lam})
    Mh = flow_map(p, pitchforks[0]["z0"], p.period / 2).jacobian
    assert np.min(np.abs(np.linalg.eigvals(Mh) - 1.0)) < 1e-7


def test_fig4_asymmetric_branches_are_unstable_mirror_images(fig4):
    _params, _vary, _b, pitchforks, plus, minus, _crit = fig4
    for br in (plus, minus):
        # the first point is the pitchfork itself (a multiplier exactly 1)
        assert br.values[0] == pitchforks[0]["value"]
        assert len(br) > 5 and not br.stable[1:].any()
    # theta_mean = pi +- a0 on the two branches, a0 growing away from the pitchfork
    assert plus.theta_mean[3] - math.pi == pytest.approx(math.pi - minus.theta_mean[3], rel=0.2)
    assert abs(plus.theta_mean[5] - math.pi) > abs(plus.theta_mean[1] - math.pi)


def test_fig4_three_methods_agree(fig4):
    """Numeric, first-harmonic (Eq. 15) and asymptotic (Eq. 20) transitions within 2 %,
    the paper's 'excellent agreement' in Fig. 3."""
    params, vary, _b, pitchforks, *_ = fig4
    lam = pitchforks[0]["value"]
    hb, _, ok_hb = transition_hb(params, vary, lam)
    asym, ok_as = transition_asymptotic(params, vary, lam)
    assert ok_hb and ok_as
    print(f"{vary}: numeric {lam:.8f}, hb {hb:.8f}, asymptotic {asym:.8f}")
    assert abs(hb - lam) / lam < 0.02 and abs(asym - lam) / lam < 0.02


@pytest.mark.parametrize("vary", sorted(FIG4))
def test_numeric_transition_independent_of_step_and_tolerance(vary):
    params, _, _start, _end = FIG4[vary]
    near = {"beta": 0.9, "gamma": 0.07, "omega": 12.0}[vary]
    a = transition_numeric(params, vary, near, step=0.02, rtol=1e-11, atol=1e-13)
    b = transition_numeric(params, vary, near, step=0.08, rtol=1e-12, atol=1e-14)
    assert a["type"] == b["type"] == "pitchfork"
    assert abs(a["value"] - b["value"]) < 1e-7


def test_first_harmonic_asymmetric_solution_near_the_pitchfork():
    """theta_mean = pi + a0 of Eq. 12 (Q = 0) against shooting, at beta = 1.1 > beta* (Fig. 4a)."""
    params = Params(1.1, 0.1, 2.0)
    b = continue_branch(params.replace(beta=0.8), "beta", 1.3, "backward")
    sp = next(s for s in b.special_points if s["type"] == "pitchfork")
    plus, _, _ = switch_branches(b, sp, to=(0.8, 1.3))
    i = int(np.argmin(np.abs(plus.values - 1.1)))
    o = find_orbit(
        params.replace(beta=float(plus.values[i])), "backward", guess=plus.z0[i], method="periodic"
    )
    (a1, _b1), ok = hb1_symmetric(o.params)
    u, ok2 = hb1_asymmetric(
        o.params, [o.theta_mean - math.pi, a1, -2 * o.params.gamma / o.params.beta]
    )
    assert ok and ok2
    a0_shoot, a0_hb = o.theta_mean - math.pi, u[0]
    assert a0_shoot * a0_hb > 0 and abs(a0_hb - a0_shoot) / abs(a0_shoot) < 0.15


def test_n_harmonic_balance_of_eq4_converges_to_shooting():
    p = Params(0.95, 0.1, 2.0)
    o = find_orbit(p, "backward", rtol=1e-13, atol=1e-15, tol=1e-12)
    errs = [np.abs(harmonic_balance_orbit(p, n).z0 - o.z0).max() for n in (1, 3, 6, 10, 16)]
    assert all(e1 > e2 for e1, e2 in itertools.pairwise(errs))
    assert errs[0] > 1e-3 and errs[-1] < 1e-10
    # Eq. 8 (small phi) converges to its own, different, solution
    s8 = [harmonic_balance_orbit(p, n, model="eq8").z0[0] for n in (10, 16)]
    assert abs(s8[0] - s8[1]) < 1e-8 and abs(s8[1] - o.z0[0]) > 1e-3


def test_n_harmonic_balance_has_its_own_continuation():
    """The 9-harmonic balance of Eq. 4 continued in beta from 0.9 to 1.2 ends on the shooting
    orbit."""
    from swimcore.approximations.hbnum import HarmonicSolution, NHarmonicProblem
    from swimcore.numerics.continuation import continuation

    p = Params(0.9, 0.1, 2.0)
    start = harmonic_balance_orbit(p, 9)
    res = continuation(
        NHarmonicProblem(p, "beta", 9),
        start.coefficients.ravel(),
        0.9,
        1.2,
        step=0.05,
        step_max=0.05,
    )
    assert res.stop_reason == "end of the parameter range reached"
    z0 = HarmonicSolution(
        p.replace(beta=1.2), "eq4", 9, res.points[-1].u.reshape(2, -1), 0.0, True
    ).z0
    o = find_orbit(p.replace(beta=1.2), "backward", rtol=1e-13, atol=1e-15, tol=1e-12)
    assert np.abs(z0 - o.z0).max() < 1e-6


def test_transition_curve_fig3a():
    """The curve from omega = 14 down to 2 against separate one-parameter continuations at
    two omegas, and the asymptotic Eq. 20 within 3 % there."""
    c = transition_curve(Params(0.9, 0.1, 14.0), "beta", "omega", 2.0, criticality=False)
    assert c.stop_reason == "end of the parameter range reached"
    w, beta = c.arrays()
    assert w[0] == 14.0 and w[-1] == 2.0 and np.all(np.diff(w) < 0)
    for wj in (4.0, 10.0):
        (bj,) = c.values_at(wj)
        single = transition_numeric(Params(1.0, 0.1, wj), "beta", bj)
        assert abs(single["value"] - bj) < 1e-7
    asym = [
        transition_asymptotic(Params(1, 0.1, float(wj)), "beta", float(bj))[0]
        for wj, bj in zip(w, beta)
    ]
    assert np.all(np.abs(np.array(asym) - beta) / beta < 0.03)


def test_pitchfork_curve_turns_at_the_nose_fig3a():
    """gamma = 0.1: from omega = 20 the lower boundary of the backward orbit's stable region
    runs down to a nose near omega ~ 0.7-0.8, turns, and comes back up as the upper
    boundary.  Both boundaries at omega = 1 agree with the pitchforks that a continuation
    in beta at omega = 1 locates (an independent computation) to 1e-6."""
    c = transition_curve(
        Params(1.0, 0.1, 20.0),
        "beta",
        "omega",
        0.5,
        near=1.0,
        criticality=False,
        vary_range=(0.3, 5.0),
    )
    assert "left the range of beta" in c.stop_reason
    turns = [s for s in c.special_points if s["type"] == "turning point" and s["in"] == "omega"]
    assert len(turns) == 1 and 0.7 < turns[0]["omega"] < 0.8
    lower, upper = c.values_at(1.0)
    b = continue_branch(Params(0.5, 0.1, 1.0), "beta", 6.0, "backward", step_max=0.1)
    pfs = sorted(s["value"] for s in b.special_points if s["type"] == "pitchfork")
    assert len(pfs) == 2
    assert abs(lower - pfs[0]) < 1e-6 and abs(upper - pfs[1]) < 1e-6
    # between the boundaries the orbit is stable, outside them not
    inside = b.stable[(b.values > pfs[0] + 1e-3) & (b.values < pfs[1] - 1e-3)]
    outside = b.stable[(b.values < pfs[0] - 1e-3) | (b.values > pfs[1] + 1e-3)]
    assert inside.all() and not outside.any()


def test_branch_save_and_load(tmp_path):
    b = continue_branch(Params(0.5, 0.1, 2.0), "beta", 1.2, "backward")
    for name in ("b.json", "b.npz"):
        b.save(tmp_path / name)
        c = Branch.load(tmp_path / name)
        np.testing.assert_allclose(c.values, b.values)
        np.testing.assert_allclose(c.multipliers, b.multipliers)
        assert c.special_points[0]["type"] == "pitchfork" and c.vary == "beta"
    with pytest.raises(ValueError):
        b.save(tmp_path / "b.txt")


def test_continuation_stops_and_says_why():
    b = continue_branch(Params(0.5, 0.1, 2.0), "beta", 2.0, "backward", max_points=4)
    assert len(b) == 4 and "maximum number of points" in b.stop_reason
    b = continue_branch(Params(0.5, 0.1, 2.0), "beta", 0.7, "backward")
    assert b.values[-1] == pytest.approx(0.7, abs=1e-12) and "end of the parameter" in b.stop_reason


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "swimcore", *args], capture_output=True, text=True)


@pytest.mark.slow
def test_cli_continue_and_transition(tmp_path):
    out = tmp_path / "branch.json"
    r = _cli(
        "continue",
        "--vary",
        "beta",
        "--from",
        "0.5",
        "--to",
        "1.5",
        "--gamma",
        "0.1",
        "--omega",
        "2",
        "--branch",
        "backward",
        "--json",
        "--out",
        str(out),
    )
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["points"] and d["special_points"][0]["type"] == "pitchfork"
    assert Branch.load(out).vary == "beta"
    values = {}
    for m in ("numeric", "hb", "asymptotic"):
        r = _cli(
            "transition",
            "--vary",
            "omega",
            "--beta",
            "1",
            "--gamma",
            "0.06",
            "--method",
            m,
            "--near",
            "12",
            "--json",
        )
        assert r.returncode == 0, r.stderr
        d = json.loads(r.stdout)
        assert d["vary"] == "omega" and d["type"] == "pitchfork" and d["method"] == m
        values[m] = d["value"]
    assert max(values.values()) - min(values.values()) < 0.02 * values["numeric"]
    r = _cli("transition", "--vary", "omega", "--beta", "1", "--method", "hb", "--near", "12")
    assert r.returncode == 2 and "gamma" in r.stderr


class _ToyFold:
    """r(u, lam) = u^2 + lam - 1: a fold at lam = 1, u = 0."""

    test_names = ()

    def residual(self, u, lam):
        return (np.array([u[0] ** 2 + lam - 1.0]), np.array([[2 * u[0]]]), np.array([1.0]), None)


def test_continuation_turns_around_a_fold():
    """The driver follows u^2 + lam = 1 from (u, lam) = (-1, 0) through its fold at lam = 1
    and back down, instead of stopping there; the fold is located."""
    from swimcore.numerics.continuation import continuation

    res = continuation(_ToyFold(), [-1.0], 0.0, 2.0, step=0.1, step_max=0.1, bounds=(-0.5, 2.0))
    lam = np.array([p.lam for p in res.points])
    u = np.array([p.u[0] for p in res.points])
    assert lam.max() < 1.0 + 1e-12 and u[-1] > 0.5 and lam[-1] == pytest.approx(-0.5)
    folds = [c for c in res.crossings if c.name == "turning_point"]
    assert len(folds) == 1
    assert folds[0].point.lam == pytest.approx(1.0, abs=1e-9) and abs(folds[0].point.u[0]) < 1e-5


def test_asymmetric_branches_end_where_they_rejoin_the_symmetric_orbit():
    """The Fig. 4(c) setting over omega in [0.4, 100]: the backward orbit has two
    pitchforks (omega ~ 0.579 and ~ 12.425); the asymmetric branches born at one run to the
    other, end there (the pitchfork solved on the extended system, which agrees with the
    symmetric branch's own pitchfork), and never go on along the symmetric orbit."""
    b = continue_branch(Params(1.0, 0.06, 0.4), "omega", 100.0, "backward")
    pfs = sorted(s["value"] for s in b.special_points if s["type"] == "pitchfork")
    assert len(pfs) == 2 and 0.5 < pfs[0] < 0.65 and 12 < pfs[1] < 13
    sp = next(s for s in b.special_points if s["type"] == "pitchfork" and s["value"] < 1)
    for br in switch_branches(b, sp)[:2]:
        assert br.values[0] == sp["value"]
        assert br.values[-1] == pytest.approx(pfs[1], abs=1e-8)
        assert br.values.max() <= pfs[1] + 1e-8  # nothing beyond the rejoin
        assert "rejoined the symmetric orbit" in br.stop_reason
        ends = [s for s in br.special_points if s.get("rejoins")]
        assert len(ends) == 1 and ends[0]["value"] == pytest.approx(pfs[1], abs=1e-8)
        # every point but the two ends is asymmetric
        assert np.all(np.abs(br.theta_mean[1:-1] - math.pi) > 1e-4)
        assert abs(br.theta_mean[-1] - math.pi) < 1e-8


@pytest.mark.slow
def test_cli_curve_json_and_switch_out_saves_every_branch(tmp_path):
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "curve",
            "--vary",
            "beta",
            "--over",
            "omega",
            "--from",
            "14",
            "--to",
            "10",
            "--gamma",
            "0.1",
            "--near",
            "1.4",
            "--json",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    d = json.loads(out.stdout)
    assert d["vary"] == "beta" and d["over"] == "omega" and d["fixed"] == {"gamma": 0.1}
    assert d["stop_reason"] == "end of the parameter range reached"
    assert d["points"][0]["omega"] == 14 and d["points"][-1]["omega"] == 10
    assert all(set(p) >= {"omega", "beta", "z0", "criticality_coefficient"} for p in d["points"])
    path = tmp_path / "b.json"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "continue",
            "--vary",
            "beta",
            "--from",
            "0.5",
            "--to",
            "2",
            "--gamma",
            "0.1",
            "--omega",
            "2",
            "--branch",
            "backward",
            "--switch",
            "--out",
            str(path),
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    files = sorted(p.name for p in tmp_path.iterdir())
    assert files == ["b.asymmetric+-1.json", "b.asymmetric--1.json", "b.json"]
    assert Branch.load(tmp_path / "b.asymmetric+-1.json").label == "asymmetric+"


def test_curve_and_switching_refuse_what_they_cannot_use(tmp_path):
    c = transition_curve(Params(0.9, 0.1, 14.0), "beta", "omega", 12.0, criticality=False)
    for bad in (math.nan, math.inf, "x"):
        with pytest.raises(ValueError, match="value"):
            c.values_at(bad)
    with pytest.raises(ValueError, match="json"):
        c.save(tmp_path / "c.npz")
    c.save(tmp_path / "c.json")
    assert json.loads((tmp_path / "c.json").read_text())["vary"] == "beta"
    b = continue_branch(Params(0.5, 0.1, 2.0), "beta", 2.0, "backward")
    sp = next(s for s in b.special_points if s["type"] == "pitchfork")
    fake = {**sp, "value": 1.7}
    with pytest.raises(ValueError, match="not a pitchfork"):
        switch_branches(b, fake)
    with pytest.raises(ValueError, match="must contain"):
        switch_branches(b, sp, to=(0.5, 0.9))
    # no pitchfork to start from: a computation that does not succeed, exit 1
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "curve",
            "--vary",
            "beta",
            "--over",
            "omega",
            "--from",
            "10",
            "--to",
            "5",
            "--gamma",
            "0",
            "--near",
            "1",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 1 and len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_criticality_on_the_upper_boundary_agrees_with_the_branches_side():
    """Fig. 3(a)'s upper boundary (omega 1, beta 4.2; the half map strongly expanding):
    the normal-form coefficient needs smaller difference steps there (with only 4e-2 and
    2e-2 it is 7e3 +- 9e5, 'degenerate'); it must be decided and give the criticality of
    the side test of switch_branches, where the asymmetric orbits actually lie."""
    from swimcore.bifurcations.normal_form import pitchfork_coefficient

    sym = continue_branch(Params(4.0, 0.1, 1.0), "beta", 4.5, "backward", step_max=0.05)
    pf = next(s for s in sym.special_points if s["type"] == "pitchfork")
    assert pf["value"] == pytest.approx(4.2031057438, abs=1e-8)
    nf = pitchfork_coefficient(Params(4.2, 0.1, 1.0).replace(beta=pf["value"]), pf, "backward")
    assert abs(nf["criticality_coefficient"]) > nf["criticality_coefficient_error"]
    side = switch_branches(sym, pf, to=(3.0, 9.0), step=0.01)[2]
    assert nf["normal_form_criticality"] == side == "subcritical"


def _growth_only(jacobians):
    """A mesh measure of growth alone (a decaying monodromy never refines
    the mesh, so a strongly stable orbit's underflows)."""
    with np.errstate(divide="ignore"):
        n = np.linalg.norm(np.asarray(jacobians, float).reshape(-1, 2, 2), axis=(1, 2))
        return np.maximum(np.log(n), 0.0)


def test_a_point_that_is_no_orbit_ends_the_branch(monkeypatch):
    """Where the continued points stop being converged orbits (here: multipliers not
    representable, the monodromy underflowing with the mesh blind to decay), the branch
    ends there and says why: it had 6 points of NaN V, theta_mean and multipliers
    counted among its points."""
    from swimcore.dynamics.shooting import mesh, segments

    for module in (mesh, segments):  # the mesh's growth, wherever it is measured
        monkeypatch.setattr(module, "strain", _growth_only)
    p = Params(10.0, 1.0, 0.012)
    b = continue_branch(
        p, "omega", 0.004, "forward", max_points=30, start=find_orbit(p, "forward").z0
    )
    assert "not a converged orbit" in b.stop_reason and "not representable" in b.stop_reason
    assert b.values.min() > 0.004
    for a in (b.V, b.X, b.theta_mean, b.log_multipliers):
        assert np.all(np.isfinite(a))
    assert all(sp["index"] < len(b) for sp in b.special_points)
    # every point is the orbit find_orbit finds there (a second solve, its own mesh)
    monkeypatch.undo()
    o = find_orbit(Params(10.0, 1.0, float(b.values[-1])), "forward")
    assert o.log_spectral_radius == pytest.approx(b.log_spectral_radius[-1], rel=1e-8)


def test_a_start_that_is_no_orbit_is_an_error(monkeypatch):
    from swimcore.dynamics import orbits

    monkeypatch.setattr(orbits, "MAX_RESIDUAL", 0.0)  # no residual is small enough
    with pytest.raises(RuntimeError, match="no starting orbit"):
        continue_branch(Params(1.0, 0.06, 2.0), "omega", 3.0, "backward", max_points=5)


def test_the_strongly_stable_forward_branch_is_continued_to_small_omega():
    """The same branch without the patch: converged and stable at every point, with
    finite log multipliers below the float range (not NaN)."""
    b = continue_branch(Params(10.0, 1.0, 0.012), "omega", 0.004, "forward", max_points=30)
    assert b.stop_reason == "end of the parameter range reached" and b.values[-1] == 0.004
    assert b.stable.all() and np.all(np.isfinite(b.log_multipliers))
    assert b.log_spectral_radius[-1] < -2000


def test_branch_inaccurate_has_the_equilibrium_guard(tmp_path):
    """Branch.inaccurate flags a point whose orbit passes within EQUILIBRIUM_RESOLUTION of
    theta = +-pi/2 as Orbit.inaccurate does (gamma = 0, beta / omega = 100: rounding
    decides the orbit), also after a JSON round trip; the resolved point is not flagged."""
    orbits = [find_orbit(Params(10.0, 0.0, w), "backward") for w in (0.1, 0.5)]
    assert orbits[0].unresolved and not orbits[1].unresolved
    b = Branch.from_orbits(
        "omega", {"beta": 10.0, "gamma": 0.0}, "backward", "symmetric", orbits, [], ""
    )
    b.save(tmp_path / "b.json")
    for branch in (b, Branch.load(tmp_path / "b.json")):
        assert [branch.inaccurate(i) for i in range(2)] == [o.inaccurate for o in orbits]
        assert branch.unresolved(0) == orbits[0].unresolved

"""Accuracy floors: error estimates of V and X checked against an
independent scipy integration, the "marginal" stability inside the stability margin, and
the log multipliers of strongly stable orbits."""

import itertools
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import fsolve

from swimcore import Params, find_orbit
from swimcore.bifurcations.branches import continue_branch
from swimcore.dynamics import orbits, shooting
from swimcore.dynamics import reference as ref
from swimcore.paper.claims import rules as claims

#: the pitchfork of the backward orbit at beta 1, gamma 0.06 near omega 12.425
PITCHFORK = (12.4251439845, 12.4251439840)


def _cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "swimcore", *map(str, args)], capture_output=True, text=True
    )


def _reference_V(params, branch, z0, tight=None):
    """V of the symmetric orbit by scipy alone: the half-period condition
    z(T/2) = S z(0) solved by fsolve on solve_ivp (rtol 1e-13), then x over a full period."""
    tight = tight or {"rtol": 1e-13, "atol": 1e-20}
    c = orbits.CENTERS[branch]
    p = params.as_tuple()

    def condition(z):
        end = ref.flow(z, params.period / 2, *p, **tight).y[:2, -1]
        return end - np.array([2 * c - z[0], -z[1]])

    z = fsolve(condition, z0, xtol=1e-14, full_output=True)[0]  # ends at its floor
    return ref.flow(z, params.period, *p, **tight).y[2, -1] / params.period


@pytest.mark.slow
@pytest.mark.parametrize("branch", ["backward", "forward"])
def test_unflagged_speeds_are_accurate_and_estimates_cover_the_error(branch):
    """At large omega the orbit is small (1e-5 at omega 1e6) and V ~ 1e-9 falls below the
    accuracy of the nodes: unflagged, V would be 15 % off at omega 1e6, 13x at 1e7.  Every
    V is either within 1 % of scipy's or flagged, and its error estimate covers the error."""
    flagged = []
    for omega in (1e3, 1e4, 1e5, 1e6, 1e7):
        p = Params(10.0, 1.0, omega)
        o = find_orbit(p, branch)
        assert o.converged
        v_ref = _reference_V(p, branch, o.z0)
        err = abs(o.V - v_ref)
        assert err <= o.V_error + 1e-3 * abs(v_ref), (omega, o.V, v_ref, o.V_error)
        assert o.V_error == pytest.approx(o.X_error / p.period)
        if "V" in o.inaccurate:
            assert "X" in o.inaccurate and o.V_error > orbits.ACCURACY * abs(o.V)
            flagged.append(omega)
        else:
            assert err <= orbits.ACCURACY * abs(v_ref), (omega, o.V, v_ref)
    assert flagged and 1e7 in flagged and 1e3 not in flagged


@pytest.mark.slow
def test_inaccurate_values_carry_their_estimate_in_text_and_json():
    args = ("orbit", "--beta", 10, "--gamma", 1, "--omega", 1e6, "--branch", "backward")
    r = _cli(*args)
    assert r.returncode == 0, r.stderr
    speed = next(line for line in r.stdout.splitlines() if "V =" in line)
    assert "INACCURATE" in speed and "+-" in speed
    d = json.loads(_cli(*args, "--json").stdout)
    assert d["inaccurate"] == ["V", "X"] and d["V_error"] > 0.01 * abs(d["V"])
    assert d["accuracy"] == orbits.ACCURACY
    # an accurate one is printed plainly, with its estimate in JSON
    r = _cli("orbit", "--beta", 1, "--gamma", 0.06, "--omega", 2, "--branch", "backward")
    assert r.returncode == 0 and "INACCURATE" not in r.stdout
    d = json.loads(
        _cli(
            "orbit", "--beta", 1, "--gamma", 0.06, "--omega", 2, "--branch", "backward", "--json"
        ).stdout
    )
    assert d["inaccurate"] == [] and 0 < d["V_error"] < 1e-8


def test_continued_points_carry_the_same_flags():
    """`continue` to the same high-frequency points: each V within 1 % of scipy's or
    flagged (the branch printed a V 14x off the orbit's), and the text counts them."""
    b = continue_branch(Params(10.0, 1.0, 3e5), "omega", 3e6, "backward", max_points=8)
    assert len(b) >= 3
    for i in (0, len(b) - 1):
        p = Params(10.0, 1.0, float(b.values[i]))
        v_ref = _reference_V(p, "backward", b.z0[i])
        err = abs(b.V[i] - v_ref)
        assert err <= b.V_error[i] + 1e-3 * abs(v_ref)
        assert "V" in b.inaccurate(i) or err <= orbits.ACCURACY * abs(v_ref)
    assert "V" in b.inaccurate(len(b) - 1)  # omega 3e6: V ~ 7e-11
    point = b.to_dict()["points"][-1]
    assert point["inaccurate"][:2] == ["V", "X"] and point["V_error"] > 0
    r = _cli(
        "continue",
        "--vary",
        "omega",
        "--from",
        3e5,
        "--to",
        3e6,
        "--beta",
        10,
        "--gamma",
        1,
        "--branch",
        "backward",
        "--max-points",
        8,
    )
    assert r.returncode == 0 and "V INACCURATE" in r.stdout, r.stdout + r.stderr


def test_branch_file_keeps_stability_and_estimates(tmp_path):
    from swimcore.bifurcations.branches import Branch

    b = continue_branch(Params(10.0, 1.0, 3e5), "omega", 1e6, "backward", max_points=4)
    for suffix in (".json", ".npz"):
        b.save(tmp_path / f"b{suffix}")
        back = Branch.load(tmp_path / f"b{suffix}")
        np.testing.assert_array_equal(back.stability, b.stability)
        np.testing.assert_allclose(back.X_error, b.X_error)
        np.testing.assert_allclose(back.log_multipliers_error, b.log_multipliers_error)


@pytest.mark.parametrize("omega", PITCHFORK)
def test_stability_inside_the_margin_is_marginal(omega):
    """At the pitchfork |rho - 1| ~ 1e-13: "unstable" at one omega and "stable" 5e-10
    away would be noise.  Within the margin the orbit is marginal, stable None/null."""
    o = find_orbit(Params(1.0, 0.06, omega), "backward")
    assert o.converged and abs(o.spectral_radius - 1) < 1e-10
    assert o.stability == "marginal" and o.stable is None
    assert "log_multipliers" in o.inaccurate  # 1e-13 against an error 5e-11
    d = o.to_dict()
    assert d["stability"] == "marginal" and d["stable"] is None
    assert d["stability_margin"] >= claims.threshold("stability_margin")
    r = _cli("orbit", "--beta", 1, "--gamma", 0.06, "--omega", omega, "--branch", "backward")
    assert r.returncode == 0 and "-> marginal" in r.stdout and "margin 1.0e-06" in r.stdout


def test_stability_margin_is_the_claims_convention_and_decides_alike():
    """An orbit is stable/unstable exactly where the claims decide it (same margin), here
    on both sides of the pitchfork near omega 12.4 and of the one near 0.579."""
    assert claims.threshold("stability_margin") == orbits.STABILITY_MARGIN
    b = continue_branch(Params(1.0, 0.06, 12.0), "omega", 13.0, "backward", max_points=40)
    (sp,) = [s for s in b.special_points if s["type"] == "pitchfork"]
    for dw in (-1e-3, -1e-7, 1e-7, 1e-3):
        o = find_orbit(Params(1.0, 0.06, sp["value"] + dw), "backward")
        holds, decided = claims._stability([o.spectral_radius], o.stability == "stable")
        assert bool(decided[0]) == (o.stability != "marginal"), (dw, o.spectral_radius)
        if o.stability != "marginal":
            assert bool(holds[0]) and o.stable == (o.log_spectral_radius < 0)
    assert find_orbit(Params(1.0, 0.06, sp["value"] + 1e-3), "backward").stable is not None


def test_marginal_orbits_pass_through_branch_consumers():
    """stable None: the branch arrays count a marginal point as not stable and say why;
    the JSON has null; _stable_side and manifolds' ordering take None."""
    from swimcore.bifurcations.branches import Branch, _stable_side

    o = find_orbit(Params(1.0, 0.06, PITCHFORK[0]), "backward")
    s = find_orbit(Params(1.0, 0.06, 12.0), "backward")
    b = Branch.from_orbits(
        "omega", {"beta": 1.0, "gamma": 0.06}, "backward", "symmetric", [s, o], [], "test"
    )
    assert list(b.stable) == [s.stable, False] and list(b.stability) == [s.stability, "marginal"]
    assert b.to_dict()["points"][1]["stable"] is None
    assert _stable_side(s, o, "omega") in ("above", "below", "neither")
    assert sorted([o, s], key=lambda x: (not x.stable, x.theta_mean))


@pytest.mark.slow
def test_strongly_stable_orbit_keeps_finite_log_multipliers():
    """beta 10, gamma 1, omega 1e-3: the forward orbit's monodromy decays below the float
    range; it must not be reported NOT CONVERGED ("multipliers not representable")."""
    o = find_orbit(Params(10.0, 1.0, 1e-3), "forward")
    assert o.converged and o.stability == "stable" and o.stable is True
    assert np.all(np.isfinite(o.log_multipliers)) and o.log_spectral_radius < -708
    d = o.to_dict()
    assert d["multipliers"] is None and d["spectral_radius"] is None
    assert d["log_spectral_radius"] == o.log_spectral_radius
    r = _cli("orbit", "--beta", 10, "--gamma", 1, "--omega", 5e-3, "--branch", "forward")
    assert r.returncode == 0 and "-> stable" in r.stdout, r.stdout + r.stderr


def _piecewise_log_spectral_radius(params, z0, pieces):
    """log rho of the orbit through z0 without the shooting mesh or the log form: the
    half period cut into equal pieces, each piece's monodromy integrated on its own
    (integrate.run; its monodromy is checked against scipy in test_orbits), the product
    normalised as it is formed in numpy; M = (S M_half)^2 with dS = -I."""
    from swimcore.dynamics.integrate import I_PHI, run

    ts = np.linspace(0.0, params.period / 2, pieces + 1)
    z, P, scale = np.asarray(z0, float), np.eye(2), 0.0
    for t0, t1 in itertools.pairwise(ts):
        y = run(params, z, t1, variational=True, rtol=1e-12, atol=1e-14, t0=t0)["y"]
        P = y[I_PHI : I_PHI + 4].reshape(2, 2) @ P
        n = np.linalg.norm(P)
        P, scale, z = P / n, scale + math.log(n), y[:2]
    return 2 * scale + math.log(np.max(np.abs(np.linalg.eigvals(P @ P))))


@pytest.mark.parametrize("params", [Params(10.0, 1.0, 5e-3), Params(2.0, 0.5, 2e-3)])
def test_strongly_stable_log_spectral_radius_matches_pieces(params):
    o = find_orbit(params, "forward")
    assert o.converged and o.stable and o.segments > 1 and o.log_spectral_radius < -1400
    expected = _piecewise_log_spectral_radius(params, o.z0, 300)
    assert o.log_spectral_radius == pytest.approx(expected, rel=1e-6)


def test_mesh_bounds_decay_as_it_bounds_growth():
    """The strain of a segment: log growth, or log decay weighted so that DECAY_TARGET
    counts as GROWTH_TARGET; an underflowed monodromy is infinitely strained."""
    g = shooting.strain(
        [
            np.eye(2) * shooting.GROWTH_TARGET / math.sqrt(2),
            np.eye(2) * shooting.DECAY_TARGET / math.sqrt(2),
            np.zeros((2, 2)),
        ]
    )
    assert g[0] == pytest.approx(math.log(shooting.GROWTH_TARGET))
    assert g[1] == pytest.approx(math.log(shooting.GROWTH_TARGET))
    assert g[2] == math.inf


def test_converged_is_said_once():
    r = _cli("orbit", "--beta", 1, "--gamma", 0.06, "--omega", 2, "--branch", "backward")
    assert r.returncode == 0
    assert "converged (converged" not in r.stdout and "converged (" in r.stdout

"""gamma -> 0: the transition at tiny gamma with its crossing, the guard on
the exact equilibria theta = +-pi/2 at gamma = 0, the basins there, the scaling fit and
the reproduction step's data."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import swimcore
from swimcore.bifurcations.branches import transition_numeric
from swimcore.maps.basins import basins
from swimcore.maps.gamma0 import codim2


def _log_rho(params):
    o = swimcore.find_orbit(params, branch="backward")
    assert o.converged
    return o.log_spectral_radius


def _bracket(params, lo, hi):
    """gamma_c by Brent's method on ln rho of find_orbit's backward orbit (in ln gamma)."""
    return math.exp(
        brentq(
            lambda lg: _log_rho(params.replace(gamma=math.exp(lg))),
            math.log(lo),
            math.log(hi),
            xtol=1e-12,
        )
    )


def test_transition_command_at_the_issues_point_against_a_bracket():
    env = dict(os.environ, PYTHONPATH=os.getcwd())
    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "transition",
            "--vary",
            "gamma",
            "--beta",
            "6",
            "--omega",
            "0.5",
            "--method",
            "numeric",
            "--near",
            "0.002",
            "--json",
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    r = json.loads(out.stdout)
    p = swimcore.Params(6, 0, 0.5)
    g = _bracket(p, 1.5e-3, 2.5e-3)
    assert abs(r["value"] - g) < 1e-6 * g
    assert r["type"] == "pitchfork" and r["multiplier"] == "+1"
    # the type by a second way: the leading multiplier is real, positive and passes 1
    below = swimcore.find_orbit(p.replace(gamma=g * (1 - 1e-3)), branch="backward")
    above = swimcore.find_orbit(p.replace(gamma=g * (1 + 1e-3)), branch="backward")
    for o, side in ((below, -1), (above, 1)):
        mu = complex(o.multipliers[0])
        assert mu.imag == 0 and mu.real > 0 and np.sign(math.log(mu.real)) == side
    assert r["normal_form_criticality"] in ("supercritical", "subcritical", "undecided")


def test_transition_at_a_gamma_below_the_old_step_floor():
    # gamma_c ~ 1e-5 at beta 6, omega 0.28: the search range near (1 -+ 0.3) is 6e-6
    # wide, below ten times a fixed step floor of 1e-6 (the floor is relative to the range)
    p = swimcore.Params(6, 0, 0.28)
    g = _bracket(p, 3e-6, 3e-5)
    r = transition_numeric(p.replace(gamma=g), "gamma", g)
    assert abs(r["value"] - g) < 1e-6 * g
    assert r["type"] == "pitchfork" and r["crossing"]["multiplier"] == "+1"


def _closest_approach_scipy(params, z0):
    """min |cos theta| over the half period by scipy's Radau at rtol 1e-12 (second method)."""
    T = params.period / 2
    sol = solve_ivp(
        lambda t, y: _rhs(params, t, y),
        (0, T),
        z0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
        dense_output=True,
    )
    t = np.linspace(0, T, 20001)
    return float(np.min(np.abs(np.cos(sol.sol(t)[0]))))


def _rhs(params, t, y):
    from generated.model import rhs

    return list(rhs(t, y[0], y[1], params.beta, params.gamma, params.omega))[:2]


@pytest.mark.parametrize(
    "beta,omega,resolved", [(6, 0.5, True), (10, 0.3, True), (10, 0.2, False), (10, 0.1, False)]
)
def test_the_guard_at_gamma_zero(beta, omega, resolved):
    p = swimcore.Params(beta, 0.0, omega)
    b = swimcore.find_orbit(p, branch="backward")
    f = swimcore.find_orbit(p, branch="forward")
    assert b.converged and f.converged
    d = b.equilibrium_distance
    if d > 1e-6:  # a second method where double precision can tell
        assert d == pytest.approx(_closest_approach_scipy(p, b.z0), rel=1e-3)
    assert (b.unresolved is None) == resolved and (f.unresolved is None) == resolved
    if resolved:
        # at gamma = 0 the two orbits are mirror images (theta -> pi - theta, phi -> -phi)
        assert abs(b.log_spectral_radius - f.log_spectral_radius) < 1e-6
        assert "log_multipliers" not in b.inaccurate
    else:
        assert {"V", "X", "log_multipliers"} <= set(b.inaccurate)
        assert b.to_dict()["unresolved"].startswith("passes within")


def test_a_huge_spectral_radius_is_unstable_not_an_overflow():
    # ln rho > 709 at beta 10, gamma 1e-4, omega 0.1 (find_orbit raised OverflowError)
    o = swimcore.find_orbit(swimcore.Params(10, 1e-4, 0.1), branch="backward")
    assert o.converged and o.log_spectral_radius > 709 and o.stability == "unstable"


@pytest.mark.parametrize("gamma", [0.0, 1e-3])
def test_basins_at_small_gamma_against_capture_at_the_orbit_alone(gamma):
    # the linear capture region of one orbit must not swallow the other (4e-3 apart)
    p = swimcore.Params(6, gamma, 0.5)
    fast = basins(p, 12, progress=False).fractions()
    plain = basins(p, 12, progress=False, linear_capture=False).fractions()
    assert fast == plain
    if gamma == 0:
        assert 0.3 < fast["backward"] < 0.7


@pytest.mark.parametrize("law,p", [("power", 2.5), ("exponential", -0.55)])
def test_scaling_fit_recovers_a_known_exponent(law, p):
    from swimcore.maps.gamma0 import scaling_fit

    rng = np.random.default_rng(0)
    x = np.geomspace(0.2, 2.0, 12) if law == "power" else np.linspace(10, 25, 12)
    y = 1e-4 * (x**p if law == "power" else np.exp(p * (x - 17)))
    y *= np.exp(1e-3 * rng.standard_normal(x.size))
    # a bend outside the law's range: the tail above 1e-2 and below 1e-6 is cut by the
    # window, a kink inside by the 'holds' criterion
    fit = scaling_fit(x, y, law)
    assert fit["holds"] and abs(fit["slope"] - p) < 5 * fit["slope_error"] + 1e-3
    kinked = np.where(
        x > np.median(x),
        y * (x / np.median(x)) ** 3 if law == "power" else y * np.exp(0.5 * (x - np.median(x))),
        y,
    )
    part = scaling_fit(x, kinked, law)
    assert part["points"] < fit["points"] or not part["holds"]
    assert not scaling_fit(x, np.exp(np.sin(x)) * 1e-4, law)["holds"]


def _root(x, g, crit):
    return {
        "omega": x,
        "gamma_c": g,
        "unresolved": None,
        "multiplier": "+1",
        "criticality": crit,
    }


def test_codim2_finds_a_criticality_change_across_an_undecided_root():
    line = [
        _root(2.0, 0.5, "subcritical"),
        _root(1.5, 0.2, "undecided"),
        _root(1.0, 0.1, "supercritical"),
        _root(0.5, 0.2, "supercritical"),
    ]
    found = codim2(line, "omega")
    assert [c["type"] for c in found] == ["criticality change", "nose (extremum of gamma_c)"]
    assert found[0]["between"] == [2.0, 1.0]


def test_codim2_reads_the_decided_criticality_not_the_coefficients_sign():
    """The roots past beta / omega ~ 10 have c ~ 6e4 +- 5.5e4 (the half map's differences
    unresolved: c ~ eps^-3): the normal form decides nothing there and the flow beside
    the transition says subcritical, so no criticality change is reported (the
    coefficient's sign alone would put one at omega 1.196 .. 0.836 on beta = 6)."""
    line = [_root(1.2, 0.11, "subcritical"), _root(0.84, 0.03, "subcritical")]
    line[1].update(criticality_coefficient=1.5e7, criticality_coefficient_error=1.5e7)
    assert codim2(line, "omega") == []


@pytest.mark.slow
def test_the_reproduction_step_data_read_back(tmp_path, monkeypatch):
    from swimcore.paper import gamma0 as step

    monkeypatch.setitem(
        step.SETTINGS,
        "quick",
        {
            "atlas_grid": (2, 2),
            "atlas_workers": 1,
            "line_points": 3,
            "lines": 1,
            "basin_grid": 4,
            "basin_gammas": 2,
            "curve_to": 0.45,
            "curve_check_every": 2,
        },
    )
    monkeypatch.setattr(step, "GAMMAS", (0.0, 1e-3))
    monkeypatch.setattr(step, "BETA", (1.0, 6.0))
    monkeypatch.setattr(step, "OMEGA", (0.5, 2.0))
    data = {"mode": "quick", "choices": []}
    step.gamma0(tmp_path, {}, data)
    back = json.loads(json.dumps(data, default=float))
    d = back["gamma0"]
    assert (tmp_path / "gamma0.png").exists() and (tmp_path / "gamma0.pdf").exists()
    # the issue's point: the same root as an independent bracket
    g = _bracket(swimcore.Params(6, 0, 0.5), 1.5e-3, 2.5e-3)
    assert abs(d["issue_point"]["gamma_c"] - g) < 1e-6 * g
    # each root on the lines: ln rho changes sign across it (a second evaluation)
    for ln in d["lines"]:
        for p in ln["points"]:
            if p["gamma_c"] is None:
                continue
            par = swimcore.Params(p["beta"], p["gamma_c"], p["omega"])
            assert (
                _log_rho(par.replace(gamma=p["gamma_c"] * 0.99))
                < 0
                < _log_rho(par.replace(gamma=p["gamma_c"] * 1.01))
            )
    # the continued curve: every point a sign change of ln rho (a second evaluation), the
    # roots in ln gamma beside it at the checked points
    c = d["curve"]
    assert c["omega"][0] == 0.5 and c["omega"][-1] == 0.45 and len(c["omega"]) >= 3
    for omega, g in zip(c["omega"], c["gamma_c"]):
        par = swimcore.Params(6.0, g, omega)
        assert _log_rho(par.replace(gamma=g * 0.99)) < 0 < _log_rho(par.replace(gamma=g * 1.01))
    assert all(k["relative"] < 1e-6 for k in c["checks"]) and len(c["checks"]) >= 2
    title, text = step.section(back)
    assert "continued as a two-parameter curve" in text
    # the issue point's criticality: decided, and by the flow (the normal form within
    # twice its error of 0 there), as the section says
    ip = d["issue_point"]
    assert ip["criticality"] == "subcritical" and ip["criticality_method"] == "simulation"
    assert "subcritical by the flow beside the transition" in text
    from swimcore.paper.claims.speed import gamma0_sensitivity

    assert gamma0_sensitivity(back) in text
    assert (
        title == "gamma -> 0"
        and text.startswith("The paper's closing question")
        and f"{d['issue_point']['gamma_c']:.10g}" in text
    )


def test_the_transitions_sensitivity_to_gamma_against_the_exponential_law():
    """Along gamma_c = exp(p beta / omega) the elasticity d ln omega / d ln gamma_c is
    -omega / (p beta) exactly: the roots' differences give it at their midpoints."""
    from swimcore.maps.gamma0 import elasticities

    p, beta = -0.556, 6.0
    omega = np.geomspace(2.0, 0.2, 60)
    line = [_root(w, math.exp(p * beta / w), "subcritical") for w in omega]
    el = elasticities(line, "omega")
    mid = np.sqrt(omega[1:] * omega[:-1])
    assert np.allclose(el["elasticity"], -mid / (p * beta), rtol=2e-3)
    assert np.all(np.abs(el["elasticity"]) < 1)  # beta / omega > 1 / |p| throughout


def test_the_gamma0_section_and_the_sensitivity_row_state_the_same_numbers():
    """The gamma -> 0 section and row gamma_sensitive_transition follow the same computed
    elasticities (they said opposite things)."""
    from swimcore.paper.claims import speed as CS

    omega = np.geomspace(2.0, 0.5, 6)
    line = {
        "fixed": {"beta": 6.0},
        "over": "omega",
        "points": [_root(w, math.exp(-0.556 * 6 / w), "subcritical") for w in omega],
    }
    data = {
        "gamma0": {"lines": [line]},
        "sensitivity": {"transition_elasticity": [0.5, 2.0], "transition_omega": [1.0, 2.0]},
    }
    text = CS.gamma0_sensitivity(data)
    assert "beta = 6" in text and "> 1 at 0 of 5 root pairs" in text
    assert text in CS._sensitive_transition(data)[1]

"""The rotating field's step-out (swimcore.maps.stepout): the saddle-node of the
synchronous orbit against the rotating frame's equilibria (no integration), the rigid
chain's omega_s in the limit beta -> 0, and the attractor classification on the model's
map (tumbling of winding 1 below, quasi-periodic above) against scipy integrations."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

import swimcore
from swimcore.maps import stepout

MODEL = swimcore.Model(ellipticity=1.0)


def _rhs(beta, omega):
    f = MODEL.rhs
    return lambda t, z: np.asarray(f(t, z[0], z[1], beta, 0.0, omega), float)[:2]


def _frame_step_out(beta):
    """omega_s as the rotating frame's saddle-node: the largest thetadot at t = 0 (field
    along +x) over the curve phidot = 0 (an equilibrium of the turning frame turns at
    thetadot = omega), phi on it by brentq, the maximum over theta by minimize_scalar."""
    f = _rhs(beta, 1.0)  # at t = 0 omega enters only through t omega

    def phi_on(theta):
        return brentq(lambda p: f(0.0, (theta, p))[1], -1.5, 1.5, xtol=1e-15)

    r = minimize_scalar(
        lambda th: -f(0.0, (th, phi_on(th)))[0],
        bounds=(-math.pi, 0.0),
        method="bounded",
        options={"xatol": 1e-10},
    )
    return -r.fun


@pytest.mark.slow
@pytest.mark.parametrize("beta", [0.4, 2.0])
def test_fold_is_the_rotating_frames_saddle_node(beta):
    omega_s, _, res, branch = stepout.fold(beta)
    assert res < 1e-10
    assert omega_s == pytest.approx(_frame_step_out(beta), rel=1e-8)
    # the branch below it: stable, its leading multiplier rising towards +1
    logs = [b[3] for b in branch]
    assert all(v < 0 for v in logs) and logs[-1] > math.log(0.8)


def test_rigid_limit():
    """omega_s / (3 beta / 4) -> 1 as beta -> 0, the deviation O(beta^2) (the joint's
    deflection is O(beta)); 3 beta / 4 from the paper's Eq. 5 with phi quasi-static
    (thetadot = -(3/4)(gamma sin theta - beta cos theta sin omega t))."""
    dev = {}
    for beta in (0.01, 0.02):
        assert stepout.rigid_step_out(beta) == pytest.approx(0.75 * beta, rel=1e-14)
        dev[beta] = stepout.fold(beta)[0] / (0.75 * beta) - 1
    assert 0 < dev[0.01] < 2e-5
    assert dev[0.02] / dev[0.01] == pytest.approx(4.0, rel=0.01)


@pytest.mark.slow
def test_classification_either_side_against_scipy():
    beta = 0.4
    omega_s = stepout.fold(beta)[0]
    below, r = stepout.synchronous(beta, 0.97 * omega_s)
    assert below and r.coverage["not_classified_share"] == 0
    (a,) = r.attractors
    assert a.type == "tumbling" and a.winding == 1.0 and a.count == 4
    omega = 0.97 * omega_s
    z = a.points[0]
    # an equilibrium of the turning frame: thetadot = omega, phidot = 0 at t = 0
    assert np.allclose(_rhs(beta, omega)(0.0, z), [omega, 0.0], atol=1e-8)
    sol = solve_ivp(_rhs(beta, omega), (0, 2 * math.pi / omega), z, rtol=1e-11, atol=1e-13)
    assert np.allclose(sol.y[:, -1], z + np.array([2 * math.pi, 0.0]), atol=1e-8)
    # above: quasi-periodic; its recorded points those of a scipy integration, and its
    # winding, the mean turns per period of the record, theirs
    omega = 1.03 * omega_s
    above, r = stepout.synchronous(beta, omega)
    assert not above
    (q,) = r.attractors
    assert q.type == "quasi-periodic" and q.count == 4 and 0 < q.winding < 1
    T, n = 2 * math.pi / omega, 20
    sol = solve_ivp(
        _rhs(beta, omega),
        (0, n * T),
        q.points[0],
        rtol=1e-10,
        atol=1e-12,
        t_eval=np.arange(n + 1) * T,
    )
    assert np.allclose(sol.y.T, q.points[: n + 1], atol=1e-5)
    turns = (q.points[-1, 0] - q.points[0, 0]) / (2 * math.pi * (len(q.points) - 1))
    assert q.winding == pytest.approx(turns, rel=1e-12)


@pytest.mark.slow
def test_bisection_brackets_the_fold():
    beta = 0.4
    omega_s = stepout.fold(beta)[0]
    _, (lo, hi) = stepout.bisect(beta, 0.93 * omega_s, 1.05 * omega_s, rtol=0.03)
    assert lo <= omega_s <= hi and hi - lo <= 0.03 * lo


def test_errors_name_the_argument():
    with pytest.raises(ValueError, match=r"^model must be in a rotating field"):
        stepout.fold(0.4, model=swimcore.Model())
    with pytest.raises(ValueError, match=r"^beta must be"):
        stepout.rigid_step_out(-1.0)


def test_attractors_of_a_model():
    """swimcore.attractors(params, model=): the model's map (the synchronous orbit at low
    omega), the paper's model through SwimmerMap as before, errors naming the argument."""
    r = swimcore.attractors(swimcore.Params(0.4, 0.0, 0.1), model=MODEL, grid=(2, 2), k_max=1)
    assert [(a.type, a.winding) for a in r.attractors] == [("tumbling", 1.0)]
    assert r.to_dict()["model"] == MODEL.name
    with pytest.raises(ValueError, match=r"^model is the model of params"):
        swimcore.attractors(fmap=stepout.ModelMap(swimcore.Params(0.4, 0, 0.1), MODEL), model=MODEL)
    with pytest.raises(ValueError, match=r"^model must have two links"):
        swimcore.attractors(swimcore.Params(0.4, 0.0, 0.1), model=swimcore.Model(lengths=[1, 1, 1]))


def test_the_measured_step_out_quoted_in_the_docs():
    """docs/attractors.md's omega_s / beta at the figure's field strengths (quoted at two
    significant figures of beta) against the rotating frame's saddle-node, to the digits
    quoted (0.7516 at beta 0.13 was 3.4e-4 off: it is 0.75126)."""
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "attractors.md").read_text()
    quoted = re.search(r"omega_s / beta = ([^:]*): the", " ".join(text.split())).group(1)
    pairs = re.findall(r"([\d.]+) at (?:beta = )?([\d.]+)", quoted)
    assert len(pairs) == 6
    for value, at in pairs:
        beta = min(stepout.FIGURE_BETAS, key=lambda b, at=at: abs(b - float(at)))
        assert float(f"{beta:.2g}") == pytest.approx(float(at), rel=0.05)
        if beta > 1.1:  # the fold's phi = beta / 2 beyond the frame search's range
            continue
        digits = len(value.split(".")[1])
        assert abs(_frame_step_out(beta) / beta - float(value)) <= 0.5 * 10**-digits

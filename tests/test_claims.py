"""The claims checklist (swimcore/claims.py) and the evidence behind it (evidence.py):
verdict semantics, deciders that fail when a point fails, and the evidence cross-checked
against a second method."""
import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from generated.model import rhs
from generated.small_phi import rhs_theta_equation
from swimcore.paper import claims as C
from swimcore.paper.claims import bifurcations as CB
from swimcore.paper.claims import orbits as CO
from swimcore.paper.claims import rules as CR
from swimcore.paper.claims import speed as CS
from swimcore.paper import evidence as E
from swimcore.dynamics import reference as ref
from swimcore.approximations.hbnum import harmonic_balance_orbit
from swimcore.dynamics.orbits import find_orbit
from swimcore.model.params import Params

ROOT = Path(__file__).resolve().parents[1]


def test_graded_verdicts():
    assert CR.graded([True, True]) == "supported"
    assert CR.graded([True, False]) == "partly supported"
    assert CR.graded([False, False]) == "not supported"
    assert CR.graded([False, True], [True, False]) == "not supported"   # fails where decided
    assert CR.graded([True, True], [True, False]) == "partly supported"
    assert CR.graded([True], [False]) == "undecided"
    assert CR.graded([]) == "undecided"


def test_intervals_name_the_part():
    x = np.array([1.0, 2.0, 3.0, 4.0, 5.0])
    assert CR.intervals(x, [False, True, True, False, True], "omega") == "omega in [2, 3] U 5"
    assert CR.intervals(x, [False] * 5, "omega") == "nowhere in omega"


def test_every_claim_is_stated_and_the_committed_verdicts_cover_them():
    assert len(C.CLAIMS) >= 14
    ids = [c.id for c in C.CLAIMS]
    assert len(set(ids)) == len(ids)
    for c in C.CLAIMS:
        assert c.words and c.where and c.threshold and c.region, c.id
    committed = json.loads((ROOT / "results" / "verdicts.json").read_text())
    assert set(committed) == set(ids)
    assert set(committed.values()) <= set(C.VERDICTS)


def _fig3(asymptotic, value, part):
    n = len(value)
    return {"boundary": {"omega": list(np.linspace(1, 20, n)), "value": value,
                         "asymptotic": asymptotic, "hb": asymptotic, "part": part,
                         "criticality_coefficient": [-1.0] * n, "criticality_error": [0.1] * n},
            "plot_window": {"omega": [0.0, 100.0], "value": [0.0, 2.0]}}


def test_eq20_decider_counts_a_point_without_a_root_as_a_failure():
    ok = _fig3([1.0, 1.01, 0.99], [1.0, 1.0, 1.0], ["lower"] * 3)
    data = {"fig3": {"a": ok, "b": ok}}
    assert CB._eq20(data)[0] == "supported"
    data["fig3"]["b"] = _fig3([1.0, math.nan, 1.2], [1.0, 1.0, 1.0], ["lower", "upper", "upper"])
    verdict, text = CB._eq20(data)
    assert verdict == "partly supported" and "1 points without a root" in text
    bad = _fig3([math.nan] * 3, [1.0] * 3, ["lower"] * 3)
    assert CB._eq20({"fig3": {"a": bad, "b": bad}})[0] == "not supported"


def test_subcritical_decider_separates_supercritical_from_undetermined():
    f3 = _fig3([1.0] * 3, [1.0] * 3, ["lower"] * 3)
    data = {"fig3": {"a": f3, "b": f3}, "fig4": {"a": {"pitchfork_list": [
        {"value": 1.0, "coefficient": -0.5, "coefficient_error": 1e-3}]}}}
    assert CO._subcritical(data)[0] == "supported"
    data["fig4"]["a"]["pitchfork_list"].append({"value": 2.0, "coefficient": 1e-4,
                                                "coefficient_error": 1e-3})
    verdict, text = CO._subcritical(data)
    assert verdict == "partly supported" and "1 undetermined" in text
    data["fig4"]["a"]["pitchfork_list"][-1]["coefficient"] = 0.3
    assert "1 supercritical" in CO._subcritical(data)[1]


def test_stability_margin_leaves_rho_near_one_undecided():
    holds, decided = CR._stability([0.5, 1 - 1e-9, 1.5, None], True)
    assert list(decided) == [True, False, True, False]
    assert list(holds) == [True, False, False, False]


def test_static_instability_against_finite_differences():
    """Sec. 1: the eigenvalues at beta = 0 from the generated Jacobian (evidence.py) against
    central differences of the generated right-hand side."""
    data = {}
    E.static_stability(data)
    h = 1e-6
    for g, back, fwd in zip(data["static"]["gamma"], data["static"]["backward_max_real"],
                            data["static"]["forward_max_real"]):
        for theta, want in ((math.pi, back), (0.0, fwd)):
            J = np.empty((2, 2))
            for j in range(2):
                e = np.zeros(2)
                e[j] = h
                J[:, j] = (np.array(rhs(0.0, theta + e[0], e[1], 0.0, g, 1.0)[:2])
                           - np.array(rhs(0.0, theta - e[0], -e[1], 0.0, g, 1.0)[:2])) / (2 * h)
            assert np.linalg.eigvals(J).real.max() == pytest.approx(want, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize("params,branch", [(Params(1.1, 1.0, 2.5), "backward"),
                                           (Params(1.0, 0.06, 12.4), "forward")])
def test_eq8_solution_is_a_periodic_orbit_of_eq8(params, branch):
    """The N-harmonic solution of Eq. 8 that small_phi compares with Eq. 4, against a direct
    time integration of Eq. 8 (scipy) from its own initial condition."""
    sol = harmonic_balance_orbit(params, E.SMALL_PHI_HARMONICS[1], branch, model="eq8")
    assert sol.converged
    m = 64
    th = E._eq8_theta(sol, m)
    c = sol.coefficients[0]
    w = params.omega
    thd0 = sum(k * w * c[2 * k] for k in range(1, (len(c) - 1) // 2 + 1))
    T = 2 * math.pi / w
    ivp = solve_ivp(lambda t, y: rhs_theta_equation(t, y[0], y[1], *params.as_tuple()),
                    (0, T), [th[0], thd0], method="DOP853", rtol=1e-12, atol=1e-12,
                    t_eval=np.arange(m) * T / m)
    assert np.max(np.abs(ivp.y[0] - th)) < 1e-6


def test_first_harmonic_amplitude_against_scipy():
    """hb_symmetric's numerical amplitude against the scipy reference orbit's (FFT)."""
    data = {"fig4": {"a": {"vary": "beta", "fixed": {"gamma": 0.1, "omega": 2.0},
                           "window": [0.5, 2.0]}}}
    E.hb_symmetric(data)
    v = data["hb_symmetric"]["a"]
    for x, amp in list(zip(v["values"], v["numeric_amplitude"]))[::4]:
        p = Params(x, 0.1, 2.0)
        z, *_ = ref.find_orbit(find_orbit(p, "backward").z0 + 1e-3, *p.as_tuple())
        m = 128
        T = 2 * math.pi / p.omega
        th = ref.flow(z, T, *p.as_tuple(), t_eval=np.arange(m) * T / m).y[0]
        assert 2 * abs(np.fft.rfft(th)[1]) / m == pytest.approx(amp, rel=1e-7)


def _speed_grid(ratio):
    betas, gammas = (1.0, 2.0), (0.1, 0.3)
    cells = [(b, g) for b in betas for g in gammas]
    opt = {"forward": {"V": 1.0}, "backward": {"V": -1.1}}
    return {"speed_grid": {"beta": [b for b, _ in cells], "gamma": [g for _, g in cells],
                           "ratio_stable": [ratio[c] for c in cells]},
            "fig5": {"a": {"optima": opt}, "b": {"optima": opt}}}


def test_amplified_compares_only_cells_with_a_stable_backward_orbit():
    data = _speed_grid({(1.0, 0.1): 1.1, (1.0, 0.3): 1.2, (2.0, 0.1): 1.05, (2.0, 0.3): 0.0})
    by_id = {c.id: c for c in C.CLAIMS}
    beta = by_id["faster_amplified_beta"].decide(data)
    gamma = by_id["faster_amplified_gamma"].decide(data)
    # in beta: (1, 0.1) -> (2, 0.1) falls; (1, 0.3) -> (2, 0.3) cannot be compared
    assert beta[0] == "not supported" and "1 pairs have a cell without" in beta[1]
    assert gamma[0] == "partly supported"          # grows at beta 1; not comparable at 2
    faster = CS._faster(data)
    assert faster[0] == "partly supported" and "no stable backward orbit at 1" in faster[1]


def test_eq15_decider_leaves_points_without_either_root_undecided():
    f3 = _fig3([math.nan, 1.0], [1.0, 1.0], ["lower"] * 2)
    f3["boundary"]["hb"] = [math.nan, 1.001]
    f3["vary"] = "beta"
    assert CB._eq15({"fig3": {"a": f3, "b": f3}})[0] == "partly supported"
    f3["boundary"]["hb"] = [math.nan, 1.5]
    assert CB._eq15({"fig3": {"a": f3, "b": f3}})[0] == "not supported"

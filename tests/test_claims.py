"""The claims checklist (swimcore/paper/claims/__init__.py) and the evidence behind it
(swimcore/paper/evidence.py): verdict semantics, deciders that fail when a point fails, and
the evidence cross-checked against a second method."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import swimcore
from generated.model import rhs
from generated.small_phi import rhs_theta_equation
from swimcore.approximations.hbnum import harmonic_balance_orbit
from swimcore.dynamics import reference as ref
from swimcore.dynamics.orbits import find_orbit
from swimcore.model.params import Params
from swimcore.paper import claims as C
from swimcore.paper import evidence as E
from swimcore.paper.claims import bifurcations as CB
from swimcore.paper.claims import orbits as CO
from swimcore.paper.claims import rules as CR
from swimcore.paper.claims import speed as CS

ROOT = Path(__file__).resolve().parents[1]


def test_graded_verdicts():
    assert CR.graded([True, True]) == "supported"
    assert CR.graded([True, False]) == "partly supported"
    assert CR.graded([False, False]) == "not supported"
    assert CR.graded([False, True], [True, False]) == "not supported"  # fails where decided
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
    return {
        "boundary": {
            "omega": list(np.linspace(1, 20, n)),
            "value": value,
            "asymptotic": asymptotic,
            "hb": asymptotic,
            "part": part,
            "criticality_coefficient": [-1.0] * n,
            "criticality_error": [0.1] * n,
            "criticality": ["subcritical"] * n,
            "criticality_method": ["normal form"] * n,
        },
        "plot_window": {"omega": [0.0, 100.0], "value": [0.0, 2.0]},
    }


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
    pf = {"value": 1.0, "coefficient": -0.5, "coefficient_error": 1e-3, "criticality": "x"}
    data = {"fig3": {"a": f3, "b": f3}, "fig4": {"a": {"pitchfork_list": [pf]}}}
    assert CO._subcritical(data)[0] == "supported"
    # within twice its error of 0 the normal form decides nothing: the branches' side does
    data["fig4"]["a"]["pitchfork_list"].append(
        {"value": 2.0, "coefficient": 6.27e4, "coefficient_error": 5.5e4, "criticality": "?"}
    )
    verdict, text = CO._subcritical(data)
    assert verdict == "partly supported" and "1 undetermined" in text
    data["fig4"]["a"]["pitchfork_list"][-1]["criticality"] = "subcritical"
    verdict, text = CO._subcritical(data)
    assert verdict == "supported" and "1 of them by the second method" in text
    data["fig4"]["a"]["pitchfork_list"][-1].update(coefficient=0.3, coefficient_error=1e-3)
    assert "1 supercritical" in CO._subcritical(data)[1]
    # on Fig. 3 the boundary's own decided criticality (normal form or the flow)
    data["fig4"]["a"]["pitchfork_list"].pop()
    f3 = _fig3([1.0] * 3, [1.0] * 3, ["lower"] * 3)
    f3["boundary"]["criticality"][1] = "undecided"
    data["fig3"]["a"] = f3
    assert CO._subcritical(data)[0] == "partly supported"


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
    for g, back, fwd in zip(
        data["static"]["gamma"],
        data["static"]["backward_max_real"],
        data["static"]["forward_max_real"],
    ):
        for theta, want in ((math.pi, back), (0.0, fwd)):
            J = np.empty((2, 2))
            for j in range(2):
                e = np.zeros(2)
                e[j] = h
                J[:, j] = (
                    np.array(rhs(0.0, theta + e[0], e[1], 0.0, g, 1.0)[:2])
                    - np.array(rhs(0.0, theta - e[0], -e[1], 0.0, g, 1.0)[:2])
                ) / (2 * h)
            assert np.linalg.eigvals(J).real.max() == pytest.approx(want, rel=1e-6, abs=1e-9)


@pytest.mark.parametrize(
    "params,branch", [(Params(1.1, 1.0, 2.5), "backward"), (Params(1.0, 0.06, 12.4), "forward")]
)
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
    ivp = solve_ivp(
        lambda t, y: rhs_theta_equation(t, y[0], y[1], *params.as_tuple()),
        (0, T),
        [th[0], thd0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        t_eval=np.arange(m) * T / m,
    )
    assert np.max(np.abs(ivp.y[0] - th)) < 1e-6


def test_first_harmonic_amplitude_against_scipy():
    """hb_symmetric's numerical amplitude against the scipy reference orbit's (FFT)."""
    data = {
        "fig4": {"a": {"vary": "beta", "fixed": {"gamma": 0.1, "omega": 2.0}, "window": [0.5, 2.0]}}
    }
    E.hb_symmetric(data)
    v = data["hb_symmetric"]["a"]
    for x, amp in list(zip(v["values"], v["numeric_amplitude"]))[::4]:
        p = Params(x, 0.1, 2.0)
        z, *_ = ref.find_orbit(find_orbit(p, "backward").z0 + 1e-3, *p.as_tuple())
        m = 128
        T = 2 * math.pi / p.omega
        th = ref.flow(z, T, *p.as_tuple(), t_eval=np.arange(m) * T / m).y[0]
        assert 2 * abs(np.fft.rfft(th)[1]) / m == pytest.approx(amp, rel=1e-7)


def _speed_grid(ratio, ratio_any=None):
    betas, gammas = (1.0, 2.0), (0.1, 0.3)
    ratio_any = ratio if ratio_any is None else ratio_any
    cells = [(b, g) for b in betas for g in gammas]
    opt = {"forward": {"V": 1.0}, "backward": {"V": -1.1}}
    return {
        "speed_grid": {
            "beta": [b for b, _ in cells],
            "gamma": [g for _, g in cells],
            "ratio_stable": [ratio[c] for c in cells],
            "ratio_any": [ratio_any[c] for c in cells],
        },
        "fig5": {"a": {"optima": opt}, "b": {"optima": opt}},
    }


def _grid(ratio, ratio_any=None):
    betas, gammas = (1.0, 2.0, 4.0), (0.1, 0.3)
    ratio_any = ratio if ratio_any is None else ratio_any
    cells = [(b, g) for b in betas for g in gammas]
    opt = {"forward": {"V": 1.0}, "backward": {"V": -1.1}}
    return {
        "speed_grid": {
            "beta": [b for b, _ in cells],
            "gamma": [g for _, g in cells],
            "ratio_stable": [ratio[c] for c in cells],
            "ratio_any": [ratio_any[c] for c in cells],
        },
        "fig5": {"a": {"optima": opt}, "b": {"optima": opt}},
    }


def test_amplified_is_the_joint_change_and_vacuous_pairs_are_not_counted():
    """'amplified for larger beta and gamma' compares cells with both larger; the ratio
    falling with beta alone (as it must when gamma / beta -> 0) does not count; a pair with
    a cell without a stable backward orbit is vacuous: not counted, not a failure."""
    ratio = {
        (1.0, 0.1): 1.1,
        (1.0, 0.3): 1.2,
        (2.0, 0.1): 1.05,
        (2.0, 0.3): 1.3,
        (4.0, 0.1): 1.0,
        (4.0, 0.3): 0.0,
    }
    verdict, text = CS._faster_amplified(_grid(ratio))
    # (1, 0.1) -> (2, 0.3) grows; (1, 0.1) -> (4, 0.3) and (2, 0.1) -> (4, 0.3) vacuous
    assert verdict == "supported" and "grows on 1 of 1" in text
    assert "2 pairs have a cell without" in text
    ratio[(4.0, 0.3)] = 1.4
    assert CS._faster_amplified(_grid(ratio))[0] == "supported"  # though it falls in beta
    ratio[(2.0, 0.3)] = 1.0
    assert CS._faster_amplified(_grid(ratio))[0] == "partly supported"
    assert "(1, 0.1) -> (2, 0.3): 1.1000 -> 1.0000" in CS._faster_amplified(_grid(ratio))[1]


def test_backward_faster_reads_every_backward_orbit_fig5_draws():
    """The sentence cites Fig. 5, which draws the unstable backward orbits too: a cell
    without a stable backward orbit is decided on its fastest backward orbit (faster there:
    supported), and a cell where every backward orbit is slower fails."""
    stable = {
        (1.0, 0.1): 1.1,
        (1.0, 0.3): 0.0,
        (2.0, 0.1): 1.05,
        (2.0, 0.3): 1.3,
        (4.0, 0.1): 1.01,
        (4.0, 0.3): 0.0,
    }
    every = {**stable, (1.0, 0.3): 1.6, (4.0, 0.3): 2.1}
    verdict, text = CS._faster(_grid(stable, every))
    assert verdict == "supported" and "faster at 6 of 6 cells" in text
    assert "(4, 0.3): 2.10000 (none stable)" in text
    every[(4.0, 0.3)] = 0.9
    assert CS._faster(_grid(stable, every))[0] == "partly supported"
    assert CS._faster(_grid(stable, dict.fromkeys(every, 0.9)))[0] == "not supported"


def test_vacuous_points_are_not_counted():
    """A point where the claim does not apply is not a point where it fails: left out, so
    a claim that holds wherever it applies is supported (there)."""
    h, d = CR.vacuous([True, False, True], [True, True, True], [True, True, False])
    assert list(h) == [True, False] and list(d) == [True, True]
    assert CR.graded(h, d) == "partly supported"
    assert CR.graded(*CR.vacuous([True, True], [True, True], [True, False])) == "supported"
    assert CR.graded(*CR.vacuous([True, False], [True, True], [True, False])) == "supported"
    assert CR.graded(*CR.vacuous([False, False], [True, True], [False, False])) == "undecided"


def test_eq27_backward_faster_is_supported_where_it_applies():
    """Points with omega <= 1 lie outside the scaling (omega > 1): not counted."""
    w = np.array([0.5, 0.8, 2.0, 5.0, 10.0])
    fwd = {"values": list(w), "eq27": list(0.1 * np.ones(5))}
    bwd = {"values": list(w), "eq27": [-0.05, -0.05, -0.12, -0.13, -0.11]}
    data = {"fig5": {"a": {"curves": {"forward": fwd, "backward": bwd}}}}
    verdict, text = CS._eq27_backward_faster(data)
    assert verdict == "supported" and "at 3 of 3 points" in text and "2 below" in text
    bwd["eq27"][3] = -0.05
    assert CS._eq27_backward_faster(data)[0] == "partly supported"


def test_hb_transitions_leaves_a_pitchfork_below_omega_1_uncounted():
    """The Fig. 4(c) pitchfork at omega 0.579 lies outside the harmonic balance's regime
    (omega > 1, Sec. 3.2.2): named, not counted; one inside that misses by 26 % fails."""

    def pf(value, hb):
        return {"value": value, "hb": hb, "asymptotic": hb}

    data = {
        "fig4": {
            "b": {"fixed": {"beta": 1.0, "omega": 10.0}, "pitchfork_list": [pf(0.0736, 0.0729)]},
            "c": {
                "fixed": {"beta": 1.0, "gamma": 0.06},
                "pitchfork_list": [pf(0.5786, 0.4277), pf(12.425, 12.357)],
            },
        }
    }
    verdict, text = CB._hb_transitions(data)
    assert verdict == "supported" and "outside the regime, not counted" in text
    data["fig4"]["b"]["pitchfork_list"][0]["hb"] = 0.054
    assert CB._hb_transitions(data)[0] == "partly supported"


def _fig5c(beta, X, eq27, gamma=0.1):
    curve = {"values": list(beta), "X": list(X), "eq27": list(np.array(eq27) / (2 * math.pi / 2.0))}
    return {
        "fig5": {
            "c": {
                "fixed": {"omega": 2.0, "gamma": gamma},
                "curves": {"forward": curve, "backward": curve},
            }
        }
    }


def test_eq27_displacement_leaves_points_outside_the_scaling_uncounted():
    """Points with beta <= gamma are outside gamma << beta: not counted, not failures; the
    agreement's end is where it stops going up from where it holds."""
    beta = np.array([0.05, 0.08, 0.3, 1.0, 1.4, 1.8, 3.0])
    X = -(beta**2)
    eq = X * np.array([1.5, 1.5, 1.01, 1.02, 1.03, 1.3, 2.0])
    verdict, text = CS._eq27_x(_fig5c(beta, X, eq))
    assert verdict == "supported" and "2 points" in text and "ends at beta = 1.8" in text
    # inside the scaling a 5 % miss below 1.5 fails
    eq[2] = X[2] * 1.2
    assert "ends at beta = 1.8" in CS._eq27_x(_fig5c(beta, X, eq))[1]
    assert CS._eq27_x(_fig5c(beta, X, eq))[0] == "partly supported"


def test_eq27_diverges_is_growth_on_the_axis_scale_not_at_each_step():
    beta = np.linspace(1.5, 6.0, 46)
    X = -np.ones_like(beta)
    dev = 0.1 * beta**2
    dev[30] = dev[29] * 0.99  # one step falls: the trend still grows
    verdict, _ = CS._eq27_diverges(_fig5c(beta, X, X * (1 + dev)))
    assert verdict == "supported"
    dev[-1] = 0.05  # at the end below its value at half the beta
    assert CS._eq27_diverges(_fig5c(beta, X, X * (1 + dev)))[0] == "partly supported"


def test_small_phi_outside_the_small_angle_regime_is_not_counted():
    s = {
        "labels": ["a", "b", "c"],
        "error": [0.01, 0.5, 0.02],
        "converged": [True] * 3,
        "phi_max": [0.2, 1.8, 0.3],
    }
    verdict, text = CB._small_phi({"small_phi": s})
    assert verdict == "supported" and "within 5 % at 2 of 2" in text
    s["error"][2] = 0.2
    assert CB._small_phi({"small_phi": s})[0] == "partly supported"
    s["phi_max"][1] = 0.2
    assert CB._small_phi({"small_phi": s})[0] == "partly supported"  # b now fails too
    s["error"] = [0.01, 0.02, 0.03]
    assert CB._small_phi({"small_phi": s})[0] == "supported"


def test_hb_symmetric_branch_is_theta_mean_where_the_solution_exists():
    v = {
        "vary": "beta",
        "values": [1.0, 2.0],
        "hb_amplitude": [0.3, 0.5],
        "numeric_amplitude": [0.3, 0.9],
        "numeric_theta_mean": [math.pi, math.pi],
    }
    data = {"hb_symmetric": {"a": v}}
    assert CB._hb_symmetric(data)[0] == "supported"  # the amplitude is not the claim
    v["hb_amplitude"][1] = math.nan
    assert CB._hb_symmetric(data)[0] == "partly supported"
    assert "within 5 % at 1 of 2" in CB._hb_amplitude(data)


def test_pitchfork_multiplier_must_cross_at_plus_one():
    rows = [{"figure": "4(a)", "value": 1.0, "leading": [[0.99, 0.0], [1.01, 0.0]]}]
    assert CO._pitchfork_multiplier({"pitchfork_multipliers": rows})[0] == "supported"
    rows.append({"figure": "4(b)", "value": 2.0, "leading": [[-0.99, 0.0], [-1.01, 0.0]]})
    assert CO._pitchfork_multiplier({"pitchfork_multipliers": rows})[0] == "partly supported"
    rows[1]["leading"] = [[0.7, 0.7], [0.72, 0.72]]  # a complex pair crossing
    assert CO._pitchfork_multiplier({"pitchfork_multipliers": rows})[0] == "partly supported"
    rows.pop(0)
    assert CO._pitchfork_multiplier({"pitchfork_multipliers": rows})[0] == "not supported"


def test_pitchfork_multipliers_against_scipy():
    """The leading multiplier beside Fig. 4(a)'s pitchfork (evidence.py) against the scipy
    reference orbit's monodromy."""
    data = {
        "fig4": {
            "a": {
                "vary": "beta",
                "fixed": {"gamma": 0.1, "omega": 2.0},
                "pitchfork_list": [{"value": 0.9242548659}],
            }
        }
    }
    E.pitchfork_multipliers(data)
    lead = data["pitchfork_multipliers"][0]["leading"]
    for (re, im), s in zip(lead, (1 - 1e-3, 1 + 1e-3)):
        p = Params(0.9242548659 * s, 0.1, 2.0)
        _, m, *_ = ref.find_orbit(find_orbit(p, "backward").z0 + 1e-4, *p.as_tuple())
        k = np.argmax(np.abs(m))
        assert complex(re, im) == pytest.approx(complex(m[k]), abs=1e-6)


def test_eq8_linearisation_and_monodromy_against_closed_form_and_scipy():
    """Eq. 8 at beta = 0 (evidence.kapitza): eigenvalues of the linearisation at 0 and pi
    against the roots of lambda^2 + (12 +- 15 gamma / 4) lambda +- 9 gamma; Eq. 8's
    monodromy (Runge-Kutta with variational equations) against central differences of a
    scipy integration of Eq. 8."""
    for g in (0.01, 1.0, 10.0):
        p = Params(0.0, g, 1.0)
        for theta, sgn in ((0.0, 1), (math.pi, -1)):
            want = np.sort(np.roots([1, 12 + sgn * 15 * g / 4, sgn * 9 * g]).real)
            got = np.sort(np.linalg.eigvals(E._eq8_jacobian(theta, p)).real)
            np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-8)
    p = Params(1.0, 0.06, 5.0)
    z = E.eq8_orbit_start(p, "backward")
    M = E.eq8_monodromy(z[0], z[1], *p.as_tuple(), 4000)
    T, h = 2 * math.pi / p.omega, 1e-5

    def flow(y0):
        return solve_ivp(
            lambda t, y: rhs_theta_equation(t, y[0], y[1], *p.as_tuple()),
            (0, T),
            y0,
            method="DOP853",
            rtol=1e-12,
            atol=1e-12,
        ).y[:, -1]

    fd = np.column_stack(
        [(flow(np.add(z, e)) - flow(np.subtract(z, e))) / (2 * h) for e in ((h, 0.0), (0.0, h))]
    )
    np.testing.assert_allclose(M, fd, atol=1e-6)
    np.testing.assert_allclose(flow(np.array(z)), z, atol=1e-6)  # a periodic orbit


def test_kapitza_decider():
    k = {
        "forward_max_real": [-1.0, -2.0],
        "backward_max_real": [0.5, 1.0],
        "omega": [1.0, 2.0, 3.0],
        "forward_rho": [0.5, 0.6, 0.7],
        "backward_rho": [1.2, 0.9, 0.8],
    }
    assert CB._kapitza({"kapitza": k})[0] == "supported"
    k["backward_rho"] = [0.7, 0.9, 0.8]  # no transition of the backward orbit
    assert CB._kapitza({"kapitza": k})[0] == "partly supported"
    k["forward_rho"][0] = 1.5
    assert "stable at 2 of 3" in CB._kapitza({"kapitza": k})[1]


def test_fastest_stable_speed_is_located_on_the_stability_boundary():
    """Where the backward optimum over omega is unstable ((beta, gamma) = (4, 1)), the
    fastest stable speed is the constrained optimum, on the stability boundary: against the
    boundary located by bisection on the branch (brentq on log rho), a second method."""
    from scipy.optimize import brentq

    br = E._branch(Params(4.0, 1.0, 30.0), "omega", 0.7, "backward")
    got = E._fastest_stable(br, (0.7, 30.0))
    st = np.asarray(br.stable, bool)
    V = np.abs(br.V)
    assert got >= V[st].max()
    k = int(np.flatnonzero(st)[np.argmax(V[st])])
    j = k + 1 if k + 1 < len(st) and not st[k + 1] else k - 1
    lo, hi = sorted((br.values[k], br.values[j]))

    def log_rho(w):
        return math.log(find_orbit(Params(4.0, 1.0, w), "backward").spectral_radius)

    wc = brentq(log_rho, lo, hi, xtol=1e-12)
    want = abs(find_orbit(Params(4.0, 1.0, wc), "backward").V)
    assert got == pytest.approx(want, rel=1e-5)


def test_findings_are_not_claims_and_the_report_holds_them():
    """What the paper does not claim is a finding (no verdict), under 'Findings beyond the
    paper', with any section added to it (the hook for the lead's sections)."""
    ids = {c.id for c in C.CLAIMS}
    moved = {
        "gamma_sensitive_speed",
        "small_beta_speed",
        "linear_response_transition",
        "hb_first_harmonic",
        "eq27_ratio",
    }
    assert not moved & ids and moved <= {f.id for f in C.FINDINGS_BEYOND}
    assert {
        "faster_amplified",
        "optimum_displacement_omega",
        "eq27_very_large",
        "pitchfork_multiplier",
        "kapitza_eq8",
        "eq27_backward_faster",
        "realistic_parameters",
    } <= ids
    from swimcore.paper.claims.report import report

    data = {
        "fig4": {},
        "fig5": {t: {"optima": {}} for t in "abc"},
        "fig2": {
            t: {
                k: {"V": 0.0, "spectral_radius": 0.5, "stable": True}
                for k in ("forward", "backward")
            }
            for t in "ab"
        },
        "atlas": {
            "gammas": [0.0],
            "grid": [2, 2],
            "seconds": 0.0,
            "forward_converged_fraction": 1.0,
            "backward_converged_fraction": 1.0,
        },
        "basins": {"grid": [2, 2], "seconds": 0.0, "fractions": {}},
    }
    data["fig2"]["b"]["asymmetric"] = []
    row = {
        "id": "x",
        "where": "w",
        "claim": "c",
        "threshold": "t",
        "region": "r",
        "reading": "read so",
        "verdict": "supported",
        "evidence": "e",
    }
    text = report(data, [row], "quick", 1.0, [("A section", "its text")])
    assert "## How each sentence is read" in text and "- `x`: read so." in text
    assert (
        text.index("## Findings beyond the paper")
        < text.index("### A section")
        < text.index("its text")
    )


def test_eq15_decider_leaves_points_without_either_root_undecided():
    f3 = _fig3([math.nan, 1.0], [1.0, 1.0], ["lower"] * 2)
    f3["boundary"]["hb"] = [math.nan, 1.001]
    f3["vary"] = "beta"
    assert CB._eq15({"fig3": {"a": f3, "b": f3}})[0] == "partly supported"
    f3["boundary"]["hb"] = [math.nan, 1.5]
    assert CB._eq15({"fig3": {"a": f3, "b": f3}})[0] == "not supported"


def test_optimum_beyond_the_paper_section_and_figure(tmp_path):
    """The 'beyond the paper' optimum: a row per beta in the report's
    section, the ratio as computed, the figure written; and FIGURES lists it."""
    from swimcore.paper import beyond as B
    from swimcore.paper.reproduce import BEYOND, FIGURES

    def trace(V, g):
        return {
            "V": V,
            "gamma": [g] * 2,
            "omega": [2.0, 4.0],
            "active": [["stability"], []],
            "converged": [True, True],
            "stability_changes": [{"between": [1.0, 2.0], "stability": "inactive"}],
        }

    r = {
        "beta": [1.0, 2.0],
        "bounds": B.BOUNDS,
        "backward": trace([0.04, 0.13], 0.1),
        "forward": trace([0.039, 0.12], 0.005),
        "backward_unconstrained": trace([0.05, 0.14], 1.0),
        "forward_unconstrained": trace([0.039, 0.12], 0.005),
        "ratio_stable": [0.04 / 0.039, 0.13 / 0.12],
        "ratio_unconstrained": [0.05 / 0.039, 0.14 / 0.12],
    }
    _title, text = B.optimum_section({"optimum_beyond": r})
    assert text.count("\n| ") == 2 + 2 - 1 and "| 1 | 0.04 |" in text
    assert "2.6 to 8.3 %" in text and "inactive between beta = 1 and 2" in text
    from swimcore.paper import figures as F

    F.save(B._figure(r), tmp_path, "optimum")
    assert (tmp_path / "optimum.png").stat().st_size > 0
    from swimcore.paper import reproduce

    assert "optimum" in FIGURES and any(step == "optimum_beyond" for _, step, _ in BEYOND)
    assert reproduce.optimum_beyond is B.optimum_beyond
    assert reproduce.optimum_section is B.optimum_section


def test_every_step_of_the_reproduction_is_a_function_of_reproduce():
    from swimcore.paper import reproduce as R

    assert len(set(R.STEP_NAMES)) == len(R.STEP_NAMES)
    for name in R.STEP_NAMES:
        assert callable(getattr(R, name)), name
    for _, _, section in R.BEYOND:
        assert callable(getattr(R, section)), section


def test_attractor_survey_section_reports_the_fig2_attractors():
    """The quick survey finds Fig. 2(b)'s two symmetric orbits with the basin shares that
    swimcore.maps.basins gives on the same 24 x 24 grid (a second method), and says the
    quick run has no atlas."""
    from swimcore.maps.basins import basins
    from swimcore.paper import attractor_survey as S

    data = {"mode": "quick"}
    S.attractor_survey(None, None, data)
    p = data["attractor_survey"]["points"]["Fig. 2(b)"]
    shares = {a["branch"]: a["basin_share"] for a in p["attractors"]}
    assert set(shares) == {"backward", "forward"}
    b = basins(swimcore.Params(10.0, 1.0, 10.0), grid=24, progress=False)
    assert shares["backward"] == pytest.approx(b.fractions()["backward"], abs=1e-12)
    title, text = S.section(data)
    assert "attractor" in title
    assert f"{100 * shares['backward']:.1f} %" in text and "full run adds" in text

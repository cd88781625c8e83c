"""The criticality of the backward orbit's pitchfork by three methods: the numerical normal
form (normal_form.pitchfork_coefficient, deciding only beyond twice its error), the flow
beside the transition (normal_form.simulated_criticality) and the first-harmonic balance
in closed form (harmonic.criticality_hb)."""

import math

import numpy as np
import pytest

from generated import harmonic_balance as gen_hb
from swimcore.approximations.harmonic import criticality_hb
from swimcore.bifurcations.branches import transition_numeric
from swimcore.bifurcations.normal_form import (
    criticality,
    null_vector,
    pitchfork_coefficient,
    simulated_criticality,
)
from swimcore.maps.gamma0 import gamma_c
from swimcore.model.params import Params


def test_a_coefficient_decides_only_beyond_twice_its_error():
    assert criticality(6.27e4, 5.5e4) == "undecided"  # beta 6, omega 0.5
    assert criticality(-3.0, 1.4) == "subcritical"
    assert criticality(3.0, 1.4) == "supercritical"
    assert criticality(3.0, 1.6) == "undecided"
    assert criticality(math.nan, 1.0) == criticality(1.0, math.inf) == "undecided"
    assert criticality(None, None) == "undecided"


def _pitchfork(params, vary):
    """The pitchfork of the backward orbit near params' ``vary``: (params there, normal
    form, the coefficient in the coordinate along theta, c / q_theta^2)."""
    near = getattr(params, vary)
    sp = transition_numeric(params, vary, near, "backward")["special_point"]
    p = params.replace(**{vary: sp["value"]})
    nf = pitchfork_coefficient(p, sp, "backward")
    return p, nf, nf["criticality_coefficient"] / null_vector(p, sp)[0] ** 2


#: the Fig. 4 pitchforks inside the harmonic balance's regime (omega > 1)
FIG4 = [
    (Params(0.9243, 0.1, 2.0), "beta"),
    (Params(1.0, 0.0736, 10.0), "gamma"),
    (Params(1.0, 0.06, 12.43), "omega"),
]


@pytest.mark.parametrize(("params", "vary"), FIG4)
def test_the_flow_beside_the_pitchfork_agrees_with_the_normal_form(params, vary):
    """Where the normal form decides (|c| ~ 1e3 errors at Fig. 4's pitchforks), the
    iterates started beside the unstable orbit withdraw from it as it says: both
    subcritical."""
    p, nf, _ = _pitchfork(params, vary)
    assert nf["normal_form_criticality"] == "subcritical"
    sim = simulated_criticality(p, vary, getattr(p, vary))
    assert sim["simulated_criticality"] == "subcritical"
    assert sim["asymmetry"] > 0.3


def test_first_harmonic_balance_holds_a0_only_as_a0_squared():
    """criticality_hb reads M1, N1's a0^2 coefficient as their difference at a0 = 1 and 0
    (Eq. 12: M1, N1 hold a0 only as a0^2)."""
    a1, b1, p = -0.3, -0.2, (1.0, 0.1, 2.0)
    r = [np.array(gen_hb.hb1_residual(a0, a1, b1, *p))[1:] for a0 in (0.0, 1.0, -2.0, 0.5)]
    assert np.allclose(r[2] - r[0], 4 * (r[1] - r[0]), rtol=1e-12, atol=1e-14)
    assert np.allclose(r[3] - r[0], 0.25 * (r[1] - r[0]), rtol=1e-12, atol=1e-14)


def test_first_harmonic_cubic_coefficient_against_the_normal_form():
    """The closed-form cubic coefficient of the first-harmonic balance, c = g T / (2 D),
    against the numerical normal form in the same coordinate (along theta): within 1 %
    at small beta (0.2, omega 10: 0.5 % apart), within 25 % at Fig. 4's pitchforks
    (the first harmonic's place is 0.6-1 % off there), and always of the same sign."""
    p, nf, c = _pitchfork(Params(0.2, 0.0036, 10.0), "gamma")
    hb = criticality_hb(p, "gamma", p.gamma)
    assert hb["criticality"] == nf["normal_form_criticality"] == "subcritical"
    assert hb["c"] == pytest.approx(c, rel=0.01)
    for params, vary in FIG4:
        p, nf, c = _pitchfork(params, vary)
        hb = criticality_hb(p, vary, getattr(p, vary))
        assert hb["criticality"] == nf["normal_form_criticality"]
        assert hb["c"] == pytest.approx(c, rel=0.25)


def test_beta6_omega05_is_undecided_by_the_normal_form_and_subcritical_by_the_flow():
    """At beta 6, omega 0.5 the normal-form coefficient is 6.3e4 +- 5.5e4 (the half map's
    differences unresolved at every step): it decides nothing, and the flow decides: the
    iterates started beside the unstable orbit withdraw from it onto the forward orbit
    (mean theta ~ 0, pi from the backward one): subcritical."""
    r = gamma_c(Params(6.0, 0.0, 0.5), "backward", guess=1.944e-3)
    assert r["gamma_c"] == pytest.approx(1.944048894e-3, rel=1e-8)
    assert abs(r["criticality_coefficient"]) <= 2 * r["criticality_coefficient_error"]
    assert r["normal_form_criticality"] == "undecided"
    assert r["criticality"] == "subcritical" and r["criticality_method"] == "simulation"
    assert r["simulation"]["asymmetry"] > 3.0


def test_switch_branches_combines_the_branches_side_with_the_normal_form():
    """The side of the asymmetric branches decides where it is known; else the normal
    form where it decides; the two are compared where both decide."""
    from swimcore.bifurcations.asymmetric import _combined

    assert _combined("subcritical", "subcritical") == {
        "criticality": "subcritical",
        "criticality_method": "asymmetric branches",
        "criticality_agrees": True,
    }
    assert _combined("subcritical", "supercritical")["criticality_agrees"] is False
    got = _combined("undecided", "subcritical")
    assert got["criticality"] == "subcritical" and got["criticality_method"] == "normal form"
    assert got["criticality_agrees"] is None
    assert _combined("undecided", "undecided")["criticality"] == "undecided"


def test_a_curves_criticality_change_needs_both_sides_decided():
    """Along a pitchfork curve a sign change of c is a change of criticality only where c
    decides on both sides (|c| > 2 errors): from -10 +- 1 to 6.3e4 +- 5.5e4 (the noise of
    an unresolved half map at gamma -> 0) it is not one."""
    from types import SimpleNamespace

    from swimcore.bifurcations import curves
    from swimcore.numerics.continuation import ContinuationResult, Crossing, RawPoint

    def point(lam, c, e):
        info = SimpleNamespace(mesh=SimpleNamespace(K=1), nf=(c, e))
        return RawPoint(np.array([3.14, 0.0, 1.0]), lam, info, np.zeros(3), np.zeros(4))

    def coefficient(u, lam, info):
        return {"criticality_coefficient": info.nf[0], "criticality_coefficient_error": info.nf[1]}

    def curve(far):
        problem = SimpleNamespace(
            vary="gamma",
            over="omega",
            kind="pitchfork",
            branch="backward",
            criticality=True,
            test_names=("criticality change",),
            tangent_tests=(("turning point in omega", -1), ("turning point in gamma", -2)),
            vary_range=None,
            params=Params(6.0, 1.0, 1.0),
            coefficient=coefficient,
        )
        pts = [point(1.2, -10.0, 1.0), point(0.8, *far)]
        cross = Crossing("criticality change", 1, point(1.0, 1e-3, 0.5))
        return curves._make_curve(problem, ContinuationResult(pts, [cross], "end"))

    assert curve((8.0, 1.0)).special_points[0]["type"] == "criticality change"
    assert curve((6.27e4, 5.5e4)).special_points[0]["type"] == "criticality undetermined"


def test_simulated_criticality_refuses_what_it_cannot_use():
    p = Params(1.0, 0.0736, 10.0)
    with pytest.raises(ValueError, match="setting"):
        simulated_criticality(p, "gamma", 0.0736, radius_typo=0.3)
    with pytest.raises(ValueError, match="offset"):
        simulated_criticality(p, "gamma", 0.0736, offset=-1.0)
    with pytest.raises(ValueError, match="vary"):
        simulated_criticality(p, "delta", 0.0736)


@pytest.mark.parametrize(("start", "offset"), [(1e-6, 3e-2), (1e-8, 3e-3)])
def test_the_flows_verdict_does_not_hang_on_its_settings(start, offset):
    """At beta 6, omega 0.5 the iterates withdraw gradually (tens to hundreds of periods,
    as ln(radius / start) / ln rho) whatever the start and the offset."""
    g = 1.944048894e-3
    r = simulated_criticality(Params(6.0, g, 0.5), "gamma", g, start=start, offset=offset)
    assert r["simulated_criticality"] == "subcritical" and r["periods"] > 10


def test_no_start_beside_an_orbit_that_grazes_the_equilibria():
    """At beta / omega = 30 (gamma_c ~ 1e-7) the orbit passes within 1e-7 of theta =
    +-pi/2: a start small against that is below rounding, so the flow decides nothing."""
    g = 9.528e-8
    r = simulated_criticality(Params(6.0, g, 0.2), "gamma", g)
    assert r["simulated_criticality"].startswith("undecided (the orbit passes within")

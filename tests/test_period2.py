"""Period doubling switched to the period-2 branch and continued.  The paper's
swimmer has none in reach (its symmetric orbits cannot: M = M_half^2 has a real
multiplier -1 only as M = -I, with det M = 1, and the flow contracts areas; the scanned
period-1 orbits of the model family have no negative multiplier beyond 1e-20), so the
machinery is checked on a map that has one: the forced damped pendulum of
test_attractors (period-1 -> period-2 at A ~ 1.0664 -> period-4 at A ~ 1.0793, Baker and
Gollub), each result against scipy's flow (the second method)."""

import math

import numpy as np
import pytest
from scipy.optimize import fsolve

from swimcore import Params
from swimcore.bifurcations.branches import continue_branch
from swimcore.bifurcations.period2 import (
    PeriodTwoProblem,
    StroboscopicFamily,
    SwimmerFamily,
    continue_period1,
    period2_branch,
    switch_period2,
)
from swimcore.maps.strobe import SwimmerMap
from tests.test_attractors import Pendulum, _flow

A0, A1, A2 = 1.05, 1.075, 1.082  # period 1 from A0 to A1, period 2 to A2


def _jacobian(A, z, periods):
    """D F^periods by central differences of scipy's flow."""
    h = 1e-6
    return np.array(
        [(_flow(A, z + h * e, periods) - _flow(A, z - h * e, periods)) / (2 * h) for e in np.eye(2)]
    ).T


@pytest.fixture(scope="module")
def branches():
    """The period-1 attractor at A0 (by iterating the map), its branch to A1 with its
    period doubling, and the period-2 branch switched onto there."""
    z = Pendulum(A0).paths(np.array([[0.1, 0.1]]), 400)[-1, 0]
    z[0] = math.remainder(z[0], 2 * math.pi)
    family = StroboscopicFamily(Pendulum)
    one = continue_period1(family, z, A0, A1, step=0.005)
    pds = [sp for sp in one.special_points if sp["type"] == "period_doubling"]
    assert len(pds) == 1
    two = period2_branch(family, np.array(pds[0]["points"][0]), pds[0]["value"], A2, step=0.002)
    return one, pds[0], two


def test_the_period_doubling_has_the_multiplier_minus_one(branches):
    """At the located period doubling, scipy's F fixes the point (to the RK4 map's 1e-8)
    and its D F has the eigenvalue -1 (1e-5)."""
    _, pd, _ = branches
    z = np.array(pd["points"][0])
    assert np.max(np.abs(_flow(pd["value"], z) - z)) < 1e-7
    assert np.min(np.abs(np.linalg.eigvals(_jacobian(pd["value"], z, 1)) + 1)) < 1e-5


def test_a_period_two_point_is_a_fixed_point_of_f2_not_of_f(branches):
    """The period-2 point nearest A = 1.07: fsolve on scipy's F^2 from a perturbed guess
    returns it (1e-6: the RK4 map is the flow's to ~1e-8), F maps z_a to z_b, it is no fixed point
    of F, the multipliers of
    F^2 are scipy's, and iterating the map from nearby (it is stable) returns to it."""
    _, _, two = branches
    i = int(np.argmin(np.abs(two.values - 1.07)))
    A, (za, zb) = two.values[i], two.points[i]

    def g(u):
        y = _flow(A, u, 2)
        return [math.remainder(y[0] - u[0], 2 * math.pi), y[1] - u[1]]

    u = fsolve(g, za + np.array([2e-3, -1e-3]), xtol=1e-13)
    assert np.max(np.abs(u - za)) < 1e-6
    Fa = _flow(A, za)
    assert abs(math.remainder(Fa[0] - zb[0], 2 * math.pi)) < 1e-6 and abs(Fa[1] - zb[1]) < 1e-6
    assert np.linalg.norm(Fa - za) > 0.1
    lead = sorted(np.linalg.eigvals(_jacobian(A, za, 2)), key=abs)[::-1]
    assert np.allclose(sorted(two.multipliers[i], key=abs)[::-1], lead, rtol=1e-4, atol=1e-6)
    assert two.stability[i] == "stable"
    path = Pendulum(A).paths(np.array([za + 1e-3]), 400)
    for z, w in ((path[-1, 0], za), (path[-2, 0], zb)):  # F^400 and F^399
        assert abs(math.remainder(z[0] - w[0], 2 * math.pi)) < 1e-7 and abs(z[1] - w[1]) < 1e-7


def test_it_meets_the_period_one_branch_with_a_square_root_amplitude(branches):
    """The branch starts on the period-1 orbit at the period doubling (both points z*,
    marginal), and its amplitude grows as |A - A_c|^(1/2) there (fitted exponent 0.5 to
    2 %, over the points within 2e-5 of A_c)."""
    one, pd, two = branches
    assert two.values[0] == pd["value"] and two.stability[0] == "marginal"
    assert np.allclose(two.points[0], [pd["points"][0]] * 2)
    d = two.values[1:] - pd["value"]
    near = (np.abs(d) < 2e-5) & (np.abs(d) > 0)
    assert near.sum() >= 4 and np.all(d > 0)  # born above A_c (supercritical)
    slope = np.polyfit(np.log(np.abs(d[near])), np.log(two.amplitude[1:][near]), 1)[0]
    assert slope == pytest.approx(0.5, rel=0.02)
    # the period-1 orbit is unstable beyond A_c, the period-2 orbit stable
    k = int(np.argmax(one.values > pd["value"] + 1e-3))
    assert one.stability[k] == "unstable" and two.stability[1] == "stable"


def test_its_own_period_doubling_to_period_four(branches):
    """The period-2 branch's own period doubling (F^2's multiplier -1): scipy's D F^2
    there has the eigenvalue -1 (1e-5), the branch stable before it and unstable after."""
    _, _, two = branches
    pds = [sp for sp in two.special_points if sp["type"] == "period_doubling"]
    assert len(pds) == 1
    sp = pds[0]
    za = np.array(sp["points"][0])
    assert np.min(np.abs(np.linalg.eigvals(_jacobian(sp["value"], za, 2)) + 1)) < 1e-5
    i = sp["index"]
    assert two.stability[i - 1] == "stable" and two.stability[i] == "unstable"


def test_the_swimmer_family_and_the_period_two_jacobian_against_differences():
    """The swimmer's one-period map: d F / d lam from the variational equations against
    central differences, and the F^2 shooting's Jacobian (u and lam) against central
    differences of its residual, at an arbitrary pair of states."""
    fam = SwimmerFamily(Params(3.0, 0.3, 1.5), "omega")
    problem = PeriodTwoProblem(fam)
    u, lam = np.array([2.0, 0.3, 4.0, -0.2]), 1.5
    _, J, Jl, _ = problem.residual(u, lam)
    h = 1e-6
    Jn = np.array(
        [
            (problem.residual(u + h * e, lam)[0] - problem.residual(u - h * e, lam)[0]) / (2 * h)
            for e in np.eye(4)
        ]
    ).T
    Jln = (problem.residual(u, lam + h)[0] - problem.residual(u, lam - h)[0]) / (2 * h)
    assert np.allclose(J, Jn, rtol=1e-5, atol=1e-7)
    assert np.allclose(Jl, Jln, rtol=1e-5, atol=1e-7)
    # the same map as a stroboscopic map of the family (its d F / d lam by differences)
    strobe = StroboscopicFamily(lambda w: SwimmerMap(Params(3.0, 0.3, w)))
    for a, b in zip(fam.step(u[:2], lam), strobe.step(u[:2], lam)):
        assert np.allclose(a, b, rtol=1e-5, atol=1e-7)


def test_switching_refuses_what_has_no_period_doubling():
    """switch_period2: a symmetric branch (M = -I at a period doubling), a special point
    of another type, and a point of a periodic branch whose multipliers are not -1 are
    refused with one-line errors naming the argument."""
    b = continue_branch(Params(1.1, 1.0, 2.5), "omega", 2.6, step_max=0.05)
    with pytest.raises(ValueError, match="special_point"):
        switch_period2(b, {"type": "period_doubling", "value": 2.55, "z0": [3.0, 0.0]})
    with pytest.raises(ValueError, match="special_point"):
        switch_period2(b, {"type": "pitchfork", "value": 2.55, "z0": [3.0, 0.0]})
    per = continue_branch(
        Params(1.1, 1.0, 2.5), "omega", 2.6, "forward", kind="periodic", step_max=0.05
    )
    sp = {"type": "period_doubling", "value": float(per.values[1]), "z0": per.z0[1].tolist()}
    with pytest.raises(ValueError, match="special_point is no period doubling"):
        switch_period2(per, sp)

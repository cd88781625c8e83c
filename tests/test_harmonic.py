"""swimcore.approximations.harmonic at the hard inputs: outside the domain of the closed-form conditions
(Eq. 15, Eq. 20) there is no root, and that is said, never returned as a number."""
import math

import pytest

from swimcore.approximations.harmonic import (Solution, asymptotic_speed, condition,
                                              transition_asymptotic, transition_eq15,
                                              transition_hb)
from swimcore.model.params import Params

OUTSIDE = Params(1.0, 1.0, 5.0)        # S = 450 + 64 (25 - 45) = -830 < 0


def test_conditions_report_their_radicands_outside_the_domain():
    F20, S = condition(OUTSIDE, "eq20")
    F15, D = condition(OUTSIDE, "eq15")
    assert S == -830.0 and D < 0 and math.isnan(F20) and math.isnan(F15)
    with pytest.raises(ValueError):
        condition(OUTSIDE, "eq19")


@pytest.mark.parametrize("solve", [transition_asymptotic, transition_eq15])
def test_no_root_in_the_domain_is_a_clear_result(solve):
    r = solve(OUTSIDE, "beta", 1.0)
    value, ok = r                                   # unpacks like the old (value, converged)
    assert not ok and not r.converged and r.status == "no_root_in_domain"
    assert math.isnan(value) and "no root in the domain" in r.message and "< 0" in r.message


@pytest.mark.parametrize("vary,near", [("beta", 1.0), ("gamma", 0.1), ("omega", 5.0)])
def test_eq15_eq20_and_hb_agree_inside_the_domain(vary, near):
    p = Params(1.0, 0.1, 5.0)
    r20, r15, rhb = (transition_asymptotic(p, vary, near), transition_eq15(p, vary, near),
                     transition_hb(p, vary, near))
    assert r20.converged and r15.converged and rhb.converged
    assert isinstance(r20, Solution) and len(rhb) == 3
    assert abs(r15.value - rhb.value) < 1e-8 * abs(rhb.value)      # the same condition
    assert abs(r20.value - rhb.value) < 0.05 * abs(rhb.value)      # its asymptotic form
    assert condition(p.replace(**{vary: r20.value}), "eq20")[1] > 0


def test_newton_stays_in_the_domain():
    """A start inside the domain whose Newton step would leave it: the step is halved, and
    the result is a root or a clear failure, never nan with converged True."""
    for near in (0.2, 0.5, 1.0, 2.0, 5.0):
        r = transition_asymptotic(Params(1.0, 0.5, 3.0), "omega", near)
        assert r.converged == math.isfinite(r.value)
        if r.converged:
            assert condition(Params(1.0, 0.5, r.value), "eq20")[1] >= 0


def test_asymptotic_speed_forms():
    """Eq. 27 as printed and the whole mean of Eq. 26 (issue numbers: -0.0391, -0.0350)."""
    p = Params(1.0, 0.06, 2.0)
    assert asymptotic_speed(p) == pytest.approx(-0.039119, abs=1e-6)
    assert asymptotic_speed(p, form="full") == pytest.approx(-0.034988, abs=1e-6)
    with pytest.raises(ValueError):
        asymptotic_speed(p, form="extended")


@pytest.mark.parametrize("near", [1.6, 3.0, 6.0, 50.0])
def test_eq20_transition_is_never_a_vanishing_tail(near):
    """Eq. 20's F carries 1 / (25 beta) and tends to 0 as beta -> infinity: Newton on F
    "converged" to beta ~ 4e14 from near = 3 (gamma 0.1, omega 0.8).  The root must be the
    sign change of F that brentq brackets (second method)."""
    from scipy.optimize import brentq
    from swimcore.approximations.harmonic import condition, transition_asymptotic
    p = Params(1.0, 0.1, 0.8)
    s = transition_asymptotic(p, "beta", near)
    want = brentq(lambda b: condition(p.replace(beta=b))[0], 0.8, 1.5, xtol=1e-14)
    assert s.converged and s.value == pytest.approx(want, rel=1e-10)

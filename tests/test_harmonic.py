"""swimcore.harmonic at the hard inputs: outside the domain of the closed-form conditions
(Eq. 15, Eq. 20) there is no root, and that is said, never returned as a number."""
import math

import pytest

from swimcore.harmonic import (Solution, asymptotic_speed, condition, transition_asymptotic,
                               transition_eq15, transition_hb)
from swimcore.params import Params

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


def _claims_data(asymptotic_failures=(), small_beta_converged=True):
    """The smallest data dict that swimcore.reproduce.claims reads."""
    opt = {"V": 0.04, "X": 0.4, "value": 2.0, "stable": True, "interior": True, "converged": True}
    f5 = {t: {"quantity": q, "vary": v, "forward_max_radius": 0.5,
              "optima": {"forward": {**opt, "V": 0.03}, "backward": {**opt, "V": -0.04},
                         "forward_gamma0": opt}}
          for t, q, v in (("a", "V", "omega"), ("b", "V", "omega"), ("c", "X", "beta"))}
    f5["small_beta"] = {b: {"numeric": 4e-4, "asymptotic": 4.04e-4, "asymptotic_full": 4e-4,
                            "rel_error": 0.01, "rel_error_full": 0.001,
                            "converged": small_beta_converged} for b in ("forward", "backward")}
    f3 = {t: {"max_rel_asymptotic_omega_ge_2": 0.02, "max_rel_asymptotic_all": 0.2,
              "asymptotic_failures": list(asymptotic_failures)} for t in "ab"}
    f4 = {t: {"pitchforks": 1, "criticality": "subcritical", "asymmetric_unstable": True,
              "numeric": 1.0, "vary": "beta", "forward_max_radius": 0.5} for t in "abc"}
    return {"fig3": f3, "fig4": f4, "fig5": f5}


def test_reproduce_claims_respect_the_convergence_flags():
    """A point where Eq. 20 has no root, or a numerical orbit that did not converge, makes
    the claim it feeds 'not supported' (it is not dropped as a NaN)."""
    from swimcore.reproduce import claims
    verdict = lambda data: {c["id"]: c["verdict"] for c in claims(data)}   # noqa: E731
    ok = verdict(_claims_data())
    assert ok["eq20_agrees"] == ok["asymptotic_speed"] == "supported"
    bad = verdict(_claims_data(asymptotic_failures=["omega = 1: no root in the domain"]))
    assert bad["eq20_agrees"] == "not supported"
    assert verdict(_claims_data(small_beta_converged=False))["asymptotic_speed"] == "not supported"

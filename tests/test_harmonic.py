"""swimcore.approximations.harmonic at the hard inputs: outside the domain of the closed-form
conditions
(Eq. 15, Eq. 20) there is no root, and that is said, never returned as a number."""

import math

import numpy as np
import pytest

from swimcore.approximations.harmonic import (
    Solution,
    asymptotic_speed,
    condition,
    transition_asymptotic,
    transition_eq15,
    transition_hb,
)
from swimcore.model.params import Params

OUTSIDE = Params(1.0, 1.0, 5.0)  # S = 450 + 64 (25 - 45) = -830 < 0


def test_conditions_report_their_radicands_outside_the_domain():
    F20, S = condition(OUTSIDE, "eq20")
    F15, D = condition(OUTSIDE, "eq15")
    assert S == -830.0 and D < 0 and math.isnan(F20) and math.isnan(F15)
    with pytest.raises(ValueError):
        condition(OUTSIDE, "eq19")


@pytest.mark.parametrize("solve", [transition_asymptotic, transition_eq15])
def test_no_root_in_the_domain_is_a_clear_result(solve):
    r = solve(OUTSIDE, "beta", 1.0)
    value, ok = r  # unpacks as a (value, converged) pair
    assert not ok and not r.converged and r.status == "no_root_in_domain"
    assert math.isnan(value) and "no root in the domain" in r.message and "< 0" in r.message


@pytest.mark.parametrize("vary,near", [("beta", 1.0), ("gamma", 0.1), ("omega", 5.0)])
def test_eq15_eq20_and_hb_agree_inside_the_domain(vary, near):
    p = Params(1.0, 0.1, 5.0)
    r20, r15, rhb = (
        transition_asymptotic(p, vary, near),
        transition_eq15(p, vary, near),
        transition_hb(p, vary, near),
    )
    assert r20.converged and r15.converged and rhb.converged
    assert isinstance(r20, Solution) and len(rhb) == 3
    assert abs(r15.value - rhb.value) < 1e-8 * abs(rhb.value)  # the same condition
    assert abs(r20.value - rhb.value) < 0.05 * abs(rhb.value)  # its asymptotic form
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


def _branch_pitchforks(params, lo, hi):
    """The first-harmonic pitchforks by a second method: the symmetric branch continued in
    omega from hi (large omega, the asymptotic regime) down to lo, and the sign changes
    of b1 + 2 gamma / beta along it (Eq. 13: the pitchfork has b1 = -2 gamma / beta)."""
    from swimcore.approximations.harmonic import HarmonicBalanceProblem, hb1_symmetric
    from swimcore.numerics.continuation import continuation

    start = params.replace(omega=hi)
    x0, ok = hb1_symmetric(start)
    assert ok
    res = continuation(
        HarmonicBalanceProblem(start, "omega"),
        x0,
        hi,
        lo,
        step_max=0.5,
        max_points=3000,
        bounds=(lo, hi),
    )
    from scipy.optimize import brentq

    from swimcore.approximations.harmonic import newton

    pts = res.points
    g = [p.u[1] + 2 * params.gamma / params.beta for p in pts]
    out = []
    for a, b, ga, gb in zip(pts[:-1], pts[1:], g[:-1], g[1:]):
        if ga * gb < 0:
            prob = HarmonicBalanceProblem(start, "omega")

            def f(w, u=a.u, prob=prob):
                x, _, ok = newton(lambda v: prob.residual(v, w)[:2], u)
                assert ok
                return x[1] + 2 * params.gamma / params.beta

            out.append(brentq(f, a.lam, b.lam, xtol=1e-13))
    return np.array(out)


@pytest.mark.parametrize("params", [Params(1.0, 0.06, 1.0), Params(2.0, 0.3, 1.0)])
def test_hb_roots_lie_on_the_symmetric_branch(params):
    """transition_hb from every start: a root on the symmetric first-harmonic branch, or
    not converged.  From omega 1e-6, 0.01, 0.03 (beta 1, gamma 0.06) it printed a
    pitchfork at omega = 0.2157 with a1 = -4.26, a solution of (M1, N1) = 0 off the branch."""
    known = _branch_pitchforks(params, 0.05, 20.0)
    assert len(known) >= 1
    off = 0
    for near in (1e-6, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 12.0):
        s = transition_hb(params, "omega", near)
        if s.converged:
            assert np.min(np.abs(known - s.value)) < 1e-8 * s.value, (near, s.value, known)
        else:
            off += "not on the symmetric first-harmonic branch" in s.message
    assert off >= 1


@pytest.mark.parametrize("vary,near", [("omega", 0.01), ("beta", 1.5), ("gamma", 0.03)])
def test_off_branch_roots_are_not_converged_in_every_parameter(vary, near):
    p = Params(1.0, 0.06, 0.2157171688352574)
    s = transition_hb(p, vary, near)
    assert not s.converged and s.status == "not_converged" and math.isnan(s.value)
    assert "not on the symmetric first-harmonic branch" in s.message


def test_off_branch_root_exits_1_on_the_command_line():
    import subprocess
    import sys

    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "transition",
            "--vary",
            "omega",
            "--beta",
            "1",
            "--gamma",
            "0.06",
            "--method",
            "hb",
            "--near",
            "1e-6",
            "--json",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 1 and "not on the symmetric first-harmonic branch" in r.stderr
    assert __import__("json").loads(r.stdout)["value"] is None

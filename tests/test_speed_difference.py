"""The backward/forward difference to first order in gamma (docs/derivation.md, Section 15;
derive/paper/speed_difference.py -> generated/asymptotic.py speed_first_order_gamma),
against shooting on the full Eq. 4."""

import itertools
import math

import pytest

import swimcore
from swimcore.approximations import speed_difference as SD
from swimcore.model.params import Params

TIGHT = {"rtol": 1e-13, "atol": 1e-15, "tol": 1e-12}


def _V(p, branch):
    o = swimcore.find_orbit(p, branch, **TIGHT)
    assert o.converged, (p, branch)
    return o.V


def test_difference_error_falls_at_third_order_along_the_scaling():
    """Decided before computing: along beta -> 0 with gamma / beta = 1/2 (omega = 10), D is
    O(beta) and the neglected terms O(gamma^3, gamma beta^4) make its error O(beta^3): each
    halving of beta and gamma divides the error by 2^3 (slope within 3 +- 0.5)."""
    errors = []
    for beta in (0.2, 0.1, 0.05):
        p = Params(beta, beta / 2, 10.0)
        errors.append(abs(SD.first_order_speed(p)["difference"] - SD.numeric_difference(p)))
    slopes = [math.log2(a / b) for a, b in itertools.pairwise(errors)]
    assert all(2.5 < s < 3.5 for s in slopes), (errors, slopes)


def test_difference_error_falls_at_sixth_order_in_the_papers_scaling():
    """Decided before computing: with gamma = beta^2 / 2 (gamma ~ eps^2, beta ~ eps, Section
    3.2.2) at omega = 10, D is O(beta^2) and its error O(gamma^3, gamma beta^4) = O(beta^6):
    slope within 6 +- 1 (the first halving, from beta = 0.4, is still approaching it)."""
    errors = []
    for beta in (0.4, 0.2, 0.1):
        p = Params(beta, beta**2 / 2, 10.0)
        errors.append(abs(SD.first_order_speed(p)["difference"] - SD.numeric_difference(p)))
    slopes = [math.log2(a / b) for a, b in itertools.pairwise(errors)]
    assert all(5.0 < s < 7.0 for s in slopes), (errors, slopes)


def test_eq27_difference_does_not_converge_along_the_scaling():
    """Eq. 27's D is proportional to gamma with the wrong coefficient: its relative error
    stays above 100 % as beta and gamma are halved (the defect the first-order form fixes)."""
    for beta in (0.2, 0.1):
        p = Params(beta, beta / 2, 10.0)
        assert SD.eq27_difference(p) / SD.numeric_difference(p) - 1 > 1.0


@pytest.mark.parametrize("omega", [3.0, 10.0])
def test_first_order_coefficient_is_the_derivative_of_the_shooting_speed(omega):
    """V1 = dV_f/dgamma at gamma = 0 against a central difference of the shooting speed in
    gamma (gamma = +-h on the forward orbit, no symmetry used); V0 against V at gamma = 0.
    Both are to beta^4: at beta = 0.2 the beta^6 terms are a few 1e-5 relative (measured
    4e-5 for V1 at omega = 3), the difference's error O(h^2) far below."""
    beta, h = 0.2, 1e-4
    pred = SD.first_order_speed(Params(beta, 0.0, omega))
    fd = (_V(Params(beta, h, omega), "forward") - _V(Params(beta, -h, omega), "forward")) / (2 * h)
    assert pred["V1"] == pytest.approx(fd, rel=2e-4)
    assert pred["V0"] == pytest.approx(_V(Params(beta, 0.0, omega), "forward"), rel=2e-4)


def test_backward_speed_is_minus_V0_plus_gamma_V1():
    """The backward prediction -V0 + gamma V1 (symmetry (S)) against the backward orbit's
    shooting speed at small beta and gamma."""
    p = Params(0.1, 0.01, 10.0)
    pred = SD.first_order_speed(p)
    assert pred["backward"] == pytest.approx(_V(p, "backward"), rel=1e-5)
    assert pred["forward"] == pytest.approx(_V(p, "forward"), rel=1e-5)


def test_findings_table_counts_its_rows():
    points = SD.POINTS[2:4]
    out = SD.findings(points)
    assert out["points"] == 2 and len(out["rows"]) == 2
    assert out["markdown"].count("\n| ") == 3  # the header and two rows
    assert out["within"]["first_order"]["5 %"] == 2
    assert out["within"]["eq27"]["20 %"] == 0

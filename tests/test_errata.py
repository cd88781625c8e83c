"""Every erratum: the print differs from the derivation and the correction agrees."""

from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derive.core import mechanics as M
from derive.core.symbols import beta, gamma, k, omega, phi
from derive.paper import harmonic as H
from derive.paper import printed as P
from derive.paper.errata import ERRATA, NOTES, corrected
from derive.paper.steps import STEPS

ROOT = Path(__file__).resolve().parents[1]
BY_KEY = {k: s for s in STEPS for k in s.errata}


def _check(key):
    step = BY_KEY[key]
    assert step.difference() > 1e-3, "the printed form should differ from the derivation"
    assert step.difference(corrected(key)) < 1e-20, "the corrected form should agree"


@pytest.mark.parametrize("key", ["eq3_vt", "eq3_vn", "eq3_thetadot"])
def test_eq3(key):
    _check(key)


def test_eq4_alpha():
    _check("eq4_alpha")


def test_eq11_labels():
    cos1, sin1 = BY_KEY["eq11_labels"].derived()
    _, M1, N1 = P.eq12()
    assert sp.expand(cos1 - M1) == 0 and sp.expand(sin1 - N1) == 0
    assert sp.expand(sin1 - M1) != 0  # Eq. 11's labelling would pair M1 with sin


def test_eq20_root():
    _check("eq20_root")
    printed = sp.lambdify((beta, gamma, omega), P.eq20())
    fixed = sp.lambdify((beta, gamma, omega), corrected("eq20_root"))
    exact = sp.lambdify((beta, gamma, omega), H.bifurcation_condition())
    # as printed there is no transition: every term is positive
    for b in np.linspace(0.05, 3, 30):
        for w in (2.0, 5.0, 10.0):  # where the square root is real
            assert printed(b, 0.05, w) > 0
    # the corrected form changes sign, at the same beta as the exact Eq. 15 for small gamma
    from scipy.optimize import brentq

    g, w = 1e-3, 4.0
    b_fix = brentq(lambda b: fixed(b, g, w), 0.05, 1.0)
    b_exact = brentq(lambda b: exact(b, g, w), 0.05, 1.0)
    assert abs(b_fix - b_exact) / b_exact < 0.05


def test_eq23():
    _check("eq23_phi")


def test_eq1_time():
    _check("eq1_time")
    assert P.tau in P.eq1().free_symbols and not P.eq1().has(sp.Symbol("t", real=True))


def test_a8_transpose():
    step = BY_KEY["a8_transpose"]
    assert step.difference() == float("inf")  # 3x1 where 1x3 is needed
    assert step.difference(corrected("a8_transpose")) == 0.0
    with pytest.raises(sp.ShapeError):  # R_bu v_b is not defined
        P.a8_coupling() * sp.Matrix(sp.symbols("v_t v_n thetadot"))


def test_a8_link_index():
    _check("a8_link_index")
    # read literally, the torque on the head is doubled and -L.z acts on the joint
    L = M.magnetic_torque()
    assert sp.simplify(P.a8_rhs()[2] - 2 * L) == 0
    assert sp.simplify(P.a8_rhs()[3] - (-L - k * phi)) == 0


def test_eq27_truncation():
    """Eq. 27 is the mean of Eq. 26 to O(eps^4) on the solution, not a misprint: what it drops
    is O(eps^5) and beyond, the order of the error of Eq. 21 itself."""
    from derive.paper import asymptotic as As

    full, kept = As.mean_speed(), As.eq27_speed()
    assert sp.expand(kept - P.eq27()) == 0
    dropped = As.term_orders(full - kept)
    assert len(dropped) == 4 and min(dropped.values()) == 5
    assert all(sp.Add.make_args(term)[0].has(gamma) for term in dropped)
    assert max(As.term_orders(kept).values()) == 4 and min(As.term_orders(kept).values()) == 3
    # the next terms of the bookkeeping series of Eq. 25 on the first-harmonic solution
    # (cubic: mean zero; quartic: O(eps^6)) are smaller still
    assert As.mean_of_series_term(3) == 0
    assert min(As.term_orders(As.mean_of_series_term(4)).values()) == 6


def test_numbers_in_the_derivation_are_reproduced():
    """The numerical checks quoted in docs/derivation.md, recomputed with swimcore."""
    from derive.paper.notes import NUMERIC_CHECKS, recompute

    for key, (value, digits) in NUMERIC_CHECKS.items():
        got = recompute(key)
        assert abs(got - value) <= 0.6 * 10.0**-digits, (key, got, value)


def test_a2_shape():
    step = BY_KEY["a2_shape"]
    assert step.difference() == float("inf")
    assert step.difference(corrected("a2_shape")) == 0.0


def test_each_erratum_has_a_step_and_a_test():
    keys = {e.key for e in ERRATA}
    assert keys == set(BY_KEY)
    for e in ERRATA + NOTES:
        path, name = e.test.split("::")
        assert (ROOT / path).exists() and f"def {name}(" in (ROOT / path).read_text()


def test_readme_and_report_list_every_erratum():
    readme = (ROOT / "README.md").read_text()
    report = (ROOT / "docs" / "derivation.md").read_text()
    for e in ERRATA + NOTES:
        assert e.test in readme and e.test in report

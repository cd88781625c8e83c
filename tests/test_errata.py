"""Every erratum: the print differs from the derivation and the correction agrees."""
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from derive import harmonic as H
from derive import printed as P
from derive.errata import ERRATA, corrected
from derive.steps import STEPS
from derive.symbols import beta, gamma, omega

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
    assert sp.expand(sin1 - M1) != 0          # Eq. 11's labelling would pair M1 with sin


def test_eq20_root():
    _check("eq20_root")
    printed = sp.lambdify((beta, gamma, omega), P.eq20())
    fixed = sp.lambdify((beta, gamma, omega), corrected("eq20_root"))
    exact = sp.lambdify((beta, gamma, omega), H.bifurcation_condition())
    # as printed there is no transition: every term is positive
    for b in np.linspace(0.05, 3, 30):
        for w in (2.0, 5.0, 10.0):             # where the square root is real
            assert printed(b, 0.05, w) > 0
    # the corrected form changes sign, at the same beta as the exact Eq. 15 for small gamma
    from scipy.optimize import brentq
    g, w = 1e-3, 4.0
    b_fix = brentq(lambda b: fixed(b, g, w), 0.05, 1.0)
    b_exact = brentq(lambda b: exact(b, g, w), 0.05, 1.0)
    assert abs(b_fix - b_exact) / b_exact < 0.05


def test_eq23():
    _check("eq23_phi")


def test_eq27():
    _check("eq27_gamma")


def test_a2_shape():
    step = BY_KEY["a2_shape"]
    assert step.difference() == float("inf")
    assert step.difference(corrected("a2_shape")) == 0.0


def test_each_erratum_has_a_step_and_a_test():
    keys = {e.key for e in ERRATA}
    assert keys == set(BY_KEY)
    for e in ERRATA:
        path, name = e.test.split("::")
        assert (ROOT / path).exists() and f"def {name}(" in (ROOT / path).read_text()


def test_readme_and_report_list_every_erratum():
    readme = (ROOT / "README.md").read_text()
    report = (ROOT / "docs" / "derivation.md").read_text()
    for e in ERRATA:
        assert e.test in readme and e.test in report

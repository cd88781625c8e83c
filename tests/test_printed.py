"""Each derived step against the paper's printed form (derive/steps.py)."""
import pytest

from derive.steps import STEPS

AGREEING = [s for s in STEPS if not s.errata]


@pytest.mark.parametrize("step", AGREEING, ids=[s.eq for s in AGREEING])
def test_derived_equals_printed(step):
    assert step.difference() < 1e-20


def test_difference_detects_a_wrong_factor():
    """The comparison is sharp: a factor 1 + 1e-6 or a flipped sign is seen."""
    import sympy as sp
    from derive.compare import max_relative_difference
    from derive.nondim import dimensionless_rhs
    f = dimensionless_rhs()[0]
    assert max_relative_difference(f, f * (1 + sp.Rational(1, 10**6))) > 1e-7
    beta = sp.Symbol("beta", real=True)
    assert max_relative_difference(f, f.subs(beta, -beta)) > 1e-3


def test_every_numbered_equation_has_a_step():
    wanted = {"A3", "A4", "A10", "A11", "A12", "A2", "A13", "Eq. 25"} | {
        f"Eq. {n}" for n in (5, 6, 7, 8, 9, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 23, 24, 26, 27)}
    have = {s.eq.split(" (")[0] for s in STEPS}
    assert wanted <= have
    assert {"Eq. 3", "Eq. 4"} <= have

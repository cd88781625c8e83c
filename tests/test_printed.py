"""Each derived step against the paper's printed form (derive/paper/steps.py)."""

import pytest

from derive.paper.steps import STEPS

AGREEING = [s for s in STEPS if not s.errata]


@pytest.mark.parametrize("step", AGREEING, ids=[s.eq for s in AGREEING])
def test_derived_equals_printed(step):
    assert step.difference() < 1e-20


def test_difference_detects_a_wrong_factor():
    """The comparison is sharp: a factor 1 + 1e-6 or a flipped sign is seen."""
    import sympy as sp

    from derive.core.compare import max_relative_difference
    from derive.core.nondim import dimensionless_rhs

    f = dimensionless_rhs()[0]
    assert max_relative_difference(f, f * (1 + sp.Rational(1, 10**6))) > 1e-7
    beta = sp.Symbol("beta", real=True)
    assert max_relative_difference(f, f.subs(beta, -beta)) > 1e-3


def test_every_numbered_equation_has_a_step():
    wanted = {"A3", "A4", "A8", "A10", "A11", "A12", "A2", "A13", "Eq. 25"} | {
        f"Eq. {n}"
        for n in (1, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 23, 24, 26, 27)
    }
    have = {s.eq.split(" (")[0] for s in STEPS}
    assert wanted <= have
    assert {"Eq. 3", "Eq. 4"} <= have


def test_derivation_document_is_a_readable_derivation():
    """docs/derivation.md: no display line over MAX_LINE characters, math that GitHub
    renders (every display a ```math fence standing on its own, with blank lines around),
    every equation of the paper from Eq. 1 to Eq. 27 and A2 to A13 tagged."""
    from pathlib import Path

    from derive.paper.texfmt import MAX_LINE, display_lines

    text = (Path(__file__).resolve().parents[1] / "docs" / "derivation.md").read_text()
    assert max(len(line) for line in display_lines(text)) <= MAX_LINE
    assert "$$" not in text
    lines = text.splitlines()
    opens = [i for i, line in enumerate(lines) if line.strip() == "```math"]
    assert len(opens) > 50
    for i in opens:
        j = lines.index("```", i)
        assert lines[i - 1].strip() == "" and lines[j + 1].strip() == "", lines[i + 1][:60]
    for tag in [str(n) for n in range(1, 28) if n not in (3,)] + [
        f"A{n}" for n in (2, 3, 4, 7, 8, 9, 10, 11, 12, 13)
    ]:
        assert f"\\tag{{{tag}}}" in text, tag
    for heading in (
        "assumptions",
        "virtual power",
        "Why the small root",
        "caveat",
        "not a misprint",
        "Checks against the numerics",
    ):
        assert heading.lower() in text.lower(), heading
    assert "vartheta" not in text and "\\vartheta" not in text


def test_eq26_from_any_form_of_eq25():
    """Eq. 26 is the eps^2 term of the bookkeeping series of Eq. 25, whatever form Eq. 25 is
    written in (the derived one, the printed one, a trig-rewritten one)."""
    import sympy as sp

    from derive.core.nondim import dimensionless_rhs
    from derive.paper import asymptotic as As
    from derive.paper import printed as P

    for form in (None, P.eq25(), sp.expand_trig(P.eq25()), sp.expand_trig(dimensionless_rhs()[2])):
        assert sp.expand(As.xdot_linearised(xdot=form) - P.eq26()) == 0

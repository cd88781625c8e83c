"""Helpers shared by the sections of docs/derivation.md: displays with the named
sub-expressions, the one-line erratum pointers, the "Reproduce this step" boxes, the
numbers quoted from derive/paper/notes.py.
"""

import sympy as sp

from ..errata import ERRATA
from ..notes import NUMERIC_CHECKS
from ..steps import STEPS
from ..symbols import harmonic_unknowns
from ..texfmt import display, matrix, system, tex

a0, a1, b1 = harmonic_unknowns(1)
sin, cos, sqrt = sp.sin, sp.cos, sp.sqrt
STEP = {s.eq: s for s in STEPS}
ERR = {e.key: e for e in ERRATA}

# named sub-expressions of the displays (each name has one meaning in the whole document)
G_sym, L_sym, mu_sym, S_sym, D_sym = sp.symbols("G L mu S Delta")
W1_sym, W5_sym, Sig_sym, A1F_sym = sp.symbols("W1 W5 Sigma a1fwd")
NAMES = {
    G_sym: "G",
    L_sym: "L",
    mu_sym: r"\mu",
    S_sym: "S",
    D_sym: r"\Delta",
    W1_sym: "W_1",
    W5_sym: "W_5",
    Sig_sym: r"\Sigma",
    A1F_sym: r"a_1^{\rm fwd}",
}

BOX_HEADING = "**Reproduce this step** (sympy; each box is run by a test):"


def _tex(e):
    return tex(e, NAMES)


def _d(lhs, rhs, tag=None, rel="="):
    return display(lhs, rhs, tag, NAMES, rel)


def _sys(pairs, tag=None):
    return system(pairs, tag, NAMES)


def _mat(lhs, M, tag=None, factor=None):
    return matrix(lhs, M, tag, NAMES, factor)


def num(key):
    """The number behind ``key`` as the document quotes it."""
    value, digits = NUMERIC_CHECKS[key]
    return f"{value:.{digits}f}"


def value(key):
    return NUMERIC_CHECKS[key][0]


def pct(a, b, digits=1):
    """|a / b - 1| in per cent, as text."""
    return f"{100 * abs(a / b - 1):.{digits}f}"


def erratum(key):
    """The one-line pointer from the main line to an erratum of Appendix B; raises unless
    the printed form differs from the derivation."""
    e = ERR[key]
    for s in STEPS:
        if key in s.errata and s.difference() < 1e-3:
            raise RuntimeError(f"erratum {key}: the print does not differ from the derivation")
    return (
        f"\n> Erratum ({e.equation}, Appendix B): the paper prints {e.printed}; the "
        f"derivation gives {e.derived}.\n"
    )


def agrees(eq):
    """Raise unless the step ``eq`` agrees with the print (Appendix A lists the check)."""
    d = STEP[eq].difference()
    if not d < 1e-20:
        raise RuntimeError(f"{eq} was expected to agree with the print (difference {d:.3g})")
    return ""


def box(code):
    """A "Reproduce this step" box: a few lines of plain sympy that check the step's claim
    with asserts (tests/test_derivation_doc.py runs every box of the document)."""
    lines = code.strip("\n").split("\n")
    if not 3 <= len(lines) <= 6:
        raise RuntimeError(f"a Reproduce box should have 3-6 lines, not {len(lines)}")
    return f"\n{BOX_HEADING}\n\n```python\n" + "\n".join(lines) + "\n```\n"


def figure(name, caption):
    """A figure of docs/figures/ (derive/paper/figures.py draws it) with its caption."""
    return f"\n![{name}](figures/{name}.png)\n\n*{caption}*\n"

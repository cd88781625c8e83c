"""Helpers shared by the sections of docs/derivation.md: displays with the named
sub-expressions, the printed-form blocks, the erratum statements.
"""
import sympy as sp

from ..errata import ERRATA
from ..notes import NUMERIC_CHECKS
from ..steps import STEPS
from ..symbols import harmonic_unknowns
from ..texfmt import details, display, system, tex

TOL = 1e-20
a0, a1, b1 = harmonic_unknowns(1)
sin, cos, sqrt = sp.sin, sp.cos, sp.sqrt
STEP = {s.eq: s for s in STEPS}
ERR = {e.key: e for e in ERRATA}

# named sub-expressions of the displays
G_sym, L_sym, S_sym, D_sym = sp.symbols("G L S Delta")
P_sym, Q_sym, R_sym = sp.symbols("P Q R")
NAMES = {G_sym: "G", L_sym: "L", S_sym: "S", D_sym: r"\Delta", P_sym: "P", Q_sym: "Q", R_sym: "R"}


def _tex(e):
    return tex(e, NAMES)


def _d(lhs, rhs, tag=None, rel="="):
    return display(lhs, rhs, tag, NAMES, rel)


def _sys(pairs, tag=None):
    return system(pairs, tag, NAMES)


def _num(key):
    value, digits = NUMERIC_CHECKS[key]
    return f"{value:.{digits}f}"


def _agrees(eq, printed_md, extra=""):
    """The collapsed block with the printed form of an agreeing step."""
    step = STEP[eq]
    d = step.difference()
    if not d < TOL:
        raise RuntimeError(f"{eq} was expected to agree with the print (difference {d:.3g})")
    how = ("symbolically" if step.symbolic
           else "at 12 random points in 30-digit arithmetic, relative difference below 1e-20")
    name = eq.replace(" (phidot)", ", second row").replace(" (thetadot)", ", first row")
    return details(f"{name} as printed: agrees ({how})", printed_md + extra)


def _erratum(key):
    """The inline statement of an erratum, with the check that it is one."""
    e = ERR[key]
    steps = [s for s in STEPS if key in s.errata]
    for s in steps:
        if s.difference() < 1e-3:
            raise RuntimeError(f"erratum {key}: the print does not differ from the derivation")
    return (f"\n> **Erratum, {e.equation}.** Printed {e.printed} → derived {e.derived}. "
            f"Why: {e.why}. (`{e.test}`)\n")


# --------------------------------------------------------------------------- sections

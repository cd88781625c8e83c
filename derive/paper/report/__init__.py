"""docs/derivation.md: the derivation from the drag law to the mean speed, as a text a
student can follow beside the paper.

Every displayed formula is computed from the derivation (derive/core, derive/paper); where a
compact form is shown instead of sympy's own, ``texfmt.same`` checks that it equals the
derived expression, so the document cannot drift from the code.  Verdicts (agrees /
erratum) come from derive/paper/steps.py, the errata and notes from derive/paper/errata.py,
the numbers from derive/paper/notes.py (recomputed by the tests).  One module per part of
the document: intro, mechanics (A1-A13, Eq. 4, 25), bifurcations (Eq. 5-20), speed
(Eq. 21-27), audit (checks, beyond the paper, errata tables).
"""
from ..errata import ERRATA
from ..texfmt import MAX_LINE, display_lines
from .audit import section_beyond, section_checks, section_tables
from .bifurcations import (section_asymptotic, section_expansion, section_harmonic,
                           section_pitchfork, section_reduction)
from .intro import INTRO
from .mechanics import (section_balance, section_drag, section_kinematics, section_nondim,
                        section_solve)
from .speed import section_speed


def render_report():
    assert len(ERRATA) == len({e.key for e in ERRATA})
    text = "".join([INTRO, section_drag(), section_kinematics(), section_balance(),
                    section_solve(), section_nondim(), section_reduction(), section_expansion(),
                    section_harmonic(), section_pitchfork(), section_asymptotic(), section_speed(),
                    section_checks(), section_beyond(), section_tables()])
    long = [line for line in display_lines(text) if len(line) > MAX_LINE]
    if long:
        raise RuntimeError(f"docs/derivation.md: {len(long)} display lines over {MAX_LINE} "
                           f"characters, the first: {long[0][:120]}...")
    return text

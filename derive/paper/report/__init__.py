"""docs/derivation.md: the derivation from the drag law to the mean speed, as a text a
student can follow by hand beside the paper.

Every displayed formula is computed from the derivation (derive/core, derive/paper); where a
compact form is shown instead of sympy's own, ``texfmt.same`` checks that it equals the
derived expression, so the document cannot drift from the code.  Verdicts (agrees /
erratum) come from derive/paper/steps.py, the errata and notes from derive/paper/errata.py,
the numbers from derive/paper/notes.py (recomputed by the tests).  One module per part of
the document: intro (Section 1), mechanics (Sections 2-6: A1-A13, Eq. 4, 25), bifurcations
(Sections 7-12: Eq. 5-20 and the linear-response transition), speed (Sections 13-14:
Eq. 21-27 and the exact small-beta speed), difference (Section 15: the backward/forward
difference to first order in gamma), audit (the appendices A-C), chapter (the worked
example, the exercises with their answers in Appendix D, the summary of results).  The prose is reflowed,
its risky inline formulas written $`...`$ (``texfmt.github_math``) and the result checked
against GitHub's rendering rules (``texfmt.render_problems``).
"""

from ..errata import ERRATA
from ..texfmt import github_math, reflow, render_problems
from .audit import section_appendix
from .bifurcations import (
    section_asymptotic,
    section_expansion,
    section_harmonic,
    section_linear_response,
    section_pitchfork,
    section_reduction,
)
from .chapter import answers, exercises, summary, worked_example
from .difference import section_speed_difference
from .intro import section_intro
from .mechanics import (
    section_balance,
    section_drag,
    section_kinematics,
    section_nondim,
    section_solve,
)
from .speed import section_small_beta, section_speed


def render_report():
    assert len(ERRATA) == len({e.key for e in ERRATA})
    main = [
        section_intro,
        section_drag,
        section_kinematics,
        section_balance,
        section_solve,
        section_nondim,
        section_reduction,
        section_expansion,
        section_harmonic,
        section_pitchfork,
        section_linear_response,
        section_asymptotic,
        section_speed,
        section_small_beta,
        section_speed_difference,
    ]
    parts = []
    for n, section in enumerate(main, 1):
        parts.append(section())
        if n == 6:
            parts.append(worked_example())
        parts.append(exercises(n))
    parts += [summary(), section_appendix(), answers()]
    text = github_math(reflow("".join(parts)))
    problems = render_problems(text)
    if problems:
        n, rule, line = problems[0]
        raise RuntimeError(
            f"docs/derivation.md: {len(problems)} lines break GitHub's math "
            f"rendering, the first (line {n}, {rule}): {line[:120]}"
        )
    return text

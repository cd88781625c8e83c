"""The closing sections of docs/derivation.md: the numeric checks, results beyond the
paper, and the errata tables.
"""
import sympy as sp

from ...core.symbols import beta, omega
from .. import asymptotic as As
from .. import expansion as Ex
from .. import harmonic as H
from ..errata import TEXT_SLIPS, markdown_table, notes_table
from ..notes import NUMERIC_CHECKS
from ..small_amplitude import small_amplitude_speed
from ..symbols import vartheta_dot
from ..texfmt import same
from .common import P_sym, Q_sym, R_sym, _d, _num, _sys, a1


def section_checks():
    n = _num

    def rel(method):
        worst = 0.0
        for key in ("beta_c_w2", "beta_c_w10", "omega_c"):
            ref = NUMERIC_CHECKS[f"{key}_floquet"][0]
            worst = max(worst, abs(NUMERIC_CHECKS[f"{key}_{method}"][0] / ref - 1))
        return f"{100 * worst:.1f}"
    return f"""
## 14. Checks against the numerics

The numerical library integrates the full Eq. 4 and Eq. 25 (no small-angle expansion),
finds the periodic orbits by shooting and their stability from the Floquet multipliers
(the eigenvalues of the period map's Jacobian). Numbers below are recomputed by
`tests/test_errata.py::test_numbers_in_the_derivation_are_reproduced`.

**The transition, Eq. 20 against Floquet.** The backward orbit changes stability where a
Floquet multiplier crosses $+1$ (a pitchfork, as Section 11 predicts).

| setting | Floquet (full model) | Eq. 15 (first harmonic) | Eq. 20 (asymptotic) |
|---|---|---|---|
| $\\beta_c$ at $\\gamma = 0.1$, $\\omega = 2$ | {n('beta_c_w2_floquet')} | {n('beta_c_w2_eq15')} | {n('beta_c_w2_eq20')} |
| $\\beta_c$ at $\\gamma = 0.1$, $\\omega = 10$ | {n('beta_c_w10_floquet')} | {n('beta_c_w10_eq15')} | {n('beta_c_w10_eq20')} |
| $\\omega_c$ at $\\beta = 1$, $\\gamma = 0.06$ | {n('omega_c_floquet')} | {n('omega_c_eq15')} | {n('omega_c_eq20')} |

Eq. 20 is within {rel('eq20')} % of the full model here and Eq. 15 within {rel('eq15')} %,
although the scaling behind Eq. 20 does not hold at these points (Section 12); the
first-harmonic truncation and the asymptotic one err in opposite directions at $\\omega = 2$.

**The sign of $V$.** At $\\beta = 1$, $\\gamma = 0.06$, $\\omega = 2$ the backward orbit swims
towards $-\\hat{{\\mathbf x}}$ and the forward one towards $+\\hat{{\\mathbf x}}$, and the backward
one is faster, as the paper finds:

| orbit | numerical $V$ | Eq. 27 | whole mean of Eq. 26 |
|---|---|---|---|
| backward ($\\bar\\theta = \\pi$) | {n('V_back_numeric')} | {n('V_back_eq27')} | {n('V_back_full')} |
| forward ($\\bar\\theta = 0$) | {n('V_fwd_numeric')} | {n('V_fwd_eq27')} | {n('V_fwd_full')} |

For the backward orbit Eq. 27 is the closer of the two; for the forward orbit the $\\gamma$
terms help. Neither is an expansion that converges at $\\beta = 1$; both get the sign and the
size.

**The $\\beta^2$ law.** $V$ is even in $\\beta$ ($\\beta \\to -\\beta$ is the half-period shift)
and, from Eq. 26, quadratic in the amplitudes, so $V \\approx \\beta^2 V_2(\\gamma, \\omega)$ for
small $\\beta$. For the forward orbit at $\\gamma = 0.06$, $\\omega = 2$: numerical
$V/\\beta^2$ = {n('V_over_beta2_b001')} at $\\beta = 0.01$ and {n('V_over_beta2_b004')} at
$\\beta = 0.04$, against $V_2$ = {n('V2_small_amplitude')} from the small-amplitude expansion of
Section 15.
"""


def _forward_solution():
    a1f, b1f = As.asymptotic_symmetric_solution(sp.S.Zero)
    Pw, Qw = 5 * omega**2 + 144, omega**2 + 144
    sub = {P_sym: Pw, Q_sym: Qw, R_sym: 2 * (9 * beta**2 * Pw**2 + 32 * omega**2 * Qw**2)}
    shown = -12 * beta * P_sym / (8 * omega * Q_sym + sp.sqrt(R_sym))
    same(shown.subs(sub), a1f, "forward a1")
    same((-48 * omega * a1 / P_sym).subs(a1, shown).subs(sub), b1f, "forward b1")
    return _sys([("a_1", shown), ("b_1", -48 * omega * a1 / P_sym)]) + (
        "\nwith $P$, $Q$, $R$ as in Eq. 21: the same magnitudes, the opposite sign of $a_1$.\n")


def section_beyond():
    return "".join([
        r"""
## 15. Beyond the paper

The same steps about $\theta = 0$ (the forward orbit, $\tilde\theta = \theta$), Eq. 9's analogue:
""",
        _d("0", sp.collect(Ex.expanded_theta_equation(sp.S.Zero, 2), vartheta_dot)),
        r"""
With two harmonics the mean equation gains terms in $a_2, b_2$ that the first-harmonic
balance cannot see:
""",
        _d("M_0", H.harmonic_balance(2, 2)[1][0]),
        r"""
The asymptotic symmetric forward solution (Eq. 21 about $\theta = 0$):
""",
        _forward_solution(),
        r"""
The small-amplitude forward speed (`derive/small_amplitude.py`): Eq. 4 linearised about
$(0, 0)$ at $O(\beta)$ is a linear system forced by $\beta\sin\omega t$; its periodic solution in
Eq. 25 to second order, averaged, gives $V = \beta^2V_2 + O(\beta^4)$ with
""",
        _d(r"\beta^2 V_2", small_amplitude_speed()),
    ])


def section_tables():
    parts = ["\n## Errata\n",
             "Where the print and the derivation disagree; the derivation is used. Each row's test "
             "shows that the printed form differs and the corrected one agrees.\n",
             markdown_table(), "\n\n## Notes on the approximations (not errata)\n",
             notes_table(), "\n\n## Slips in the text (not equations)\n"]
    parts += [f"- {s}" for s in TEXT_SLIPS]
    return "\n".join(parts) + "\n"

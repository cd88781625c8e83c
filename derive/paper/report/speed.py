"""The section of docs/derivation.md on the mean speed (Eq. 21-27).
"""
import sympy as sp

from ...core.symbols import beta, gamma, omega, t
from .. import asymptotic as As
from .. import printed as P
from ..small_amplitude import small_amplitude_speed
from ..symbols import c1, d1
from ..texfmt import same
from .common import P_sym, Q_sym, R_sym, _agrees, _d, _erratum, _sys, _tex, a1, cos, sin


def _leading_speed():
    """lim V / beta^2 at gamma = 0 of Eq. 27 (backward) and the small-amplitude law (forward)."""
    lead = sp.limit((As.asymptotic_speed(sp.pi) / beta**2).subs(gamma, 0), beta, 0)
    lead = sp.factor(lead.replace(lambda e: e.is_Pow and e.exp == sp.S.Half,
                                  lambda e: sp.sqrt(sp.factor(e.base))))
    small = sp.factor((small_amplitude_speed() / beta**2).subs(gamma, 0))
    if sp.simplify(lead + small) != 0:
        raise RuntimeError("Eq. 27 at leading order should be minus the forward beta^2 law")
    return lead


def section_speed():
    b1_of_a1, (qa, qb, qc) = As.symmetric_quadratic()
    a1s, b1s = As.asymptotic_symmetric_solution()
    Pw, Qw = 5 * omega**2 + 144, omega**2 + 144
    Rw = 2 * (9 * beta**2 * Pw**2 + 32 * omega**2 * Qw**2)
    a1_shown = 12 * beta * P_sym / (8 * omega * Q_sym + sp.sqrt(R_sym))
    sub = {P_sym: Pw, Q_sym: Qw, R_sym: Rw}
    same(a1_shown.subs(sub), a1s, "a1 (Eq. 21)")
    same((-48 * omega * a1 / P_sym).subs(a1, a1_shown).subs(sub), b1s, "b1 (Eq. 21)")
    c1s, d1s = As.phi_harmonic_coefficients()
    x26 = As.xdot_linearised()
    full, kept = As.mean_speed(), As.eq27_speed()
    orders = As.term_orders(full)
    order_rows = "\n".join(f"| ${_tex(term)}$ | $\\varepsilon^{{{_tex(o)}}}$ | "
                           f"{'yes' if o <= As.EQ27_ORDER else 'no'} |"
                           for term, o in sorted(orders.items(), key=lambda x: (x[1], str(x[0]))))
    return "".join([
        r"""
## 13. The mean speed (Eq. 21-27)

To predict how fast the backward orbit swims, Section 3.2.3 needs $\theta(t)$ and $\phi(t)$
on the symmetric orbit, now not at the transition but anywhere ($b_1$ is no longer fixed by
Eq. 13). The truncated pair Eq. 16, Eq. 19 at $a_0 = 0$ is solved for $(a_1, b_1)$:
eliminating $a_1^2$ between them leaves $b_1$ linear in $a_1$,
""",
        _d("b_1", b1_of_a1),
        r"""
and Eq. 16 becomes the quadratic $q_a a_1^2 + q_b a_1 + q_c = 0$ with $q_a = """ + _tex(qa)
        + r"$, $q_b = " + _tex(qb) + r"$, $q_c = " + _tex(qc) + r"""$. Its small root, by the same
argument as for Eq. 17, with $P = 5\omega^2 + 144$, $Q = \omega^2 + 144$,
$R = 2(9\beta^2P^2 + 32\omega^2Q^2)$:
""",
        _sys([("a_1", a1_shown), ("b_1", -48 * omega * a1 / P_sym)], "21"),
        r"""
The paper prints $a_1 = 2(\sqrt{R} - 8\omega Q)/(3\beta P)$, the textbook root formula. It is the
same number, but not numerically: for small $\beta$, $\sqrt R$ and $8\omega Q$ agree in their
leading digits, and the difference, divided by $\beta$, loses them all: in double precision
the printed form is off by 0.4-1.3 % in $a_1$ at $\beta = 10^{-6}$ and by a factor 30-300 at
$10^{-8}$, where the speed built on it even has the wrong sign. Multiplying by the conjugate,
$a_1 = 2q_c/(-q_b + \sqrt{q_b^2 - 4q_aq_c})$, removes the cancellation; this is the form the
code emits, accurate to $10^{-15}$ down to $\beta = 10^{-8}$.
""",
        _agrees("Eq. 21", _sys([("a_1", P.eq21()[0]), ("b_1", P.eq21()[1])])),
        r"""
For $\phi$ the same first-harmonic ansatz, without a mean (the orbit is symmetric):
""",
        _d(r"\phi", c1 * cos(omega * t) + d1 * sin(omega * t), "22"),
        r"""
$\phi$ obeys the second row of Eq. 5, a first-order equation; with $\sin\theta$, $\cos\theta$
expanded to second order about $\pi$ it reads
""",
        _d("0", As.phi_equation_expanded(), "23"),
        _erratum("eq23_phi"),
        r"""
Projected on $\cos\omega t$ and $\sin\omega t$ with $\tilde\theta = a_1\cos\omega t + b_1\sin\omega t$
it gives two linear equations for $c_1$, $d_1$:
""",
        _sys([("c_1", c1s), ("d_1", d1s)], "24"),
        _agrees("Eq. 24", "The same (they follow from the corrected Eq. 23).\n"),
        r"""
The swimming velocity Eq. 25 is now expanded for small motions. Eq. 26 is the leading term
of a series in a bookkeeping parameter $\varepsilon$: put $\theta = \pi + \varepsilon\tilde\theta$,
$\phi \to \varepsilon\phi$, $\beta \to \varepsilon\beta$ (the motion and the forcing are small
together; $\gamma$ is a parameter). Eq. 25 has no $\varepsilon^0$ or $\varepsilon^1$ term
(a swimmer that does not flap does not move, and one that flaps symmetrically to first
order goes nowhere on average), and its $\varepsilon^2$ term is
""",
        _d(r"\dot x", x26, "26"),
        _agrees("Eq. 26", "$\\dot x = -\\frac{3(\\pi-\\theta)(G' - 5G' + 4\\phi)}{32} - \\frac{3\\phi(G' + 3\\phi)}{8}$ with "
                "$G' = \\beta\\sin\\omega t + \\gamma(\\pi-\\theta) + \\phi$; the series gives it from any "
                "equivalent form of Eq. 25, the printed one included.\n"),
        r"""
Averaged over a period on the first harmonics of $\tilde\theta$ and $\phi$ (products of
harmonics: $\overline{\cos^2} = \overline{\sin^2} = \tfrac12$, $\overline{\beta\sin\omega t\,\tilde\theta} = \tfrac12\beta b_1$),
the mean of Eq. 26 is
""",
        _d(r"\overline{\dot x}", full),
        r"""
On the solution, $a_1, c_1 = O(\beta/\omega) = O(\varepsilon^{3/2})$ and
$b_1, d_1 = O(\beta/\omega^2) = O(\varepsilon^2)$ under the scaling of Section 3.2.2, and the
terms have the orders
""",
        "\n| term | order | in Eq. 27 |\n|---|---|---|\n" + order_rows + "\n",
        r"""
Eq. 27 keeps everything to $O(\varepsilon^4)$:
""",
        _d("V", kept, "27"),
        r"""
At leading order (with Eq. 21, 24 inserted, $\gamma = 0$, $\beta \to 0$):
""",
        _d(r"\lim_{\beta\to0} V/\beta^2", _leading_speed()),
        r"""
the same magnitude, with the opposite sign, as the exact small-amplitude speed of the forward
orbit (Section 15) at $\gamma = 0$: a check of Eqs. 21-27 against an independent
expansion. It has no interior optimum in $\omega$; the optimum that Eq. 27 shows comes
from the nonlinear terms that Eqs. 21 and 24 keep, outside the formal ordering, which is
why it captures the optimum only "with some deviation", as the paper says.
""",
        _agrees("Eq. 27", "$V \\approx -\\frac{3}{64}(4\\beta b_1 + 16c_1^2 + 4\\beta d_1 + 16d_1^2)$.\n"),
        r"""
**Eq. 27 is not a misprint.** The four $\gamma$ terms it drops are $O(\varepsilon^5)$ and
$O(\varepsilon^6)$, the order at which Eq. 21 is itself in error (Eq. 19 drops
$\tfrac{15}{4}a_1\gamma\omega$, $O(\varepsilon^2)$ relative to the terms it keeps); the
terms of Eq. 25 beyond Eq. 26 add still less: the $\varepsilon^3$ term of the series averages
to zero and the $\varepsilon^4$ term contributes $O(\varepsilon^6)$. Eq. 27 is a consistent
truncation, and it is what the figures draw (Fig. 5 draws the whole mean beside it, labelled
"+ $\gamma$ terms"). Which is closer to the numerics depends on the regime: see Section 14.
With Eq. 21 and Eq. 24 inserted, Eq. 27 is a closed formula $V(\beta, \gamma, \omega)$
(`generated/asymptotic.py`: `asymptotic_speed_backward`, and `_forward` for the orbit about
$\theta = 0$).
""",
    ])

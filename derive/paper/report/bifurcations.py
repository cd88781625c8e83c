"""Sections of docs/derivation.md on the paper's analysis: the small-phi reduction (Eq. 5-8),
the expansion (Eq. 9), harmonic balance (Eq. 10-15) and its asymptotic form (Eq. 16-20).
"""
import sympy as sp

from ...core.symbols import beta, gamma, omega, theta_dot
from .. import asymptotic as As
from .. import expansion as Ex
from .. import harmonic as H
from .. import reduction as Rd
from ..symbols import vartheta_dot
from ..texfmt import same
from .common import S_sym, _agrees, _d, _erratum, _sys, _tex, a0, a1, b1


def section_reduction():
    f, g = Rd.small_phi_system()
    shift, g0 = Rd.phi_operator_equation()
    e8 = sp.collect(Rd.theta_equation(), theta_dot)
    return "".join([
        r"""
## 8. Small joint angle and the elimination of $\phi$ (Eq. 5-8)

The joint angle stays small in the regimes of interest (the spring is stiff compared with
the torques it transmits). Keeping Eq. 4 to first order in $\phi$, i.e. the Taylor polynomial
$e(0) + e'(0)\phi$ of each right-hand side, gives a system that is linear in $\phi$:
""",
        _sys([(r"\dot\theta", f), (r"\dot\phi", g)], "5"),
        _agrees("Eq. 5", "$\\dot\\theta = \\frac{60(\\gamma\\sin\\theta - \\beta\\cos\\theta\\sin\\omega t) + 96\\phi}{-16}$, "
                "$\\dot\\phi = -6(\\gamma\\sin\\theta + 2\\phi - \\beta\\cos\\theta\\sin\\omega t)$.\n"),
        r"""
The second row is a linear first-order equation for $\phi$ driven by $\theta$. With
$D = d/dt$ it reads
""",
        _d(r"(D + " + _tex(shift) + r")\,\phi", g0, "6"),
        _agrees("Eq. 6", "The same.\n"),
        r"""
Apply $(D + 12)$ to the first row of Eq. 5: the left side becomes $\ddot\theta + 12\dot\theta$,
and on the right $(D+12)\phi$ appears, which Eq. 6 replaces by a function of $\theta$ and $t$:
""",
        _d(r"(D+12)\,\dot\theta",
           r"-\tfrac{15}{4}(D+12)\big(\gamma\sin\theta - \beta\cos\theta\sin\omega t\big) - 6\,(D+12)\,\phi", "7"),
        _agrees("Eq. 7", "The same, written $\\frac{60(D+12)(\\dots) + 96(D+12)\\phi}{-16}$ (checked symbolically "
                "with $\\theta(t)$, $\\phi(t)$ as functions).\n"),
        r"""
With Eq. 6 substituted, $\phi$ is gone and one second-order equation in $\theta$ remains:
""",
        _d("0", e8, "8"),
        _agrees("Eq. 8", "The same terms, in another order.\n"),
        r"""
It is a damped pendulum ($\ddot\theta + 12\dot\theta + 9\gamma\sin\theta$: the static field
is gravity, $\theta = 0$ the hanging and $\theta = \pi$ the inverted position) with parametric,
state-dependent damping and a forcing through the oscillating field: the Kapitza pendulum
with an inclined base excitation, which is why the inverted position can be stabilised by
fast forcing.
""",
    ])


def section_expansion():
    e9 = sp.collect(Ex.expanded_theta_equation(), vartheta_dot)
    return "".join([
        r"""
## 9. The backward orientation (Eq. 9)

The backward orbit oscillates about $\theta = \pi$. Writing $\theta = \pi + \tilde\theta$ and
keeping $\sin\theta = -\tilde\theta$, $\cos\theta = -1 + \tilde\theta^2/2$ (second order, the
lowest that keeps a nonlinearity, and with it the pitchfork) turns Eq. 8 into a polynomial
equation in $\tilde\theta$:
""",
        _d("0", e9, "9"),
        _agrees("Eq. 9", "The same terms, grouped as $\\gamma(-1+\\tfrac12\\tilde\\theta^2)$.\n"),
        r"""
Its symmetry: $(\tilde\theta, t) \to (-\tilde\theta, t + T/2)$ changes the sign of every
term, so the mirror image of a solution, shifted by half a period, is a solution. A
*symmetric* orbit is its own image (mean $\bar{\tilde\theta} = 0$); an asymmetric one
comes with its twin.
""",
    ])


def section_harmonic():
    u, th, thd, thdd = H.fourier_ansatz(1)
    _, (M0, M1, N1) = H.harmonic_balance(1, 2)
    return "".join([
        r"""
## 10. Harmonic balance (Eq. 10-12)

A periodic solution is sought as its first Fourier harmonics:
""",
        _sys([(r"\tilde\theta", th), (r"\dot{\tilde\theta}", thd), (r"\ddot{\tilde\theta}", thdd)], "10"),
        _agrees("Eq. 10", "The same.\n"),
        r"""
Substituted into Eq. 9 this cannot satisfy it exactly: the cubic and product terms create
harmonics $2\omega$ and $3\omega$. The method asks instead that the *residual* $r(t)$ be
orthogonal to the functions the ansatz is made of, a Galerkin projection:
$\frac1T\int_0^T r\,dt = 0$, $\frac2T\int_0^T r\cos\omega t\,dt = 0$,
$\frac2T\int_0^T r\sin\omega t\,dt = 0$. The residual is a trigonometric polynomial, so these
are its coefficients in
""",
        _d("r(t)", r"M_0 + \sum_{k\ge1}\big(M_k\cos k\omega t + N_k\sin k\omega t\big)", "11"),
        _erratum("eq11_labels"),
        r"""
and the first three must vanish (the code writes $\cos k\omega t$, $\sin k\omega t$ through
$e^{\pm ik\omega t}$ and reads off the coefficients):
""",
        _sys([("M_0", sp.factor(M0)), ("M_1", M1), ("N_1", N1)], "12"),
        _agrees("Eq. 12", "The same polynomials.\n"),
    ])


def section_pitchfork():
    small, large, disc = H.bifurcation_a1_roots()
    qa, qb, qc = sp.Poly(H.bifurcation_M1(), a1).all_coeffs()
    e15 = sp.collect(H.bifurcation_N1(), a1)
    return "".join([
        r"""
## 11. The pitchfork (Eq. 13-15)

The half-period symmetry acts on the coefficients as $a_0 \to -a_0$ with $a_1$, $b_1$ fixed.
Hence $M_0$ is odd in $a_0$ and $M_1$, $N_1$ are even: $M_0 = a_0\,Q(b_1)$ with
$Q = -\tfrac92\beta b_1 - 9\gamma$. There are two kinds of solutions: *symmetric*, $a_0 = 0$,
and *asymmetric* pairs $\pm a_0$ with $Q = 0$. At the pitchfork the asymmetric pair is born
from the symmetric orbit, so both conditions hold at once: $a_0 = 0$ and $Q = 0$, plus
$M_1 = N_1 = 0$, four equations for $a_0, a_1, b_1$: one condition on $(\beta, \gamma, \omega)$.
$Q = 0$ fixes
""",
        _d("b_1", H.bifurcation_b1(), "13"),
        _agrees("Eq. 13", "The same.\n"),
        r"""
With it, $M_1 = 0$ is a quadratic $q_a a_1^2 + q_b a_1 + q_c = 0$ with
""",
        _sys([("q_a", sp.factor(qa)), ("q_b", sp.factor(qb)), ("q_c", sp.factor(qc))]),
        r"""
and discriminant $\Delta = q_b^2 - 4q_aq_c$. Of its two roots one tends to zero with the
forcing and continues the small oscillation of the symmetric orbit; the other grows like
$\omega/\beta$ and is outside the expansion. The small one is
""",
        _d("a_1", r"\frac{-q_b - \sqrt{\Delta}}{2q_a}", "14"),
        _d(r"\Delta", disc),
        _agrees("Eq. 14", "$a_1 = \\frac{2(\\sqrt{\\dots}/\\beta^2 - 36\\gamma - 8\\omega^2)}{15(2\\gamma^2\\omega/\\beta + \\beta\\omega)}$, "
                "with $64\\beta^4\\Delta$ under the root: the same function where $\\Delta \\ge 0$.\n"),
        r"""
Where $\Delta < 0$ there is no real $a_1$: the condition has no root there, and the
generated code returns $\Delta$ beside the condition so that the library says so
(`swimcore.approximations.harmonic.transition_eq15`) instead of returning a NaN. Finally $N_1 = 0$, a cubic in
$a_1$, with the small root inserted is the first-harmonic pitchfork condition:
""",
        _d("0", e15, "15"),
        _agrees("Eq. 15", "The same polynomial in $a_1$, $b_1$ (printed before substituting Eq. 13).\n"),
    ])


def _order_table(exprs, names):
    paper = As.term_orders(exprs[0], As.PAPER_SCALING)
    rows = ["| equation | term | order, paper's bookkeeping ($a_1\\sim1$, $b_1\\sim\\varepsilon$) "
            "| kept | order at the bifurcation ($a_1\\sim\\varepsilon^{3/2}$, $b_1\\sim\\varepsilon$) |",
            "|---|---|---|---|---|"]
    at_bif = {gamma: 2, beta: 1, omega: sp.Rational(-1, 2), a1: sp.Rational(3, 2), b1: 1}
    for expr, name in zip(exprs, names):
        paper = As.term_orders(expr, As.PAPER_SCALING)
        bif = As.term_orders(expr, at_bif)
        for term in sorted(paper, key=lambda x: (paper[x], str(x))):
            rows.append(f"| {name} | ${_tex(term)}$ | $\\varepsilon^{{{_tex(paper[term])}}}$ | "
                        f"{'yes' if paper[term] <= 1 else 'no'} | $\\varepsilon^{{{_tex(bif[term])}}}$ |")
    return "\n" + "\n".join(rows) + "\n"


def section_asymptotic():
    _, (M0, M1, N1) = H.harmonic_balance(1, 2)
    M1t, N1t = As.truncated_balance()
    small, large = As.asymptotic_a1_roots()
    Sx = As.eq17_radicand()
    a1_small = 2 * (sp.sqrt(S_sym) - 8 * omega) / (15 * beta)
    a1_large = -2 * (sp.sqrt(S_sym) + 8 * omega) / (15 * beta)
    same(a1_small.subs(S_sym, Sx), small, "small root (Eq. 17)")
    same(a1_large.subs(S_sym, Sx), large, "large root (Eq. 17)")
    cond = As.asymptotic_bifurcation_condition()
    shown = (32 * omega * (8 * omega - sp.sqrt(S_sym)) + 10 * gamma * (5 * omega**2 + 144)) / (25 * beta)
    same(shown.subs(S_sym, Sx), cond, "Eq. 20")
    return "".join([
        r"""
## 12. The asymptotic pitchfork condition (Eq. 16-20)

Eq. 15 is exact within the first-harmonic balance but unwieldy. Section 3.2.2 simplifies it
for a weak field and fast forcing, $\gamma \ll \beta \ll 1 < \omega$, made concrete with a
small $\varepsilon$: $\gamma\sim\varepsilon^2$, $\beta\sim\varepsilon$,
$\omega\sim\varepsilon^{-1/2}$, keeping terms up to $O(\varepsilon)$. The print's truncation
is reproduced exactly when, in addition, $a_1$ counts as $O(1)$ and $b_1 = -2\gamma/\beta$ as
$O(\varepsilon)$: this is the paper's bookkeeping, and the table shows every term of $M_1$ and
$N_1$ at $a_0 = 0$ with its order:
""",
        _order_table([M1.subs(a0, 0), N1.subs(a0, 0)], ["$M_1$", "$N_1$"]),
        r"""
What is kept:
""",
        _d("0", M1t, "16"),
        _agrees("Eq. 16", "The same four terms.\n"),
        _d("0", N1t, "19"),
        _agrees("Eq. 19", "The same four terms.\n"),
        r"""
**A caveat on the scaling.** On the root it selects, $a_1$ is not $O(1)$: the small root
below is $a_1 \approx (450\beta^2 - 2880\gamma)/(120\beta\omega) = O(\varepsilon^{3/2})$. With
that size (last column) the leading balance of $M_1$ is linear,
$-a_1\omega^2 + 12b_1\omega + \tfrac{15}{4}\beta\omega = O(\varepsilon^{1/2})$, and the kept
$a_1^2$ term is no larger than dropped ones such as $-9a_1\gamma$; in $N_1$, $-b_1\omega^2$ is
$O(1)$ and alone at that order. So Eqs. 16-20 are not a consistent expansion in
$\varepsilon$ at the transition: they are a model equation, which keeps the quadratic
nonlinearity of $M_1$. Expanding $\sqrt S$ about $8\omega$ shows what Eq. 20 is at leading
order:
""",
        _d("0", _eq20_leading(), None),
        r"""
the balance of the linear forced response, $\gamma(\omega^2 + 144) = 18\beta^2$: at the
transition $\gamma \sim \beta^2/\omega^2 \sim \varepsilon^3$, not $\varepsilon^2$ as assumed,
which is why the stated ordering cannot hold there. At the transition points of the paper's figures ($\beta \approx 1$,
$\gamma = 0.1$, $\omega$ from 2 to 20) $\varepsilon$ is not small anyway. Its justification
is the comparison with the Floquet transition in Section 14, which it passes within about
1 % (and within 3 % along the curves of Fig. 3 for $\omega \ge 2$; `python -m swimcore reproduce`
reports the number).

With $b_1 = -2\gamma/\beta$ (Eq. 13), Eq. 16 is a quadratic in $a_1$ with the roots
""",
        _sys([(r"a_1^{\rm small}", a1_small), (r"a_1^{\rm large}", a1_large)], "17"),
        _d("S", Sx),
        _agrees("Eq. 17", "$a_1 \\approx -\\frac{2(\\pm\\sqrt{450\\beta^2 + 64(\\omega^2 - 45\\gamma)} + 8\\omega)}{15\\beta}$: the two roots.\n"),
        r"""
**Why the small root.** The symmetric backward orbit must shrink to $\theta = \pi$ when the
forcing is switched off, $a_1 \to 0$ as $\beta, \gamma \to 0$. The small root does
($\sqrt S - 8\omega \approx (450\beta^2 - 2880\gamma)/(16\omega)$); the large one tends to
$-32\omega/(15\beta)$, which diverges. Solved for $a_1^2$, Eq. 16 gives
""",
        _d("a_1^2", As.a1_squared(), "18"),
        _agrees("Eq. 18", "The same.\n"),
        r"""
and Eq. 18 and then the small root of Eq. 17 in Eq. 19 give the asymptotic pitchfork
condition:
""",
        _d("0", shown, "20"),
        _erratum("eq20_root"),
        r"""
As with Eq. 15, $S < 0$ means that there is no real $a_1$ and no root: the generated code
returns $S$ beside the condition and `swimcore.approximations.harmonic.transition_asymptotic` answers
"no root in the domain" (for instance at $\beta = 1$, $\gamma = 1$, $\omega = 5$, where
$S = -830$).
""",
    ])


def _eq20_leading():
    """Eq. 20 with sqrt(S) replaced by its first-order expansion about 8 omega: 50 gamma (omega^2
    + 144) - 900 beta^2 (the numerator, times 25 beta)."""
    delta = sp.Symbol("delta")
    S_split = 64 * omega**2 + delta * (As.eq17_radicand() - 64 * omega**2)
    shown = 32 * omega * (8 * omega - sp.sqrt(S_split)) + 10 * gamma * (5 * omega**2 + 144)
    lead = sp.series(shown, delta, 0, 2).removeO().subs(delta, 1)
    return sp.factor(sp.expand(lead) / 50)

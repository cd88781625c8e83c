"""Sections of docs/derivation.md on the paper's analysis: the small-phi reduction (Eq. 5-8),
the expansion (Eq. 9), harmonic balance (Eq. 10-15), the linear-response transition (not in
the paper) and its refinement, the asymptotic condition (Eq. 16-20).
"""

import math

import sympy as sp

from ...core.symbols import beta, gamma, omega, phi, t, theta, theta_dot
from .. import asymptotic as As
from .. import expansion as Ex
from .. import figures as F
from .. import harmonic as H
from .. import linear_response as LR
from .. import reduction as Rd
from ..symbols import theta_ddot, vartheta_dot
from ..texfmt import same
from .common import (
    S_sym,
    _d,
    _sys,
    _tex,
    a0,
    a1,
    agrees,
    b1,
    box,
    cos,
    erratum,
    figure,
    mu_sym,
    num,
    pct,
    sin,
    value,
)

MU = beta * cos(theta) * sin(omega * t) - gamma * sin(theta)


def _phi_table():
    """|phi| on the orbits against the linear estimate 6 beta / sqrt(omega^2 + 144), and the
    coefficient (cos phi + 3)^2 / (9 - cos^2 phi) of Eq. 4 there against its value 2 at 0."""
    rows = [
        "| where | $\\beta, \\gamma, \\omega$ | estimate $6\\beta/\\sqrt{\\omega^2+144}$ | "
        "largest $\\lvert\\phi\\rvert$, forward / backward | coefficient at the larger, "
        "against 2 |",
        "|---|---|---|---|---|",
    ]
    for label, (bb, gg, ww), key in (
        ("Section 12, 13 check point", (1, 0.06, 2), "check"),
        ("Fig. 2(b)", (10, 1, 10), "fig2b"),
    ):
        f, bk = value(f"phi_max_{key}_forward"), value(f"phi_max_{key}_backward")
        c = math.cos(max(f, bk))
        coef = (c + 3) ** 2 / (9 - c**2)
        rows.append(
            f"| {label} | {bb}, {gg}, {ww} | {6 * bb / math.sqrt(ww**2 + 144):.2f} | "
            f"{num(f'phi_max_{key}_forward')} / {num(f'phi_max_{key}_backward')} rad | "
            f"{coef:.2f} ({100 * abs(coef / 2 - 1):.0f} % off) |"
        )
    return "\n" + "\n".join(rows) + "\n"


BOX7 = r"""
import sympy as sp
t, w, b, g = sp.symbols('t omega beta gamma', real=True); th = sp.Function('theta')(t); D = lambda e: sp.diff(e, t)
mu, R = b*sp.cos(th)*sp.sin(w*t) - g*sp.sin(th), sp.Rational(15, 4)         # Eq. 5: D th = R mu - 6 phi, (D + 12) phi = 6 mu
eq8 = D(D(th)) + 12*D(th) - R*(D(mu) + 12*mu) + 6*6*mu                          # (D + 12) on Eq. 5's first row, Eq. 6 inserted
paper = D(D(th)) + R*D(th)*(b*sp.sin(th)*sp.sin(w*t) + g*sp.cos(th)) + 9*g*sp.sin(th) + 12*D(th) - R*b*w*sp.cos(th)*sp.cos(w*t) - 9*b*sp.cos(th)*sp.sin(w*t)
assert sp.expand(eq8 - paper) == 0
"""


def section_reduction():
    f, g = Rd.small_phi_system()
    same(sp.Rational(15, 4) * MU - 6 * phi, f, "thetadot (Eq. 5)")
    same(6 * MU - 12 * phi, g, "phidot (Eq. 5)")
    shift, g0 = Rd.phi_operator_equation()
    if shift != 12 or sp.expand(g0 - 6 * MU) != 0:
        raise RuntimeError("Eq. 6 is expected to read (D + 12) phi = 6 mu")
    e8 = Rd.theta_equation()
    mu_dot = sp.diff(MU.subs(theta, sp.Function("th")(t)), t)
    mu_dot = mu_dot.subs(sp.Derivative(sp.Function("th")(t), t), theta_dot).subs(
        sp.Function("th")(t), theta
    )
    if sp.expand(e8 - (theta_ddot + 12 * theta_dot - sp.Rational(15, 4) * mu_dot - 9 * MU)) != 0:
        raise RuntimeError("Eq. 8 is expected to read thetaddot + 12 thetadot = 15/4 mudot + 9 mu")
    for eq in ("Eq. 5", "Eq. 6", "Eq. 7", "Eq. 8"):
        agrees(eq)
    return "".join(
        [
            r"""
## 7. Small joint angle and the elimination of $\phi$ (Eq. 5-8)

**Goal.** One second-order equation for $\theta$ alone, valid when $\phi$ is small, and the
numbers that say when it is.

**Step 1: first order in $\phi$.** In Eq. 4 the angle $\phi$ enters through $\cos\phi$, which is
$1 + O(\phi^2)$, and linearly. To first order in $\phi$ every coefficient is taken at
$\cos\phi = 1$: $(\cos^2\phi + 9)/(9 - \cos^2\phi) \to \tfrac54$ and
$(\cos\phi + 3)^2/(9 - \cos^2\phi) \to 2$, so
""",
            _sys(
                [
                    (r"\dot\theta", sp.Rational(15, 4) * mu_sym - 6 * phi),
                    (r"\dot\phi", 6 * mu_sym - 12 * phi),
                ],
                "5",
            ),
            r"""
**Step 2: the joint angle as a filtered torque.** The second row, with $D = d/dt$, is
""",
            _d(r"(D + 12)\,\phi", 6 * mu_sym, "6"),
            r"""
**Step 3: apply $(D + 12)$ to the first row** (the left side becomes $\ddot\theta + 12\dot\theta$):
""",
            _d(r"(D+12)\,\dot\theta", r"\tfrac{15}{4}(D+12)\,\mu - 6\,(D+12)\,\phi", "7"),
            r"""
**Step 4: insert Eq. 6.** $-6(D+12)\phi = -36\mu$, and $\tfrac{15}{4}\cdot12\,\mu = 45\mu$: the
two torque terms combine to $45\mu - 36\mu = 9\mu$. This is where the 9s of Eq. 8 come from:
""",
            _d(r"\ddot\theta + 12\dot\theta", r"\tfrac{15}{4}\dot\mu + 9\mu"),
            r"""
**Step 5: the chain rule.** $\mu = \beta\cos\theta\sin\omega t - \gamma\sin\theta$ depends on
time directly and through $\theta$:
$\dot\mu = -\beta\sin\theta\,\dot\theta\sin\omega t + \beta\omega\cos\theta\cos\omega t - \gamma\cos\theta\,\dot\theta$.
The first and the last term carry $\dot\theta$ and join the damping; the middle one is a
forcing. With $9\mu = 9\beta\cos\theta\sin\omega t - 9\gamma\sin\theta$:
""",
            _d("0", sp.collect(e8, theta_dot), "8"),
            r"""
It is a damped pendulum ($\ddot\theta + 12\dot\theta + 9\gamma\sin\theta$: the static field is
gravity, $\theta = 0$ the hanging and $\theta = \pi$ the inverted position) with parametric,
state-dependent damping and a forcing through the oscillating field: the Kapitza pendulum with
an inclined base excitation, which is why the inverted position can be stabilised by fast
forcing.

**Step 6: when is $\phi$ small?** Eq. 6 filters the torque: with $\lvert\cos\theta\rvert \approx 1$
and $\gamma\sin\theta$ small, $\phi \approx 6\beta\,\mathrm{Im}(e^{i\omega t}/(12 + i\omega))$, of
amplitude $6\beta/\sqrt{\omega^2 + 144}$. Step 1 then errs by the change of the coefficients
with $\cos\phi$. At the point where Sections 12 and 13 check their formulas the estimate holds
and $\phi$ is moderate; at Fig. 2(b) it is not small at all (the largest $\lvert\phi\rvert$ on
the numerical orbits of the full Eq. 4):
""",
            _phi_table(),
            r"""
So the reduction is a fair approximation for $6\beta/\sqrt{\omega^2+144} \lesssim 0.5$ (a
coefficient off by about 10 %), and not a small-angle approximation at the paper's Fig. 2(b),
where the joint swings by more than a right angle.
""",
            box(BOX7),
        ]
    )


BOX8 = r"""
import sympy as sp
u, ud, udd, t, w, b, g = sp.symbols('u udot uddot t omega beta gamma', real=True); R = sp.Rational(15, 4)
s, c = -u, -1 + u**2/2                                                # sin, cos of pi + u to second order
e9 = udd + R*ud*(b*s*sp.sin(w*t) + g*c) + 9*g*s + 12*ud - R*b*w*c*sp.cos(w*t) - 9*b*c*sp.sin(w*t)   # Eq. 8
flip = sp.expand(e9.subs({u: -u, ud: -ud, udd: -udd, t: t + sp.pi/w}, simultaneous=True))
assert sp.expand(flip + e9) == 0                                      # (u, t) -> (-u, t + T/2) flips every term
"""


def section_expansion():
    e9 = sp.collect(Ex.expanded_theta_equation(), vartheta_dot)
    agrees("Eq. 9")
    return "".join(
        [
            r"""
## 8. The backward orientation (Eq. 9)

**Goal.** A polynomial equation for the deviation from $\theta = \pi$.

**Step 1: expand.** Write $\theta = \pi + \tilde\theta$ and keep $\sin\theta = -\tilde\theta$,
$\cos\theta = -1 + \tilde\theta^2/2$ (second order: the lowest that keeps a nonlinearity, and
with it the pitchfork). Eq. 8 becomes
""",
            _d("0", e9, "9"),
            r"""
**Step 2: its symmetry.** $(\tilde\theta, t) \to (-\tilde\theta, t + T/2)$ changes the sign of
every term, so the mirror image of a solution, shifted by half a period, is a solution. A
*symmetric* orbit is its own image (mean $\bar{\tilde\theta} = 0$); an asymmetric one comes
with its twin.
""",
            box(BOX8),
        ]
    )


BOX9 = r"""
import sympy as sp
x, w, b, g, a0, a1, b1 = sp.symbols('x omega beta gamma a0 a1 b1', real=True); R = sp.Rational(15, 4)   # x = omega t
u = a0 + a1*sp.cos(x) + b1*sp.sin(x); ud, udd = w*sp.diff(u, x), w**2*sp.diff(u, x, 2)                   # Eq. 10
e9 = udd + R*ud*(-b*u*sp.sin(x) + g*(-1 + u**2/2)) - 9*g*u + 12*ud - R*b*w*(-1 + u**2/2)*sp.cos(x) - 9*b*(-1 + u**2/2)*sp.sin(x)
M0 = sp.integrate(sp.expand(e9), (x, 0, 2*sp.pi))/(2*sp.pi)
assert sp.factor(M0) == sp.factor(-9*a0*(b*b1 + 2*g)/2)
"""


def section_harmonic():
    _u, th, thd, thdd = H.fourier_ansatz(1)
    _, (M0, M1, N1) = H.harmonic_balance(1, 2)
    bw = sum(
        t
        for t in sp.Add.make_args(sp.expand(M1))
        if t.has(beta) and t.has(omega) and not t.has(gamma)
    )
    R = sp.Rational
    worked = beta * omega * (R(15, 4) - R(15, 8) * a0**2 - R(15, 32) * a1**2 - R(45, 32) * b1**2)
    if sp.expand(bw - worked) != 0:
        raise RuntimeError(f"the beta omega terms of M_1 worked in Section 9 differ: {bw}")
    for eq in ("Eq. 10", "Eq. 12"):
        agrees(eq)
    return "".join(
        [
            r"""
## 9. Harmonic balance (Eq. 10-12)

**Goal.** Algebraic equations for the first harmonics of a periodic solution of Eq. 9.

**Step 1: the ansatz.**
""",
            _sys(
                [
                    (r"\tilde\theta", th),
                    (r"\dot{\tilde\theta}", thd),
                    (r"\ddot{\tilde\theta}", thdd),
                ],
                "10",
            ),
            r"""
**Step 2: project the residual.** Substituted into Eq. 9 the ansatz cannot satisfy it exactly:
the cubic and product terms create harmonics $2\omega$ and $3\omega$. The method asks instead
that the residual $r(t)$ be orthogonal to the functions the ansatz is made of (a Galerkin
projection): $\frac1T\int_0^T r\,dt = 0$, $\frac2T\int_0^T r\cos\omega t\,dt = 0$ and
$\frac2T\int_0^T r\sin\omega t\,dt = 0$. The residual is a trigonometric polynomial, so these
are its coefficients in
""",
            _d("r(t)", r"M_0 + \sum_{k\ge1}\big(M_k\cos k\omega t + N_k\sin k\omega t\big)", "11"),
            erratum("eq11_labels"),
            r"""
**Step 3: the mean, by hand.** Average each term of Eq. 9 over a period, using that a product
of an odd number of first harmonics has mean zero and
$\overline{\cos^2\omega t} = \overline{\sin^2\omega t} = \tfrac12$. The derivatives average to
zero, and so does $\tfrac{15}{8}\gamma\tilde\theta^2\dot{\tilde\theta} = \tfrac58\gamma\,\tfrac{d}{dt}\tilde\theta^3$.
$-9\gamma\tilde\theta$ gives $-9\gamma a_0$; $-\tfrac92\beta\tilde\theta^2\sin\omega t$ gives
$-\tfrac92\beta a_0b_1$; and the two terms in $\beta\omega$, $-\tfrac{15}{4}\beta\tilde\theta\dot{\tilde\theta}\sin\omega t$
and $-\tfrac{15}{8}\beta\omega\tilde\theta^2\cos\omega t$, give $+\tfrac{15}{8}\beta\omega a_0a_1$ and
$-\tfrac{15}{8}\beta\omega a_0a_1$, which cancel.

**Step 4: $M_1$ and $N_1$, by hand.** $M_1 = 2\,\overline{r\cos\omega t}$ and
$N_1 = 2\,\overline{r\sin\omega t}$. Now products of up to four first harmonics occur, and their
means are needed: with $c = \cos\omega t$, $s = \sin\omega t$,
$\overline{c^2} = \overline{s^2} = \tfrac12$, $\overline{c^4} = \overline{s^4} = \tfrac38$,
$\overline{s^2c^2} = \tfrac18$ (from $s^2c^2 = \tfrac14\sin^22\omega t$), and every mean with an
odd power of $c$ or of $s$ vanishes. Take the $\beta\omega$ terms of $M_1$. They come from two
terms of Eq. 9. First, $-\tfrac{15}{4}\beta\omega\cos\theta\cos\omega t$ with
$\cos\theta = -1 + \tilde\theta^2/2$ gives $\tfrac{15}{4}\beta\omega c - \tfrac{15}{8}\beta\omega\tilde\theta^2c$.
With $\tilde\theta^2 = a_0^2 + a_1^2c^2 + b_1^2s^2 + 2a_0a_1c + 2a_0b_1s + 2a_1b_1sc$,
$\overline{\tilde\theta^2c^2} = \tfrac12a_0^2 + \tfrac38a_1^2 + \tfrac18b_1^2$, so this term adds
$\tfrac{15}{4}\beta\omega - \tfrac{15}{8}\beta\omega\big(a_0^2 + \tfrac34a_1^2 + \tfrac14b_1^2\big)$ to $M_1$.
Second, $-\tfrac{15}{4}\beta\tilde\theta\dot{\tilde\theta}\sin\omega t$ with
$\dot{\tilde\theta} = \omega(-a_1s + b_1c)$: of $\tilde\theta\dot{\tilde\theta}\,sc$ only
$-a_1^2\omega s^2c^2$ and $b_1^2\omega s^2c^2$ survive the mean, $\omega(b_1^2 - a_1^2)/8$, which adds
$-\tfrac{15}{16}\beta\omega(b_1^2 - a_1^2)$. Together
$\tfrac{15}{4}\beta\omega - \tfrac{15}{8}\beta\omega a_0^2 - \tfrac{15}{32}\beta\omega a_1^2 - \tfrac{45}{32}\beta\omega b_1^2$:
the $\beta\omega$ terms of $M_1$ below. The other terms, and $N_1$, are collected the same way
(more terms, no new idea). Together:
""",
            _sys([("M_0", sp.factor(M0)), ("M_1", M1), ("N_1", N1)], "12"),
            box(BOX9),
        ]
    )


BOX10 = r"""
import sympy as sp
b, g, w, a1, b1 = sp.symbols('beta gamma omega a1 b1', real=True)
(b1c,) = sp.solve(-sp.Rational(9, 2)*b*b1 - 9*g, b1)                                   # Q = 0 (Eq. 13)
lin = (-a1*w**2 - 9*a1*g - sp.Rational(9, 4)*a1*b1*b).subs(b1, b1c)                   # the a1 terms of M_1 (Eq. 12)
assert b1c == -2*g/b and sp.expand(lin + a1*(9*g + 2*w**2)/2) == 0
"""


def _criticality():
    """The asymmetric pair near the pitchfork from Eq. 12: M_1, N_1 kept as the linear
    response (Section 11: linear in a1, b1, no gamma) plus their lowest a0 terms, with Q = 0;
    then with the cubic of sin(theta) that Eq. 9 drops added to M_0.  Returns the kept
    (M_1, N_1) and a0^2 in both forms."""
    _, (_M0, M1, N1) = H.harmonic_balance(1, 2)

    def kept(e):
        terms = sp.Add.make_args(sp.expand(e).subs(gamma, 0))
        return sum(
            t
            for t in terms
            if sp.Poly(t, a1, b1).total_degree() + sp.degree(t, a0) <= 1
            or (sp.degree(t, a0) == 2 and sp.Poly(t, a1, b1).total_degree() == 0)
        )

    M1k, N1k = kept(M1), kept(N1)
    tilt = 1 - a0**2 / 2
    want = (
        -a1 * omega**2 + 12 * b1 * omega + sp.Rational(15, 4) * beta * omega * tilt,
        -12 * a1 * omega - b1 * omega**2 + 9 * beta * tilt,
    )
    if any(sp.expand(x - y) != 0 for x, y in zip((M1k, N1k), want)):
        raise RuntimeError("the a0^2 terms of M_1, N_1 are not the tilted forcing")
    sol = sp.solve([M1k, N1k], [a1, b1], dict=True)[0]
    if sp.simplify(sol[b1] + 36 * beta * tilt / (omega**2 + 144)) != 0:
        raise RuntimeError("b_1 on the asymmetric pair")
    s2 = sp.Symbol("s2")
    Q = H.symmetry_factor().subs(b1, sol[b1]).subs(a0**2, s2)
    (pair,) = sp.solve(Q, s2)
    bc2 = gamma * (omega**2 + 144) / 18
    if sp.simplify(pair - 2 * (1 - bc2 / beta**2)) != 0:
        raise RuntimeError(f"unexpected a0^2 on the pair: {pair}")
    (cubic,) = sp.solve(Q + sp.Rational(3, 2) * gamma * s2, s2)
    slopes = [
        sp.simplify(
            sp.diff(f.subs(gamma, 18 * sp.Symbol("bc") ** 2 / (omega**2 + 144)), beta)
        ).subs(beta, sp.Symbol("bc"))
        * sp.Symbol("bc")
        for f in (pair, cubic)
    ]
    if [sp.simplify(x) for x in slopes] != [4, 6]:
        raise RuntimeError(f"unexpected slopes {slopes}")
    return M1k, N1k, pair, cubic


def _criticality_table():
    rows = [
        "| transition (full model) | normal-form coefficient $c$ | criticality |",
        "|---|---|---|",
    ]
    for key, label in (
        ("w2", f"$\\beta_c = {num('beta_c_w2_floquet')}$ at $\\gamma = 0.1$, $\\omega = 2$"),
        ("w10", f"$\\beta_c = {num('beta_c_w10_floquet')}$ at $\\gamma = 0.1$, $\\omega = 10$"),
        ("omega", f"$\\omega_c = {num('omega_c_floquet')}$ at $\\beta = 1$, $\\gamma = 0.06$"),
    ):
        c = value(f"nf_c_{key}")
        rows.append(
            f"| {label} | {num(f'nf_c_{key}')} | {'subcritical' if c < 0 else 'supercritical'} |"
        )
    return "\n" + "\n".join(rows) + "\n"


def section_pitchfork():
    _small, _large, disc = H.bifurcation_a1_roots()
    m2, m1, m0 = sp.Poly(H.bifurcation_M1(), a1).all_coeffs()
    e15 = sp.collect(H.bifurcation_N1(), a1)
    for eq in ("Eq. 13", "Eq. 14", "Eq. 15"):
        agrees(eq)
    return "".join(
        [
            r"""
## 10. The pitchfork (Eq. 13-15)

**Goal.** The condition on $(\beta, \gamma, \omega)$ at which the symmetric backward orbit
gives birth to an asymmetric pair, within the first-harmonic balance.

**Step 1: two kinds of solutions.** The half-period symmetry acts on the coefficients as
$a_0 \to -a_0$ with $a_1$, $b_1$ fixed, so $M_0$ is odd in $a_0$ and $M_1$, $N_1$ are even:
$M_0 = a_0\,Q$ with $Q = -\tfrac92\beta b_1 - 9\gamma$. Solutions are *symmetric*, $a_0 = 0$,
or *asymmetric* pairs $\pm a_0$ with $Q = 0$.

**Step 2: where they meet.** At the pitchfork the pair is born from the symmetric orbit, so
$a_0 = 0$ and $Q = 0$ hold together, with $M_1 = N_1 = 0$: four equations for the three
unknowns $a_0, a_1, b_1$, hence one condition on $(\beta, \gamma, \omega)$. $Q = 0$ fixes
""",
            _d("b_1", H.bifurcation_b1(), "13"),
            r"""
**Step 3: $M_1 = 0$ is a quadratic** $m_2a_1^2 + m_1a_1 + m_0 = 0$ in $a_1$ with
""",
            _sys([("m_2", sp.factor(m2)), ("m_1", sp.factor(m1)), ("m_0", sp.factor(m0))]),
            r"""
and discriminant $\Delta = m_1^2 - 4m_2m_0$. **Why the small root.** Of the two roots one tends
to zero with the forcing and continues the small oscillation of the symmetric orbit; the
other grows like $\omega/\beta$ and lies outside the expansion. The small one is
""",
            _d("a_1", r"\frac{-m_1 - \sqrt{\Delta}}{2m_2}", "14"),
            _d(r"\Delta", disc),
            r"""
Where $\Delta < 0$ there is no real $a_1$ and no pitchfork of this kind.

**Step 4: $N_1 = 0$,** a cubic in $a_1$, with the small root inserted, is the first-harmonic
pitchfork condition:
""",
            _d("0", e15, "15"),
            _criticality_text(),
            box(BOX10),
        ]
    )


def _tidy_cubic(cubic):
    W = omega**2 + 144
    same(6 * (18 * beta**2 - gamma * W) / (54 * beta**2 - gamma * W), cubic, "a0^2 with the cubic")
    return r"\frac{6\,\big(18\beta^2 - \gamma(\omega^2 + 144)\big)}{54\beta^2 - \gamma(\omega^2 + 144)}"


def _criticality_text():
    M1k, N1k, _, cubic = _criticality()
    return "".join(
        [
            r"""
### The criticality: subcritical, from the first-harmonic balance

**Step 5: the asymmetric pair near the pitchfork.** Keep in $M_1$ and $N_1$ (Eq. 12) what the
linear response of Section 11 keeps (the terms linear in $a_1$, $b_1$, without $\gamma$) and the
lowest terms in $a_0$, $-\tfrac{15}{8}\beta\omega a_0^2$ in $M_1$ and $-\tfrac92\beta a_0^2$ in
$N_1$. They come from where the forcing comes from: $\cos\theta = -1 + \tilde\theta^2/2$ with
$\tilde\theta = a_0 + \dots$ turns $-9\beta\cos\theta\sin\omega t$ into
$9\beta(1 - a_0^2/2)\sin\omega t + \dots$: a swimmer tilted by $a_0$ feels the oscillating torque
reduced by $\cos a_0 \approx 1 - a_0^2/2$. So
""",
            _sys([("0", M1k), ("0", N1k)]),
            r"""
which is Section 11's system with $\beta$ replaced by $\beta(1 - a_0^2/2)$, so that
$b_1 = -36\beta(1 - a_0^2/2)/(\omega^2 + 144)$. The pair's own condition $Q = 0$,
$-\tfrac92\beta b_1 = 9\gamma$, becomes $162\beta^2(1 - a_0^2/2) = 9\gamma(\omega^2 + 144)$:
""",
            _d("a_0^2", r"2\Big(1 - \frac{\gamma(\omega^2 + 144)}{18\beta^2}\Big)"),
            r"""
with $\beta_c^2 = \gamma(\omega^2 + 144)/18$ of R1 (Section 11): $a_0^2 = 2(1 - \beta_c^2/\beta^2)
\approx 4(\beta - \beta_c)/\beta_c$ near the transition.

**Step 6: the sign.** $a_0^2 > 0$ needs $\beta > \beta_c$: the asymmetric pair exists on the side
where the symmetric orbit is *stable* ($Q > 0$ there: a small mean deviation obeys
$12\dot a_0 \approx -Q a_0$, Section 11, Step 1), and none exists where it is unstable. That is a
**subcritical** pitchfork: as $\beta$ falls to $\beta_c$ the unstable pair closes in on the
symmetric orbit and hands it its instability, and below $\beta_c$ there is no nearby asymmetric
orbit to settle on: the swimmer leaves the backward orbit for a distant attractor.

**Where this stops being trustworthy.** (i) Eq. 9 keeps $\sin\theta$ to first order only. The
cubic it drops, $9\gamma\sin\theta \ni \tfrac32\gamma\tilde\theta^3$, adds
$\tfrac32\gamma a_0^3$ to $M_0$, the same order as the terms that decided the sign; with it
$Q = 0$ gives
""",
            _d("a_0^2", _tidy_cubic(cubic)),
            r"""
and near $\beta_c$ $a_0^2 \approx 6(\beta - \beta_c)/\beta_c$ instead of 4: the size changes by
half, the sign does not. The first-harmonic balance gives the criticality, not the size of
the pair. (ii) It rests on the linear response, $a_1 \sim \beta/\omega$ small and
$\gamma \ll \beta$; where $\beta/\omega$ is not small (low $\omega$: the nose and the upper part of
Fig. 3(a)) the first harmonic is not the orbit, and only the full model decides. (iii) At the
three transitions of Section 11 the full model agrees: the cubic coefficient $c$ of the normal
form of the half-period map at the Floquet transition ($c < 0$: subcritical), with an error
estimate below $10^{-4}$ at each:
""",
            _criticality_table(),
        ]
    )


def _transition_table(methods):
    """The transition at the three settings of Appendix A by the given methods."""
    heads = {
        "floquet": "Floquet (full model)",
        "eq15": "Eq. 15",
        "eq20": "Eq. 20",
        "linear": "linear response (R1)",
    }
    rows = [
        "| setting | " + " | ".join(heads[m] for m in methods) + " |",
        "|---" * (len(methods) + 1) + "|",
    ]
    for key, label in (
        ("beta_c_w2", "$\\beta_c$ at $\\gamma = 0.1$, $\\omega = 2$"),
        ("beta_c_w10", "$\\beta_c$ at $\\gamma = 0.1$, $\\omega = 10$"),
        ("omega_c", "$\\omega_c$ at $\\beta = 1$, $\\gamma = 0.06$"),
    ):
        ref = value(f"{key}_floquet")
        cells = [
            num(f"{key}_{m}") + ("" if m == "floquet" else f" ({pct(value(f'{key}_{m}'), ref)} %)")
            for m in methods
        ]
        rows.append(f"| {label} | " + " | ".join(cells) + " |")
    return "\n" + "\n".join(rows) + "\n"


def worst(method):
    """The largest difference (per cent) from Floquet over the three settings."""
    return (
        max(
            abs(value(f"{k}_{method}") / value(f"{k}_floquet") - 1)
            for k in ("beta_c_w2", "beta_c_w10", "omega_c")
        )
        * 100
    )


BOX11 = r"""
import sympy as sp
b, g, w, a1, b1 = sp.symbols('beta gamma omega a1 b1', real=True)
sol = sp.solve([-a1*w**2 + 12*b1*w + sp.Rational(15, 4)*b*w, -12*a1*w - b1*w**2 + 9*b], [a1, b1])   # linear M_1, N_1
Q = -sp.Rational(9, 2)*b*sol[b1] - 9*g                                                          # M_0 = a_0 Q
assert sp.simplify(sol[b1] + 36*b/(w**2 + 144)) == 0 and sp.simplify(Q*(w**2 + 144)/9 - (18*b**2 - g*(w**2 + 144))) == 0
"""


def section_linear_response():
    M1l, N1l = LR.linear_balance()
    a1l, b1l = LR.linear_response()
    F = LR.linear_transition()
    bc, gc, wc = LR.critical_values()
    Qb = sp.factor(H.symmetry_factor().subs(b1, b1l))
    return "".join(
        [
            r"""
## 11. The transition from the linear response (not in the paper)

**Goal.** The stability transition of the symmetric backward orbit at leading order, in one
line. The paper does not state it; its Eq. 20 (Section 12) refines it.

**Step 1: what decides stability.** On the symmetric orbit $a_0 = 0$, and a small mean
deviation $a_0$ obeys the mean of Eq. 9, $12\,\dot a_0 + Q\,a_0 \approx 0$ for slowly varying
$a_0$ (the mean of $12\dot{\tilde\theta}$ is $12\dot a_0$; $M_0 = a_0 Q$ is the rest). A mean
deviation decays where $Q > 0$ and grows where $Q < 0$: the orbit changes stability where
$Q = -\tfrac92\beta b_1 - 9\gamma$ vanishes, which is Eq. 13 again. All that is needed is $b_1$
on the symmetric orbit.

**Step 2: $b_1$ from the linear forced response.** At first order in $\beta$ the orbit is the
response of the linear part of Eq. 9: drop the nonlinear terms and (as $\gamma$ is a size
smaller than $\beta$) the $\gamma$ terms. What is left of $M_1 = 0$ and $N_1 = 0$ at $a_0 = 0$:
""",
            _sys([("0", M1l), ("0", N1l)]),
            r"""
The first gives $a_1 = (12b_1 + \tfrac{15}{4}\beta)/\omega$; in the second,
$-144b_1 - 45\beta - \omega^2 b_1 + 9\beta = 0$, so
""",
            _sys([("a_1", a1l), ("b_1", b1l)]),
            r"""
**Step 3: the transition.** Then $Q = """
            + _tex(Qb)
            + r"""$: the static field destabilises the
inverted position by $9\gamma$, the fast forcing stabilises it by $162\beta^2/(\omega^2+144)$ (the
Kapitza effect). $Q = 0$ is
""",
            _d("0", F, "R1"),
            r"""
that is $\gamma(\omega^2 + 144) = 18\beta^2$, or
""",
            _sys([(r"\beta_c", bc), (r"\gamma_c", gc), (r"\omega_c", wc)]),
            r"""
The orbit is stable for $\beta > \beta_c$ (where $Q > 0$). $\omega_c$ exists where
$18\beta^2 > 144\gamma$; for larger $\gamma$ the orbit is unstable at every frequency.

**Step 4: against the full model.** The critical values of the full Eq. 4 (where a Floquet
multiplier of the backward orbit crosses $+1$), of the first-harmonic Eq. 15 and of R1, with
the difference from Floquet:
""",
            _transition_table(("floquet", "eq15", "linear")),
            f"""
R1 is within {worst("linear"):.1f} % of the full model at these settings, although its
assumptions (small $\\beta$, $\\gamma \\ll \\beta$) do not hold there ($\\beta \\approx 1$). It
cannot follow the boundary beyond the nose of Fig. 3(a) (R1 has one $\\beta_c$ per $\\omega$), and
it degrades towards low $\\omega$, where $a_1 \\sim \\beta/\\omega$ is no longer small. The
reproduction draws it beside Eq. 15 and 20 in Fig. 3 and names the range of $\\omega$ where it
is within 5 % (Appendix A).
""",
            box(BOX11),
        ]
    )


#: the sizes on the orbit at the transition: a1 ~ beta/omega, b1 ~ beta/omega^2 and
#: gamma ~ 18 beta^2/omega^2 (R1), with beta ~ eps, omega ~ eps^(-1/2)
ON_ORBIT = {gamma: 3, beta: 1, omega: sp.Rational(-1, 2), a1: sp.Rational(3, 2), b1: 2}


def _consistency(exprs):
    """Per balance: (orders of the kept quadratic terms, largest order of a dropped term)
    counted on the orbit (ON_ORBIT); Eq. 16, 19 keep what the paper's count puts at eps^1."""
    out = []
    for expr in exprs:
        paper = As.term_orders(expr, As.PAPER_SCALING)
        orbit = As.term_orders(expr, ON_ORBIT)
        kept_nonlinear = sorted(
            orbit[t] for t in paper if paper[t] <= 1 and sp.Poly(t, a1, b1).total_degree() > 1
        )
        dropped = min(orbit[t] for t in paper if paper[t] > 1)
        out.append((kept_nonlinear, dropped))
    return out


def _order_table(exprs, names):
    rows = [
        "| equation | term | order, counting $a_1\\sim1$, $b_1\\sim\\varepsilon$ | in Eq. 16, 19 "
        "| order on the orbit at the transition, $a_1\\sim\\varepsilon^{3/2}$, "
        "$b_1\\sim\\varepsilon^2$, $\\gamma\\sim\\varepsilon^3$ |",
        "|---|---|---|---|---|",
    ]
    on_orbit = ON_ORBIT
    for expr, name in zip(exprs, names):
        paper = As.term_orders(expr, As.PAPER_SCALING)
        orbit = As.term_orders(expr, on_orbit)
        for term in sorted(paper, key=lambda x: (paper[x], str(x))):
            rows.append(
                f"| {name} | ${_tex(term)}$ | $\\varepsilon^{{{_tex(paper[term])}}}$ | "
                f"{'yes' if paper[term] <= 1 else 'no'} | "
                f"$\\varepsilon^{{{_tex(orbit[term])}}}$ |"
            )
    return "\n" + "\n".join(rows) + "\n"


def _transition_figure():
    """Figure 5 with its caption's numbers: R1 and Eq. 20 against the recorded Floquet
    transitions (docs/figures/numeric.json)."""
    from scipy.optimize import brentq

    d = F.numeric_data()["transition"]
    g = d["gamma"]
    cond = sp.lambdify((beta, omega), As.asymptotic_bifurcation_condition().subs(gamma, g))
    err1, err20 = {}, {}
    for w, bc in zip(d["omega"], d["beta_c"]):
        err1[w] = abs(math.sqrt(g * (w**2 + 144) / 18) / bc - 1)
        err20[w] = abs(brentq(lambda b, w=w: cond(b, w), 0.8, 3.0) / bc - 1)
    hi = [w for w in d["omega"] if w >= 2]
    lo = min(d["omega"])
    return figure(
        "transition",
        f"Figure 3. The stability transition $\\beta_c(\\omega)$ of the backward orbit at "
        f"$\\gamma = {g:g}$: R1, Eq. 20 and the Floquet transition of the full model. For "
        f"$\\omega \\ge 2$ R1 is within {100 * max(err1[w] for w in hi):.1f} % and Eq. 20 within "
        f"{100 * max(err20[w] for w in hi):.1f} %; at $\\omega = {lo:g}$, where "
        f"$a_1 \\sim \\beta/\\omega$ is not small, they are {100 * err1[lo]:.0f} % and "
        f"{100 * err20[lo]:.0f} % off.",
    )


def _eq20_leading():
    """Eq. 20 with sqrt(S) replaced by its first-order expansion about 8 omega, over 50:
    the linear-response condition R1."""
    delta = sp.Symbol("delta")
    S_split = 64 * omega**2 + delta * (As.eq17_radicand() - 64 * omega**2)
    shown = 32 * omega * (8 * omega - sp.sqrt(S_split)) + 10 * gamma * (5 * omega**2 + 144)
    lead = sp.factor(sp.expand(sp.series(shown, delta, 0, 2).removeO().subs(delta, 1)) / 50)
    if sp.expand(lead - LR.linear_transition()) != 0:
        raise RuntimeError("Eq. 20 at leading order should be the linear-response condition")
    return lead


BOX12 = r"""
import sympy as sp
b, g, w, d = sp.symbols('beta gamma omega delta', positive=True)
S = 64*w**2 + d*(450*b**2 - 2880*g)                        # Eq. 17's radicand, its correction marked by delta
F = 32*w*(8*w - sp.sqrt(S)) + 10*g*(5*w**2 + 144)          # 25 beta times Eq. 20 (small root)
assert sp.expand(sp.series(F, d, 0, 2).removeO().subs(d, 1)/50 - (g*(w**2 + 144) - 18*b**2)) == 0
"""


def section_asymptotic():
    _, (_M0, M1, N1) = H.harmonic_balance(1, 2)
    M1t, N1t = As.truncated_balance()
    M1l, N1l = LR.linear_balance()
    for kept, lin, name in ((M1t, M1l, "Eq. 16"), (N1t, N1l, "Eq. 19")):
        extra = sp.expand(kept - lin)
        if len(sp.Add.make_args(extra)) != 1 or sp.degree(extra, a1) != 2:
            raise RuntimeError(f"{name} should be the linear balance plus one a1^2 term")
    small, large = As.asymptotic_a1_roots()
    Sx = As.eq17_radicand()
    a1_small = 2 * (sp.sqrt(S_sym) - 8 * omega) / (15 * beta)
    a1_large = -2 * (sp.sqrt(S_sym) + 8 * omega) / (15 * beta)
    same(a1_small.subs(S_sym, Sx), small, "small root (Eq. 17)")
    same(a1_large.subs(S_sym, Sx), large, "large root (Eq. 17)")
    cond = As.asymptotic_bifurcation_condition()
    shown = (32 * omega * (8 * omega - sp.sqrt(S_sym)) + 10 * gamma * (5 * omega**2 + 144)) / (
        25 * beta
    )
    same(shown.subs(S_sym, Sx), cond, "Eq. 20")
    for eq in ("Eq. 16", "Eq. 17", "Eq. 18", "Eq. 19"):
        agrees(eq)
    S_neg = Sx.subs({beta: 1, gamma: 1, omega: 5})
    cons = _consistency([M1.subs(a0, 0), N1.subs(a0, 0)])
    if not (cons[0][0][0] < cons[0][1] and cons[1][0][0] == cons[1][1]):
        raise RuntimeError(f"the order counting on the orbit changed: {cons}")
    return "".join(
        [
            r"""
## 12. The paper's asymptotic condition (Eq. 16-20) as a refinement

**Goal.** Follow Section 3.2.2 of the paper in its order, and see what it adds to R1.

**Step 1: the paper's scaling.** A weak field and fast forcing, $\gamma \ll \beta \ll 1 < \omega$,
made concrete with a small $\varepsilon$: $\gamma\sim\varepsilon^2$, $\beta\sim\varepsilon$,
$\omega\sim\varepsilon^{-1/2}$, keeping terms up to $O(\varepsilon)$. The paper does not say how
large $a_1$ and $b_1$ count; its truncation is reproduced exactly by counting $a_1\sim1$ and
$b_1\sim\varepsilon$ (third column of the table below). What it keeps of $M_1$ at $a_0 = 0$ is
the linear balance of Section 11 plus one quadratic term:
""",
            _d("0", M1t, "16"),
            r"""
**Step 2: solve for $a_1$** with $b_1 = -2\gamma/\beta$ of Eq. 13 (which the paper uses here
without saying so); the two roots are
""",
            _sys([(r"a_1^{\rm small}", a1_small), (r"a_1^{\rm large}", a1_large)], "17"),
            _d("S", Sx),
            r"""
The small root is the one that vanishes with the forcing:
$\sqrt S - 8\omega \approx (450\beta^2 - 2880\gamma)/(16\omega)$, while the large one tends to
$-32\omega/(15\beta)$ (Step 3 of Section 10 again).

**Step 3: Eq. 16 solved for $a_1^2$:**
""",
            _d("a_1^2", As.a1_squared(), "18"),
            r"""
**Step 4: $N_1$ kept the same way,** the linear balance plus one quadratic term:
""",
            _d("0", N1t, "19"),
            r"""
**Step 5: the condition.** Eq. 18 for $a_1^2$ in Eq. 19, then the small root of Eq. 17 and
$b_1 = -2\gamma/\beta$, give
""",
            _d("0", shown, "20"),
            erratum("eq20_root"),
            r"""
Where $S < 0$ there is no real $a_1$ and Eq. 20 has no root (for instance at $\beta = 1$,
$\gamma = 1$, $\omega = 5$, where $S = """
            + _tex(S_neg)
            + r"""$).

**Step 6: Eq. 20 refines R1.** Expanding $\sqrt S$ to first order about $8\omega$ in Eq. 20
gives back the linear-response condition of Section 11 exactly:
""",
            _d("0", _eq20_leading()),
            r"""
Eq. 20 adds the quadratic terms $-\tfrac{15}{32}a_1^2\beta\omega$ and $-\tfrac98a_1^2\beta$ to R1.

**A caveat on the ordering.** The paper counts $\gamma\sim\varepsilon^2$, but at the transition
$\gamma \approx 18\beta^2/\omega^2$ (R1) $= O(\varepsilon^3)$, and on the orbit
$a_1 = O(\beta/\omega) = O(\varepsilon^{3/2})$ and $b_1 = -2\gamma/\beta = O(\beta/\omega^2)
= O(\varepsilon^2)$ (Section 11), not $O(1)$ and $O(\varepsilon)$. Counted with these sizes (last
column of the table), the truncation is consistent in $M_1$ and not in $N_1$: in $M_1$ the kept
$-\tfrac{15}{32}a_1^2\beta\omega$ is $O(\varepsilon^{"""
            + _tex(cons[0][0][0])
            + r"""})$ and every dropped term is $O(\varepsilon^{"""
            + _tex(cons[0][1])
            + r"""})$ or smaller; in $N_1$ the kept $-\tfrac98a_1^2\beta$ is $O(\varepsilon^{"""
            + _tex(cons[1][0][0])
            + r"""})$, and so are two dropped ones, $\tfrac{15}{16}a_1b_1\beta\omega$ and
$\tfrac{15}{4}a_1\gamma\omega$. So Eqs. 16-20 are not a consistent expansion beyond R1: they are R1
with one nonlinearity of each balance kept, one of them among others of its order. The
comparison with the full model decides whether that helps:
""",
            _order_table([M1.subs(a0, 0), N1.subs(a0, 0)], ["$M_1$", "$N_1$"]),
            _transition_table(("floquet", "eq20", "linear")),
            _transition_figure(),
            f"""
Here it helps: Eq. 20 is within {worst("eq20"):.1f} % of the full model, R1 within
{worst("linear"):.1f} %, and at each setting Eq. 20 is the closer of the two.
""",
            box(BOX12),
        ]
    )

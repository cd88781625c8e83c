"""The sections of docs/derivation.md on the mean speed: Eq. 21-27 for both orbits, and the
exact small-beta speeds with their optimum (not in the paper).
"""

import sympy as sp

from ...core.symbols import beta, gamma, omega, t
from .. import asymptotic as As
from .. import figures as F
from .. import linear_response as LR
from .. import printed as P
from ..notes import SMALL_BETA, SMALL_BETA_POINTS
from ..symbols import c1, d1
from ..texfmt import same
from .common import (
    A1F_sym,
    Sig_sym,
    W1_sym,
    W5_sym,
    _d,
    _mat,
    _sys,
    _tex,
    a1,
    agrees,
    box,
    cos,
    erratum,
    figure,
    num,
    pct,
    sin,
    value,
)

W1, W5 = omega**2 + 144, 5 * omega**2 + 144
SIGMA = 2 * (9 * beta**2 * W5**2 + 32 * omega**2 * W1**2)
SUB = {W1_sym: W1, W5_sym: W5, Sig_sym: SIGMA}
CENTERS = ((sp.pi, "backward"), (sp.S.Zero, "forward"))


def _solution(center):
    """(a1, b1) of Eq. 21 about ``center`` in the W notation, checked against the derivation."""
    sign = 1 if center == sp.pi else -1
    a1_shown = sign * 12 * beta * W5_sym / (8 * omega * W1_sym + sp.sqrt(Sig_sym))
    b1_shown = -48 * omega * a1 / W5_sym
    a1d, b1d = As.asymptotic_symmetric_solution(center)
    same(a1_shown.subs(SUB), a1d, f"a1 (Eq. 21 about {center})")
    same(b1_shown.subs(a1, a1_shown).subs(SUB), b1d, f"b1 (Eq. 21 about {center})")
    return a1_shown, b1_shown


def _quadratic():
    b1_of_a1, (k2, k1, k0) = As.symmetric_quadratic()
    same(b1_of_a1, (-48 * omega * a1 / W5_sym).subs(SUB), "b1(a1)")
    return b1_of_a1, (k2, k1, k0)


def _harmonic_figure():
    """Figure 4 and its caption's numbers: Eq. 21 against shooting's first harmonic."""
    data = F.numeric_data()
    d = data["first_harmonic"]
    g, w = data["check_point"][1], data["check_point"][2]
    a1d, _ = As.asymptotic_symmetric_solution(sp.pi)
    a1l, _ = LR.linear_response()
    err = {}
    for b, a in zip(d["beta"], d["a1"]):
        at = {beta: b, gamma: g, omega: w}
        err[b] = (abs(float(a1d.subs(at)) / a - 1), abs(float(a1l.subs(at)) / a - 1))
    top = max(d["beta"])
    return figure(
        "harmonic",
        f"Figure 4. The first harmonic $(a_1, b_1)$ of $\\theta - \\pi$ on the backward orbit at "
        f"$\\gamma = {g:g}$, $\\omega = {w:g}$: Eq. 21 (lines), the linear response of Section 11 "
        f"(dotted) and the Fourier coefficients of the orbit found by shooting on the full Eq. 4 "
        f"(points). At $\\beta = 1$ Eq. 21's $a_1$ is {100 * err[1.0][0]:.1f} % from shooting; at "
        f"$\\beta = {top:g}$ it is {100 * err[top][0]:.1f} % off and the linear response "
        f"{100 * err[top][1]:.0f} %.",
    )


def _orbits_figure():
    data = F.numeric_data()
    b, g, w = data["check_point"]
    o = data["orbits"]
    for branch, key in (("forward", "fwd"), ("backward", "back")):
        if abs(o[branch]["V"] - value(f"V_{key}_numeric")) > 1e-6:
            raise RuntimeError("docs/figures/numeric.json and notes.py disagree on V")
    return figure(
        "orbits",
        f"Figure 5. The forward (solid) and backward (dashed) orbits over one period $T$ at "
        f"$\\beta = {b:g}$, $\\gamma = {g:g}$, $\\omega = {w:g}$, by shooting on the full Eq. 4: "
        f"$\\tilde\\theta$ (the deviation from $0$ or $\\pi$) and $\\phi$. Both are nearly first "
        f"harmonics, with $\\lvert\\phi\\rvert$ up to "
        f"{max(abs(x) for x in o['forward']['phi']):.3f} (forward) and "
        f"{max(abs(x) for x in o['backward']['phi']):.3f} (backward); the mean speeds are "
        f"$V = {o['forward']['V']:.4f}$ and ${o['backward']['V']:.4f}$.",
    )


def _speed_table():
    rows = ["| orbit | numerical $V$ | Eq. 27 | whole mean of Eq. 26 |", "|---|---|---|---|"]
    for key, label in (
        ("back", "backward ($\\bar\\theta = \\pi$)"),
        ("fwd", "forward ($\\bar\\theta = 0$)"),
    ):
        ref = value(f"V_{key}_numeric")
        rows.append(
            f"| {label} | {num(f'V_{key}_numeric')} | {num(f'V_{key}_eq27')} "
            f"({pct(value(f'V_{key}_eq27'), ref)} %) | {num(f'V_{key}_full')} "
            f"({pct(value(f'V_{key}_full'), ref)} %) |"
        )
    return "\n" + "\n".join(rows) + "\n"


def _eq27_small_beta():
    """lim V / beta^2 of Eq. 27 (backward) over the exact -V2(-gamma), to first order in
    gamma: f(omega); each piece checked in the form Section 13 derives it by hand, and the
    forward orbit's factor 1 - gamma f."""
    W = omega**2 + 144
    first = (5 * omega**2 + 1296) / (8 * W)
    exact = {sp.pi: LR.backward_speed() / beta**2, sp.S.Zero: LR.V2()}
    for center, sign in ((sp.pi, 1), (sp.S.Zero, -1)):
        lead = sp.limit(As.asymptotic_speed(center) / beta**2, beta, 0)
        by_hand = (
            -sign * sp.Rational(27, 4) / W * (1 + sign * gamma * (5 * omega**2 + 1872) / (8 * W)),
            -sign * sp.Rational(27, 4) / W * (1 + sign * 72 * gamma / W),
        )
        for shown, derived in zip(by_hand, (lead, exact[center])):
            d = sp.series(sp.simplify(derived - shown), gamma, 0, 2).removeO()
            if sp.simplify(d) != 0:
                raise RuntimeError(f"the small-beta speed about {center} to first order in gamma")
        ratio = sp.series(sp.cancel(sp.simplify(lead / exact[center])), gamma, 0, 2).removeO()
        if sp.simplify(ratio - 1 - sign * gamma * first) != 0:
            raise RuntimeError(f"Eq. 27 over the exact speed about {center}")
    return first


BOX13 = r"""
import sympy as sp
x, b, g, a1, b1, c1, d1 = sp.symbols('x beta gamma a1 b1 c1 d1', real=True)               # x = omega t
u, p, r = a1*sp.cos(x) + b1*sp.sin(x), c1*sp.cos(x) + d1*sp.sin(x), sp.Rational(3, 8)
xdot = -4*r*p**2 + r*g*u**2 - r*b*sp.sin(x)*(p + u) + r*g*p*u                             # Eq. 26 (backward)
V = sp.integrate(sp.expand(xdot), (x, 0, 2*sp.pi))/(2*sp.pi)
assert sp.expand(V + sp.Rational(3, 64)*(4*b*b1 + 16*c1**2 + 4*b*d1 + 16*d1**2) - sp.Rational(3, 16)*g*(a1**2 + b1**2 + a1*c1 + b1*d1)) == 0
"""


def section_speed():
    _b1_of_a1, (k2, k1, k0) = _quadratic()
    sols = {name: _solution(center) for center, name in CENTERS}
    phi_eqs = {name: As.phi_equation_expanded(center) for center, name in CENTERS}
    cd = {name: As.phi_harmonic_coefficients(center) for center, name in CENTERS}
    x26 = {name: As.xdot_linearised(center) for center, name in CENTERS}
    full = {name: As.mean_speed(center) for center, name in CENTERS}
    kept = {name: As.eq27_speed(center) for center, name in CENTERS}
    x0, x1, _ = As.xdot_series(sp.pi, 2)
    if x0 != 0 or x1 != 0:
        raise RuntimeError("Eq. 25 should have no terms below delta^2")
    orders = As.term_orders(full["backward"])
    order_rows = "\n".join(
        f"| ${_tex(term)}$ | $\\varepsilon^{{{_tex(o)}}}$ | "
        f"{'yes' if o <= As.EQ27_ORDER else 'no'} |"
        for term, o in sorted(orders.items(), key=lambda x: (x[1], str(x[0])))
    )
    first = _eq27_small_beta()
    g0, w0 = SMALL_BETA_POINTS["g006_w2"]
    first_num = float(first.subs({omega: w0})) * g0
    for eq in ("Eq. 21", "Eq. 24", "Eq. 26", "Eq. 27"):
        agrees(eq)
    a1p, b1p = P.eq21()
    same(
        (2 * (sp.sqrt(Sig_sym) - 8 * omega * W1_sym) / (3 * beta * W5_sym)).subs(SUB),
        a1p,
        "a1 as printed (Eq. 21)",
    )
    same(
        (32 * omega * (8 * omega * W1_sym - sp.sqrt(Sig_sym)) / (beta * W5_sym**2)).subs(SUB),
        b1p,
        "b1 as printed (Eq. 21)",
    )
    return "".join(
        [
            r"""
## 13. The mean speed (Eq. 21-27), backward and forward

**Goal.** A closed formula for the mean speed $V$ on the symmetric orbits, following Section
3.2.3 of the paper for the backward orbit ($\theta$ near $\pi$) and, in the same steps, for the
forward one ($\theta$ near 0), which the paper only says "can be obtained in a similar way".
This section uses the paper's $\varepsilon$ ($\gamma\sim\varepsilon^2$, $\beta\sim\varepsilon$,
$\omega\sim\varepsilon^{-1/2}$) to count orders, and a separate amplitude parameter $\delta$ to
expand $\dot x$ (Step 4).

**Step 1: $(a_1, b_1)$ away from the transition.** Now $b_1$ is not fixed by Eq. 13: the pair
Eq. 16, Eq. 19 at $a_0 = 0$ is solved for both. Eliminate $a_1^2$: Eq. 18 in Eq. 19 gives
$-\tfrac35(-4a_1\omega + 15\beta + 48b_1) - 12a_1\omega - b_1\omega^2 + 9\beta = 0$, where the
$\beta$ terms cancel and $-\tfrac{48}{5}a_1\omega - (\omega^2 + \tfrac{144}{5})b_1 = 0$ is left: $b_1$ is
linear in $a_1$. With $W_1 = \omega^2 + 144$ and $W_5 = 5\omega^2 + 144$,
""",
            _d("b_1", -48 * omega * a1 / W5_sym),
            r"""
and Eq. 16 with it, multiplied by $32W_5$, becomes the quadratic
$\kappa_2a_1^2 + \kappa_1a_1 + \kappa_0 = 0$ with
""",
            _sys([(r"\kappa_2", k2), (r"\kappa_1", k1), (r"\kappa_0", k0)]),
            r"""
Its small root (the one that vanishes with $\beta$), with $\Sigma = 2(9\beta^2W_5^2 + 32\omega^2W_1^2)$,
written without the difference of nearly equal numbers that the textbook root formula forms
at small $\beta$ (multiply numerator and denominator by the conjugate):
""",
            _sys([("a_1", sols["backward"][0]), ("b_1", sols["backward"][1])], "21"),
            _harmonic_figure(),
            r"""
The paper prints the textbook form, $a_1 = 2(\sqrt\Sigma - 8\omega W_1)/(3\beta W_5)$ and
$b_1 = 32\omega(8\omega W_1 - \sqrt\Sigma)/(\beta W_5^2)$, with $W_1$, $W_5$, $\Sigma$ written out:
the same functions. About $\theta = 0$ the same steps give the same magnitudes with the
opposite sign of $a_1$:
""",
            _sys(
                [
                    (r"a_1^{\rm fwd}", sols["forward"][0]),
                    (r"b_1^{\rm fwd}", -48 * omega * A1F_sym / W5_sym),
                ]
            ),
            r"""
**Step 2: the joint angle.** For $\phi$ the same first-harmonic ansatz, without a mean (the
orbit is symmetric):
""",
            _d(r"\phi", c1 * cos(omega * t) + d1 * sin(omega * t), "22"),
            r"""
$\phi$ obeys Eq. 6, a first-order equation. With $\sin\theta$, $\cos\theta$ expanded to second
order about $\pi$ (backward) and about 0 (forward), with $\tilde\theta$ the deviation,
""",
            _sys([("0", phi_eqs["backward"]), ("0", phi_eqs["forward"])], "23"),
            erratum("eq23_phi"),
            r"""
**Step 3: project** on $\cos\omega t$ and $\sin\omega t$ with
$\tilde\theta = a_1\cos\omega t + b_1\sin\omega t$: two linear equations for $c_1$, $d_1$.
Backward:
""",
            _sys([("c_1", cd["backward"][0]), ("d_1", cd["backward"][1])], "24"),
            r"""
and forward:
""",
            _sys([(r"c_1^{\rm fwd}", cd["forward"][0]), (r"d_1^{\rm fwd}", cd["forward"][1])]),
            r"""
**Step 4: expand $\dot x$ for small motions.** Put $\theta = \pi + \delta\tilde\theta$ (or
$\delta\tilde\theta$ forward), $\phi \to \delta\phi$ and $\beta \to \delta\beta$ in Eq. 25 (the
motion and the forcing are small together; $\gamma$ is a parameter) and expand in $\delta$.
By hand: to second order $v_t \approx \tfrac38\phi(4\phi - \mu)$ and $v_n \approx \tfrac38\mu$ (the
$\phi$ term of $v_n$ vanishes at $\phi = 0$). Backward, $\cos\theta \approx -1$,
$\sin\theta \approx -\tilde\theta$ and $\mu \approx -\beta\sin\omega t + \gamma\tilde\theta$, so
$\dot x \approx -v_t + \tilde\theta v_n$; forward, $\dot x \approx v_t - \tilde\theta v_n$ with
$\mu \approx \beta\sin\omega t - \gamma\tilde\theta$. The $\delta^0$ and $\delta^1$ terms are
identically zero (a swimmer that does not flap does not move, and to first order it only
wobbles), and the $\delta^2$ term is, backward and forward,
""",
            _sys([(r"\dot x", x26["backward"]), (r"\dot x^{\rm fwd}", x26["forward"])], "26"),
            r"""
**Step 5: average** over a period on the first harmonics of $\tilde\theta$ and $\phi$ (the mean
of a product of two first harmonics: $\overline{\cos^2} = \overline{\sin^2} = \tfrac12$,
$\overline{\sin\cos} = 0$; for instance $\overline{\beta\sin\omega t\,\tilde\theta} = \tfrac12\beta b_1$):
""",
            _sys(
                [
                    (r"\overline{\dot x}", full["backward"]),
                    (r"\overline{\dot x}^{\rm fwd}", full["forward"]),
                ]
            ),
            r"""
**Step 6: keep what Eq. 27 keeps.** On the solution $a_1, c_1 = O(\beta/\omega) = O(\varepsilon^{3/2})$
and $b_1, d_1 = O(\beta/\omega^2) = O(\varepsilon^2)$, and the terms of the backward mean have
the orders (the forward ones alike)
""",
            "\n| term | order | in Eq. 27 |\n|---|---|---|\n" + order_rows + "\n",
            r"""
Eq. 27 keeps everything to $O(\varepsilon^4)$, and so does its forward analogue:
""",
            _sys([("V", kept["backward"]), (r"V^{\rm fwd}", kept["forward"])], "27"),
            r"""
With Eq. 21 and Eq. 24 inserted, each is a closed formula $V(\beta, \gamma, \omega)$. At
$\beta = 1$, $\gamma = 0.06$, $\omega = 2$ the backward orbit swims towards $-\hat{\mathbf x}$, the
forward one towards $+\hat{\mathbf x}$, the backward one faster, as the paper finds (difference
from the numerical $V$ of the full model in brackets):
""",
            _speed_table(),
            _orbits_figure(),
            r"""
**What "consistent" means here.** Eq. 27 is a consistent truncation of the mean in Step 5
*given* $a_1, b_1, c_1, d_1$: what it drops is $O(\varepsilon^5)$. It is not a consistent
expansion of $V$ itself, for the reason of Section 12: Eq. 21 comes from Eqs. 16 and 19, which
drop $\gamma$ terms (such as $-9a_1\gamma$ and $\tfrac{15}{4}a_1\gamma\omega$) of the same order
as terms of Eq. 27. Section 14 measures the effect exactly, and the comparison can be done by
hand. For small $\beta$, with $W = \omega^2 + 144$, Eq. 27 with Eq. 21 and 24 inserted tends
(backward, to first order in $\gamma$) to
$V/\beta^2 \to -\frac{27}{4W}\Big(1 + \gamma\,\frac{5\omega^2 + 1872}{8W}\Big)$. The exact law
of Section 14, $-\tfrac{27}{4}/\big((\omega + 9\gamma/\omega)^2 + (12 - \tfrac{15}{4}\gamma)^2\big)$, has
the denominator $\omega^2 + 18\gamma + 144 - 90\gamma + O(\gamma^2) = W - 72\gamma + O(\gamma^2)$, so
it is $-\frac{27}{4W}\big(1 + \frac{72\gamma}{W}\big)$. Their ratio is $1 + \gamma\,f(\omega) + O(\gamma^2)$
with $f = (5\omega^2 + 1872 - 576)/(8W)$:
""",
            _d(r"f(\omega)", first),
            f"""
$f(2) = {float(first.subs(omega, 2)):.3f}$, so at $\\gamma = {g0}$, $\\omega = {w0:g}$ Eq. 27 is
{100 * first_num:.1f} % off even where the expansion should be best (Section 14 gives the
numbers). **The forward orbit** is the backward one at $-\\gamma$, turned round (Section 6),
in Eq. 27 as in the exact law, so its factor is $1 - \\gamma f(\\omega)$: with $f > 0$, Eq. 27
overstates the backward speed and understates the forward one by the same fraction to first
order in $\\gamma$ (Section 14's table: {pct(value("Vb2_back_eq27_g006_w2"), value("Vb2_back_numeric_g006_w2"))} % too fast
backward and {pct(value("Vb2_fwd_eq27_g006_w2"), value("Vb2_fwd_numeric_g006_w2"))} % too slow forward at this point).
""",
            box(BOX13),
        ]
    )


def _small_beta_table():
    rows = [
        "| $\\gamma$, $\\omega$ | orbit | numerical $V/\\beta^2$ | exact | Eq. 27 |",
        "|---|---|---|---|---|",
    ]
    for tag in ("g006_w2", "g01_w2", "g01_w10"):
        g, w = SMALL_BETA_POINTS[tag]
        for key, label in (("back", "backward"), ("fwd", "forward")):
            ref = value(f"Vb2_{key}_numeric_{tag}")
            rows.append(
                f"| {g:g}, {w:g} | {label} | {num(f'Vb2_{key}_numeric_{tag}')} | "
                f"{num(f'Vb2_{key}_exact_{tag}')} "
                f"({pct(value(f'Vb2_{key}_exact_{tag}'), ref, 4)} %) | "
                f"{num(f'Vb2_{key}_eq27_{tag}')} "
                f"({pct(value(f'Vb2_{key}_eq27_{tag}'), ref)} %) |"
            )
    return "\n" + "\n".join(rows) + "\n"


def _optimum_table():
    rows = ["| $\\omega$ | numerical $V/\\beta^2$ | exact $V_2$ |", "|---|---|---|"]
    for tag in ("g006_w05", "g006_wopt", "g006_w1"):
        _, w = SMALL_BETA_POINTS[tag]
        rows.append(
            f"| {w:.4g} | {num(f'Vb2_fwd_numeric_{tag}')} | {num(f'Vb2_fwd_exact_{tag}')} |"
        )
    return "\n" + "\n".join(rows) + "\n"


BOX14 = r"""
import sympy as sp
w, g = sp.symbols('omega gamma', positive=True); m = lambda A, B: sp.re(A*sp.conjugate(B))/2   # mean of Im(A e) Im(B e)
J, f = sp.Matrix([[-sp.Rational(15, 4)*g, -6], [-6*g, -12]]), sp.Matrix([sp.Rational(15, 4), 6])   # Eq. 5 at (0, 0)
Th, Ph = (sp.I*w*sp.eye(2) - J).LUsolve(f)                                                     # per unit beta
V2 = sp.Rational(3, 2)*m(Ph, Ph) + sp.Rational(3, 8)*(g*m(Th, Th) - m(Ph, 1) - m(Th, 1) + g*m(Ph, Th))   # forward Eq. 26
assert sp.simplify(V2 - sp.Rational(27, 4)/((w - 9*g/w)**2 + (12 + sp.Rational(15, 4)*g)**2)) == 0
"""


TIDY_V2 = r"\frac{27/4}{(\omega - 9\gamma/\omega)^2 + (12 + \tfrac{15}{4}\gamma)^2}"
TIDY_BACK = r"-\frac{27/4}{(\omega + 9\gamma/\omega)^2 + (12 - \tfrac{15}{4}\gamma)^2}"


def _small_beta_pieces():
    """The five pieces of Section 14's Step 3 (times |Delta_J|^2), checked."""
    w, g = omega, gamma
    D = 9 * g - w**2 + sp.I * w * (12 + sp.Rational(15, 4) * g)
    Th, Ph = (9 + sp.Rational(15, 4) * sp.I * w), 6 * sp.I * w
    Db = sp.conjugate(D)
    pieces = [
        sp.expand(x)
        for x in (
            Ph * sp.conjugate(Ph),
            Th * sp.conjugate(Th),
            sp.re(Ph * sp.conjugate(Th)),
            sp.re(Ph * Db),
            sp.re(Th * Db),
        )
    ]
    R = sp.Rational
    shown = [
        36 * w**2,
        81 + R(225, 16) * w**2,
        R(45, 2) * w**2,
        6 * w**2 * (12 + R(15, 4) * g),
        9 * (9 * g - w**2) + R(15, 4) * w**2 * (12 + R(15, 4) * g),
    ]
    if any(sp.expand(a - b) != 0 for a, b in zip(pieces, shown)):
        raise RuntimeError("Section 14's pieces")
    numerator = R(3, 4) * shown[0] + R(3, 16) * (g * shown[1] + g * shown[2] - shown[3] - shown[4])
    if sp.expand(numerator - R(27, 4) * w**2) != 0:
        raise RuntimeError("Section 14's numerator")


def section_small_beta():
    _small_beta_pieces()
    V2 = LR.V2()
    tidy = sp.Rational(27, 4) / (
        (omega - 9 * gamma / omega) ** 2 + (12 + sp.Rational(15, 4) * gamma) ** 2
    )
    same(tidy, V2, "V2")
    back = LR.backward_speed() / beta**2
    back_tidy = -sp.Rational(27, 4) / (
        (omega + 9 * gamma / omega) ** 2 + (12 - sp.Rational(15, 4) * gamma) ** 2
    )
    same(back_tidy, back, "backward V2")
    w_opt = LR.speed_optimum()
    if w_opt != 3 * sp.sqrt(gamma):
        raise RuntimeError(f"unexpected optimum {w_opt}")
    g_opt, w_num = SMALL_BETA_POINTS["g006_wopt"]
    J = sp.Matrix([[-sp.Rational(15, 4) * gamma, -6], [-6 * gamma, -12]])
    worst = max(
        abs(value(f"Vb2_{k}_exact_{tag}") / value(f"Vb2_{k}_numeric_{tag}") - 1)
        for tag in ("g006_w2", "g01_w2", "g01_w10")
        for k in ("back", "fwd")
    )
    worst27 = [
        abs(value(f"Vb2_{k}_eq27_{tag}") / value(f"Vb2_{k}_numeric_{tag}") - 1)
        for tag in ("g006_w2", "g01_w2", "g01_w10")
        for k in ("back", "fwd")
    ]
    return "".join(
        [
            r"""
## 14. The exact small-$\beta$ speed and its optimum (not in the paper)

**Goal.** The mean speed of both orbits to leading order in $\beta$ exactly, without the
first-harmonic truncation and the $\varepsilon$ bookkeeping of Section 13, and the frequency at
which it is largest.

**Step 1: linearise.** For $\beta \to 0$ the forward orbit is $\theta, \phi = O(\beta)$, and at
first order Eq. 4 (or Eq. 5, the same at this order) about $(0, 0)$ is a linear system forced
by $\beta\sin\omega t$: $\dot\theta = -\tfrac{15}{4}\gamma\theta - 6\phi + \tfrac{15}{4}\beta\sin\omega t$ and
$\dot\phi = -6\gamma\theta - 12\phi + 6\beta\sin\omega t$, that is
""",
            _d(
                r"\frac{d}{dt}(\theta, \phi)^T",
                r"\mathbf J(\theta, \phi)^T + \beta\sin\omega t\,"
                r"(\tfrac{15}{4}, 6)^T",
            ),
            _mat(r"\mathbf J", J),
            r"""
**Step 2: complex amplitudes.** Write $\sin\omega t = \mathrm{Im}\,e^{i\omega t}$ and
$(\theta, \phi) = \beta\,\mathrm{Im}\big((\Theta, \Phi)\,e^{i\omega t}\big)$; then
$(i\omega - \mathbf J)(\Theta, \Phi)^T = (\tfrac{15}{4}, 6)^T$, with
$\det(i\omega - \mathbf J) = 9\gamma - \omega^2 + i\omega(12 + \tfrac{15}{4}\gamma)$ (trace $-12 - \tfrac{15}{4}\gamma$,
determinant $45\gamma - 36\gamma = 9\gamma$).

**Step 3: average the quadratic velocity.** The forward Eq. 26 is exact at second order (it
is the $\delta^2$ term of $\dot x$), and the mean of a product of two such harmonics is
$\overline{\mathrm{Im}(Ae^{i\omega t})\,\mathrm{Im}(Be^{i\omega t})} = \tfrac12\mathrm{Re}(A\bar B)$.
With $\Delta_J = \det(i\omega - \mathbf J)$, Cramer's rule gives $\Theta = (9 + \tfrac{15}{4}i\omega)/\Delta_J$
and $\Phi = 6i\omega/\Delta_J$, and the mean of the forward Eq. 26 is
$V/\beta^2 = \tfrac34\lvert\Phi\rvert^2 + \tfrac{3}{16}\big(\gamma\lvert\Theta\rvert^2 + \gamma\,\mathrm{Re}\,\Phi\bar\Theta - \mathrm{Re}\,\Phi - \mathrm{Re}\,\Theta\big)$.
Over the common denominator $\lvert\Delta_J\rvert^2$, with
$\bar\Delta_J = 9\gamma - \omega^2 - i\omega(12 + \tfrac{15}{4}\gamma)$, the five pieces are
$\lvert\Phi\rvert^2 = 36\omega^2$, $\lvert\Theta\rvert^2 = 81 + \tfrac{225}{16}\omega^2$,
$\mathrm{Re}\,\Phi\bar\Theta = \mathrm{Re}\,6i\omega(9 - \tfrac{15}{4}i\omega) = \tfrac{45}{2}\omega^2$,
$\mathrm{Re}\,\Phi = \mathrm{Re}\,6i\omega\bar\Delta_J = 6\omega^2(12 + \tfrac{15}{4}\gamma)$ and
$\mathrm{Re}\,\Theta = \mathrm{Re}(9 + \tfrac{15}{4}i\omega)\bar\Delta_J = 9(9\gamma - \omega^2) + \tfrac{15}{4}\omega^2(12 + \tfrac{15}{4}\gamma)$
(each times $\lvert\Delta_J\rvert^{-2}$). In the bracket the $\gamma$ terms cancel in pairs
($81\gamma$ against $-81\gamma$; $\tfrac{225}{16}\gamma\omega^2 + \tfrac{45}{2}\gamma\omega^2$ against
$-\tfrac{45}{2}\gamma\omega^2 - \tfrac{225}{16}\gamma\omega^2$), leaving $(9 - 72 - 45)\omega^2 = -108\omega^2$; so the
numerator is $\tfrac34\cdot36\omega^2 - \tfrac{3}{16}\cdot108\omega^2 = 27\omega^2 - \tfrac{81}{4}\omega^2 = \tfrac{27}{4}\omega^2$.
Dividing numerator and denominator by $\omega^2$,
$\lvert\Delta_J\rvert^2/\omega^2 = (\omega - 9\gamma/\omega)^2 + (12 + \tfrac{15}{4}\gamma)^2$:
$V = \beta^2V_2 + O(\beta^4)$ ($V$ is even in $\beta$, Section 6) with
""",
            _d("V_2", TIDY_V2, "R2"),
            r"""
that is $V_2 = """
            + _tex(V2)
            + r"""$.

**Step 4: the backward orbit by symmetry.** By Section 6 the backward orbit at $(\beta, \gamma)$
is the forward one at $(\beta, -\gamma)$ turned round, so its speed is $-\beta^2V_2(-\gamma)$, which
the expansion about $\theta = \pi$ confirms term by term:
""",
            _d(r"V^{\rm back}/\beta^2", TIDY_BACK),
            r"""
**Step 5: the optimum.** Only $(\omega \mp 9\gamma/\omega)^2$ depends on $\omega$. Forward, it is
zero at $\omega^2 = 9\gamma$; backward, $\omega + 9\gamma/\omega \ge 6\sqrt\gamma$ with equality at
the same place. Both speeds are largest at
""",
            _d(r"\omega^*", w_opt),
            r"""
with $V_2(\omega^*) = 108/(48 + 15\gamma)^2$ forward and
$\tfrac{27}{4}/\big(36\gamma + (12 - \tfrac{15}{4}\gamma)^2\big)$ backward: the frequency at which the
forcing resonates with the static field's restoring stiffness $9\gamma$ (the determinant of
$\mathbf J$). At $\gamma = 0$ the optimum moves to $\omega \to 0$ and $V_2 = \tfrac{27}{4}/(\omega^2 + 144)$
decreases with $\omega$: the "no interior optimum" of the $\gamma$-free leading order of Eq. 27
describes that truncation, not the swimmer. (The optima of the paper's Fig. 5, at
$\beta \approx 1$ and $\omega \approx 2$-4, are not this small-$\beta$ one.)

**Step 6: against the full model.** Shooting on the full Eq. 4 at $\beta = """
            + f"{SMALL_BETA:g}"
            + r"""$ (difference from the numerical value in brackets):
""",
            _small_beta_table(),
            f"""
The exact law agrees with the full model to {100 * worst:.4f} % (the $O(\\beta^2)$ relative
correction), where Eq. 27 is {100 * min(worst27):.1f}-{100 * max(worst27):.1f} % off. Around the
optimum, at $\\gamma = {g_opt}$ ($\\omega^* = {w_num:.4f}$), the numerical speed has the interior
maximum that R2 predicts:
""",
            _optimum_table(),
            r"""
The reproduction draws R2 beside Eq. 27 in Fig. 5(a) and (c) and names the range of $\beta$
along Fig. 5(c) where it is within 5 % of the full model (Appendix A): a law for small $\beta$,
it is not meant for the $\beta \approx 1$ of Fig. 5(a).
""",
            box(BOX14),
        ]
    )

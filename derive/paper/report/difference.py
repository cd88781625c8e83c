"""The section of docs/derivation.md on the headline effect to first order in gamma (not in
the paper): derive/paper/speed_difference.py, and its comparison with shooting."""

import math

import sympy as sp

from ...core.symbols import beta, gamma, omega
from .. import asymptotic as As
from .. import speed_difference as SD
from ..notes import DIFFERENCE_POINTS
from ..texfmt import same
from .common import _d, _mat, _sys, box, num, value

BOX15 = r"""
import sympy as sp
b, g, w = sp.symbols('beta gamma omega', positive=True)
V2 = sp.Rational(27, 4)/((w - 9*g/w)**2 + (12 + sp.Rational(15, 4)*g)**2)         # R2, forward
D = sp.series((V2.subs(g, -g) - V2)/(2*V2.subs(g, 0)), g, 0, 2).removeO()          # -(odd part) / V_0
assert sp.simplify(D - 72*g/(w**2 + 144)) == 0
"""


def _expanded_difference():
    """(d1, d3): D = gamma (d1 + beta^2 d3) + O(gamma^3, gamma beta^4), from -gamma V1 / V0."""
    (a0, a1), (b0, b1) = SD.speed_coefficients(sp.S.Zero, 2)
    d1, d3 = sp.factor(-a1 / a0), sp.factor(-(b1 / a0 - a1 * b0 / a0**2))
    same(d1, 72 / (omega**2 + 144), "d1")
    same(d3, -81 * (17 * omega**2 + 1872) / (omega**2 + 144) ** 3, "d3")
    D = SD.speed_difference(2)
    check = sp.series(D.subs(beta, sp.sqrt(sp.Symbol("_b2"))) / gamma, sp.Symbol("_b2"), 0, 2)
    if sp.simplify(check.removeO() - d1 - sp.Symbol("_b2") * d3) != 0:
        raise RuntimeError("the expanded D is not -gamma V1 / V0 to beta^2")
    return d1, d3


def _next_amplitude_term(d1, d3):
    """d5: D = gamma (d1 + beta^2 d3 + beta^4 d5) + O(gamma^3, gamma beta^6), from the orbit
    carried one order further (V to beta^6)."""
    (a0, a1), (b0, b1), (c0, c1) = SD.speed_coefficients(sp.S.Zero, SD.ORDER + 1)
    x = sp.Symbol("_x")
    ser = sp.series(-(a1 + b1 * x + c1 * x**2) / (a0 + b0 * x + c0 * x**2), x, 0, 3).removeO()
    if sp.simplify(ser.coeff(x, 0) - d1) != 0 or sp.simplify(ser.coeff(x, 1) - d3) != 0:
        raise RuntimeError("the next order does not continue R3")
    return sp.factor(sp.simplify(ser.coeff(x, 2)))


def _d5_display(d5):
    """d5 as 9 P(omega) / (1024 omega^4 (omega^2 + 16)^2 (omega^2 + 144)^5), P written out."""
    den = 1024 * omega**4 * (omega**2 + 16) ** 2 * (omega**2 + 144) ** 5
    P = sp.expand(sp.cancel(d5 * den / 9))
    if not P.is_polynomial(omega):
        raise RuntimeError("d5 has another denominator")
    same(9 * P / den, d5, "d5")
    return _sys(
        [
            ("d_5", r"\frac{9\,P(\omega)}{1024\,\omega^4(\omega^2+16)^2(\omega^2+144)^5}"),
            (r"P(\omega)", P),
        ]
    )


def _eq27_difference(b, g, w):
    """D of Eq. 27 at a point (both orbits' speeds over the forward one at gamma = 0)."""
    at = {beta: b, gamma: g, omega: w}
    Vb = float(As.asymptotic_speed(sp.pi).subs(at))
    Vf = float(As.asymptotic_speed(sp.S.Zero).subs(at))
    V0 = float(As.asymptotic_speed(sp.S.Zero).subs({**at, gamma: 0}))
    return (abs(Vb) - abs(Vf)) / (2 * V0)


def _table(d1, d3):
    """Section 15's table: D by shooting, Eq. 27's, R3 as printed (the expansion
    gamma (d1 + beta^2 d3)) and the ratio -gamma V1 / V0 unexpanded, each with its error."""
    D = SD.speed_difference()
    R3 = gamma * (d1 + beta**2 * d3)
    rows = [
        "| where | $\\beta$ | $\\gamma$ | $\\omega$ | $D$ numerical | Eq. 27 (error) | "
        "R3 as printed, $\\gamma(d_1 + \\beta^2 d_3)$ (error) | "
        "the ratio $-\\gamma V_1/V_0$ (error) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    errs = {"27": {}, "R3": {}, "ratio": {}}
    for tag, (where, (b, g, w)) in DIFFERENCE_POINTS.items():
        ref = value(f"D_{tag}")
        at = {beta: b, gamma: g, omega: w}
        e27, r3, ratio = _eq27_difference(b, g, w), float(R3.subs(at)), float(D.subs(at))
        errs["27"][tag] = e27 / ref - 1
        errs["R3"][tag], errs["ratio"][tag] = abs(r3 / ref - 1), abs(ratio / ref - 1)
        rows.append(
            f"| {where} | {b:g} | {g:g} | {w:g} | {num(f'D_{tag}')} | {e27:.4g} "
            f"({100 * abs(errs['27'][tag]):.3g} %) | {r3:.4g} ({100 * errs['R3'][tag]:.3g} %) | "
            f"{ratio:.4g} ({100 * errs['ratio'][tag]:.3g} %) |"
        )
    return "\n" + "\n".join(rows) + "\n", errs


def _count(errs, bound):
    return sum(abs(e) <= bound for e in errs.values())


def _pct(errs, *tags):
    return ", ".join(f"{100 * errs[t]:.2g} %" for t in tags)


def section_speed_difference():
    V0, V1 = SD.first_order_speed()
    (v02, v12), (v04, v14) = SD.speed_coefficients(sp.S.Zero, SD.ORDER)
    d1, d3 = _expanded_difference()
    th1, ph1, _ = SD.taylor_terms(sp.S.Zero, 1)[1]
    L = sp.Matrix([[sp.diff(f, x) for x in (SD._v, SD._p)] for f in (th1, ph1)])
    table, errs = _table(d1, d3)
    n = len(errs["R3"])
    d5 = _next_amplitude_term(d1, d3)
    growth = [
        100 * float((b**4 * d5 / d1).subs(omega, 2)) for b in (0.5, 1, 2)
    ]  # beta^4 d5 / d1 along Fig. 5(c)
    at2 = [float((v12 + b**2 * v14).subs(omega, 2)) for b in (1, 2)]
    if not abs(at2[1]) < 0.05 * abs(at2[0]):
        raise RuntimeError("V_1 at beta = 2, omega = 2 was expected to nearly vanish")
    if not min(errs["27"].values()) > 0:
        raise RuntimeError("Eq. 27 should overestimate D everywhere in the table")
    if (
        sp.simplify(
            V0 + gamma * V1 - (beta**2 * (v02 + gamma * v12) + beta**4 * (v04 + gamma * v14))
        )
        != 0
    ):
        raise RuntimeError("V0, V1 are not the sums of their orders")
    lo = [tag for tag in DIFFERENCE_POINTS if tag.startswith("s")]
    ratio = [value(f"D_{t}") for t in lo]
    return "".join(
        [
            r"""
## 15. The backward/forward difference to first order in $\gamma$ (not in the paper)

**Goal.** The headline effect, that the backward orbit is faster than the forward one, as a
formula: $D = (\lvert V_b\rvert - \lvert V_f\rvert)/2V_0$, with $V_0$ the speed at $\gamma = 0$.
Eq. 27 predicts it """
            + f"{1 + min(errs['27'].values()):.1f} to {1 + max(errs['27'].values()):.0f}"
            + r""" times too large (the table below), and adding back the $\gamma$ terms
of the mean of Eq. 26 that Eq. 27 drops (Section 13) does not repair it: those terms are only
part of the $O(\gamma)$ change, and the change of the orbit itself is missing.

**Step 1: the effect is odd in $\gamma$.** By the symmetry of Section 6, $\theta \to \theta + \pi$
is $(\beta, \gamma) \to (-\beta, -\gamma)$ and reverses $\dot x$; $V$ is even in $\beta$. So
$V_b(\beta, \gamma, \omega) = -V_f(\beta, -\gamma, \omega)$, and with $V_f > 0 > V_b$,
$\lvert V_b\rvert - \lvert V_f\rvert = V_f(-\gamma) - V_f(\gamma)$: twice the odd part of $V_f$
in $\gamma$, with a minus sign. At $\gamma = 0$ both orbits swim equally fast, and the
difference is, to leading order,
""",
            _d(
                "D",
                r"-\frac{\gamma}{V_0}\,\frac{\partial V_f}{\partial\gamma}\Big|_{\gamma=0} + O(\gamma^3)",
            ),
            r"""
**Step 2: a regular expansion about the $\gamma = 0$ orbit.** Write the forward orbit as
$z = (\theta, \phi) = z_0(t) + \gamma z_1(t) + O(\gamma^2)$: $z_0$ is the orbit at $\gamma = 0$ and
$z_1$ the periodic solution of Eq. 4 linearised about $z_0$, forced by $\partial(\text{Eq. 4})/\partial\gamma$.
Neither is known in closed form at finite $\beta$, so expand both in the amplitude: the
symmetric orbit satisfies $z(t + T/2) = -z(t)$ (odd harmonics only) and is odd in $\beta$,
$z = \sum_{n\ \rm odd}\beta^n\big(z_{n0}(t) + \gamma z_{n1}(t)\big)$. At each order $n$ the
unknown $z_n$ enters only through the linear part of Eq. 4 about $(0, 0)$,
""",
            _mat(r"\mathbf L_0 + \gamma\mathbf L_1", L),
            r"""
and the rest, $R_n$, is made of the lower orders (for $n = 1$ the forcing
$\beta\sin\omega t\,(\tfrac{15}{4}, 6)^T$). On the harmonic $e^{ik\omega t}$ the problem is
$(ik\omega - \mathbf L_0)z_{n0,k} = R_{n0,k}$ (the $\gamma = 0$ orbit) and then
$(ik\omega - \mathbf L_0)z_{n1,k} = R_{n1,k} + \mathbf L_1 z_{n0,k}$ (the linearised periodic problem).
$\det(ik\omega - \mathbf L_0) = ik\omega(ik\omega + 12)$ vanishes only for $k = 0$, which a
symmetric orbit does not have: the shift of $\theta$, neutral at $\gamma = 0$, never enters, and
the expansion is regular. The $1/ik\omega$ of the $\theta$ row is why the next order carries
$\beta^2/\omega^2$: the expansion is in $\beta$ and $\beta/\omega$.

**Step 3: the mean speed.** Eq. 25 expanded in $(\theta, \phi, \beta)$ to fourth degree and
averaged on the orbit (to $\beta^3$) gives $V_f = V_0 + \gamma V_1 + O(\gamma^2)$ with
""",
            _d("V_j", r"\beta^2 V_{j,2}(\omega) + \beta^4 V_{j,4}(\omega), \quad j = 0, 1"),
            _sys([("V_{0,2}", v02), ("V_{0,4}", v04), ("V_{1,2}", v12), ("V_{1,4}", v14)]),
            r"""
**How the $\beta^4$ terms are obtained.** At order $\beta^3$ the orbit has the harmonics 1 and 3:
$R_3$ collects the cubic terms of Eq. 4 expanded about $(0, 0)$ (from the $\phi$-dependence of the
coefficients and from $\cos\theta$, $\sin\theta$ in $\mu$) evaluated on the $\beta^1$ solution,
and each harmonic is solved with $(ik\omega - \mathbf L_0)^{-1}$ as in Step 2, then again with
$\mathbf L_1$ for the $\gamma$ part. The mean of Eq. 25 to fourth degree in $(\theta, \phi, \beta)$
is then a sum of products of these harmonics. No step is new (each is Step 2's, or Section 14's
averaging), but the bookkeeping, dozens of terms with rational coefficients in $\omega$, is
computer algebra's; by hand one checks the $\beta^2$ terms against R2 (Exercise 13) and the
structure ($V_{j,4}$ carries $1/\omega^2$ from the $\theta$ row's $1/ik\omega$).

(the $\beta^2$ terms are R2 of Section 14 to first order in $\gamma$; the expansion about
$\theta = \pi$ gives $-V_0 + \gamma V_1$, as Step 1 says), so that $V_b = -V_0 + \gamma V_1$ and
""",
            _sys(
                [("D", r"-\gamma\,\frac{V_1}{V_0}"), ("", gamma * d1 + gamma * beta**2 * d3)], "R3"
            ),
            r"""
up to $O(\gamma^3, \gamma\beta^4)$, with $d_1 = 72/(\omega^2 + 144)$ and
$d_3 = -81(17\omega^2 + 1872)/(\omega^2 + 144)^3$: the effect is $72\gamma/(\omega^2 + 144)$ at small
amplitude, and a larger amplitude lowers it. The ratio $-\gamma V_1/V_0$ left unexpanded is the
same to this order but a different function at finite $\beta$ (at $\omega = 2$ its numerator
$V_{1,2} + \beta^2V_{1,4}$ nearly vanishes at $\beta = 2$, where $D$ does not); the table shows
both, R3 as printed being the expansion.

**Step 4: what is left.** The neglected terms are $O(\gamma^3)$ (the next odd power) and
$O(\gamma\beta^4)$ (the next order of the amplitude). Along $\beta \to 0$ with $\gamma/\beta$
fixed, $D = O(\beta)$ and its error is $O(\beta^3)$: halving $\beta$ and $\gamma$ divides the
error by 8 (a test measures the slope, and in the paper's scaling $\gamma \propto \beta^2$,
where the error is $O(\beta^6)$ against $D = O(\beta^2)$, the slope 6). Eq. 27 has its own
$O(\gamma)$ term (through Eq. 24's $\gamma$) but not the change of $a_1, b_1$ with $\gamma$ nor the
$\gamma$ terms of Eq. 26, so its $D$ is proportional to $\gamma$ with the wrong coefficient and
its relative error does not fall with $\beta$.

**Step 5: against the full model.** $D$ by shooting on the full Eq. 4 (both orbits and the
forward one at $\gamma = 0$), and the three predictions (relative error in brackets):
""",
            table,
            f"""
Of the {n} points: Eq. 27 within 5 % at {_count(errs["27"], 0.05)}, within 20 % at
{_count(errs["27"], 0.2)}; R3 as printed within 5 % at {_count(errs["R3"], 0.05)} and within 20 %
at {_count(errs["R3"], 0.2)}; the unexpanded ratio within 5 % at {_count(errs["ratio"], 0.05)} and
within 20 % at {_count(errs["ratio"], 0.2)} of them. Along the scaling the numerical $D$ halves
with $\\beta$ ({ratio[0]:.4f}, {ratio[1]:.4f}, {ratio[2]:.4f}) and R3's error falls by about 4
each time, its relative $O(\\beta^2)$ ($O(\\gamma^2)$ here, the $\\gamma^3$ term). R3 holds where
$\\beta/\\omega$ and $\\gamma$ are small: along Fig. 5(a) ($\\beta = 1$, $\\gamma = 0.06$) from
$\\omega = 2$ to 30 ({_pct(errs["R3"], "a_w2", "a_w5", "a_w10", "a_w30")}), along Fig. 5(c)
($\\omega = 2$) to $\\beta = 2$ ({_pct(errs["R3"], "c_b05", "c_b1", "c_b2")} at $\\beta$ = 0.5, 1, 2),
and in Fig. 5(b) ($\\beta = 2$, $\\gamma = 0.3$) to within {math.ceil(100 * max(errs["R3"][t] for t in ("b_w3", "b_w10", "b_w30")))} %
({_pct(errs["R3"], "b_w30", "b_w10", "b_w3")} at $\\omega$ = 30, 10, 3). Eq. 27 holds nowhere for
$D$, although it gets $V$ itself (Section 13).

**How R3's error grows.** Carried one order further (the orbit to $\\beta^5$, $V$ to $\\beta^6$),
the expansion continues $D = \\gamma(d_1 + \\beta^2d_3 + \\beta^4d_5) + O(\\gamma^3, \\gamma\\beta^6)$ with
""",
            _d5_display(d5),
            f"""
so R3's relative error is $\\beta^4d_5/d_1$ plus the $O(\\gamma^2)$ of the $\\gamma^3$ term: at fixed
$\\gamma$ and $\\omega$ it grows with $\\beta^4$, sixteen times per doubling of $\\beta$ (the
$\\omega^{{-4}}$ of $d_5$ at small $\\omega$ makes it a growth in $(\\beta/\\omega)^4$). Along Fig. 5(c)
$\\beta^4d_5/d_1$ is {growth[0]:.2g} %, {growth[1]:.2g} % and {growth[2]:.2g} % at $\\beta$ = 0.5, 1 and
2: below the $O(\\gamma^2)$ part (about 0.2 % at $\\gamma = 0.1$) at the first two, the larger part at
$\\beta = 2$, where $\\beta/\\omega = 1$ and the next terms are as large (adding $\\gamma\\beta^4d_5$ there
overshoots).
""",
            box(BOX15),
        ]
    )

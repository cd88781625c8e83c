"""The parts of docs/derivation.md that make it a chapter: the worked example in physical
units (after Section 6), the exercises at the end of the main sections with their answers
(Appendix D), and the summary of results (after Section 15).  Every number is computed
here, from the derivation or from the recorded numerics (derive/paper/notes.py)."""

import math

import sympy as sp

from ...core.symbols import gamma, omega
from .. import linear_response as LR
from ..notes import DIFFERENCE_POINTS, DIFFERENCES, SMALL_BETA_POINTS
from .bifurcations import worst
from .common import pct, value

# ------------------------------------------------------------------ the worked example

#: a swimmer of stated size: link length and radius, water, a spring, a field at 20 Hz
LINK = 10e-6  # m
RADIUS = 0.5e-6  # m
VISCOSITY = 1.0e-3  # Pa s (water at 20 C)
FREQUENCY = 20.0  # Hz
FIELD_B = 2.0e-3  # T, the oscillating field
#: the point of Sections 12-13 whose speeds the document has: beta, gamma, omega
POINT = (1.0, 0.06, 2.0)


def _sci(x):
    """x as LaTeX, m \\times 10^{e} with three significant figures."""
    e = math.floor(math.log10(abs(x)))
    return f"{x / 10**e:.3g}\\times10^{{{e}}}"


def worked_example():
    b_, g_, w_ = POINT
    ct = 2 * math.pi * VISCOSITY / math.log(LINK / RADIUS)
    Omega = 2 * math.pi * FREQUENCY
    tk = w_ / Omega  # omega = Omega t_k fixes the spring through t_k
    k = ct * LINK**3 / tk
    h = b_ * k / FIELD_B  # beta = b h / k
    c = g_ * k / h  # gamma = c h / k
    unit = LINK / tk  # the speed unit l / t_k
    Vf, Vb = value("V_fwd_numeric"), value("V_back_numeric")
    return f"""
### Worked example: a swimmer in physical units

Take links of $l = {LINK * 1e6:g}\\ \\mu\\mathrm{{m}}$ and radius $a = {RADIUS * 1e6:g}\\ \\mu\\mathrm{{m}}$ in
water, $\\mu = {VISCOSITY:g}\\ \\mathrm{{Pa\\,s}}$, driven at $f = {FREQUENCY:g}\\ \\mathrm{{Hz}}$. Slender-body
theory gives, to leading order in $1/\\ln(l/a)$, $c_t \\approx 2\\pi\\mu/\\ln(l/a) = {ct:.3g}\\ \\mathrm{{N\\,s\\,m^{{-2}}}}$
(and $c_n \\approx 2c_t$, the model's ratio). Aim at the point where Sections 12-13 check their
formulas, $(\\beta, \\gamma, \\omega) = ({b_:g}, {g_:g}, {w_:g})$:

1. $\\omega = \\Omega t_k = 2\\pi f\\,t_k = {w_:g}$ fixes $t_k = {tk * 1e3:.3g}\\ \\mathrm{{ms}}$, hence the spring,
   $k = c_tl^3/t_k = {_sci(k)}\\ \\mathrm{{N\\,m}}$.
2. $\\beta = bh/k = {b_:g}$ with an oscillating field of $b = {FIELD_B * 1e3:g}\\ \\mathrm{{mT}}$ needs the moment
   $h = {_sci(h)}\\ \\mathrm{{A\\,m^2}}$.
3. $\\gamma = ch/k = {g_:g}$ is a static field of $c = \\gamma k/h = {c * 1e3:.3g}\\ \\mathrm{{mT}}$.
4. The speed unit is $l/t_k = {unit * 1e6:.0f}\\ \\mu\\mathrm{{m\\,s^{{-1}}}}$, and the numerical speeds of
   Section 13 ($V = {Vf:.4f}$ forward, ${Vb:.4f}$ backward) become
   ${Vf * unit * 1e6:.1f}\\ \\mu\\mathrm{{m\\,s^{{-1}}}}$ forward and ${abs(Vb) * unit * 1e6:.1f}\\ \\mu\\mathrm{{m\\,s^{{-1}}}}$
   backward: about {Vf * unit / LINK / FREQUENCY:.2f} and {abs(Vb) * unit / LINK / FREQUENCY:.2f} body lengths per
   field period.
"""


# ------------------------------------------------------------------ the exercises


def _exercises():
    """section -> [(question, answer)], the answers checked here."""
    C = sp.Symbol("C")
    # Section 5 at phi = 0: thetadot = 3 ((C^2 + 9) L - (C + 3)^2 k phi) / (c_t l^3 (9 - C^2))
    thd0 = (3 * (C**2 + 9) / (9 - C**2)).subs(C, 1)
    assert thd0 == sp.Rational(15, 4)
    x = sp.Symbol("x")
    mean = lambda f: sp.integrate(f, (x, 0, 2 * sp.pi)) / (2 * sp.pi)  # noqa: E731
    assert mean(sp.cos(x) ** 4) == sp.Rational(3, 8)
    assert mean(sp.sin(x) ** 2 * sp.cos(x) ** 2) == sp.Rational(1, 8)
    s_ = sp.Symbol("s", positive=True)
    lc = sp.Symbol("l", positive=True)
    assert sp.integrate(s_**2, (s_, 0, lc)) == lc**3 / 3
    bc = math.sqrt(0.1 * (2**2 + 144) / 18)
    wc = math.sqrt(18 * 1**2 / 0.06 - 144)
    assert abs(bc - value("beta_c_w2_linear")) < 1e-5 and abs(wc - value("omega_c_linear")) < 1e-4
    V2 = LR.V2()
    assert sp.simplify(V2.subs(omega, 3 * sp.sqrt(gamma)) - 108 / (48 + 15 * gamma) ** 2) == 0
    d0 = sp.series((V2.subs(gamma, -gamma) - V2) / (2 * V2.subs(gamma, 0)), gamma, 0, 2)
    assert sp.simplify(d0.removeO() - 72 * gamma / (omega**2 + 144)) == 0
    v12 = sp.series(V2, gamma, 0, 2).removeO().coeff(gamma, 1)
    assert sp.simplify(v12 + 486 / (omega**2 + 144) ** 2) == 0
    ex = {
        1: [
            (
                "From $\\mathbf L = h\\hat{\\mathbf t}\\times\\mathbf B$ show that "
                "$L = h(b\\sin\\Omega t\\cos\\theta - c\\sin\\theta)$. Where is the torque zero "
                "when $b = 0$, and which of the two positions is stable?",
                "$L = h(t_xB_y - t_yB_x)$. With $b = 0$, $L = -hc\\sin\\theta$ vanishes at "
                "$\\theta = 0$ (stable: $dL/d\\theta = -hc < 0$) and $\\theta = \\pi$ (unstable).",
            )
        ],
        2: [
            (
                "Show that the rotational drag of a link about one of its ends is "
                "$c_nl^3/3$, four times the value about its centre.",
                "$\\int_0^l c_ns^2\\,ds = c_nl^3/3 = 4\\cdot c_nl^3/12$.",
            )
        ],
        4: [
            (
                "Work out $A_{11}$ and $A_{22}$ as $A_{23}$ is worked in Step 5.",
                "$A_{11} = c_tl(1 + 1 + \\sin^2\\phi) = c_tl(2 + \\sin^2\\phi)$ and "
                "$A_{22} = c_tl(2 + 1 + \\cos^2\\phi) = c_tl(3 + \\cos^2\\phi)$.",
            )
        ],
        5: [
            (
                "At $\\phi = 0$, find $\\dot\\theta$ from A12 and compare it with the "
                "coefficient of $\\mu$ in Eq. 5.",
                "$\\dot\\theta = 3\\cdot10L/(8c_tl^3) = \\tfrac{15}{4}L/(c_tl^3)$: the "
                "$\\tfrac{15}{4}$ of Eq. 5.",
            ),
            (
                "Show that $\\det\\hat{\\mathbf A}_{vv} = 9 - \\cos^2\\phi$ (Step 2) and explain why "
                "it cannot vanish.",
                "$(2 + s^2)(3 + c^2) - s^2c^2 = 6 + 2c^2 + 3s^2 = 9 - c^2 \\ge 8$.",
            ),
        ],
        6: [
            (
                "Check that $(\\theta, \\phi, t) \\to (-\\theta, -\\phi, t + T/2)$ maps solutions "
                "of Eq. 4 to solutions.",
                "$\\mu \\to -\\mu$ (both of its terms change sign), the coefficients are even in "
                "$\\phi$, so both right-hand sides change sign, as do the left-hand sides.",
            ),
            (
                "In the worked example, double the link length at the same field frequency and "
                "the same $(\\beta, \\gamma, \\omega)$. How must $k$ change, and what happens to the "
                "speed in micrometres per second?",
                "$t_k$ is fixed by $\\omega$ and $f$, so $k = c_tl^3/t_k$ grows eight times "
                "(times the change of $c_t$ through $\\ln(l/a)$); the speed $V\\,l/t_k$ doubles.",
            ),
        ],
        9: [
            (
                "Show $\\overline{\\cos^4\\omega t} = \\tfrac38$ and "
                "$\\overline{\\sin^2\\omega t\\cos^2\\omega t} = \\tfrac18$.",
                "$\\cos^4x = (3 + 4\\cos2x + \\cos4x)/8$; $\\sin^2x\\cos^2x = \\tfrac14\\sin^22x = "
                "(1 - \\cos4x)/8$.",
            )
        ],
        10: [
            (
                "Repeat Step 5 keeping the $\\gamma$ terms $\\tfrac{15}{8}a_0^2b_1\\gamma\\omega$ and "
                "$-\\tfrac{15}{8}a_0^2a_1\\gamma\\omega$. Does the sign of the criticality change for "
                "$\\gamma \\ll \\beta$?",
                "No: relative to the $\\beta a_0^2$ terms they are $O(\\gamma)$ or smaller (with "
                "$b_1 = -2\\gamma/\\beta$ and $a_1 = O(\\beta/\\omega)$), so $a_0^2$ keeps the sign of "
                "$\\beta - \\beta_c$.",
            )
        ],
        11: [
            (
                "From R1, find $\\beta_c$ at $\\gamma = 0.1$, $\\omega = 2$ and $\\omega_c$ at "
                "$\\beta = 1$, $\\gamma = 0.06$.",
                f"$\\beta_c = \\sqrt{{0.1\\cdot148/18}} = {bc:.5f}$; "
                f"$\\omega_c = \\sqrt{{18/0.06 - 144}} = \\sqrt{{156}} = {wc:.4f}$ (the table of Step 4).",
            )
        ],
        14: [
            (
                "Show that $V_2$ is largest at $\\omega^* = 3\\sqrt\\gamma$ and that "
                "$V_2(\\omega^*) = 108/(48 + 15\\gamma)^2$.",
                "Only $(\\omega - 9\\gamma/\\omega)^2$ depends on $\\omega$; it vanishes at "
                "$\\omega^2 = 9\\gamma$, where $V_2 = \\tfrac{27}{4}/(12 + \\tfrac{15}{4}\\gamma)^2$.",
            )
        ],
        15: [
            (
                "From R2 alone, show that $D \\to 72\\gamma/(\\omega^2 + 144)$ for small "
                "$\\beta$ and $\\gamma$.",
                "$D = (V_2(-\\gamma) - V_2(\\gamma))/(2V_2(0))$; the denominator of $V_2$ is "
                "$\\omega^2 + 144 + 72\\gamma + O(\\gamma^2)$, so $D = 72\\gamma/(\\omega^2 + 144) + "
                "O(\\gamma^2)$ (the box of this section).",
            ),
            (
                "Show from R2 that $V_{0,2} = \\tfrac{27}{4}/(\\omega^2 + 144)$ and "
                "$V_{1,2} = -486/(\\omega^2 + 144)^2$ (the $\\beta^2$ terms of Step 3).",
                "$V_2$'s denominator is $\\omega^2 + 144 + 72\\gamma + O(\\gamma^2)$, so "
                "$V_2 = \\tfrac{27}{4}/(\\omega^2 + 144) - \\tfrac{27}{4}\\cdot72\\gamma/(\\omega^2 + 144)^2 + "
                "O(\\gamma^2)$, and $\\tfrac{27}{4}\\cdot72 = 486$.",
            ),
            (
                "Why is the effect $D$ odd in $\\gamma$, and why does it vanish at $\\gamma = 0$?",
                "By Section 6, $V_b(\\gamma) = -V_f(-\\gamma)$, so $\\lvert V_b\\rvert - "
                "\\lvert V_f\\rvert = V_f(-\\gamma) - V_f(\\gamma)$, odd in $\\gamma$.",
            ),
        ],
    }
    return ex


EXERCISES = _exercises()


def _numbered():
    n, out = 0, {}
    for section in sorted(EXERCISES):
        out[section] = []
        for q, a in EXERCISES[section]:
            n += 1
            out[section].append((n, q, a))
    return out


NUMBERED = _numbered()


def exercises(section):
    """The ``### Exercises`` of a main section ('' if it has none)."""
    if section not in NUMBERED:
        return ""
    items = "\n".join(f"{n}. {q}" for n, q, _ in NUMBERED[section])
    return f"\n### Exercises\n\n{items}\n\n(Answers and hints in Appendix D.)\n"


def answers():
    lines = ["\n## Appendix D. Answers and hints to the exercises\n"]
    for section in sorted(NUMBERED):
        for n, _, a in NUMBERED[section]:
            lines.append(f"{n}. (Section {section}) {a}")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ the summary


def _r3_errors():
    out = {}
    for tag, (_, (b, g, w)) in DIFFERENCE_POINTS.items():
        r3 = 72 * g / (w**2 + 144) - 81 * b**2 * g * (17 * w**2 + 1872) / (w**2 + 144) ** 3
        out[tag] = abs(r3 / DIFFERENCES[tag] - 1)
    return out


def summary():
    r3 = _r3_errors()
    r2 = max(
        abs(value(f"Vb2_{k}_exact_{t}") / value(f"Vb2_{k}_numeric_{t}") - 1)
        for t in ("g006_w2", "g01_w2", "g01_w10")
        for k in ("back", "fwd")
    )
    g, w = SMALL_BETA_POINTS["g006_w2"]
    e27 = (
        pct(value("V_back_eq27"), value("V_back_numeric")),
        pct(value("V_fwd_eq27"), value("V_fwd_numeric")),
    )
    cphi = math.cos(max(value("phi_max_check_forward"), value("phi_max_check_backward")))
    coef_off = 100 * abs((cphi + 3) ** 2 / (9 - cphi**2) / 2 - 1)
    crit = all(value(f"nf_c_{k}") < 0 for k in ("w2", "w10", "omega"))
    assert crit
    rows = [
        "| result | formula | assumptions | where it holds | measured against the full model |",
        "|---|---|---|---|---|",
        "| A12, Eq. 4, 25 (Sections 2-6) | the velocities of the swimmer | RFT with "
        "$c_n = 2c_t$, no inertia, planar | the model itself | exact: the equations the "
        "numerics solve |",
        "| Eq. 8 (Section 7) | $\\ddot\\theta + 12\\dot\\theta = \\tfrac{15}{4}\\dot\\mu + 9\\mu$ | "
        "$\\cos\\phi \\approx 1$ | $6\\beta/\\sqrt{\\omega^2+144} \\lesssim 0.5$ | the "
        f"coefficient $(\\cos\\phi+3)^2/(9-\\cos^2\\phi)$ {coef_off:.0f} % off its value 2 at "
        "the check point $(1, 0.06, 2)$ (Section 7's table) |",
        "| Eq. 15 (Section 10) | the first-harmonic pitchfork | Eq. 9 (second order about "
        "$\\pi$), first harmonic | near the transition, $\\beta/\\omega$ small | within "
        f"{worst('eq15'):.1f} % of the Floquet transition at three settings |",
        "| criticality (Section 10) | $a_0^2 = 2(1 - \\beta_c^2/\\beta^2)$: subcritical | "
        "linear response, $\\gamma \\ll \\beta$ | $\\beta/\\omega$ small | the sign agrees with "
        "the numerical normal form at the three settings; the size changes by half with the "
        "dropped cubic |",
        "| R1 (Section 11) | $\\gamma(\\omega^2 + 144) = 18\\beta^2$ | linear response, "
        "$\\gamma \\ll \\beta$ | below the nose of Fig. 3(a) | within "
        f"{worst('linear'):.1f} % at three settings |",
        "| Eq. 20 (Section 12) | R1 with one quadratic term per balance | the paper's "
        f"$\\varepsilon$-ordering | where $S > 0$ | within {worst('eq20'):.1f} % at three "
        "settings |",
        "| Eq. 27 (Section 13) | $V(\\beta, \\gamma, \\omega)$ with Eq. 21, 24 | first harmonics, "
        "$O(\\varepsilon^4)$ of the mean | the paper's scaling: $\\gamma \\ll \\beta \\ll 1 < \\omega$ | "
        f"{e27[0]} % (backward), {e27[1]} % (forward) at $(1, 0.06, 2)$; wrong by "
        "$1 \\pm \\gamma f(\\omega)$ at small $\\beta$ |",
        "| R2 (Section 14) | $V_2 = \\frac{27/4}{(\\omega - 9\\gamma/\\omega)^2 + "
        "(12 + 15\\gamma/4)^2}$ | $\\beta \\to 0$, exact in $\\gamma$, $\\omega$ | small "
        f"$\\beta$ | within {100 * r2:.4f} % at $\\beta = 0.01$ ($\\gamma = {g:g}$-0.1, "
        f"$\\omega = {w:g}$-10) |",
        "| R3 (Section 15) | $D = \\gamma(d_1 + \\beta^2d_3)$ | first order in $\\gamma$, "
        "$O(\\beta^4)$ dropped | $\\beta/\\omega$, $\\gamma$ small; error grows as $\\beta^4$ | "
        f"within 5 % at {sum(e < 0.05 for e in r3.values())} of {len(r3)} points, within 20 % "
        f"at {sum(e < 0.2 for e in r3.values())} |",
    ]
    return (
        "\n## Summary of results\n\nEach result, what it assumes, where it holds and how close "
        "it comes to the full model (the numbers are the ones derived and tabulated in its "
        "section; Appendix A lists the checks):\n\n" + "\n".join(rows) + "\n"
    )

"""Errata: where the printed equations (derive/paper/printed.py) and the derivation disagree.

Each entry says what is printed, what the derivation gives, why, and which test shows
it; ``corrected(key)`` returns the corrected form that the test checks against the
derivation (the printed one is checked to differ).  The table in README.md and in
docs/derivation.md is generated from ``ERRATA``.
"""

from dataclasses import dataclass

import sympy as sp

from ..core.symbols import Omega, b, beta, c, c_t, gamma, h, k, l, omega, phi, t, theta
from . import printed as P
from .notes import NUMERIC_CHECKS
from .symbols import vartheta


@dataclass(frozen=True)
class Erratum:
    key: str
    equation: str
    printed: str
    derived: str
    why: str
    test: str


ERRATA = (
    Erratum(
        "eq1_time",
        "Eq. 1",
        r"$\mathbf B(t) = c\hat{\mathbf x} + b\sin(\Omega\tau)\hat{\mathbf y}$",
        r"$\mathbf B(t) = c\hat{\mathbf x} + b\sin(\Omega t)\hat{\mathbf y}$",
        "the field is a function of $t$ (as Section 2 writes it); $\\tau$ is defined nowhere "
        "before and is the spring torque $\\tau=-k\\phi$ in Eq. 2's text and A6",
        "tests/test_errata.py::test_eq1_time",
    ),
    Erratum(
        "eq3_vt",
        "Eq. 3, $v_t$",
        r"$\cos\phi\,(bh\sin\theta + k\phi - bh\cos\theta\sin\Omega t)$",
        r"$\cos\phi\,(ch\sin\theta + k\phi - bh\cos\theta\sin\Omega t)$",
        "the static field enters through $c$, as in A11 and A12",
        "tests/test_errata.py::test_eq3",
    ),
    Erratum(
        "eq3_vn",
        "Eq. 3, $v_n$",
        r"$\cos^2\phi\,(c\sin\theta+\dots)$ and $\sin(t\omega)$",
        r"$\cos^2\phi\,(ch\sin\theta+\dots)$ and $\sin(t\Omega)$",
        "the torque is $h(b\\cos\\theta\\sin\\Omega t - c\\sin\\theta)$; Eq. 3 is dimensional",
        "tests/test_errata.py::test_eq3",
    ),
    Erratum(
        "eq3_thetadot",
        "Eq. 3, $\\dot\\theta$",
        r"$(\sin^2\phi-19)(ch\sin\theta + kh\phi - \dots)$",
        r"$(\sin^2\phi-19)(ch\sin\theta + k\phi - \dots)$",
        "the spring torque is $-k\\phi$ (A6); $kh\\phi$ is not even a torque",
        "tests/test_errata.py::test_eq3",
    ),
    Erratum(
        "eq4_alpha",
        "Eq. 4, $\\dot\\theta$",
        r"$\dots + 36\alpha\phi\cos\phi$, split over two rows",
        r"$\dots + 36\phi\cos\phi$, one row",
        "$\\alpha$ is defined nowhere; A12 made dimensionless gives 1",
        "tests/test_errata.py::test_eq4_alpha",
    ),
    Erratum(
        "eq11_labels",
        "Eq. 11",
        r"$M_0 + \sum M_k \sin k\omega t + N_k\cos k\omega t$",
        r"$M_0 + \sum M_k \cos k\omega t + N_k\sin k\omega t$",
        "Eq. 12's $M_1$ holds $-a_1\\omega^2$, the $\\cos$ part of $\\ddot{\\tilde\\theta}$ "
        "(also: the sum's upper limit is printed $k$, its own index, and the brackets around "
        "$M_k\\sin + N_k\\cos$ are missing; the residual has harmonics up to $3\\omega$)",
        "tests/test_errata.py::test_eq11_labels",
    ),
    Erratum(
        "eq20_root",
        "Eq. 20",
        r"$32\omega(\sqrt{S}+8\omega) + 10\gamma(5\omega^2+144) = 0$",
        r"$32\omega(8\omega-\sqrt{S}) + 10\gamma(5\omega^2+144) = 0$",
        "the print takes the root $a_1=-2(\\sqrt S+8\\omega)/(15\\beta)$ of Eq. 17, which does not "
        "vanish with the forcing; with it every term is positive and there is no transition. "
        "The small root $a_1=2(\\sqrt S-8\\omega)/(15\\beta)$ gives the corrected form, whose "
        "root agrees with Eq. 15",
        "tests/test_errata.py::test_eq20_root",
    ),
    Erratum(
        "eq23_phi",
        "Eq. 23",
        r"$\ddot\phi + 6(\gamma(\pi-\theta) - 2\phi + \beta(-1+\tfrac12(\theta-\pi)^2)\sin\omega t) = 0$",
        r"$\dot\phi + 6(\gamma(\pi-\theta) + 2\phi + \beta(1-\tfrac12(\theta-\pi)^2)\sin\omega t) = 0$",
        "the second row of Eq. 5 is first order in $\\phi$; two signs are flipped. Eq. 24 "
        "follows from the corrected form, not from the printed one",
        "tests/test_errata.py::test_eq23",
    ),
    Erratum(
        "a2_shape",
        "A2",
        r"$(\dot x,\dot y)^T = R_{3\times3}^T (v_t, v_n)^T$",
        r"$(\dot x,\dot y)^T = R_{2\times2}^T (v_t, v_n)^T$",
        "a 3x3 matrix cannot act on a 2-vector; its upper 2x2 block gives A13",
        "tests/test_errata.py::test_a2_shape",
    ),
    Erratum(
        "a8_transpose",
        "A8, second equation",
        r"$\mathbf R_{bu}\mathbf v_b + R_{uu}\dot\phi = \dots$",
        r"$\mathbf R_{bu}^T\mathbf v_b + R_{uu}\dot\phi = \dots$",
        "$\\mathbf R_{bu}$ is $3\\times1$ and $\\mathbf v_b$ is $3\\times1$: the product is not "
        "defined; $\\sum\\mathbf E_i^T\\mathbf R_i\\mathbf T_i = \\mathbf R_{bu}^T$ "
        "($\\mathbf R_i$ symmetric), as A9 writes it",
        "tests/test_errata.py::test_a8_transpose",
    ),
    Erratum(
        "a8_link_index",
        "A8 (and A6)",
        r"$\sum\mathbf T_i^T\mathbf F_b$, $\sum\mathbf E_i^T\mathbf F_b - k\phi$",
        r"$\sum\mathbf T_i^T\mathbf F_{b,i}$, $\sum\mathbf E_i^T\mathbf F_{b,i} - k\phi$, "
        r"$\mathbf F_{b,1} = (0,0,\mathbf L\cdot\hat{\mathbf z})$, $\mathbf F_{b,2} = 0$",
        "only the head is magnetised; with the one $\\mathbf F_b$ of A6 on both links the sums "
        "give $(0, 0, 2\\mathbf L\\cdot\\hat{\\mathbf z}, -\\mathbf L\\cdot\\hat{\\mathbf z}-k\\phi)$ "
        "instead of A11's $(0, 0, \\mathbf L\\cdot\\hat{\\mathbf z}, -k\\phi)$; A7 and A9 "
        "carry the index",
        "tests/test_errata.py::test_a8_link_index",
    ),
)


@dataclass(frozen=True)
class Note:
    """Where the print is a deliberate approximation, not a misprint: what it keeps, what
    it drops and why that is consistent, and the test that shows it."""

    key: str
    equation: str
    printed: str
    full: str
    why: str
    test: str


def _eq27_small_beta_error():
    """|Eq. 27 / shooting - 1| of the backward V / beta^2 at beta = 0.01, gamma = 0.06, omega = 2
    (derive/paper/notes.py, recomputed by the tests)."""
    return abs(
        NUMERIC_CHECKS["Vb2_back_eq27_g006_w2"][0] / NUMERIC_CHECKS["Vb2_back_numeric_g006_w2"][0]
        - 1
    )


NOTES = (
    Note(
        "eq27_truncation",
        "Eq. 27",
        r"$V \approx -\tfrac{3}{64}(4\beta b_1 + 16c_1^2 + 4\beta d_1 + 16 d_1^2)$",
        r"$\bar{\dot x} = -\tfrac{3}{64}(4\beta b_1 + 16c_1^2 + 4\beta d_1 + 16 d_1^2) "
        r"+ \tfrac{3}{16}\gamma(a_1^2 + b_1^2 + a_1c_1 + b_1 d_1)$",
        "the time mean of Eq. 26 has four $\\gamma$ terms more. The paper does not state its "
        "truncation; the one that gives Eq. 27 counts $a_1, c_1 = O(\\varepsilon^{3/2})$ and "
        "$b_1, d_1 = O(\\varepsilon^2)$ on the solution ($\\gamma\\sim\\varepsilon^2$, "
        "$\\beta\\sim\\varepsilon$, $\\omega\\sim\\varepsilon^{-1/2}$) and keeps $O(\\varepsilon^3)$ "
        "and $O(\\varepsilon^4)$: the dropped terms are $O(\\varepsilon^5)$ and "
        "$O(\\varepsilon^6)$, and the terms of Eq. 25 beyond Eq. 26 add $O(\\varepsilon^6)$. "
        "Consistent is not accurate at the paper's own parameters: there the formally small "
        "$\\gamma$ corrections are not small (the $\\gamma$ term of Eq. 17's radicand, "
        "$64\\omega^2(1 - 45\\gamma/\\omega^2)$, is $45\\gamma/\\omega^2 \\approx 0.7$ of the leading "
        "one at $\\omega = 2$, $\\gamma = 0.06$), and Eq. 21 drops the $\\gamma$ terms of "
        "Eqs. 16, 19 altogether, so that even at $\\beta = 0.01$ Eq. 27 is "
        f"{100 * _eq27_small_beta_error():.1f} % off the exact speed there "
        "(docs/derivation.md, Section 14)",
        "tests/test_errata.py::test_eq27_truncation",
    ),
)


#: slips in the text (references, captions) that no equation test can show
TEXT_SLIPS = (
    "Appendix A: 'Eq. (1) can be written in the matrix form' refers to the drag law, Eq. (2).",
    "Fig. 3 caption: the asymptotic curve is 'obtained below in in Eq. (19)'; it is Eq. (20) "
    "(and 'in' is doubled).",
    "Fig. 4 caption: '(a) and (c), omega = 2, gamma = 0.1' should read '(a) and (d)'.",
    "Fig. 5 caption: the analytical speed is 'using Eq. (23)'; it is Eq. (27).",
    "Section 3.2: 'Multiplying the first equation of (5) by (D+12) and substituting Eq. (6), one "
    "obtains (7)': Eq. (7) still holds (D+12) phi; Eq. (6) is substituted only in the next step "
    "('Eliminating phi by substitution of (6) into (7)').",
    "Section 3.2.3: 'The mean speed xdot(t) ... can be obtained as (25)': Eq. (25) is the "
    "velocity xdot(t); the mean speed is its time mean V (Eq. 27).",
    "Section 3.2.2: 'Which gives a1 as (17)' and 'Substituting (17) and (18) into (19)' also use "
    "b1 = -2 gamma / beta of Eq. (13), which the text does not say (Eq. 17 contains gamma only "
    "through it).",
    "Section 3.2.3: 'the symmetric periodic solution of (12) with a0 = 0 is obtained as (21)': "
    "Eq. (21) solves the truncated pair (16), (19) (without Eq. 13, hence no gamma), not Eq. (12).",
    "Section 3.2.3: 'In Fig. 5(c), for large beta, the deviation ... is very large since beta and "
    "gamma are large, ... and it is not shown for higher values of beta': the sentence mixes two "
    "panels. 'Since beta and gamma are large' describes Fig. 5(b), the panel with larger beta and "
    "gamma (Section 3.1: 'amplified for larger beta and gamma, see Fig. 5(b)'); 'not shown for "
    "higher values of beta' fits Fig. 5(c), X against beta, which the next sentence introduces "
    "afresh.",
    "Section 3.2.3: 'The dashed curves in Fig. 5 (a) and (c) show the analytical prediction of V': "
    "V is drawn in Fig. 5(a) and (b); (c) shows the displacement X.",
    "Appendix A, before (A7): 'the net forces and torques on each link will be zero': (A7) is not "
    "the balance of each link (that one would need the joint's reaction force on each) but the "
    "sum over the links projected on the swimmer's degrees of freedom (virtual power), in which "
    "the reaction forces cancel.",
    "Appendix A, last line: 'Using the nondimensionalization introduced in Section 2, one obtains "
    "Eq. (25)': Section 2 scales time and frequency only; Eq. (25) also needs the length unit l "
    "(velocities in l / t_k), which is never stated.",
)


def _G():
    return c * h * sp.sin(theta) + k * phi - b * h * sp.cos(theta) * sp.sin(t * Omega)


def corrected(key):
    """The corrected form of an erratum, in the shape of the printed one."""
    sin, cos = sp.sin, sp.cos
    if key == "eq3_vt":
        return -(
            3 * sin(phi) * (cos(phi) * _G() + 3 * k * phi) / (c_t * l**2 * (cos(phi) ** 2 - 9))
        )
    if key == "eq3_vn":
        return (
            6
            * (cos(phi) ** 2 * _G() - (sin(phi) ** 2 + 5) * _G() + 4 * k * phi * cos(phi))
            / (c_t * l**2 * (68 - 4 * cos(2 * phi)))
        )
    if key == "eq3_thetadot":
        return (
            3 * cos(phi) ** 2 * _G() - 3 * (sin(phi) ** 2 - 19) * _G() + 36 * k * phi * cos(phi)
        ) / (c_t * l**3 * (cos(2 * phi) - 17))
    if key == "eq4_alpha":
        return P.eq4()[0].subs(P.alpha, 1)
    if key == "eq20_root":
        return (32 * omega * (8 * omega - P._S()) + 10 * gamma * (5 * omega**2 + 144)) / (25 * beta)
    if key == "eq23_phi":
        return P.phi_dot_symbol + 6 * (
            gamma * (-vartheta)
            + 2 * phi
            + beta * (1 - sp.Rational(1, 2) * vartheta**2) * sin(t * omega)
        )
    if key == "eq1_time":
        return P.eq1().subs(P.tau, t)
    if key == "a8_transpose":
        return P.a8_coupling().T
    if key == "a8_link_index":
        from ..core.mechanics import magnetic_torque, transformation_matrices

        T1, T2, E1, E2 = transformation_matrices()
        F1, F2 = sp.Matrix([0, 0, magnetic_torque()]), sp.zeros(3, 1)
        rb = T1.T * F1 + T2.T * F2
        return sp.Matrix([rb[0], rb[1], rb[2], (E1.T * F1 + E2.T * F2)[0, 0] - k * phi])
    if key == "a2_shape":
        return P.a2_rotation()[:2, :2]
    raise KeyError(key)


def markdown_table():
    rows = ["| equation | as printed | as derived | why | test |", "|---|---|---|---|---|"]
    for e in ERRATA:
        rows.append(f"| {e.equation} | {e.printed} | {e.derived} | {e.why} | `{e.test}` |")
    return "\n".join(rows)


def notes_table():
    rows = [
        "| equation | as printed | in full | why the print stands | test |",
        "|---|---|---|---|---|",
    ]
    for n in NOTES:
        rows.append(f"| {n.equation} | {n.printed} | {n.full} | {n.why} | `{n.test}` |")
    return "\n".join(rows)

"""The derivation as a sequence of steps, each compared with the paper's printed form.

Shared by the tests (tests/test_printed.py, tests/test_errata.py) and the report
(docs/derivation.md): one place says what is derived, what is printed, and which
errata (derive/paper/errata.py) separate the two.
"""

from collections.abc import Callable
from dataclasses import dataclass, field

import sympy as sp

from ..core import mechanics as M
from ..core import nondim as N
from ..core.compare import max_relative_difference
from . import asymptotic as As
from . import expansion as Ex
from . import harmonic as H
from . import printed as P
from . import reduction as Rd
from .symbols import harmonic_unknowns

a0, a1, b1 = harmonic_unknowns(1)


def _symbolic_difference(e1, e2):
    """0.0 when e1 - e2 expands to zero (componentwise), 1.0 otherwise; inf on a shape mismatch."""
    if isinstance(e1, sp.MatrixBase) or isinstance(e2, sp.MatrixBase):
        if sp.Matrix(e1).shape != sp.Matrix(e2).shape:
            return float("inf")
        e1, e2 = list(e1), list(e2)
    if isinstance(e1, (tuple, list)):
        return max(_symbolic_difference(a, b) for a, b in zip(e1, e2))
    return 0.0 if sp.simplify(sp.expand(e1 - e2)) == 0 else 1.0


@dataclass(frozen=True)
class Step:
    eq: str
    title: str
    what: str
    derived: Callable
    printed: Callable
    errata: tuple = ()
    symbolic: bool = False
    ranges: dict = field(default_factory=dict)

    def difference(self, other=None):
        """Largest relative difference between the derived and the printed (or ``other``) form."""
        d, p = self.derived(), (other if other is not None else self.printed())
        if self.symbolic:
            return _symbolic_difference(d, p)
        return max_relative_difference(d, p, ranges=self.ranges)


def _eq11_printed_labels():
    _, M1, N1 = P.eq12()
    return N1, M1  # Eq. 11 puts N1 with cos and M1 with sin


def _hb_cos_sin():
    _, (_M0, cos1, sin1) = H.harmonic_balance(1, 2)
    return cos1, sin1


STEPS = (
    Step(
        "Eq. 1",
        "The field",
        "$\\mathbf B(t) = c\\hat{\\mathbf x} + b\\sin(\\Omega t)\\hat{\\mathbf y}$.",
        M.magnetic_field,
        P.eq1,
        errata=("eq1_time",),
        symbolic=True,
    ),
    Step(
        "A3",
        "Resistance matrices",
        "Drag law of Eq. 2 for the head (along $\\hat t$) and the tail (at angle $-\\phi$), "
        "$c_n = 2c_t$.",
        M.resistance_matrices,
        P.a3,
        symbolic=True,
    ),
    Step(
        "A4",
        "Link kinematics",
        "Velocity of the tail's centre from the head's $(v_t, v_n, \\dot\\theta)$ "
        "and $\\dot\\phi$.",
        M.transformation_matrices,
        P.a4,
        symbolic=True,
    ),
    Step(
        "A8 (coupling)",
        "Balance equations",
        "The matrix multiplying $v_b$ in the second equation of A8.",
        M.balance_coupling,
        P.a8_coupling,
        errata=("a8_transpose",),
        symbolic=True,
    ),
    Step(
        "A8 (forces)",
        "",
        "The generalised magnetic and spring forces of A8.",
        M.generalised_forces,
        P.a8_rhs,
        errata=("a8_link_index",),
        symbolic=True,
    ),
    Step(
        "A10",
        "Assembled resistance matrix",
        "$A = \\begin{pmatrix}R_{bb}&R_{bu}\\\\R_{bu}^T&R_{uu}\\end{pmatrix}$ from A5-A9.",
        lambda: M.assembled_system()[0],
        P.a10,
    ),
    Step(
        "A11",
        "Generalised forces",
        "Magnetic torque on the head and the spring torque (A6, A9).",
        lambda: M.assembled_system()[1],
        P.a11,
    ),
    Step(
        "A12", "Body velocities", "Exact solve of $A(v_b,\\dot\\phi)=b$.", M.body_velocities, P.a12
    ),
    Step(
        "A2",
        "Rotation to the world frame",
        "The rotation acting on $(v_t, v_n)$.",
        lambda: M.rotation_matrix().T,
        P.a2_rotation,
        errata=("a2_shape",),
        symbolic=True,
    ),
    Step("A13", "World-frame velocities", "A2 applied to A12.", M.world_velocities, P.a13),
    Step(
        "Eq. 3 (v_t)",
        "Body velocities in the text",
        "Eq. 3 repeats A12.",
        lambda: M.body_velocities()[0],
        lambda: P.eq3()[0],
        errata=("eq3_vt",),
    ),
    Step(
        "Eq. 3 (v_n)",
        "",
        "",
        lambda: M.body_velocities()[1],
        lambda: P.eq3()[1],
        errata=("eq3_vn",),
    ),
    Step(
        "Eq. 3 (thetadot)",
        "",
        "",
        lambda: M.body_velocities()[2],
        lambda: P.eq3()[2],
        errata=("eq3_thetadot",),
    ),
    Step("Eq. 3 (phidot)", "", "", lambda: M.body_velocities()[3], lambda: P.eq3()[3]),
    Step(
        "Eq. 4 (thetadot)",
        "Dimensionless equations",
        "$\\beta=bh/k$, $\\gamma=ch/k$, $t_k=c_tl^3/k$, $\\omega=\\Omega t_k$.",
        lambda: N.dimensionless_rhs()[0],
        lambda: P.eq4()[0],
        errata=("eq4_alpha",),
    ),
    Step("Eq. 4 (phidot)", "", "", lambda: N.dimensionless_rhs()[1], lambda: P.eq4()[1]),
    Step(
        "Eq. 25",
        "Dimensionless swimming velocity",
        "A13 in units of $l/t_k$.",
        lambda: N.dimensionless_rhs()[2],
        P.eq25,
    ),
    Step(
        "Eq. 5",
        "Small-$\\phi$ reduction",
        "Eq. 4 linearised in $\\phi$ about 0.",
        Rd.small_phi_system,
        P.eq5,
    ),
    Step(
        "Eq. 6",
        "The D operator",
        "Second row of Eq. 5 as $(D+12)\\phi = \\dots$.",
        Rd.phi_operator_equation,
        P.eq6,
        symbolic=True,
    ),
    Step(
        "Eq. 7",
        "",
        "$(D+12)$ applied to the first row of Eq. 5.",
        Rd.d_operator_step,
        P.eq7,
        symbolic=True,
    ),
    Step(
        "Eq. 8",
        "The $\\theta$ equation",
        "Eq. 6 substituted into Eq. 7 eliminates $\\phi$.",
        Rd.theta_equation,
        P.eq8,
        symbolic=True,
    ),
    Step(
        "Eq. 9",
        "Expansion about $\\theta=\\pi$",
        "$\\theta=\\pi+\\tilde\\theta$, $\\sin$ and $\\cos$ to second order.",
        Ex.expanded_theta_equation,
        P.eq9,
        symbolic=True,
    ),
    Step(
        "Eq. 10",
        "First-harmonic ansatz",
        "The truncated Fourier series and its derivatives.",
        lambda: H.fourier_ansatz(1)[1:],
        P.eq10,
        symbolic=True,
    ),
    Step(
        "Eq. 11",
        "Harmonic-balance labels",
        "Which coefficient goes with $\\cos\\omega t$.",
        _hb_cos_sin,
        _eq11_printed_labels,
        errata=("eq11_labels",),
        symbolic=True,
    ),
    Step(
        "Eq. 12",
        "First-harmonic balance",
        "Eq. 10 substituted into Eq. 9, projected on $1, \\cos\\omega t, \\sin\\omega t$.",
        lambda: H.harmonic_balance(1, 2)[1],
        P.eq12,
        symbolic=True,
    ),
    Step(
        "Eq. 13",
        "Bifurcation: $Q = 0$",
        "$M_0 = a_0 Q(b_1)$, $Q=0$.",
        H.bifurcation_b1,
        P.eq13,
        symbolic=True,
    ),
    Step(
        "Eq. 14",
        "Bifurcation: $M_1 = 0$",
        "The root $a_1$ that vanishes with the forcing.",
        lambda: H.bifurcation_a1_roots()[0],
        P.eq14,
    ),
    Step(
        "Eq. 15",
        "Bifurcation: $N_1 = 0$",
        "$N_1$ at $a_0=0$, $b_1=-2\\gamma/\\beta$.",
        H.bifurcation_N1,
        lambda: P.eq15().subs(b1, P.eq13()),
        symbolic=True,
    ),
    Step(
        "Eq. 16",
        "Asymptotic $M_1$",
        "$\\gamma\\sim\\varepsilon^2$, $\\beta\\sim\\varepsilon$, "
        "$\\omega\\sim\\varepsilon^{-1/2}$, $a_1\\sim 1$, $b_1\\sim\\varepsilon$; terms up to "
        "$O(\\varepsilon)$.",
        lambda: As.truncated_balance()[0],
        P.eq16,
        symbolic=True,
    ),
    Step(
        "Eq. 17",
        "",
        "Eq. 16 solved for $a_1$ with Eq. 13 (both roots).",
        As.asymptotic_a1_roots,
        lambda: P.eq17()[::-1],
    ),
    Step("Eq. 18", "", "Eq. 16 solved for $a_1^2$.", As.a1_squared, P.eq18, symbolic=True),
    Step(
        "Eq. 19",
        "Asymptotic $N_1$",
        "Same truncation.",
        lambda: As.truncated_balance()[1],
        P.eq19,
        symbolic=True,
    ),
    Step(
        "Eq. 20",
        "Asymptotic bifurcation condition",
        "Eq. 18, 17 and 13 in Eq. 19.",
        As.asymptotic_bifurcation_condition,
        P.eq20,
        errata=("eq20_root",),
    ),
    Step(
        "Eq. 21",
        "Asymptotic symmetric solution",
        "Truncated Eq. 16 and Eq. 19 solved together.",
        As.asymptotic_symmetric_solution,
        P.eq21,
    ),
    Step(
        "Eq. 23",
        "$\\phi$ equation about $\\theta=\\pi$",
        "Second row of Eq. 5 expanded.",
        As.phi_equation_expanded,
        P.eq23,
        errata=("eq23_phi",),
    ),
    Step(
        "Eq. 24",
        "Harmonic balance of $\\phi$",
        "$\\phi=c_1\\cos\\omega t+d_1\\sin\\omega t$.",
        As.phi_harmonic_coefficients,
        P.eq24,
    ),
    Step(
        "Eq. 26",
        "Linearised swimming velocity",
        "Each trig function of Eq. 25 to first order.",
        As.xdot_linearised,
        P.eq26,
    ),
    Step(
        "Eq. 27",
        "Asymptotic mean speed",
        "Time mean of Eq. 26 to $O(\\varepsilon^4)$ on the solution.",
        As.eq27_speed,
        P.eq27,
        symbolic=True,
    ),
)

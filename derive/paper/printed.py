"""The paper's equations transcribed exactly as printed, apparent typos included.

Nothing here is corrected: derive/paper/errata.py holds the corrections and tests compare
both against the derivation.  Conventions of the print that are not typos:
- an operator repeated at a line break ("a - \\\\ - b", "a + \\\\ + b") is one operator;
- in Eq. 4 the first row (thetadot) is split over two rows of the column vector, each
  with its own denominator: it is the sum of the two;
- Eq. 11 labels M_k with sin(k omega t) and N_k with cos(k omega t) (see errata).
"""

import sympy as sp

from ..core.symbols import (
    Omega,
    b,
    beta,
    c,
    c_t,
    gamma,
    h,
    k,
    l,
    omega,
    phi,
    phi_dot,
    t,
    theta,
    theta_dot,
)
from .symbols import c1, d1, harmonic_unknowns, theta_ddot, vartheta, vartheta_ddot, vartheta_dot

sin, cos, sqrt, pi = sp.sin, sp.cos, sp.sqrt, sp.pi
R = sp.Rational
a0, a1, b1 = harmonic_unknowns(1)

#: symbols that appear only in the print: lowercase omega in the dimensional Eq. 3 and
#: the undefined alpha of Eq. 4
omega_typo = sp.Symbol("omega_printed", positive=True)
alpha = sp.Symbol("alpha", real=True)
#: the printed second derivative of Eq. 23 and the first derivative it should be
phi_ddot_symbol = sp.Symbol("phiddot", real=True)
phi_dot_symbol = phi_dot


#: the time symbol of the printed Eq. 1 (tau is the spring torque in A6)
tau = sp.Symbol("tau", real=True)


def eq1():
    """Eq. 1: B(t) = c x + b sin(Omega tau) y, as the vector (B_x, B_y)."""
    return sp.Matrix([c, b * sin(Omega * tau)])


def eq3():
    """Eq. 3: (v_t, v_n, thetadot, phidot), dimensional."""
    W = Omega
    G = c * h * sin(theta) + k * phi - b * h * cos(theta) * sin(t * W)
    v_t = -(
        3
        * sin(phi)
        * (
            cos(phi) * (b * h * sin(theta) + k * phi - b * h * cos(theta) * sin(t * W))
            + 3 * k * phi
        )
        / (c_t * l**2 * (cos(phi) ** 2 - 9))
    )
    v_n = (
        6
        * (
            cos(phi) ** 2 * (c * sin(theta) + k * phi - b * h * cos(theta) * sin(t * W))
            - (sin(phi) ** 2 + 5)
            * (c * h * sin(theta) + k * phi - b * h * cos(theta) * sin(t * omega_typo))
            + 4 * k * phi * cos(phi)
        )
        / (c_t * l**2 * (68 - 4 * cos(2 * phi)))
    )
    th = (
        3 * cos(phi) ** 2 * G
        - 3
        * (sin(phi) ** 2 - 19)
        * (c * h * sin(theta) + k * h * phi - b * h * cos(theta) * sin(t * W))
        + 36 * k * phi * cos(phi)
    ) / (c_t * l**3 * (cos(2 * phi) - 17))
    ph = (
        6
        * (cos(phi) + 3) ** 2
        * (c * h * sin(theta) + 2 * k * phi - b * h * cos(theta) * sin(t * W))
        / (c_t * l**3 * (cos(2 * phi) - 17))
    )
    return v_t, v_n, th, ph


def eq4():
    """Eq. 4: (thetadot, phidot), dimensionless; thetadot is the sum of the first two rows."""
    G = gamma * sin(theta) + phi - beta * cos(theta) * sin(t * omega)
    row1 = 3 * cos(phi) ** 2 * G / (cos(2 * phi) - 17)
    row2 = (-3 * (sin(phi) ** 2 - 19) * G + 36 * alpha * phi * cos(phi)) / (cos(2 * phi) - 17)
    row3 = (
        6
        * (cos(phi) + 3) ** 2
        * (gamma * sin(theta) + 2 * phi - beta * cos(theta) * sin(t * omega))
        / (cos(2 * phi) - 17)
    )
    return row1 + row2, row3


def eq5():
    """Eq. 5: the small-phi system."""
    G = gamma * sin(theta) - beta * cos(theta) * sin(t * omega)
    return (
        (60 * G + 96 * phi) / (-16),
        -6 * (gamma * sin(theta) + 2 * phi - beta * cos(theta) * sin(t * omega)),
    )


def eq6():
    """Eq. 6: (D + 12) phi = rhs; returns (12, rhs)."""
    return 12, -6 * gamma * sin(theta) + 6 * beta * cos(theta) * sin(t * omega)


def eq7():
    """Eq. 7 as (lhs, rhs) with theta(t), phi(t); D = d/dt."""
    Th, Ph = sp.Function("theta")(t), sp.Function("phi")(t)
    D12 = lambda e: sp.diff(e, t) + 12 * e  # noqa: E731
    G = gamma * sin(Th) - beta * cos(Th) * sin(t * omega)
    return D12(sp.diff(Th, t)), (60 * D12(G) + 96 * D12(Ph)) / (-16)


def eq8():
    """Eq. 8: left-hand side of ... = 0."""
    return (
        theta_ddot
        + R(15, 4) * theta_dot * (beta * sin(theta) * sin(t * omega) + gamma * cos(theta))
        + 9 * gamma * sin(theta)
        + 12 * theta_dot
        - R(15, 4) * beta * omega * cos(theta) * cos(t * omega)
        - 9 * beta * cos(theta) * sin(t * omega)
    )


def eq9():
    """Eq. 9: left-hand side, vartheta = theta - pi."""
    q = -1 + R(1, 2) * vartheta**2
    return (
        vartheta_ddot
        + R(15, 4) * vartheta_dot * (-beta * vartheta * sin(t * omega) + gamma * q)
        - 9 * gamma * vartheta
        + 12 * vartheta_dot
        - R(15, 4) * beta * omega * q * cos(t * omega)
        - 9 * beta * q * sin(t * omega)
    )


def eq10():
    """Eq. 10: (vartheta, its first and second time derivatives)."""
    return (
        a0 + a1 * cos(t * omega) + b1 * sin(t * omega),
        -a1 * omega * sin(t * omega) + b1 * omega * cos(t * omega),
        -(omega**2) * (a1 * cos(t * omega) + b1 * sin(t * omega)),
    )


def eq12():
    """Eq. 12: (M0, M1, N1)."""
    M0 = a0 * (-R(9, 2) * beta * b1 - 9 * gamma)
    M1 = (
        R(15, 8) * a0**2 * b1 * gamma * omega
        - R(15, 8) * a0**2 * beta * omega
        + R(15, 32) * a1**2 * b1 * gamma * omega
        - R(15, 32) * a1**2 * beta * omega
        - R(9, 4) * a1 * beta * b1
        - 9 * a1 * gamma
        - a1 * omega**2
        + R(15, 32) * b1**3 * gamma * omega
        - R(45, 32) * beta * b1**2 * omega
        + 12 * b1 * omega
        - R(15, 4) * b1 * gamma * omega
        + R(15, 4) * beta * omega
    )
    N1 = (
        -R(15, 8) * a0**2 * a1 * gamma * omega
        - R(9, 2) * a0**2 * beta
        - R(1, 32) * 15 * a1**3 * gamma * omega
        - R(9, 8) * a1**2 * beta
        - R(15, 32) * a1 * b1**2 * gamma * omega
        + R(15, 16) * a1 * beta * b1 * omega
        - 12 * a1 * omega
        + R(15, 4) * a1 * gamma * omega
        - R(27, 8) * beta * b1**2
        - 9 * b1 * gamma
        - b1 * omega**2
        + 9 * beta
    )
    return M0, M1, N1


def eq13():
    """Eq. 13: b1 at the bifurcation."""
    return -2 * gamma / beta


def eq14():
    """Eq. 14: a1 at the bifurcation."""
    root = sqrt(
        1296 * beta**4 * gamma**2
        - 2304 * beta**4 * gamma * omega**2
        - 5760 * beta**2 * gamma**3 * omega**2
        + 450 * beta**6 * omega**2
        + 1125 * beta**4 * gamma**2 * omega**2
        + 64 * beta**4 * omega**4
        - 900 * gamma**6 * omega**2
    )
    return (
        2
        * (root / beta**2 - 36 * gamma - 8 * omega**2)
        / (15 * (2 * gamma**2 * omega / beta + beta * omega))
    )


def eq15():
    """Eq. 15: left-hand side in a1, b1."""
    return (
        9 * beta
        - R(15, 32) * a1**3 * gamma * omega
        - R(9, 8) * a1**2 * beta
        - 12 * a1 * omega
        - R(15, 32) * a1 * b1**2 * gamma * omega
        + R(15, 16) * a1 * beta * b1 * omega
        + R(15, 4) * a1 * gamma * omega
        - R(27, 8) * beta * b1**2
        - 9 * b1 * gamma
        - b1 * omega**2
    )


def eq16():
    """Eq. 16: left-hand side."""
    return (
        -R(15, 32) * a1**2 * beta * omega
        - a1 * omega**2
        + R(15, 4) * beta * omega
        + 12 * b1 * omega
    )


def _S():
    return sqrt(450 * beta**2 + 64 * (omega**2 - 45 * gamma))


def eq17():
    """Eq. 17: the two values of a1 (upper sign, lower sign of the printed +-)."""
    return tuple(-2 * (s * _S() + 8 * omega) / (15 * beta) for s in (1, -1))


def eq18():
    """Eq. 18: a1^2."""
    return 8 * (-4 * a1 * omega + 15 * beta + 48 * b1) / (15 * beta)


def eq19():
    """Eq. 19: left-hand side."""
    return -R(9, 8) * a1**2 * beta - 12 * a1 * omega - b1 * omega**2 + 9 * beta


def eq20():
    """Eq. 20: left-hand side."""
    return (32 * omega * (_S() + 8 * omega) + 10 * gamma * (5 * omega**2 + 144)) / (25 * beta)


def eq21():
    """Eq. 21: (a1, b1) of the asymptotic symmetric backward solution."""
    root = sqrt(2) * sqrt(
        9 * beta**2 * (5 * omega**2 + 144) ** 2 + 32 * omega**2 * (omega**2 + 144) ** 2
    )
    A1 = 2 * (root - 8 * omega**3 - 1152 * omega) / (3 * beta * (5 * omega**2 + 144))
    root2 = sqrt(2) * sqrt(
        32 * omega**2 * (144 + omega**2) ** 2 + 9 * beta**2 * (144 + 5 * omega**2) ** 2
    )
    B1 = 32 * omega * (1152 * omega + 8 * omega**3 - root2) / (beta * (144 + 5 * omega**2) ** 2)
    return A1, B1


def eq23():
    """Eq. 23: left-hand side, with ``phi_ddot`` for the printed second derivative and
    theta written through vartheta = theta - pi."""
    th = vartheta + pi
    return phi_ddot_symbol + 6 * (
        gamma * (pi - th) - 2 * phi + beta * (-1 + R(1, 2) * (th - pi) ** 2) * sin(t * omega)
    )


def eq24():
    """Eq. 24: (c1, d1)."""
    C1 = -(
        3
        * (
            -24 * a1 * beta * b1
            + a1**2 * beta * omega
            - 96 * a1 * gamma
            + 3 * beta * b1**2 * omega
            + 8 * b1 * gamma * omega
            - 8 * beta * omega
        )
        / (4 * (omega**2 + 144))
    )
    D1 = (
        3
        * (
            a1 * beta * b1 * omega
            + 6 * a1**2 * beta
            + 4 * a1 * gamma * omega
            + 18 * beta * b1**2
            + 48 * b1 * gamma
            - 48 * beta
        )
        / (2 * (omega**2 + 144))
    )
    return C1, D1


def eq25():
    """Eq. 25: xdot, dimensionless."""
    G = -beta * cos(theta) * sin(t * omega) + gamma * sin(theta) + phi
    return -3 * sin(theta) * (cos(phi) ** 2 * G - (sin(phi) ** 2 + 5) * G + 4 * phi * cos(phi)) / (
        34 - 2 * cos(2 * phi)
    ) - 3 * sin(phi) * cos(theta) * (cos(phi) * G + 3 * phi) / (cos(phi) ** 2 - 9)


def eq26():
    """Eq. 26: xdot to first order about theta = pi, phi = 0, through vartheta = theta - pi."""
    th = vartheta + pi
    G = beta * sin(t * omega) + gamma * (pi - th) + phi
    return -3 * (pi - th) * (G - 5 * G + 4 * phi) / 32 - 3 * phi * (G + 3 * phi) / 8


def eq27():
    """Eq. 27: V."""
    return -R(3, 64) * (4 * beta * b1 + 16 * c1**2 + 4 * beta * d1 + 16 * d1**2)


def a2_rotation():
    """A2: the printed 3x3 rotation matrix, applied (transposed) to the 2-vector (v_t, v_n)."""
    return sp.Matrix([[cos(theta), sin(theta), 0], [-sin(theta), cos(theta), 0], [0, 0, 1]]).T


def a3():
    """A3: R1, R2."""
    R1 = c_t * l * sp.diag(1, 2, R(1, 6) * l**2)
    R2 = (
        c_t
        * l
        * sp.Matrix(
            [
                [1 + sin(phi) ** 2, cos(phi) * sin(phi), 0],
                [cos(phi) * sin(phi), 1 + cos(phi) ** 2, 0],
                [0, 0, R(1, 6) * l**2],
            ]
        )
    )
    return R1, R2


def a4():
    """A4: T1, T2, E1, E2 (0.5 printed as a decimal, read as 1/2)."""
    half = R(1, 2)
    return (
        sp.eye(3),
        sp.Matrix(
            [[1, 0, -half * l * sin(phi)], [0, 1, -half * l - half * l * cos(phi)], [0, 0, 1]]
        ),
        sp.zeros(3, 1),
        sp.Matrix([half * l * sin(phi), half * l * cos(phi), -1]),
    )


def a8_rhs():
    """A8, right-hand sides: sum T_i^T F_b and sum E_i^T F_b - k phi, with the one F_b of A6
    (no link index) in both terms of each sum, as printed."""
    from ..core.mechanics import magnetic_torque, transformation_matrices

    T1, T2, E1, E2 = transformation_matrices()
    F_b = sp.Matrix([0, 0, magnetic_torque()])
    rb = T1.T * F_b + T2.T * F_b
    ru = (E1.T * F_b + E2.T * F_b)[0, 0] - k * phi
    return sp.Matrix([rb[0], rb[1], rb[2], ru])


def a8_coupling():
    """A8, second equation: the matrix that multiplies v_b, printed R_bu (3 x 1)."""
    from ..core.mechanics import assembled_system

    return assembled_system()[0][:3, 3]


def a10():
    """A10: A."""
    s, co = sin(phi), cos(phi)
    return (
        c_t
        * l
        * sp.Matrix(
            [
                [s**2 + 2, s * co, -l / 2 * s * (co + 2), l * s],
                [s * co, co**2 + 3, -2 * l * cos(phi / 2) ** 4, l * co],
                [
                    -l / 2 * s * (co + 2),
                    -2 * l * cos(phi / 2) ** 4,
                    l**2 / 24 * (24 * co + 3 * cos(2 * phi) + 29),
                    l**2 / 6 * (-3 * co - 4),
                ],
                [l * s, l * co, l**2 / 6 * (-3 * co - 4), 2 * l**2 / 3],
            ]
        )
    )


def a11():
    """A11: b."""
    return sp.Matrix([0, 0, h * (b * cos(theta) * sin(t * Omega) - c * sin(theta)), -k * phi])


def _G_dim(two=1):
    return -b * h * cos(theta) * sin(t * Omega) + c * h * sin(theta) + two * k * phi


def a12():
    """A12: (v_t, v_n, thetadot, phidot)."""
    G = _G_dim()
    v_t = -(
        3 * sin(phi) * (cos(phi) * G + 3 * k * phi) / (l**2 * c_t * (cos(phi) - 3) * (cos(phi) + 3))
    )
    v_n = -(
        3
        * (cos(phi) ** 2 * G - (sin(phi) ** 2 + 5) * G + 4 * k * phi * cos(phi))
        / (2 * l**2 * c_t * (cos(2 * phi) - 17))
    )
    th = (3 * cos(phi) ** 2 * G - 3 * (sin(phi) ** 2 - 19) * G + 36 * k * phi * cos(phi)) / (
        l**3 * c_t * (cos(2 * phi) - 17)
    )
    ph = 6 * (cos(phi) + 3) ** 2 * _G_dim(2) / (l**3 * c_t * (cos(2 * phi) - 17))
    return v_t, v_n, th, ph


def a13():
    """A13: (xdot, ydot)."""
    G = _G_dim()
    P = cos(phi) ** 2 * G - (sin(phi) ** 2 + 5) * G + 4 * k * phi * cos(phi)
    Q = cos(phi) * G + 3 * k * phi
    xd = 3 * sin(theta) * P / (2 * (cos(2 * phi) - 17)) - 3 * cos(theta) * sin(phi) * Q / (
        (cos(phi) - 3) * (cos(phi) + 3)
    )
    yd = -3 * cos(theta) * P / (2 * (cos(2 * phi) - 17)) - 3 * sin(theta) * sin(phi) * Q / (
        (cos(phi) - 3) * (cos(phi) + 3)
    )
    return xd / (c_t * l**2), yd / (c_t * l**2)

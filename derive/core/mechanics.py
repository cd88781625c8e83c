"""Appendix A: resistive-force theory of the two-link swimmer, from the
resistance matrices (A3) and the link kinematics (A4) to the body velocities
(A12) and the world-frame velocities (A2, A13)."""

import functools

import sympy as sp

from .symbols import Omega, b, c, c_t, h, k, l, phi, t, theta


def _link_frame(angle):
    """Unit tangent and normal of a link at ``angle`` to the head, in the head frame."""
    return (sp.Matrix([sp.cos(angle), sp.sin(angle)]), sp.Matrix([-sp.sin(angle), sp.cos(angle)]))


def resistance_matrices():
    """R1, R2 of Eq. A3 from the drag law of Eq. 2, both in the head frame (t, n).

    f_i = -c_t l (v.t_i) t_i - c_n l (v.n_i) n_i and m_i = -c_n l^3 omega_i / 12 with
    c_n = 2 c_t; the head lies along t (angle 0), the tail at angle -phi (theta_2 =
    theta - phi, so that its angular velocity is thetadot - phidot, E2 of A4).
    """
    c_n = 2 * c_t
    mats = []
    for angle in (0, -phi):
        t_i, n_i = _link_frame(angle)
        R = sp.zeros(3, 3)
        R[:2, :2] = (c_t * l * t_i * t_i.T + c_n * l * n_i * n_i.T).applyfunc(sp.expand)
        R[2, 2] = c_n * l**3 / 12
        mats.append(R.applyfunc(sp.factor_terms))
    return tuple(mats)


def transformation_matrices():
    """T1, T2, E1, E2 of Eq. A4: V_i = T_i v_b + E_i phidot (A1), from rigid-body kinematics.

    The head's centre moves with (v_t, v_n); the joint is at -l/2 t; the tail's centre
    at the joint minus l/2 t_2.  In the plane, w x r = w (-r_y, r_x).
    """
    vt, vn, th_d, ph_d = sp.symbols("_vt _vn _thd _phd")
    cross = lambda w, r: w * sp.Matrix([-r[1], r[0]])  # noqa: E731
    t2, _ = _link_frame(-phi)
    r_joint = sp.Matrix([-l / 2, 0])
    v2 = sp.Matrix([vt, vn]) + cross(th_d, r_joint) + cross(th_d - ph_d, -l / 2 * t2)
    V2 = sp.Matrix([v2[0], v2[1], th_d - ph_d]).applyfunc(sp.expand)
    T2 = V2.jacobian([vt, vn, th_d])
    E2 = V2.jacobian([ph_d])
    return sp.eye(3), T2, sp.zeros(3, 1), E2


def magnetic_field():
    """(B_x, B_y) = (c, b sin(Omega t)) of Eq. 1 and Section 2."""
    return sp.Matrix([c, b * sp.sin(Omega * t)])


def magnetic_torque():
    """L . z with L = h t x B (Section 2), B = c x + b sin(Omega t) y (Eq. 1)."""
    t_hat = sp.Matrix([sp.cos(theta), sp.sin(theta), 0])
    B = sp.Matrix([*magnetic_field(), 0])
    return (h * t_hat.cross(B))[2]


def generalised_forces():
    """The right-hand sides of A8 and A9, link by link: sum_i T_i^T F_b,i and
    sum_i E_i^T F_b,i - k phi with F_b,1 = (0, 0, L.z), F_b,2 = 0 (only the head is magnetised)."""
    return assembled_system()[1]


def balance_coupling():
    """The matrix that multiplies v_b in the second equation of A8: sum_i E_i^T R_i T_i = R_bu^T."""
    R = resistance_matrices()
    T1, T2, E1, E2 = transformation_matrices()
    return (E1.T * R[0] * T1 + E2.T * R[1] * T2).applyfunc(lambda e: sp.factor_terms(sp.expand(e)))


@functools.cache
def assembled_system():
    """A and b of Eq. A9, assembled by A5-A8 (A and b are not copied from A10, A11).

    Force balance (A7): sum T_i^T (F_hyd,i + F_b,i) = 0 and
    sum E_i^T (F_hyd,i + F_b,i) + tau = 0, with F_hyd,i = -R_i (T_i v_b + E_i phidot)
    (A5), F_b,1 = (0, 0, L.z), F_b,2 = 0 (only the head is magnetised, A6) and
    tau = -k phi.
    """
    R = resistance_matrices()
    T1, T2, E1, E2 = transformation_matrices()
    T, E = (T1, T2), (E1, E2)
    R_bb = sum((T[i].T * R[i] * T[i] for i in range(2)), sp.zeros(3, 3))
    R_bu = sum((T[i].T * R[i] * E[i] for i in range(2)), sp.zeros(3, 1))
    R_uu = sum((E[i].T * R[i] * E[i] for i in range(2)), sp.zeros(1, 1))
    A = sp.zeros(4, 4)
    A[:3, :3] = R_bb
    A[:3, 3] = R_bu
    A[3, :3] = R_bu.T
    A[3, 3] = R_uu[0, 0]
    A = A.applyfunc(lambda e: sp.factor_terms(sp.expand(e)))
    F_b = (sp.Matrix([0, 0, magnetic_torque()]), sp.zeros(3, 1))
    rhs_b = sum((T[i].T * F_b[i] for i in range(2)), sp.zeros(3, 1))
    rhs_u = sum((E[i].T * F_b[i] for i in range(2)), sp.zeros(1, 1))[0, 0] - k * phi
    bvec = sp.Matrix([rhs_b[0], rhs_b[1], rhs_b[2], rhs_u])
    return A, bvec


# sin(phi), cos(phi) as polynomial variables for the exact solve of A12
_S, _C = sp.symbols("S C")
_PYTHAGORAS = [_S**2 + _C**2 - 1]


def _to_polynomial(expr):
    """An expression in sin(phi), cos(phi) as a polynomial in S, C reduced modulo S^2 + C^2 = 1."""
    p = sp.expand(sp.expand_trig(expr).subs({sp.sin(phi): _S, sp.cos(phi): _C}))
    if p.has(phi):
        raise RuntimeError("phi left outside sin(phi), cos(phi)")
    return sp.reduced(p, _PYTHAGORAS, _S, _C)[1]


@functools.cache
def body_velocities():
    """(v_t, v_n, thetadot, phidot) solving A (v_b, phidot) = b (A12).

    A depends on phi alone and scales as A = c_t l D Ah D with D = diag(1, 1, l, l), so
    inv(A) = inv(D) inv(Ah) inv(D) / (c_t l).  The entries of Ah are written as
    polynomials in S = sin(phi), C = cos(phi) reduced modulo S^2 + C^2 = 1; inv(Ah) is
    then adj(Ah) / det(Ah) with exact polynomial arithmetic, and each entry is
    cancelled as a rational function of (S, C).  Only the columns 3 and 4 of inv(A) are
    needed, because b = (0, 0, L.z, -k phi) (A11).  This replaces the brute-force
    simplification of a raw 4x4 solution (minutes) by a solve that takes a fraction of
    a second and gives the compact form of A12 directly.
    """
    A, bvec = assembled_system()
    D = sp.diag(1, 1, l, l)
    Ah = (D.inv() * A * D.inv() / (c_t * l)).applyfunc(_to_polynomial)
    det = _to_polynomial(Ah.det(method="berkowitz"))
    back = {_S: sp.sin(phi), _C: sp.cos(phi)}
    velocities = []
    for i in range(4):
        total = 0
        for j in (2, 3):
            inv_ij = sp.factor(sp.cancel(_to_polynomial(Ah.cofactor(j, i)) / det))
            total += inv_ij.subs(back) * bvec[j] / (c_t * l * D[i, i] * D[j, j])
        velocities.append(total)
    return tuple(velocities)


def rotation_matrix():
    """The rotation of A2 (its upper 2x2 block): world = rotation_matrix().T * head frame."""
    return sp.Matrix([[sp.cos(theta), sp.sin(theta)], [-sp.sin(theta), sp.cos(theta)]])


def world_velocities():
    """(xdot, ydot) by the rotation of A2 applied to (v_t, v_n) (A13)."""
    v_t, v_n, _, _ = body_velocities()
    return tuple(rotation_matrix().T * sp.Matrix([v_t, v_n]))

"""The N-link chain: Appendix A (A1-A13) generalised from two links to N >= 2.

A planar chain of N rigid links, link 1 the head, link i + 1 trailing link i, joined by
torsion springs.  Dimensionless as in Section 2: c_t = 1, head length l_1 = 1, first
joint stiffness k_1 = 1, magnetisation scale h = 1, time in c_t l^3 / k, field in k / h.

State: theta (the head's angle to x), phi_j = theta_j - theta_{j+1} (j = 1..N-1), so that
link i lies at theta_i = theta - (phi_1 + ... + phi_{i-1}) and its angle to the head is
a_i = -(phi_1 + ... + phi_{i-1}) (for N = 2, a_2 = -phi as in A3-A4).  Generalised
velocities u = (v_t, v_n, thetadot, phidot_1, ..., phidot_{N-1}) with (v_t, v_n) the
velocity of the head's centre in the head frame (A1).

Model parameters are symbols (for the parameter sensitivities); ``model_system(spec)``
substitutes the values of a model (any object with the attributes ``lengths``,
``stiffness``, ``magnetization``, ``magnetization_angle``, ``drag_ratio`` and
``ellipticity``, such as swimcore.model.spec.ModelSpec).  Two solves are offered:
``body_velocities(spec)``, the closed form A^-1 b (A12 generalised; its cost grows fast
with N), and ``model_system(spec)``, the pair (A, b) for a numeric solve in the kernel.
"""

import functools
from dataclasses import dataclass

import sympy as sp
from sympy.polys.matrices import DomainMatrix

from .mechanics import rotation_matrix
from .symbols import beta, gamma, omega, phi, t, theta


@dataclass(frozen=True)
class ChainSymbols:
    """The symbols of an N-link chain: joint angles and model parameters.

    ``length`` and ``stiffness`` start with the literal 1 (head length and first joint
    stiffness are the units); every other entry is a symbol.
    """

    n: int
    joints: tuple
    length: tuple
    stiffness: tuple
    magnetization: tuple
    magnetization_angle: tuple
    drag_ratio: sp.Symbol
    ellipticity: sp.Symbol

    def parameters(self):
        """The free model parameters, in the order of ``values``."""
        return (
            self.length[1:]
            + self.stiffness[1:]
            + self.magnetization
            + self.magnetization_angle
            + (self.drag_ratio, self.ellipticity)
        )

    def values(self, spec):
        """{symbol: exact value} of a model (floats as the exact rationals they are)."""
        if len(spec.lengths) != self.n:
            raise ValueError(f"the model has {len(spec.lengths)} links, the chain {self.n}")
        numbers = (
            tuple(spec.lengths[1:])
            + tuple(spec.stiffness[1:])
            + tuple(spec.magnetization)
            + tuple(spec.magnetization_angle)
            + (spec.drag_ratio, spec.ellipticity)
        )
        return {s: sp.Rational(float(v)) for s, v in zip(self.parameters(), numbers)}


def _real(name):
    return sp.Symbol(name, real=True)


def _positive(name):
    return sp.Symbol(name, positive=True)


#: the drag ratio c_n / c_t of Eq. 2 and the field's ellipticity, shared by every chain
c_n, epsilon = _positive("c_n"), _real("epsilon")


@functools.cache
def chain_symbols(n):
    """The chain's symbols; for N = 2 the joint angle is the paper's ``phi``."""
    if not (isinstance(n, int) and n >= 2):
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    joints = (phi,) if n == 2 else tuple(_real(f"phi_{j}") for j in range(1, n))
    return ChainSymbols(
        n=n,
        joints=joints,
        length=(sp.Integer(1), *(_positive(f"l_{i}") for i in range(2, n + 1))),
        stiffness=(sp.Integer(1), *(_positive(f"k_{j}") for j in range(2, n))),
        magnetization=tuple(_real(f"M_{i}") for i in range(1, n + 1)),
        magnetization_angle=tuple(_real(f"alpha_{i}") for i in range(1, n + 1)),
        drag_ratio=c_n,
        ellipticity=epsilon,
    )


def link_angles(n):
    """a_i = theta_i - theta = -(phi_1 + ... + phi_{i-1}): link i's angle to the head."""
    joints = chain_symbols(n).joints
    return tuple(-sum(joints[:i], sp.Integer(0)) for i in range(n))


def drag_coefficients(n):
    """diag(l_i, c_n l_i, c_n l_i^3 / 12) of every link: the drag law of Eq. 2 in the link's
    own frame (t_i, n_i) with c_t = 1, f_i = -l_i ((v.t_i) t_i + c_n (v.n_i) n_i) and
    m_i = -c_n l_i^3 omega_i / 12.  Rotated to the head frame it is R_i of A3."""
    s = chain_symbols(n)
    return tuple((l_i, s.drag_ratio * l_i, s.drag_ratio * l_i**3 / 12) for l_i in s.length)


def link_velocities(n):
    """J_i with V_i = J_i u: link i's centre velocity in its own frame and its angular velocity.

    J_i = Q_i [T_i E_i] of A1 and A4, Q_i the rotation from the head frame to link i's.  The
    head's centre moves with (v_t, v_n), in link i's frame R(a_i) (v_t, v_n); link j turns at
    omega_j = thetadot - phidot_1 - ... - phidot_{j-1} (E_2 of A4 generalised) and moves the
    points behind it by omega_j d n_j, n_j seen from link i as (sin(a_i - a_j), cos(a_i - a_j)).
    Link i's centre lies l_1/2 t_1 behind the head's centre, then l_j t_j behind each link
    1 < j < i, then l_i/2 t_i behind joint i - 1.
    """
    s = chain_symbols(n)
    u = sp.symbols(f"_u0:{n + 2}")
    v_t, v_n, th_d, ph_d = u[0], u[1], u[2], u[3:]
    rates = [th_d - sum(ph_d[:i], sp.Integer(0)) for i in range(n)]
    angles = link_angles(n)
    out = []
    for i, a_i in enumerate(angles):
        along = v_t * sp.cos(a_i) + v_n * sp.sin(a_i)
        across = -v_t * sp.sin(a_i) + v_n * sp.cos(a_i)
        behind = [] if i == 0 else [s.length[0] / 2, *s.length[1:i], s.length[i] / 2]
        for j, d in enumerate(behind):
            along -= rates[j] * d * sp.sin(a_i - angles[j])
            across -= rates[j] * d * sp.cos(a_i - angles[j])
        out.append(sp.Matrix([along, across, rates[i]]).jacobian(u))
    return tuple(out)


def magnetic_field():
    """B(t) = (gamma + epsilon beta cos(omega t), beta sin(omega t)): Eq. 1 with an ellipticity."""
    return sp.Matrix([gamma + epsilon * beta * sp.cos(omega * t), beta * sp.sin(omega * t)])


def magnetic_torques(n):
    """(m_i x B).z of every link (the L.z of A6): m_i of size M_i at alpha_i to t_i, at
    theta_i = theta + a_i to x."""
    s = chain_symbols(n)
    B = magnetic_field()
    torques = []
    for M_i, alpha_i, a_i in zip(s.magnetization, s.magnetization_angle, link_angles(n)):
        angle = theta + a_i + alpha_i
        torques.append(M_i * (sp.cos(angle) * B[1] - sp.sin(angle) * B[0]))
    return tuple(torques)


@functools.cache
def assembled_system(n):
    """A (N+2 square) and b of A9 for N links, by A5-A8, in symbolic model parameters.

    Force balance (A7): sum_i J_i^T (F_hyd,i + F_b,i) + (0, 0, 0, tau) = 0 with
    F_hyd,i = -D_i J_i u (A5, D_i the drag in the link's frame), F_b,i = (0, 0, (m_i x B).z)
    (A6: a pure torque, the same in every frame) and the springs tau_j = -k_j phi_j (A6),
    so A = sum_i J_i^T D_i J_i (A8, A9) and b = sum_i J_i^T F_b,i + tau.  Left as sums of
    products of sines and cosines of the joint angles' partial sums: expanding costs
    more than it saves (minutes at N = 6) and the code generator's cse shares the terms.
    """
    s = chain_symbols(n)
    A = sp.zeros(n + 2, n + 2)
    bvec = sp.zeros(n + 2, 1)
    for D_i, J_i, tau_i in zip(drag_coefficients(n), link_velocities(n), magnetic_torques(n)):
        for d, row in zip(D_i, (J_i[0, :], J_i[1, :], J_i[2, :])):
            A += d * row.T * row
        bvec += tau_i * J_i[2, :].T
    for j, (k_j, phi_j) in enumerate(zip(s.stiffness, s.joints)):
        bvec[3 + j] -= k_j * phi_j
    return A, bvec


@functools.cache
def model_system(spec):
    """(A, b) of A9 for a model's values: what a numeric solve A u = b needs.

    A depends on the joint angles only; b on (t, theta, phi_j, beta, gamma, omega).
    """
    A, bvec = assembled_system(len(spec.lengths))
    values = chain_symbols(len(spec.lengths)).values(spec)
    return A.xreplace(values), bvec.xreplace(values)


def _trig_polynomials(joints):
    """The ring QQ[S_j, C_j] of polynomials in S_j = sin(phi_j), C_j = cos(phi_j), the ideal
    S_j^2 + C_j^2 - 1 (a Groebner basis: its leading terms are coprime), and the maps
    from expressions (reduced modulo the ideal) and back to sin, cos."""
    S = sp.symbols(f"_S1:{len(joints) + 1}")
    C = sp.symbols(f"_C1:{len(joints) + 1}")
    ring = sp.QQ[tuple(g for pair in zip(S, C) for g in pair)]
    ideal = [ring.from_sympy(s_j**2 + c_j**2 - 1) for s_j, c_j in zip(S, C)]
    forward = {
        f(p): g for p, s_j, c_j in zip(joints, S, C) for f, g in ((sp.sin, s_j), (sp.cos, c_j))
    }
    back = {g: e for e, g in forward.items()}

    def to_ring(expr):
        p = sp.expand(sp.expand_trig(expr).xreplace(forward))
        if p.has(*joints):
            raise RuntimeError("a joint angle left outside sin, cos")
        return ring.from_sympy(p).rem(ideal)

    return ring, ideal, to_ring, back


@functools.cache
def body_velocities(spec):
    """u = (v_t, v_n, thetadot, phidot_1..phidot_{N-1}) solving A u = b in closed form (A12).

    The entries of A are written as polynomials in S_j = sin(phi_j), C_j = cos(phi_j)
    reduced modulo S_j^2 + C_j^2 = 1 and solved fraction-free (A X = det E with exact
    polynomial arithmetic, by the characteristic polynomial); each entry of X / det is
    reduced and cancelled.  Only the columns of A^-1 that meet b's non-zero rows
    (thetadot, phidot_j: magnetic torques and springs, A11) are needed: b_1 = b_2 = 0
    because a magnetic torque exerts no net force (A6).
    """
    A, bvec = model_system(spec)
    ring, ideal, to_ring, back = _trig_polynomials(chain_symbols(len(spec.lengths)).joints)
    size = A.rows
    matrix = DomainMatrix(
        [[to_ring(A[i, j]) for j in range(size)] for i in range(size)], (size, size), ring
    )
    used = [j for j in range(size) if bvec[j] != 0]
    unit = DomainMatrix(
        [[ring.one if i == j else ring.zero for j in used] for i in range(size)],
        (size, len(used)),
        ring,
    )
    numerators, det = matrix.solve_den_charpoly(unit)
    det = det.rem(ideal)
    velocities = []
    for i in range(size):
        total = sp.Integer(0)
        for col, j in enumerate(used):
            num, den = numerators[i, col].element.rem(ideal).cancel(det)
            entry = sp.factor(ring.to_sympy(num) / ring.to_sympy(den))
            total += entry.xreplace(back) * bvec[j]
        velocities.append(total)
    return tuple(velocities)


def world_velocities(v_t, v_n):
    """(xdot, ydot) of the head's centre by the rotation of A2 (A13), for any (v_t, v_n)."""
    return tuple(rotation_matrix().T * sp.Matrix([v_t, v_n]))


@functools.cache
def dimensionless_rhs(spec):
    """(thetadot, phidot_1..phidot_{N-1}, xdot, ydot) in closed form: Eq. 4 and Eq. 25
    generalised to N links."""
    u = body_velocities(spec)
    return tuple(u[2:]) + world_velocities(u[0], u[1])

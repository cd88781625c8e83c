"""Sections of docs/derivation.md on the model: the drag law, kinematics and force balance
(A1-A11), the solve by the Schur complement (A12, A2, A13) and the dimensionless
equations (Eq. 4, 25) with their symmetries.
"""

import sympy as sp

from ...core import mechanics as M
from ...core import nondim as N
from ...core.symbols import beta, c_t, gamma, k, l, omega, phi, t, theta
from .. import schur as Sc
from ..texfmt import math_block, same
from .common import (
    L_sym,
    _d,
    _mat,
    _sys,
    _tex,
    agrees,
    box,
    cos,
    erratum,
    figure,
    mu_sym,
    sin,
)

Sphi, Cphi = sin(phi), cos(phi)


def _compact_trig(e):
    """The shortest of a few equivalent forms of a trigonometric polynomial in phi."""
    base = sp.factor_terms(sp.trigsimp(e)).subs(sin(2 * phi), 2 * Sphi * Cphi)
    forms = [base, sp.factor(sp.expand(base).subs(Sphi**2, 1 - Cphi**2))]
    best = min(forms, key=lambda f: len(_tex(f)))
    return same(best, e, "a matrix entry")


BOX2 = r"""
import sympy as sp
p, s, l, ct = sp.symbols('phi s l c_t', positive=True)
t2, n2 = sp.Matrix([sp.cos(p), -sp.sin(p)]), sp.Matrix([sp.sin(p), sp.cos(p)])
R2 = ct*l*(t2*t2.T + 2*n2*n2.T)                                   # c_n = 2 c_t
assert sp.simplify(R2 - ct*l*sp.Matrix([[1 + sp.sin(p)**2, sp.sin(p)*sp.cos(p)], [sp.sin(p)*sp.cos(p), 1 + sp.cos(p)**2]])) == sp.zeros(2)
assert sp.integrate(2*ct*s**2, (s, -l/2, l/2)) == 2*ct*l**3/12    # rotational drag c_n l^3 / 12
"""


def section_drag():
    R1, R2 = M.resistance_matrices()
    R2c = R2.applyfunc(_compact_trig)
    same(R2c, R2, "R2 (A3)")
    agrees("A3")
    return "".join(
        [
            r"""
## 2. The drag on one link (Eq. 2, A1, A3)

**Goal.** The force and torque that the fluid exerts on one link, as a matrix acting on the
link's velocity, in the head's frame.

**Step 1: the drag law.** RFT gives the force and torque on link $i$ moving with velocity
$\mathbf v_i$ (at its centre) and angular velocity $\omega_i$:
""",
            _sys(
                [
                    (
                        r"\mathbf f_i",
                        [
                            r"-c_t l\,(\mathbf v_i\cdot\hat{\mathbf t}_i)\,\hat{\mathbf t}_i",
                            r"- c_n l\,(\mathbf v_i\cdot\hat{\mathbf n}_i)\,\hat{\mathbf n}_i",
                        ],
                    ),
                    ("m_i", r"-\tfrac{1}{12}c_n l^3\omega_i"),
                ],
                "2",
            ),
            r"""
**Step 2: the torque coefficient.** A point at the distance $s$ from the centre moves across
the link at $s\,\omega_i$; its drag $c_n s\,\omega_i$ per unit length has the lever arm $s$, and
$\int_{-l/2}^{l/2} c_n s^2\,ds = c_n l^3/12$.

**Step 3: as matrices.** Collect $\mathbf F_i = (\mathbf f_i, m_i)$ and
$\mathbf V_i = (\mathbf v_i, \omega_i)$, all written in the head's frame
$(\hat{\mathbf t}, \hat{\mathbf n})$; then $\mathbf F_i = -\mathbf R_i\mathbf V_i$ (A1). For the
head $\hat{\mathbf t}_1 = (1, 0)$. The tail's axis is rotated by $-\phi$,
$\hat{\mathbf t}_2 = (\cos\phi, -\sin\phi)$, $\hat{\mathbf n}_2 = (\sin\phi, \cos\phi)$, and its
force block is $c_t l\,\hat{\mathbf t}_2\hat{\mathbf t}_2^T + c_n l\,\hat{\mathbf n}_2\hat{\mathbf n}_2^T$:
""",
            _mat(r"\mathbf R_1", R1 / (c_t * l), "A3", factor=c_t * l),
            _mat(r"\mathbf R_2", R2c / (c_t * l), None, factor=c_t * l),
            r"""
Both are symmetric and positive definite: the power the fluid takes from a link,
$\mathbf V_i^T\mathbf R_i\mathbf V_i$, is positive for every motion.
""",
            figure(
                "drag",
                "Figure 2. The drag on a link moving at 45° to its axis, from A3: with "
                "$c_n = 2c_t$ the force $-c_tl\\,(v_t, 2v_n)$ leans towards the normal instead of "
                "opposing the velocity (dashed). This anisotropy is what lets a bending chain push "
                "itself along.",
            ),
            box(BOX2),
        ]
    )


BOX3 = r"""
import sympy as sp
p, l, vt, vn, thd, phd = sp.symbols('phi l v_t v_n thetadot phidot', real=True)
zx = lambda w, r: w*sp.Matrix([-r[1], r[0]])                          # (w z) x r in the plane
v2 = sp.Matrix([vt, vn]) + zx(thd, [-l/2, 0]) + zx(thd - phd, [-l/2*sp.cos(p), l/2*sp.sin(p)])
assert sp.expand(v2 - sp.Matrix([vt - l*sp.sin(p)*(thd - phd)/2, vn - l*(1 + sp.cos(p))*thd/2 + l*sp.cos(p)*phd/2])) == sp.zeros(2, 1)
"""


def section_kinematics():
    _T1, T2, _E1, E2 = M.transformation_matrices()
    agrees("A4")
    return "".join(
        [
            r"""
## 3. Where the tail goes when the head moves (A4)

**Goal.** The tail's velocity $\mathbf V_2$ in terms of the head's $\mathbf v_b$ and the joint
rate $\dot\phi$.

**Step 1: positions.** The joint is at $-\tfrac l2\hat{\mathbf t}$ from the head's centre, and
the tail's centre a further $-\tfrac l2\hat{\mathbf t}_2$ from the joint. The head turns at
$\dot\theta$ and the tail at $\dot\theta - \dot\phi$.

**Step 2: rigid-body velocities.** In the plane $\omega\hat{\mathbf z}\times\mathbf r = \omega(-r_y, r_x)$, so
$\mathbf v_2 = (v_t, v_n) + \dot\theta\,\hat{\mathbf z}\times(-\tfrac l2\hat{\mathbf t}) + (\dot\theta-\dot\phi)\,\hat{\mathbf z}\times(-\tfrac l2\hat{\mathbf t}_2)$.

**Step 3: as matrices.** Written as $\mathbf V_i = \mathbf T_i\mathbf v_b + \mathbf E_i\dot\phi$
(A1), with $\mathbf T_1 = \mathbf I$ and $\mathbf E_1 = 0$ for the head:
""",
            _mat(r"\mathbf T_2", T2, "A4"),
            _mat(r"\mathbf E_2", E2),
            box(BOX3),
        ]
    )


BOX4 = r"""
import sympy as sp
p, l = sp.symbols('phi l', positive=True); s, c = sp.sin(p), sp.cos(p)
R1, R2 = sp.diag(1, 2, l**2/6), sp.Matrix([[1 + s**2, s*c, 0], [s*c, 1 + c**2, 0], [0, 0, l**2/6]])
J1, J2 = sp.eye(3).row_join(sp.zeros(3, 1)), sp.Matrix([[1, 0, -l*s/2, l*s/2], [0, 1, -l*(1 + c)/2, l*c/2], [0, 0, 1, -1]])
A = (J1.T*R1*J1 + J2.T*R2*J2).applyfunc(sp.simplify)                          # A10 over c_t l
assert A == A.T and sp.simplify(A[1, 2] + l*(1 + c)**2/2) == 0 and sp.simplify(A[2, 3] + l**2*(3*c + 4)/6) == 0
"""


def section_balance():
    A, bvec = M.assembled_system()
    same(A[1, 2], -l * (1 + Cphi) ** 2 / 2 * c_t * l, "A23 (Section 4)")
    same(A[3, 3], sp.Rational(2, 3) * l**2 * c_t * l, "A44 (Section 4)")
    agrees("A10")
    agrees("A11")
    return "".join(
        [
            r"""
## 4. The balance of forces by virtual power; the assembled system (A5-A11)

**Goal.** Four linear equations for the four velocities $(v_t, v_n, \dot\theta, \dot\phi)$,
with a symmetric matrix.

**Step 1: the loads.** The hydrodynamic load on link $i$ is
$\mathbf F_{hyd,i} = -\mathbf R_i(\mathbf T_i\mathbf v_b + \mathbf E_i\dot\phi)$ (A5). The magnetic
load acts on the head only, $\mathbf F_{b,1} = (0, 0, L)$ and $\mathbf F_{b,2} = 0$ (A6), and the
spring acts on the joint angle with $\tau = -k\phi$.

**Step 2: virtual power.** Without inertia the loads are in equilibrium: for every virtual
velocity $(\delta\mathbf v_b, \delta\dot\phi)$ the total power of all loads vanishes. Link $i$
then moves with $\mathbf T_i\delta\mathbf v_b + \mathbf E_i\delta\dot\phi$, so the power is
$\delta\mathbf v_b^T\sum_i\mathbf T_i^T(\mathbf F_{hyd,i}+\mathbf F_{b,i}) + \delta\dot\phi\,[\sum_i\mathbf E_i^T(\mathbf F_{hyd,i}+\mathbf F_{b,i}) + \tau]$,
and it vanishes for all $\delta\mathbf v_b$, $\delta\dot\phi$ when
""",
            _sys(
                [
                    (r"\sum_i \mathbf T_i^T(\mathbf F_{hyd,i}+\mathbf F_{b,i})", "0"),
                    (r"\sum_i \mathbf E_i^T(\mathbf F_{hyd,i}+\mathbf F_{b,i}) + \tau", "0"),
                ],
                "A7",
            ),
            r"""
These are the balances projected on the swimmer's four degrees of freedom (the head's
motion and the joint's), not the balance of each link on its own: the links exchange
forces at the joint.

**Step 3: the velocities to the left.** Inserting A5,
""",
            _sys(
                [
                    (
                        r"\mathbf R_{bb}\mathbf v_b + \mathbf R_{bu}\dot\phi",
                        r"\sum_i\mathbf T_i^T\mathbf F_{b,i}",
                    ),
                    (
                        r"\mathbf R_{bu}^T\mathbf v_b + R_{uu}\dot\phi",
                        r"\sum_i\mathbf E_i^T\mathbf F_{b,i} - k\phi",
                    ),
                ],
                "A8",
            ),
            r"""
with $\mathbf R_{bb} = \sum\mathbf T_i^T\mathbf R_i\mathbf T_i$, $\mathbf R_{bu} = \sum\mathbf T_i^T\mathbf R_i\mathbf E_i$ and $R_{uu} = \sum\mathbf E_i^T\mathbf R_i\mathbf E_i$.
In the second equation the velocities are multiplied by $\sum\mathbf E_i^T\mathbf R_i\mathbf T_i$,
which is $\mathbf R_{bu}^T$ because each $\mathbf R_i$ is symmetric.
""",
            erratum("a8_transpose"),
            erratum("a8_link_index"),
            r"""
**Step 4: one symmetric matrix.** So $\mathbf A(\mathbf v_b, \dot\phi)^T = \mathbf b$ (A9) with
""",
            _d(
                r"\mathbf A",
                r"\sum_i \mathbf J_i^T\mathbf R_i\mathbf J_i,\qquad \mathbf J_i = "
                r"(\mathbf T_i\;\mathbf E_i)",
                "A9",
            ),
            r"""
$\mathbf A$ is the resistance matrix of the whole swimmer in the coordinates
$(\mathbf v_b, \dot\phi)$: the matrix of the dissipated power $\sum_i\mathbf V_i^T\mathbf R_i\mathbf V_i$.
It is symmetric, and positive definite (the head's own block is $\mathbf T_1 = \mathbf I$, so no
motion escapes the drag), hence invertible for every $\phi$.

**Step 5: one entry in full, $A_{23}$.** Write $s = \sin\phi$, $c = \cos\phi$ and divide by $c_tl$.
Entry $(i, j)$ of $\mathbf J^T\mathbf R\mathbf J$ is $\mathbf j_i^T\mathbf R\mathbf j_j$, with $\mathbf j_i$ the
$i$-th column of $\mathbf J$. The head has $\mathbf J_1 = (\mathbf I\;0)$, so it adds $\mathbf R_1$'s entry,
$(\mathbf R_1)_{23} = 0$. For the tail, read the columns of $\mathbf J_2 = (\mathbf T_2\;\mathbf E_2)$
off A4: the $v_n$ column is $(0, 1, 0)^T$ and the $\dot\theta$ column is
$(-\tfrac l2 s, -\tfrac l2(1 + c), 1)^T$. The first picks row 2 of $\mathbf R_2/(c_tl)$,
$(sc, 1 + c^2, 0)$, and
$A_{23}/(c_tl) = sc\cdot(-\tfrac l2 s) + (1 + c^2)\cdot(-\tfrac l2(1 + c)) = -\tfrac l2\big(s^2c + 1 + c + c^2 + c^3\big)$.
With $s^2c = c - c^3$ the cubes cancel: $A_{23} = -\tfrac l2(1 + 2c + c^2)\,c_tl = -\tfrac{l}{2}(1 + \cos\phi)^2\,c_tl$
(the paper's $-2l\cos^4(\phi/2)$, since $1 + \cos\phi = 2\cos^2(\phi/2)$).

**The pattern for the rest.** Every entry is the head's $\mathbf R_1$ entry (only in the
$3\times3$ block of $v_t, v_n, \dot\theta$: $1$, $2$, $l^2/6$ on the diagonal) plus one product
$\mathbf j_i^T\mathbf R_2\mathbf j_j$ of the tail ($\mathbf j_i$ the columns of $\mathbf J_2$); the $\dot\phi$ column of $\mathbf J_2$ is
$(\tfrac l2 s, \tfrac l2 c, -1)^T$. Each product is a polynomial in $s, c$ that $s^2 + c^2 = 1$
shortens. For instance
$A_{44}/(c_tl) = \tfrac{l^2}{4}\big(s^2(1 + s^2) + 2s^2c^2 + c^2(1 + c^2)\big) + \tfrac{l^2}{6} = \tfrac{l^2}{4}\big(1 + (s^2 + c^2)^2\big) + \tfrac{l^2}{6} = \tfrac23l^2$,
independent of $\phi$. Carried out, the sums give (the upper triangle; the matrix is
symmetric):
""",
            _upper_triangle(A),
            r"""
and the load vector holds the magnetic torque on the head and the spring torque on the joint:
""",
            _mat(r"\mathbf b", bvec, "A11"),
            box(BOX4),
        ]
    )


def _upper_triangle(A):
    pairs = []
    for i in range(4):
        for j in range(i, 4):
            pairs.append((f"A_{{{i + 1}{j + 1}}}", _compact_trig(A[i, j])))
    lines = [
        ",\\qquad ".join(f"{p} = {_tex(e)}" for p, e in pairs[n : n + 2])
        for n in range(0, len(pairs), 2)
    ]
    return math_block(
        "\\begin{aligned}\n"
        + " \\\\\n".join("&" + x for x in lines)
        + "\n\\end{aligned} \\tag{A10}"
    )


def _hand_forms():
    """The forms of Section 5, written as a student would, each checked against the
    elimination (derive/paper/schur.py) and the exact solve of A12."""
    C, S = Cphi, Sphi
    Y = sp.Matrix([[-S * (C + 3), 3 * S], [-(C + 1) * (C + 3) / 2, 2 * C]])
    K = sp.Matrix([[2 * (C + 3) ** 2, -((C + 3) ** 2)], [-((C + 3) ** 2), C**2 + 9]])
    Kinv = sp.Matrix([[C**2 + 9, (C + 3) ** 2], [(C + 3) ** 2, 2 * (C + 3) ** 2]])
    back = {Sc.S: S, Sc.C: C}
    same(Y / (9 - C**2), Sc.elimination().subs(back), "Ah_vv^-1 Ah_vw")
    same(K / (3 * (9 - C**2)), Sc.reduced_resistance().subs(back), "the reduced resistance K")
    det_vv, det_K = Sc.determinants()
    if sp.expand(det_vv - (9 - Sc.C**2)) != 0 or det_K != sp.Rational(1, 9):
        raise RuntimeError(f"unexpected determinants {det_vv}, {det_K}")
    L, kp = L_sym, k * phi
    thd = 3 * ((C**2 + 9) * L - (C + 3) ** 2 * kp) / (c_t * l**3 * (9 - C**2))
    phd = 3 * (C + 3) ** 2 * (L - 2 * kp) / (c_t * l**3 * (9 - C**2))
    v_t = 3 * S * ((C + 3) * kp - C * L) / (c_t * l**2 * (9 - C**2))
    v_n = 3 * ((3 - C**2) * L + (C**2 + 2 * C - 3) * kp) / (2 * c_t * l**2 * (9 - C**2))
    torque = M.magnetic_torque()
    for name, shown, derived, other in zip(
        ("v_t", "v_n", "thetadot", "phidot"),
        (v_t, v_n, thd, phd),
        Sc.velocities(),
        M.body_velocities(),
    ):
        same(shown.subs(L, torque), derived, f"{name} (Section 5)")
        same(shown.subs(L, torque), other, f"{name} (A12)")
    return Y, K, Kinv, (v_t, v_n, thd, phd)


BOX5 = r"""
import sympy as sp
C = sp.symbols('C'); S = sp.sqrt(1 - C**2)                               # C = cos(phi), S = sin(phi)
Avv, Avw = sp.Matrix([[S**2 + 2, S*C], [S*C, C**2 + 3]]), sp.Matrix([[-S*(C + 2)/2, S], [-(C + 1)**2/2, C]])
Aww = sp.Matrix([[(3*C**2 + 12*C + 13)/12, -(3*C + 4)/6], [-(3*C + 4)/6, sp.Rational(2, 3)]])
K = (Aww - Avw.T*Avv.inv()*Avw).applyfunc(sp.simplify)                   # the reduced resistance
assert sp.expand(Avv.det()) == 9 - C**2 and sp.simplify(K.det()) == sp.Rational(1, 9)
"""


def section_solve():
    Y, K, Kinv, (v_t, v_n, thd, phd) = _hand_forms()
    xd, _ = M.world_velocities()
    vt_s, vn_s = sp.symbols("v_t v_n")
    same(
        (vt_s * cos(theta) - vn_s * sin(theta)).subs(
            {vt_s: M.body_velocities()[0], vn_s: M.body_velocities()[1]}
        ),
        xd,
        "xdot",
    )
    agrees("A12")
    agrees("A13")
    return "".join(
        [
            r"""
## 5. Solving for the velocities (A12, A2, A13, and Eq. 3)

**Goal.** Solve $\mathbf A(v_t, v_n, \dot\theta, \dot\phi)^T = \mathbf b$ by hand. The key is
that $\mathbf b = (0, 0, L, -k\phi)$ has no force entries: eliminate $(v_t, v_n)$ first.

**Step 1: blocks.** Pull out the units, $\mathbf A = c_t l\,\mathbf D\hat{\mathbf A}\mathbf D$ with
$\mathbf D = \mathrm{diag}(1, 1, l, l)$, and split $\hat{\mathbf A}$ into $2\times2$ blocks for
$\mathbf v = (v_t, v_n)$ and $\mathbf w = (\dot\theta, \dot\phi)$, read off A10:
""",
            _mat(
                r"\hat{\mathbf A}_{vv}",
                Sc.blocks()[0].subs({Sc.S: Sphi, Sc.C: Cphi}).applyfunc(_compact_trig),
            ),
            _mat(
                r"\hat{\mathbf A}_{vw}",
                Sc.blocks()[1].subs({Sc.S: Sphi, Sc.C: Cphi}).applyfunc(sp.factor),
            ),
            _mat(
                r"\hat{\mathbf A}_{ww}",
                Sc.blocks()[2].subs({Sc.S: Sphi, Sc.C: Cphi}).applyfunc(sp.factor),
            ),
            r"""
The four equations read $\hat{\mathbf A}_{vv}\mathbf v + l\hat{\mathbf A}_{vw}\mathbf w = 0$ and
$l\hat{\mathbf A}_{vw}^T\mathbf v + l^2\hat{\mathbf A}_{ww}\mathbf w = (L, -k\phi)^T/(c_t l)$.

**Step 2: the velocity block.** Its determinant is
$(\sin^2\phi + 2)(\cos^2\phi + 3) - \sin^2\phi\cos^2\phi = 6 + 3\sin^2\phi + 2\cos^2\phi = 9 - \cos^2\phi$,
never zero. The first two equations give $\mathbf v = -l\,\hat{\mathbf A}_{vv}^{-1}\hat{\mathbf A}_{vw}\mathbf w$ with
""",
            _mat(r"\hat{\mathbf A}_{vv}^{-1}\hat{\mathbf A}_{vw}", Y, factor=1 / (9 - Cphi**2)),
            r"""
**Step 3: the reduced resistance.** Inserted in the last two equations,
$c_t l^3\,\mathbf K\mathbf w = (L, -k\phi)^T$ with the Schur complement
$\mathbf K = \hat{\mathbf A}_{ww} - \hat{\mathbf A}_{vw}^T\hat{\mathbf A}_{vv}^{-1}\hat{\mathbf A}_{vw}$, the
resistance of the two angles once the head's centre moves freely:
""",
            _mat(r"\mathbf K", K, factor=r"\frac{1}{3(9 - \cos^2\phi)}"),
            r"""
Its determinant is a constant:
$\det\mathbf K = \frac{(\cos\phi+3)^2\left[2(\cos^2\phi+9) - (\cos\phi+3)^2\right]}{9(9-\cos^2\phi)^2} = \frac{(\cos\phi+3)^2(\cos\phi-3)^2}{9(9-\cos^2\phi)^2} = \frac19$.

**Step 4: invert.** So $\mathbf K^{-1} = 9\,\mathrm{adj}\,\mathbf K$,
""",
            _mat(r"\mathbf K^{-1}", Kinv, factor=3 / (9 - Cphi**2)),
            r"""
and $\mathbf w = \mathbf K^{-1}(L, -k\phi)^T/(c_t l^3)$ gives the angular rates, the last two
rows of A12:
""",
            _sys([(r"\dot\theta", thd), (r"\dot\phi", phd)], "A12"),
            r"""
**Step 5: back-substitute** in $\mathbf v = -l\,\hat{\mathbf A}_{vv}^{-1}\hat{\mathbf A}_{vw}\mathbf w$; a
factor $(\cos\phi + 3)(\cos\phi - 3)$ cancels in each row:
""",
            _sys([("v_t", v_t), ("v_n", v_n)]),
            r"""
The paper writes the same four rows with $G = k\phi - L$ in place of $L$. Read them
physically: with no field ($L = 0$) a bent joint relaxes, $\dot\phi = -6k\phi(\cos\phi+3)^2/(c_t l^3(9-\cos^2\phi)) < 0$
for $\phi > 0$, on the time scale $c_t l^3/k$. With the joint straight ($\phi = 0$) the head
only slides across itself, $v_t = 0$ and $v_n = 3L/(8c_tl^2)$: motion along the body needs a
bent joint ($v_t \propto \sin\phi$), and net propulsion needs the joint to flap.

**Step 6: the world frame.** The head-frame velocity rotated by $\theta$ is
$(\dot x, \dot y)^T = \mathbf R(\theta)^T(v_t, v_n)^T$ with the rotation
""",
            _mat(r"\mathbf R(\theta)", M.rotation_matrix(), "A2"),
            erratum("a2_shape"),
            r"""
and with the rows of A12 inserted this is A13:
""",
            _sys(
                [
                    (r"\dot x", r"v_t\cos\theta - v_n\sin\theta"),
                    (r"\dot y", r"v_t\sin\theta + v_n\cos\theta"),
                ],
                "A13",
            ),
            r"""
The paper's Eq. 3 repeats A12; its $\dot\phi$ row agrees and the three others carry
misprints:
""",
            erratum("eq3_vt"),
            erratum("eq3_vn"),
            erratum("eq3_thetadot"),
            box(BOX5),
        ]
    )


BOX6 = r"""
import sympy as sp
th, p, b, g, w, t = sp.symbols('theta phi beta gamma omega t', real=True); C = sp.cos(p)
mu = lambda th, b, g: b*sp.cos(th)*sp.sin(w*t) - g*sp.sin(th)                   # L / k
thd = lambda th, b, g: 3*((C**2 + 9)*mu(th, b, g) - (C + 3)**2*p)/(9 - C**2)     # Eq. 4, first row
assert sp.simplify(thd(th + sp.pi, b, g) - thd(th, -b, -g)) == 0 and sp.simplify(thd(-th, -b, g).subs(p, -p) + thd(th, b, g)) == 0
"""


def section_nondim():
    rhs = N.dimensionless_rhs()
    mu = beta * cos(theta) * sin(omega * t) - gamma * sin(theta)
    C, S = Cphi, Sphi
    thd = 3 * ((C**2 + 9) * mu_sym - (C + 3) ** 2 * phi) / (9 - C**2)
    phd = 3 * (C + 3) ** 2 * (mu_sym - 2 * phi) / (9 - C**2)
    v_t = 3 * S * ((C + 3) * phi - C * mu_sym) / (9 - C**2)
    v_n = 3 * ((3 - C**2) * mu_sym + (C**2 + 2 * C - 3) * phi) / (2 * (9 - C**2))
    for name, shown, derived in (
        ("thetadot", thd, rhs[0]),
        ("phidot", phd, rhs[1]),
        ("xdot", v_t * cos(theta) - v_n * sin(theta), rhs[2]),
    ):
        same(shown.subs(mu_sym, mu), derived, f"{name} (Eq. 4, 25)")
    agrees("Eq. 4 (phidot)")
    agrees("Eq. 25")
    return "".join(
        [
            r"""
## 6. Units: the elastic time scale (Eq. 4, Eq. 25) and two symmetries

**Goal.** The equations in the three numbers that matter, and the symmetries that organise
the rest.

**Step 1: units.** Measure torques in units of $k$, lengths in units of $l$ and time in units
of the elastic relaxation time $t_k = c_t l^3/k$. Three numbers are left: $\beta = bh/k$ and
$\gamma = ch/k$ (the oscillating and the static magnetic torque relative to the spring) and
$\omega = \Omega t_k$ (how fast the field oscillates compared with the relaxation of the
joint). The torque becomes
""",
            _d(r"\mu = L/k", mu),
            r"""
**Step 2: Eq. 4 and Eq. 25.** Set $k = 1$, $c_t l^3 = 1$ in A12. The angles obey a closed
system ($x$, $y$ do not enter: the dynamics is the same wherever the swimmer is, which is why
$(\theta, \phi)$ alone is the state):
""",
            _sys([(r"\dot\theta", thd), (r"\dot\phi", phd)], "4"),
            erratum("eq4_alpha"),
            r"""
and the swimming velocity along $\hat{\mathbf x}$ is, in units of $l/t_k$,
""",
            _sys([(r"\dot x", r"v_t\cos\theta - v_n\sin\theta"), ("v_t", v_t), ("v_n", v_n)], "25"),
            r"""
**Step 3: two symmetries.** (i) Shifting time by half a period flips the forcing,
$\sin\omega(t + T/2) = -\sin\omega t$, so $(\theta, \phi, t) \to (-\theta, -\phi, t + T/2)$ maps
solutions to solutions ($\mu$ changes sign, and so do both rows of Eq. 4). (ii) Replacing
$\theta$ by $\theta + \pi$ changes the sign of $\cos\theta$ and $\sin\theta$, which is the same
as $(\beta, \gamma) \to (-\beta, -\gamma)$ in $\mu$; in Eq. 25 it also changes the sign of
$\dot x$. With (i), $\beta \to -\beta$ is only a time shift, so the orbit about $\theta = \pi$
(backward) at $(\beta, \gamma)$ is the orbit about $\theta = 0$ (forward) at $(\beta, -\gamma)$,
turned round: the backward orientation sees the static field as destabilising, and swims
towards $-\hat{\mathbf x}$ where the forward one swims towards $+\hat{\mathbf x}$.
""",
            box(BOX6),
        ]
    )

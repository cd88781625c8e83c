"""Sections of docs/derivation.md on the model: the drag law, kinematics and force balance
(A1-A11), the solve (A12, A13) and the dimensionless equations (Eq. 4, 25).
"""
import sympy as sp

from ...core import mechanics as M
from ...core import nondim as N
from ...core.symbols import Omega, b, beta, c, c_t, gamma, h, k, l, omega, phi, t, theta
from .. import printed as P
from ..texfmt import matrix, same
from .common import NAMES, G_sym, _agrees, _d, _erratum, _sys, _tex, cos, sin


def section_drag():
    R1, R2 = M.resistance_matrices()
    R2c = R2.applyfunc(_compact_trig)
    same(R2c, R2, "R2 (A3)")
    Bx, By = M.magnetic_field()
    return "".join([
        _d(r"\mathbf B(t)", _tex(Bx) + r"\,\hat{\mathbf x} + " + _tex(By) + r"\,\hat{\mathbf y}", "1"),
        _d(r"\mathbf L\cdot\hat{\mathbf z} = h(\hat{\mathbf t}\times\mathbf B)\cdot\hat{\mathbf z}",
           M.magnetic_torque()),
        r"""
with $G = c h\sin\theta + k\phi - b h\cos\theta\sin(\Omega t)$.

## 2. The drag on one link (Eq. 2, A1, A3)

RFT gives the force and torque on link $i$ moving with velocity $\mathbf v_i$ (at its
centre) and angular velocity $\omega_i$:
""",
        _d(r"\mathbf f_i", r"-c_t l\,(\mathbf v_i\cdot\hat{\mathbf t}_i)\,\hat{\mathbf t}_i - c_n l\,(\mathbf v_i\cdot\hat{\mathbf n}_i)\,\hat{\mathbf n}_i,\qquad m_i = -\tfrac{1}{12}c_n l^3\omega_i", "2"),
        r"""
The torque coefficient is the drag $c_n\,s\,\omega_i$ per unit length at the distance $s$
from the centre, times the lever arm $s$, integrated over $-l/2 < s < l/2$. Collect
$\mathbf F_i = (\mathbf f_i, m_i)$ and $\mathbf V_i = (\mathbf v_i, \omega_i)$, all written in
the head's frame $(\hat{\mathbf t}, \hat{\mathbf n})$; then $\mathbf F_i = -\mathbf R_i\mathbf V_i$
(A1) with a resistance matrix $\mathbf R_i$. For the head $\hat{\mathbf t}_1 = (1, 0)$; the
tail's axis is rotated by $-\phi$, $\hat{\mathbf t}_2 = (\cos\phi, -\sin\phi)$,
$\hat{\mathbf n}_2 = (\sin\phi, \cos\phi)$, and
$c_t\hat{\mathbf t}_2\hat{\mathbf t}_2^T + c_n\hat{\mathbf n}_2\hat{\mathbf n}_2^T$ gives
""",
        matrix(r"\mathbf R_1", R1 / (c_t * l), "A3", NAMES, factor=c_t * l),
        matrix(r"\mathbf R_2", R2c / (c_t * l), None, NAMES, factor=c_t * l),
        r"""
Both are symmetric and positive definite: the power the fluid takes from a link,
$\mathbf V_i^T\mathbf R_i\mathbf V_i$, is positive for every motion.
""",
        _agrees("A3", matrix(r"\mathbf R_2", (P.a3()[1] / (c_t * l)), None, NAMES, factor=c_t * l)),
    ])


def section_kinematics():
    T1, T2, E1, E2 = M.transformation_matrices()
    return "".join([
        r"""
## 3. Where the tail goes when the head moves (A4)

The tail's velocity follows from rigid-body kinematics. The joint is at $-\tfrac l2\hat{\mathbf t}$
from the head's centre, the tail's centre a further $-\tfrac l2\hat{\mathbf t}_2$ from the joint;
the head turns at $\dot\theta$ and the tail at $\dot\theta - \dot\phi$. In the plane,
$\omega\hat{\mathbf z}\times\mathbf r = \omega(-r_y, r_x)$, so
$\mathbf v_2 = (v_t, v_n) + \dot\theta\,\hat{\mathbf z}\times(-\tfrac l2\hat{\mathbf t})
+ (\dot\theta-\dot\phi)\,\hat{\mathbf z}\times(-\tfrac l2\hat{\mathbf t}_2)$. Written as
$\mathbf V_i = \mathbf T_i\mathbf v_b + \mathbf E_i\dot\phi$ (A1), with $\mathbf T_1 = \mathbf I$,
$\mathbf E_1 = 0$:
""",
        _sys([(r"\mathbf T_2", r"\begin{pmatrix}" + r" \\ ".join(
            " & ".join(_tex(T2[i, j]) for j in range(3)) for i in range(3)) + r"\end{pmatrix}"),
              (r"\mathbf E_2", r"\begin{pmatrix}" + r" \\ ".join(_tex(E2[i]) for i in range(3))
               + r"\end{pmatrix}")], "A4"),
        _agrees("A4", "The same matrices, with $0.5$ for $\\tfrac12$.\n"),
    ])


def section_balance():
    A, bvec = M.assembled_system()
    Rbu = A[:3, 3]
    return "".join([
        r"""
## 4. The balance of forces by virtual power; why $\mathbf A$ is symmetric (A5-A9)

The hydrodynamic load on link $i$ is $\mathbf F_{hyd,i} = -\mathbf R_i(\mathbf T_i\mathbf v_b + \mathbf E_i\dot\phi)$
(A5). The magnetic load acts on the head only: $\mathbf F_{b,1} = (0, 0, \mathbf L\cdot\hat{\mathbf z})$,
$\mathbf F_{b,2} = 0$ (A6), and the spring acts on the joint angle with $\tau = -k\phi$.

Without inertia the loads are in equilibrium, and the cleanest way to write that for a
chain of bodies is the principle of virtual power: for every virtual velocity
$(\delta\mathbf v_b, \delta\dot\phi)$ the total power of all loads vanishes. The virtual
velocity of link $i$ is $\mathbf T_i\delta\mathbf v_b + \mathbf E_i\delta\dot\phi$, so the total
virtual power is $\delta\mathbf v_b^T\sum_i\mathbf T_i^T(\mathbf F_{hyd,i}+\mathbf F_{b,i})
+ \delta\dot\phi\,[\sum_i\mathbf E_i^T(\mathbf F_{hyd,i}+\mathbf F_{b,i}) + \tau]$, and its
vanishing for all $\delta\mathbf v_b$, $\delta\dot\phi$ gives the four equations

$$
\sum_i \mathbf T_i^T(\mathbf F_{hyd,i}+\mathbf F_{b,i}) = 0,\qquad
\sum_i \mathbf E_i^T(\mathbf F_{hyd,i}+\mathbf F_{b,i}) + \tau = 0 \tag{A7}
$$

Inserting A5 moves the velocities to the left:

$$
\mathbf R_{bb}\mathbf v_b + \mathbf R_{bu}\dot\phi = \sum_i\mathbf T_i^T\mathbf F_{b,i},\qquad
\mathbf R_{bu}^T\mathbf v_b + R_{uu}\dot\phi = \sum_i\mathbf E_i^T\mathbf F_{b,i} - k\phi \tag{A8}
$$

with $\mathbf R_{bb} = \sum\mathbf T_i^T\mathbf R_i\mathbf T_i$, $\mathbf R_{bu} = \sum\mathbf T_i^T\mathbf R_i\mathbf E_i$,
$R_{uu} = \sum\mathbf E_i^T\mathbf R_i\mathbf E_i$. In the second equation the velocities are
multiplied by $\sum\mathbf E_i^T\mathbf R_i\mathbf T_i$, which is $\mathbf R_{bu}^T$ because each
$\mathbf R_i$ is symmetric. So the whole system is
$\mathbf A(\mathbf v_b, \dot\phi)^T = \mathbf b$ (A9) with

$$
\mathbf A = \sum_i \mathbf J_i^T\mathbf R_i\mathbf J_i,\qquad \mathbf J_i = (\mathbf T_i\;\mathbf E_i) \tag{A9}
$$

This is why $\mathbf A$ is symmetric: it is the resistance matrix of the whole swimmer in the
coordinates $(\mathbf v_b, \dot\phi)$, the matrix of the quadratic form
$\sum_i\mathbf V_i^T\mathbf R_i\mathbf V_i$, the power dissipated in the fluid. It is also
positive definite (the head's own block is $\mathbf T_1 = \mathbf I$, so no motion escapes the
drag), hence invertible for every $\phi$: the motion is determined uniquely by the loads.
""",
        _erratum("a8_transpose"),
        _erratum("a8_link_index"),
        r"""
## 5. The assembled system (A10, A11)

Carried out, the sums give (entries trigonometrically simplified; the matrix is
symmetric, so only the upper triangle is listed):
""",
        _upper_triangle(A),
        _agrees("A10", "The paper prints the same entries, with $-2l\\cos^4(\\phi/2)$ for the "
                "(2,3) entry and $\\tfrac{l^2}{24}(24\\cos\\phi + 3\\cos2\\phi + 29)$ for the (3,3) "
                "entry, which are the same functions.\n"),
        r"""
The load vector holds the magnetic torque on the head and the spring torque on the joint:
""",
        _d(r"\mathbf b", r"\begin{pmatrix} 0 & 0 & " + _tex(bvec[2]) + " & " + _tex(bvec[3])
           + r"\end{pmatrix}^T", "A11"),
        _agrees("A11", "Identical.\n"),
    ])


def _compact_trig(e):
    """The shortest of a few equivalent forms of a trigonometric polynomial in phi."""
    base = sp.factor_terms(sp.trigsimp(e)).subs(sin(2 * phi), 2 * sin(phi) * cos(phi))
    forms = [base, sp.factor(sp.expand(base).subs(sin(phi)**2, 1 - cos(phi)**2))]
    best = min(forms, key=lambda f: len(_tex(f)))
    return same(best, e, "a matrix entry")


def _upper_triangle(A):
    pairs = []
    for i in range(4):
        for j in range(i, 4):
            e = _compact_trig(A[i, j])
            same(e, A[i, j], f"A[{i + 1},{j + 1}] (A10)")
            pairs.append((f"A_{{{i + 1}{j + 1}}}", e))
    lines = []
    for n in range(0, len(pairs), 2):
        row = pairs[n:n + 2]
        lines.append(",\\qquad ".join(f"{p} = {_tex(e)}" for p, e in row))
    return ("\n$$\n\\begin{aligned}\n" + " \\\\\n".join("&" + x for x in lines)
            + "\n\\end{aligned} \\tag{A10}\n$$\n")


def _body_compact(dimensional=True):
    """(v_t, v_n, thetadot, phidot) through G (compact forms of A12 / Eq. 4, Eq. 25)."""
    kk = k if dimensional else 1
    a, bb = (c_t * l**2, c_t * l**3) if dimensional else (1, 1)
    G = G_sym
    v_t = -3 * sin(phi) * (G * cos(phi) + 3 * kk * phi) / (a * (cos(phi)**2 - 9))
    v_n = 3 * ((5 - cos(2 * phi)) * G - 4 * kk * phi * cos(phi)) / (2 * a * (cos(2 * phi) - 17))
    th = 3 * ((cos(2 * phi) + 19) * G + 12 * kk * phi * cos(phi)) / (bb * (cos(2 * phi) - 17))
    ph = 6 * (cos(phi) + 3)**2 * (G + kk * phi) / (bb * (cos(2 * phi) - 17))
    return v_t, v_n, th, ph


def _G(dimensional=True):
    if dimensional:
        return c * h * sin(theta) + k * phi - b * h * cos(theta) * sin(Omega * t)
    return gamma * sin(theta) + phi - beta * cos(theta) * sin(omega * t)


def _det_hat():
    A, _ = M.assembled_system()
    D = sp.diag(1, 1, l, l)
    Ah = (D.inv() * A * D.inv() / (c_t * l))
    det = M._to_polynomial(Ah.det(method="berkowitz"))
    S, C = sp.symbols("S C")
    shown = sp.factor(sp.expand(det.subs(C, sp.sqrt(1 - S**2)))).subs({S: sin(phi), C: cos(phi)})
    return same(shown, det.subs({S: sin(phi), C: cos(phi)}), "det A-hat")


def section_solve():
    derived = M.body_velocities()
    compact = _body_compact()
    for name, cf, dv in zip(("v_t", "v_n", "thetadot", "phidot"), compact, derived):
        same(cf.subs(G_sym, _G()), dv, f"{name} (A12)")
    xd, yd = M.world_velocities()
    v_t, v_n = sp.symbols("v_t v_n")
    same((v_t * cos(theta) - v_n * sin(theta)).subs({v_t: derived[0], v_n: derived[1]}), xd, "xdot")
    return "".join([
        r"""
## 6. Solving for the velocities (A12, A2, A13, and Eq. 3)

$\mathbf A$ depends on $\phi$ only, and $\mathbf b = (0, 0, L, -k\phi)$ has two nonzero
entries, so only the last two columns of $\mathbf A^{-1}$ are needed. The code writes
$\mathbf A = c_t l\,\mathbf D\hat{\mathbf A}\mathbf D$ with $\mathbf D = \mathrm{diag}(1, 1, l, l)$,
treats $S = \sin\phi$, $C = \cos\phi$ as polynomial variables with $S^2 + C^2 = 1$, and inverts
$\hat{\mathbf A}$ exactly (adjugate over determinant); the determinant,
$\det\hat{\mathbf A} = """ + _tex(_det_hat()) + r"""$, never vanishes. In terms of
$G = k\phi - L$ the result is
""",
        _sys([("v_t", compact[0]), ("v_n", compact[1]), (r"\dot\theta", compact[2]),
              (r"\dot\phi", compact[3])], "A12"),
        r"""
Read it physically: with no field ($L = 0$) a bent joint relaxes,
$\dot\phi = 12 k\phi(\cos\phi+3)^2/(c_t l^3(\cos2\phi-17)) < 0$ for $\phi > 0$, on the time scale
$c_t l^3/k$. And with the joint straight ($\phi = 0$) the head only slides across itself,
$v_t = 0$, $v_n = 3L/(8c_tl^2)$: motion along the body needs a bent joint ($v_t \propto \sin\phi$),
and net propulsion needs the joint to flap.
""",
        _agrees("A12", _sys([("v_t", P.a12()[0].subs(_G(), G_sym)),
                             ("v_n", P.a12()[1].subs(_G(), G_sym))]),
                "\n(the $\\dot\\theta$, $\\dot\\phi$ rows likewise; the paper writes $v_t$'s denominator "
                "as $(\\cos\\phi-3)(\\cos\\phi+3)$ and $v_n$'s as $2(\\cos2\\phi-17)$.)\n"),
        r"""
The world-frame velocity of the head's centre is the head-frame velocity rotated by
$\theta$: $\dot x = v_t\cos\theta - v_n\sin\theta$, $\dot y = v_t\sin\theta + v_n\cos\theta$,
that is
""",
        _d(r"\begin{pmatrix}\dot x\\ \dot y\end{pmatrix}",
           r"\begin{pmatrix}\cos\theta & \sin\theta\\ -\sin\theta & \cos\theta\end{pmatrix}^T"
           r"\begin{pmatrix} v_t\\ v_n\end{pmatrix}", "A2"),
        _erratum("a2_shape"),
        r"""
Inserting A12 gives A13, which is the same pair with $v_t$, $v_n$ written out:
""",
        _sys([(r"\dot x", r"v_t\cos\theta - v_n\sin\theta"),
              (r"\dot y", r"v_t\sin\theta + v_n\cos\theta")], "A13"),
        _agrees("A13", "The paper writes out both components with $v_t$, $v_n$ of A12 substituted.\n"),
        r"""
Eq. 3 of the paper's Section 2 repeats A12. Its $\dot\phi$ row agrees; the three others carry
misprints (each is a slip against A12, not a different model):
""",
        _erratum("eq3_vt"), _erratum("eq3_vn"), _erratum("eq3_thetadot"),
        r"""
The field itself, as Eq. 1 prints it, has a stray time symbol:
""",
        _erratum("eq1_time"),
    ])


def section_nondim():
    rhs = N.dimensionless_rhs()
    compact = _body_compact(dimensional=False)
    for name, cf, dv in zip(("thetadot", "phidot"), compact[2:], rhs[:2]):
        same(cf.subs(G_sym, _G(False)), dv, f"{name} (Eq. 4)")
    same((compact[0] * cos(theta) - compact[1] * sin(theta)).subs(G_sym, _G(False)), rhs[2],
         "xdot (Eq. 25)")
    return "".join([
        r"""
## 7. Units: the elastic time scale (Eq. 4, Eq. 25)

Only ratios matter. Measure torques in units of $k$, lengths in units of $l$ and time in units
of the elastic relaxation time $t_k = c_t l^3/k$. Then three numbers are left:
$\beta = bh/k$ and $\gamma = ch/k$ (the oscillating and the static magnetic torque relative to
the spring) and $\omega = \Omega t_k$ (how fast the field oscillates compared with the
relaxation of the joint). With the dimensionless
""",
        _d("G", _G(False)),
        r"""
the angles obey a closed system, Eq. 4 ($x$, $y$ do not enter: the dynamics is the same
wherever the swimmer is and whichever way it has drifted, which is why $(\theta, \phi)$
alone is the state of Section 3.1):
""",
        _sys([(r"\dot\theta", compact[2]), (r"\dot\phi", compact[3])], "4"),
        _erratum("eq4_alpha"),
        _agrees("Eq. 4 (phidot)", "The $\\dot\\phi$ row as printed.\n"),
        r"""
and the swimming velocity along $\hat{\mathbf x}$ is, with $v_t$, $v_n$ the dimensionless rows of A12,
""",
        _d(r"\dot x", r"v_t\cos\theta - v_n\sin\theta,\qquad v_t = " + _tex(compact[0])
           + r",\quad v_n = " + _tex(compact[1]), "25"),
        _agrees("Eq. 25", _d(r"\dot x", P.eq25().subs(-_G(False), -G_sym).subs(_G(False), G_sym)
                             .subs(-beta * cos(theta) * sin(omega * t) + gamma * sin(theta) + phi, G_sym))),
        r"""
Two symmetries organise everything that follows. Shifting time by half a period flips the
forcing, $\sin\omega(t + T/2) = -\sin\omega t$, so $(\theta, \phi, t) \to (-\theta, -\phi, t + T/2)$
maps solutions to solutions; and $\theta \to \theta + \pi$ is the same as
$(\beta, \gamma) \to (-\beta, -\gamma)$, i.e. (with the half-period shift) as $\gamma \to -\gamma$:
the backward orientation sees the static field as destabilising. Orbits about $\theta = 0$ swim towards $+\hat{\mathbf x}$ (forward), orbits
about $\theta = \pi$ towards $-\hat{\mathbf x}$ (backward).
""",
    ])

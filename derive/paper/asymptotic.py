"""Section 3.2.2-3.2.3: the asymptotic bifurcation condition (Eq. 16-20) and the
asymptotic symmetric solution and mean speed (Eq. 21-27).

Scaling (Section 3.2.2): gamma ~ eps^2, beta ~ eps, omega ~ eps^(-1/2).  The paper's
truncation of Eq. 12 to Eq. 16 and Eq. 19 is reproduced exactly when, in addition,
a1 ~ eps^0 and b1 ~ eps^1 (b1 = -2 gamma / beta at the bifurcation, Eq. 13) and every
term of order higher than eps^1 is dropped; ``PAPER_SCALING`` holds these exponents.
"""

import functools

import sympy as sp

from ..core.nondim import dimensionless_rhs
from ..core.symbols import beta, gamma, omega, phi, phi_dot, t, theta
from .expansion import taylor_trig
from .harmonic import bifurcation_b1, fourier_coefficients, harmonic_balance
from .reduction import small_phi_system
from .symbols import c1, d1, harmonic_unknowns, vartheta

a0, a1, b1 = harmonic_unknowns(1)
_eps = sp.Symbol("epsilon", positive=True)  # bookkeeping parameter of Eq. 26
PAPER_SCALING = {gamma: 2, beta: 1, omega: sp.Rational(-1, 2), a1: 0, b1: 1}


def truncate(expr, scaling=None, keep=1):
    """Keep the terms of ``expr`` of order eps^p with p <= keep under ``scaling``."""
    scaling = PAPER_SCALING if scaling is None else scaling
    terms = sp.Add.make_args(sp.expand(expr))
    kept = []
    for term in terms:
        power = sum(sp.degree(term, s) * p if term.has(s) else 0 for s, p in scaling.items())
        if power <= keep:
            kept.append(term)
    return sp.Add(*kept)


@functools.cache
def truncated_balance(center=sp.pi):
    """Eq. 16 (M1) and Eq. 19 (N1) at a0 = 0, truncated under the paper's scaling."""
    _, (_M0, M1, N1) = harmonic_balance(1, 2, center)
    return truncate(M1.subs(a0, 0)), truncate(N1.subs(a0, 0))


def eq17_radicand():
    """S = 450 beta^2 + 64 (omega^2 - 45 gamma): Eq. 17 has real roots a1 only where S >= 0."""
    M1, _ = truncated_balance()
    qa, qb, qc = sp.Poly(M1.subs(b1, bifurcation_b1()), a1).all_coeffs()
    disc = sp.expand(qb**2 - 4 * qa * qc)
    return sp.expand(disc * 64 / omega**2)


def asymptotic_a1_roots():
    """Eq. 17: the roots a1 of Eq. 16 with b1 = -2 gamma / beta (Eq. 13); (small, large)."""
    M1, _ = truncated_balance()
    qa, qb, qc = sp.Poly(M1.subs(b1, bifurcation_b1()), a1).all_coeffs()
    disc = sp.factor(sp.expand(qb**2 - 4 * qa * qc))
    return ((-qb - sp.sqrt(disc)) / (2 * qa), (-qb + sp.sqrt(disc)) / (2 * qa))


def a1_squared():
    """Eq. 18: Eq. 16 solved for a1^2."""
    M1, _ = truncated_balance()
    A2 = sp.Symbol("A2")
    (sol,) = sp.solve(M1.subs(a1**2, A2), A2)
    return sp.factor(sol)


def asymptotic_bifurcation_condition(root=0):
    """Eq. 20: Eq. 19 with a1^2 from Eq. 18, a1 from Eq. 17 (``root`` 0: small) and b1 from Eq. 13.

    The printed form is the same expression multiplied by -1.
    """
    _, N1 = truncated_balance()
    A2 = sp.Symbol("A2")
    e = sp.expand(N1.subs(a1**2, A2)).subs(A2, a1_squared())
    e = e.subs(b1, bifurcation_b1()).subs(a1, asymptotic_a1_roots()[root])
    return sp.expand(e)


def small_root(qa, qb, qc):
    """The root of qa x^2 + qb x + qc = 0 that vanishes with qc, in the cancellation-free form.

    (-qb - sign(qb) sqrt(D)) / (2 qa) is the large root; the small one is
    2 qc / (-qb - sign(qb) sqrt(D)) (the product of the roots is qc / qa).  Written
    this way no difference of nearly equal terms is formed when qc is small, which is
    what keeps the generated speed accurate at small beta.  qb must have a definite
    sign on the domain (sympy decides it from the symbols' assumptions).
    """
    sign = 1 if qb.is_positive else -1 if qb.is_negative else None
    if sign is None:
        raise ValueError(f"the sign of {qb} is not definite")
    disc = sp.factor(sp.expand(qb**2 - 4 * qa * qc))
    return 2 * qc / (-qb - sign * sp.sqrt(disc))


@functools.cache
def symmetric_quadratic(center=sp.pi):
    """Eq. 16 and Eq. 19 at a0 = 0 reduced to one quadratic in a1 and b1 linear in a1.

    Eliminating a1^2 between them gives b1 = b1(a1) (linear); Eq. 16 with it is the
    quadratic qa a1^2 + qb a1 + qc = 0.  Returns (b1(a1), (qa, qb, qc)).
    """
    M1, N1 = truncated_balance(center)
    A2 = sp.Symbol("A2")
    (a1sq,) = sp.solve(M1.subs(a1**2, A2), A2)
    (b1_of_a1,) = sp.solve(N1.subs(a1**2, A2).subs(A2, a1sq), b1)
    quad = sp.Poly(sp.numer(sp.together(M1.subs(b1, b1_of_a1))), a1)
    return sp.factor(b1_of_a1), tuple(sp.factor(q) for q in quad.all_coeffs())


@functools.cache
def asymptotic_symmetric_solution(center=sp.pi):
    """Eq. 21: (a1, b1) of the symmetric solution solving the truncated Eq. 16 and Eq. 19.

    The root of the quadratic that vanishes with the forcing beta is taken (the other
    one is O(omega / beta), far outside the expansion), written by ``small_root``:
    a1 = 2 qc / (-qb + sqrt(D)), the rationalised form of the printed Eq. 21.
    """
    b1_of_a1, (qa, qb, qc) = symmetric_quadratic(center)
    a1_sol = sp.factor(sp.cancel(small_root(qa, qb, qc)))
    return a1_sol, sp.factor(b1_of_a1.subs(a1, a1_sol))


def phi_equation_expanded(center=sp.pi, order=2):
    """Eq. 23: the second row of Eq. 5 with sin, cos of theta expanded about ``center``.

    Returned as phidot - rhs, to be zero; theta enters through theta - center.
    """
    th = vartheta
    s, c = taylor_trig(center, order, th)
    phidot = small_phi_system()[1].subs({sp.sin(theta): s, sp.cos(theta): c})
    return phi_dot - sp.expand(phidot)


@functools.cache
def phi_harmonic_coefficients(center=sp.pi):
    """Eq. 24: phi = c1 cos + d1 sin (Eq. 22) balanced in Eq. 23 with vartheta = a1 cos + b1 sin."""
    th = vartheta
    theta_t = a1 * sp.cos(omega * t) + b1 * sp.sin(omega * t)
    phi_t = c1 * sp.cos(omega * t) + d1 * sp.sin(omega * t)
    e = phi_equation_expanded(center).subs({phi_dot: sp.diff(phi_t, t), th: theta_t, phi: phi_t})
    _, (cos1,), (sin1,) = fourier_coefficients(e, 1)
    sol = sp.solve([cos1, sin1], [c1, d1], dict=True)[0]
    return sp.factor(sol[c1]), sp.factor(sol[d1])


@functools.cache
def xdot_series(center=sp.pi, order=2, xdot=None):
    """Coefficients (x_0, ..., x_order) of Eq. 25 in a bookkeeping parameter eps.

    theta = center + eps vartheta, phi = eps phi and beta -> eps beta: the amplitudes of
    the motion and of the forcing are small together; gamma is a parameter.
    """
    xdot = dimensionless_rhs()[2] if xdot is None else xdot
    e = xdot.subs(
        {theta: center + _eps * vartheta, phi: _eps * phi, beta: _eps * beta}, simultaneous=True
    )
    series = sp.expand(sp.series(e, _eps, 0, order + 1).removeO())
    return tuple(sp.expand(sp.simplify(series.coeff(_eps, n))) for n in range(order + 1))


def xdot_linearised(center=sp.pi, xdot=None):
    """Eq. 26: the leading term of Eq. 25 in the bookkeeping parameter of ``xdot_series``.

    xdot = eps^2 xdot_2 + O(eps^3): there is no eps^0 or eps^1 term, and xdot_2, quadratic
    in (vartheta, phi, beta sin omega t), is Eq. 26.  It does not depend on how Eq. 25 is
    written: ``xdot`` may be any equivalent form of it (the printed one, for instance);
    the default is the derived Eq. 25.
    """
    x0, x1, x2 = xdot_series(center, 2, xdot)
    if x0 != 0 or x1 != 0:
        raise RuntimeError("Eq. 25 has terms below second order")
    return x2


def _on_first_harmonics(expr):
    return expr.subs(
        {
            vartheta: a1 * sp.cos(omega * t) + b1 * sp.sin(omega * t),
            phi: c1 * sp.cos(omega * t) + d1 * sp.sin(omega * t),
        }
    )


def mean_of_series_term(n, center=sp.pi):
    """The time mean of the eps^n term of Eq. 25 on the first-harmonic solution: what the
    terms beyond Eq. 26 add to the mean speed (zero for n = 3)."""
    term = xdot_series(center, n)[n]
    mean, _, _ = fourier_coefficients(sp.expand(_on_first_harmonics(term)), 1)
    return sp.expand(mean)


@functools.cache
def mean_speed(center=sp.pi):
    """The time mean of Eq. 26 with vartheta = a1 cos + b1 sin, phi = c1 cos + d1 sin, in full.

    It has the terms of the printed Eq. 27 and four gamma terms more; ``eq27_speed``
    is its consistent truncation.
    """
    e = _on_first_harmonics(xdot_linearised(center))
    mean, _, _ = fourier_coefficients(e, 1)
    return sp.expand(mean)


#: orders in eps of the asymptotic symmetric solution (Eq. 21, 24) under the scaling of
#: Section 3.2.2: a1 ~ beta / omega, b1 ~ beta / omega^2, and c1, d1 alike
SOLUTION_SCALING = {
    beta: 1,
    gamma: 2,
    omega: sp.Rational(-1, 2),
    a1: sp.Rational(3, 2),
    b1: 2,
    c1: sp.Rational(3, 2),
    d1: 2,
}
#: Eq. 27 keeps the mean speed to this order
EQ27_ORDER = 4


def term_orders(expr, scaling=None):
    """{term: order in eps} of each term of ``expr`` under ``scaling`` (default
    SOLUTION_SCALING)."""
    scaling = SOLUTION_SCALING if scaling is None else scaling
    return {
        term: sum(sp.degree(term, s) * p for s, p in scaling.items() if term.has(s))
        for term in sp.Add.make_args(sp.expand(expr))
    }


@functools.cache
def eq27_speed(center=sp.pi):
    """Eq. 27: the mean of Eq. 26 to O(eps^4) on the solution; the gamma terms are O(eps^5)."""
    return truncate(mean_speed(center), SOLUTION_SCALING, keep=EQ27_ORDER)


def asymptotic_speed(center=sp.pi, printed=True):
    """V(beta, gamma, omega): Eq. 27 (``printed``) or the full mean of Eq. 26, with Eq. 21
    and Eq. 24 substituted."""
    a1s, b1s = asymptotic_symmetric_solution(center)
    c1s, d1s = phi_harmonic_coefficients(center)
    sub = {a1: a1s, b1: b1s}
    V = eq27_speed(center) if printed else mean_speed(center)
    return V.subs({c1: c1s.subs(sub), d1: d1s.subs(sub)}).subs(sub)

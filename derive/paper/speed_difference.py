"""The headline effect to first order in gamma (beyond the paper; docs/derivation.md, Section 15).

The backward orbit is faster than the forward one only because gamma != 0: theta -> theta
+ pi is the same as (beta, gamma) -> (-beta, -gamma) in Eq. 4 and turns xdot (Eq. 25)
into -xdot, and V is even in beta, so

    V_b(beta, gamma, omega) = -V_f(beta, -gamma, omega)                        (S)

and (|V_b| - |V_f|) / 2 = -(odd part of V_f in gamma) = -gamma dV_f/dgamma|_0 + O(gamma^3).
The effect is first order in gamma; Eq. 27, which keeps only some of its gamma terms
(Eq. 24's) and drops the rest as O(eps^5), gets its size wrong.

This module expands the symmetric orbit regularly about the gamma = 0 orbit:

    z = z0 + gamma z1 + O(gamma^2),  z = (theta - centre, phi),

z1 the periodic solution of the linearised problem about z0, forced by d(Eq. 4)/dgamma.
z0 and z1 are not closed-form at finite beta, so both are expanded in beta (the amplitude):
the symmetric orbit (z(t + T/2) = -z(t), odd harmonics only) is odd in beta,

    z = sum_{n odd} beta^n (z_n0(t) + gamma z_n1(t)),

and each order is a linear constant-coefficient problem, solved exactly harmonic by
harmonic.  The linear part of Eq. 4 about (centre, 0) at gamma = 0 is
thetadot = -6 phi, phidot = -12 phi (Eq. 5): invertible on every harmonic k != 0, and the
symmetric orbit has no k = 0 part, so the theta shift (neutral at gamma = 0) never enters.
The mean of Eq. 25 then gives

    V_f = sum_{m = 1}^{ORDER} beta^(2m) (V0_2m(omega) + gamma V1_2m(omega)) + O(gamma^2, beta^(2
    ORDER + 2)),

and with (S) the prediction of the headline effect, with V_0 = V_f at gamma = 0:

    D = (|V_b| - |V_f|) / (2 V_0) = -gamma V1(beta, omega) / V0(beta, omega) + O(gamma^3, gamma
    beta^(2 ORDER)).

Time is carried by z = exp(i omega t): a periodic function is a dict {k: coefficient of
z^k}, d/dt multiplies the k-th coefficient by i k omega, and the mean is the k = 0 one.
"""

import functools

import sympy as sp

from ..core.nondim import dimensionless_rhs
from ..core.symbols import beta, gamma, omega, phi, t, theta

#: V is kept to beta^(2 ORDER): the orbit to beta^(2 ORDER - 1), Eq. 4 and 25 to that degree
ORDER = 2
_e = sp.Symbol("_e")  # bookkeeping: theta - centre, phi, beta are O(_e)
_s = sp.Symbol("_s")  # sin(omega t)
_v, _p = sp.symbols("_v _p")  # theta - centre, phi


def first_order(expr):
    """expr to first order in gamma (every coefficient here is a polynomial in gamma)."""
    e = sp.expand(expr)
    return e.coeff(gamma, 0) + gamma * e.coeff(gamma, 1)


def _truncated_series(expr, degree):
    """The Taylor polynomial in _e of ``expr`` to _e^degree, where sin and cos have arguments
    O(_e) or constant centres: each is replaced by its Taylor polynomial and the quotient of
    the two polynomials is divided out as power series (faster than sympy's series)."""

    def trig(arg):
        a0 = arg.subs(_e, 0)
        return (
            sp.series(sp.sin(a0 + _e * sp.Symbol("_x")), _e, 0, degree + 1).removeO(),
            sp.series(sp.cos(a0 + _e * sp.Symbol("_x")), _e, 0, degree + 1).removeO(),
            sp.expand((arg - a0) / _e),
        )

    rep = {}
    for f in expr.atoms(sp.sin, sp.cos):
        s, c, x = trig(f.args[0])
        rep[f] = (s if isinstance(f, sp.sin) else c).subs(sp.Symbol("_x"), x)
    num, den = sp.fraction(sp.together(expr.xreplace(rep)))
    num = sp.Poly(sp.expand(num), _e).all_coeffs()[::-1]
    den = sp.Poly(sp.expand(den), _e).all_coeffs()[::-1]
    coeff = lambda c, j: c[j] if j < len(c) else 0  # noqa: E731
    if den[0] == 0:
        raise RuntimeError("the denominator vanishes at the centre")
    out = []
    for j in range(degree + 1):  # num = den * out, term by term
        out.append(
            sp.expand((coeff(num, j) - sum(coeff(den, j - i) * out[i] for i in range(j))) / den[0])
        )
    return out


@functools.cache
def taylor_terms(center, degree):
    """[(thetadot_m, phidot_m, xdot_m) for m = 0..degree]: Eq. 4 and Eq. 25 with theta =
    centre + _v, phi = _p, beta sin(omega t) = beta _s (the forcing), expanded in (_v, _p, beta);
    the m-th
    entry is homogeneous of degree m in (_v, _p, beta), to first order in gamma."""
    series = []
    for f in dimensionless_rhs()[:3]:
        e = f.subs(sp.sin(omega * t), _s).subs(
            {theta: center + _e * _v, phi: _e * _p, beta: _e * beta}, simultaneous=True
        )
        series.append([first_order(c) for c in _truncated_series(e, degree)])
    out = [tuple(series[i][m] for i in range(3)) for m in range(degree + 1)]
    if any(x != 0 for x in out[0]):
        raise RuntimeError("(centre, 0) is not an equilibrium of Eq. 4 at beta = 0")
    return out


# --- the arithmetic: coefficients a + gamma b (gamma^2 dropped) with a, b rational
# functions of s = i omega; a periodic function is {k: coefficient of exp(i k omega t)}, a
# power series in beta {n: periodic function}.  The forcing is taken as beta cos(omega t)
# (time shifted by a quarter period: the orbit is shifted alike and V is unchanged); then
# every coefficient is real in s, the one of -k is that of k with s -> -s, and exact
# rational arithmetic in Q(s) needs no simplification.

_SW = sp.Symbol("_s")
K = sp.QQ.frac_field(_SW)
_ZERO = (K.zero, K.zero)


def _dual(expr):
    """expr (polynomial of first degree in gamma, no other symbol than omega) as (a, b)."""
    e = sp.expand(expr)
    return K.from_sympy(e.coeff(gamma, 0)), K.from_sympy(e.coeff(gamma, 1))


def _real(c):
    """The element c(s) of K at s = i omega, as a real sympy expression in omega."""
    e = sp.factor(sp.cancel(sp.expand(K.to_sympy(c).subs(_SW, sp.I * omega))))
    if e.has(sp.I):
        raise RuntimeError(f"{e} is not real")
    return e


def _dmul(x, y):
    return x[0] * y[0], x[0] * y[1] + x[1] * y[0]


def _dadd(x, y):
    return x[0] + y[0], x[1] + y[1]


def _mul(a, b, top):
    """Product of two beta-series of periodic functions, to beta^top."""
    out = {}
    for n1, f1 in a.items():
        for n2, f2 in b.items():
            if n1 + n2 > top:
                continue
            row = out.setdefault(n1 + n2, {})
            for k1, c1 in f1.items():
                for k2, c2 in f2.items():
                    row[k1 + k2] = _dadd(row.get(k1 + k2, _ZERO), _dmul(c1, c2))
    return out


def _evaluate(poly, series, top, powers):
    """The polynomial ``poly`` in (_v, _p, _s) on the beta-series ``series`` (of theta -
    centre, phi, beta sin(omega t); ``poly`` homogeneous, beta already counted), to beta^top;
    ``powers`` caches the powers of the series."""

    def power(var, j):
        if (var, j) not in powers:
            powers[(var, j)] = (
                {0: {0: (K.one, K.zero)}} if j == 0 else _mul(power(var, j - 1), series[var], top)
            )
        return powers[(var, j)]

    total = {}
    for (i, j, m), coeff in sp.Poly(sp.expand(poly), _v, _p, _s).terms():
        c = _dual(coeff.subs(beta, 1))
        for n, row in _mul(_mul(power(_v, i), power(_p, j), top), power(_s, m), top).items():
            dst = total.setdefault(n, {})
            for k, x in row.items():
                dst[k] = _dadd(dst.get(k, _ZERO), _dmul(c, x))
    return total


#: the forcing beta cos(omega t) as a beta-series: beta (exp(i omega t) + exp(-i omega t)) / 2
_BS = {1: {1: (K.one / 2, K.zero), -1: (K.one / 2, K.zero)}}


def _linear(center):
    """(L0, L1, forcing): the degree-1 part of Eq. 4 about (centre, 0) is
    (L0 + gamma L1) (theta - centre, phi) + beta sin(omega t) forcing; L0 is gamma-free."""
    th1, ph1, _ = taylor_terms(center, 1)[1]
    L = [[sp.diff(f, x) for x in (_v, _p)] for f in (th1, ph1)]
    L0 = [[K.from_sympy(e.subs(gamma, 0)) for e in row] for row in L]
    L1 = [[K.from_sympy(sp.diff(e, gamma)) for e in row] for row in L]
    force = [_dual(sp.diff(f, _s).subs(beta, 1)) for f in (th1, ph1)]
    return L0, L1, force


def _solve(A, r):
    """A^-1 r for the 2 x 2 matrix A over K."""
    det = A[0][0] * A[1][1] - A[0][1] * A[1][0]
    return [(A[1][1] * r[0] - A[0][1] * r[1]) / det, (A[0][0] * r[1] - A[1][0] * r[0]) / det]


@functools.cache
def orbit_series(center, order=ORDER):
    """{n: (v_n, p_n)} for odd n < 2 order: theta - centre = sum beta^n v_n(t), phi = sum
    beta^n p_n(t), each {k: (z_n0, z_n1)} (the coefficient z_n0 + gamma z_n1 of
    exp(i k omega t)).

    At each order n, i k omega z_n,k = (L0 + gamma L1) z_n,k + R_n,k, with R_n the degree
    >= 2 terms of Eq. 4 on the lower orders (R_1: the forcing).  It is solved as
    z_n0 = (i k omega - L0)^-1 R_n0 (the gamma = 0 orbit), then z_n1 = (i k omega - L0)^-1
    (R_n1 + L1 z_n0) (the linearised periodic problem forced by gamma).
    """
    top = 2 * order - 1
    L0, L1, force = _linear(center)
    terms = taylor_terms(center, top)
    iw = K.from_sympy(_SW)
    sol = {}
    for n in range(1, top + 1, 2):
        known = {_v: {m: sol[m][0] for m in sol}, _p: {m: sol[m][1] for m in sol}, _s: _BS}
        powers = {}
        rhs = [{}, {}]
        if n == 1:
            rhs = [{k: _dmul(force[i], c) for k, c in _BS[1].items()} for i in range(2)]
        for m in range(2, n + 1):
            for i in range(2):
                for k, c in _evaluate(terms[m][i], known, n, powers).get(n, {}).items():
                    rhs[i][k] = _dadd(rhs[i].get(k, _ZERO), c)
        v, p = {}, {}
        for k in sorted(set(rhs[0]) | set(rhs[1])):
            r = [rhs[i].get(k, _ZERO) for i in range(2)]
            if k % 2 == 0:
                if any(x != K.zero for c in r for x in c):
                    raise RuntimeError(f"an even harmonic {k} at order {n}: not symmetric")
                continue
            A = [[(iw * k if i == j else K.zero) - L0[i][j] for j in range(2)] for i in range(2)]
            z0 = _solve(A, [r[0][0], r[1][0]])
            L1z0 = [L1[i][0] * z0[0] + L1[i][1] * z0[1] for i in range(2)]
            z1 = _solve(A, [r[0][1] + L1z0[0], r[1][1] + L1z0[1]])
            v[k], p[k] = (z0[0], z1[0]), (z0[1], z1[1])
        sol[n] = (v, p)
    return sol


@functools.cache
def speed_coefficients(center=sp.S.Zero, order=ORDER):
    """((V0_2, V1_2), (V0_4, V1_4), ...): V = sum beta^(2m) (V0_2m + gamma V1_2m) of the
    orbit about ``centre`` (0: forward, pi: backward), the mean of Eq. 25 on ``orbit_series``."""
    sol = orbit_series(center, order)
    terms = taylor_terms(center, 2 * order)
    known = {_v: {m: sol[m][0] for m in sol}, _p: {m: sol[m][1] for m in sol}, _s: _BS}
    powers = {}
    top = 2 * order
    xdot = [_evaluate(terms[m][2], known, top, powers) for m in range(2, top + 1)]
    out = []
    for n in range(2, top + 1, 2):
        mean = _ZERO
        for row in xdot:
            mean = _dadd(mean, row.get(n, {}).get(0, _ZERO))
        out.append(tuple(_real(c) for c in mean))
    return tuple(out)


@functools.cache
def first_order_speed(order=ORDER):
    """(V0, V1): V_f = V0(beta, omega) + gamma V1(beta, omega) + O(gamma^2), each to
    beta^(2 order).  Checked: the backward orbit's own expansion is -V0 + gamma V1 (the
    symmetry (S)); the beta^2 terms are the small-beta law -beta^2 V2(-gamma, omega)
    (linear_response.py) to first order in gamma."""
    fwd = speed_coefficients(sp.S.Zero, order)
    bwd = speed_coefficients(sp.pi, order)
    for (f0, f1), (b0, b1) in zip(fwd, bwd):
        if sp.simplify(f0 + b0) != 0 or sp.simplify(f1 - b1) != 0:
            raise RuntimeError("the backward expansion is not V_b(gamma) = -V_f(-gamma)")
    from .small_amplitude import small_amplitude_speed

    exact2 = sp.series(small_amplitude_speed() / beta**2, gamma, 0, 2).removeO()
    if any(sp.simplify(exact2.coeff(gamma, j) - fwd[0][j]) != 0 for j in (0, 1)):
        raise RuntimeError("the beta^2 terms differ from the small-beta law V2")
    V0 = sum(beta ** (2 * m + 2) * c[0] for m, c in enumerate(fwd))
    V1 = sum(beta ** (2 * m + 2) * c[1] for m, c in enumerate(fwd))
    return V0, V1


def speed_difference(order=ORDER):
    """D = (|V_b| - |V_f|) / (2 V_0) = -gamma V1 / V0 to first order in gamma."""
    V0, V1 = first_order_speed(order)
    return -gamma * V1 / V0

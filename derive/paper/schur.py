"""A12 by hand: the velocities from A (v_b, phidot) = b through the Schur complement of
the block of (v_t, v_n) (docs/derivation.md, Section 5).

b = (0, 0, L, -k phi) (A11) has no force entries, so the first two rows of A9 give
(v_t, v_n) in terms of w = (thetadot, phidot); inserted in the last two rows they leave a
2 x 2 resistance K of w alone, whose determinant is a constant.  Written with
A = c_t l D Ah D, D = diag(1, 1, l, l), in S = sin(phi), C = cos(phi) reduced modulo
S^2 + C^2 = 1 (derive/core/mechanics.py's polynomial form).
"""

import functools

import sympy as sp

from ..core import mechanics as M
from ..core.symbols import c_t, l, phi

S, C = M._S, M._C


def _reduce(e):
    """A rational function of S, C with numerator and denominator reduced modulo S^2 + C^2 = 1."""
    n, d = sp.fraction(sp.cancel(sp.together(e)))
    return sp.factor(M._to_polynomial(n)) / sp.factor(M._to_polynomial(d))


@functools.cache
def blocks():
    """(Ah_vv, Ah_vw, Ah_ww): the 2 x 2 blocks of Ah in S, C."""
    A, _ = M.assembled_system()
    D = sp.diag(1, 1, l, l)
    Ah = (D.inv() * A * D.inv() / (c_t * l)).applyfunc(M._to_polynomial)
    return Ah[:2, :2], Ah[:2, 2:], Ah[2:, 2:]


@functools.cache
def elimination():
    """Y = Ah_vv^-1 Ah_vw: rows 1-2 of A9 give (v_t, v_n) = -l Y (thetadot, phidot)."""
    Avv, Avw, _ = blocks()
    return (Avv.adjugate() * Avw / _reduce(Avv.det())).applyfunc(_reduce)


@functools.cache
def reduced_resistance():
    """K = Ah_ww - Ah_vw^T Ah_vv^-1 Ah_vw: c_t l^3 K (thetadot, phidot) = (L, -k phi)."""
    _, Avw, Aww = blocks()
    return (Aww - Avw.T * elimination()).applyfunc(_reduce)


@functools.cache
def velocities():
    """(v_t, v_n, thetadot, phidot) by the elimination, in sin(phi), cos(phi)."""
    _, bvec = M.assembled_system()
    K = reduced_resistance()
    w = (K.adjugate() / _reduce(K.det())).applyfunc(_reduce) * sp.Matrix(bvec[2:]) / (c_t * l**3)
    v = -l * elimination() * w
    back = {S: sp.sin(phi), C: sp.cos(phi)}
    return tuple(sp.factor(e).subs(back) for e in (v[0], v[1], w[0], w[1]))


def determinants():
    """(det Ah_vv, det K) in S, C: 9 - C^2 and the constant 1/9."""
    Avv, _, _ = blocks()
    return _reduce(Avv.det()), _reduce(reduced_resistance().det())

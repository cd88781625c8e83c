"""docs/models.md's hand check that the N-link chain is the paper's swimmer at N = 2, and its
statement of where the half-period symmetry needs the magnetisation angles, redone in sympy."""

from pathlib import Path

import sympy as sp

DOC = (Path(__file__).resolve().parents[1] / "docs" / "models.md").read_text(encoding="utf-8")


def test_tail_velocity_rows_are_a4_rotated():
    p, vt, vn, thd, phd = sp.symbols("phi v_t v_n thetadot phidot", real=True)
    s, c = sp.sin(p), sp.cos(p)
    a2, half = -p, sp.Rational(1, 2)
    along = vt * sp.cos(a2) + vn * sp.sin(a2) - half * thd * sp.sin(a2) - half * (thd - phd) * 0
    across = -vt * sp.sin(a2) + vn * sp.cos(a2) - half * thd * sp.cos(a2) - half * (thd - phd)
    v2 = sp.Matrix([vt - half * s * (thd - phd), vn - half * (1 + c) * thd + half * c * phd])
    t2, n2 = sp.Matrix([c, -s]), sp.Matrix([s, c])
    assert sp.simplify(along - (v2.T * t2)[0]) == 0
    assert sp.simplify(across - (v2.T * n2)[0]) == 0
    assert sp.simplify(along - (c * vt - s * vn + half * s * thd)) == 0
    assert sp.simplify(across - (s * vt + c * vn - half * (1 + c) * thd + half * phd)) == 0
    assert "N = 2 is the paper's swimmer" in DOC


def test_symmetry_needs_alpha_congruent_to_minus_the_centre():
    th, al, tc, bx, by = sp.symbols("theta alpha theta_c B_x B_y", real=True)

    def torque(t, a, Bx, By):
        return sp.cos(t + a) * By - sp.sin(t + a) * Bx

    flip = sp.expand_trig(torque(2 * tc - th, al, bx, -by) + torque(th, al, bx, by))
    for a in (-tc, sp.pi - tc):
        assert sp.simplify(flip.subs(al, a)) == 0
    for a, c in ((0.3, 0.0), (0.3, sp.pi), (0.0, 0.4)):  # an angle off its centre's class
        assert sp.simplify(flip.subs({al: a, tc: c})) != 0
    assert "\\alpha_i \\equiv -\\theta_c \\pmod\\pi" in DOC

"""The cheaper generated right-hand sides: integer powers printed as products,
the monodromy's right-hand side alone (rhs_monodromy), computed by rhs_variational with
the same code (so that every integration level takes the same steps)."""

from pathlib import Path

import numpy as np
import sympy as sp

from derive.core.codegen import NumbaPrinter
from generated.variational import rhs_monodromy, rhs_variational

ROOT = Path(__file__).resolve().parents[1]


def test_small_integer_powers_are_products():
    x, y = sp.symbols("x y")
    p = NumbaPrinter()
    assert p.doprint(x**3) == "(x*x*x)"
    assert p.doprint(x**-1) == "1.0/x"
    assert p.doprint(x**-2) == "(1.0/(x*x))"
    assert p.doprint((x + y) ** -2) == "(1.0/((x + y)*(x + y)))"
    for name in ("model", "variational"):  # no libm pow in the right-hand sides
        assert "**" not in (ROOT / "generated" / f"{name}.py").read_text()


def test_monodromy_outputs_are_those_of_the_variational_system():
    rng = np.random.default_rng(3)
    for _ in range(2000):
        t, theta, phi = rng.uniform(0, 10), rng.uniform(-7, 7), rng.uniform(-2, 2)
        p = (rng.uniform(0, 20), rng.uniform(0, 2), rng.uniform(0.05, 20))
        m = rhs_monodromy(t, theta, phi, *p)
        r = rhs_variational(t, theta, phi, *p)
        assert m == (r[0], r[1], r[4], r[5], r[6], r[7])  # to the last bit

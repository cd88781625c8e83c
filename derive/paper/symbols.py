"""The symbols of the paper's analysis (Eq. 8-27), beside the model's (derive/core/symbols.py)."""

import sympy as sp

# theta-only equation (Eq. 8) and its expansion (Eq. 9): deviation from the centre
theta_ddot = sp.Symbol("thetaddot", real=True)
vartheta = sp.Symbol("vartheta", real=True)  # \tilde\theta = theta - centre
vartheta_dot, vartheta_ddot = sp.symbols("varthetadot varthetaddot", real=True)


def harmonic_unknowns(n_harmonics):
    """a0, a1, b1, ..., a_n, b_n of the truncated Fourier series (Eq. 10)."""
    names = ["a0"]
    for j in range(1, n_harmonics + 1):
        names += [f"a{j}", f"b{j}"]
    return tuple(sp.Symbol(n, real=True) for n in names)


# harmonic-balance coefficients of phi (Eq. 22)
c1, d1 = sp.symbols("c1 d1", real=True)

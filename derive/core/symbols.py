"""The symbols of the model, shared by every derivation step.

Dimensional (Section 2, Appendix A): link length ``l``, tangential drag ``c_t``
(``c_n = 2 c_t``, Eq. 2), spring stiffness ``k``, magnetisation ``h``, field
``B = c x + b sin(Omega t) y`` (Eq. 1).  Dimensionless (Section 2):
``beta = b h / k``, ``gamma = c h / k``, ``omega = Omega t_k``, ``t_k = c_t l^3 / k``.
"""

import sympy as sp

# time and state
t = sp.Symbol("t", real=True)
theta, phi = sp.symbols("theta phi", real=True)
x, y = sp.symbols("x y", real=True)

# dimensional parameters (Eq. 1, 2, A3-A6)
l, c_t, k, h, b, c, Omega = sp.symbols("l c_t k h b c Omega", positive=True)  # noqa: E741 (l: the paper's link length)

# dimensionless parameters (Section 2)
beta, gamma = sp.symbols("beta gamma", real=True)
omega = sp.Symbol("omega", positive=True)
PARAMS = (beta, gamma, omega)

# body velocities in the head frame (A1)
v_t, v_n = sp.symbols("v_t v_n", real=True)
theta_dot, phi_dot = sp.symbols("thetadot phidot", real=True)

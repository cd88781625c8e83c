"""The N-link chain (derive/core/chain.py) against an independent formulation written here:
the resistance matrix of the generalised coordinates (x, y, theta, phi_j) assembled with
numpy from the world-frame geometry of the links, no sympy; against the paper's two-link
system (derive/core/mechanics.py, A9) and Eq. 4 / Eq. 25 (derive/core/nondim.py) for the
paper's model; and the rigid limit (a stiff second joint makes one link of the two)."""

import functools

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from derive.core import chain, mechanics, nondim
from derive.core import symbols as sym
from swimcore.model.spec import ModelSpec

RNG = np.random.default_rng(19)

VARIANTS = {
    "paper": ModelSpec(),
    "three_links": ModelSpec(lengths=[1, 1, 1]),
    "magnetised_tail": ModelSpec(magnetization=[1.0, 0.7]),
    "tail_only_magnetised": ModelSpec(magnetization=[0.0, 1.0]),
    "long_tail": ModelSpec(lengths=[1, 2]),
    "drag_ratio_1.5": ModelSpec(drag_ratio=1.5),
    "tilted": ModelSpec(magnetization_angle=[0.4, 0.0]),
    "elliptic": ModelSpec(ellipticity=0.5),
    "four_links_mixed": ModelSpec(
        lengths=[1, 0.7, 1.3, 0.5],
        stiffness=[1, 2, 0.5],
        magnetization=[1, 0, -0.5, 0.3],
        magnetization_angle=[0.2, 0, 0.1, -0.3],
        drag_ratio=1.7,
        ellipticity=0.3,
    ),
}


def reference_rhs(spec, t, z, beta, gamma, omega):
    """(thetadot, phidot_1..phidot_{N-1}, xdot, ydot) by numpy, in the coordinates
    q = (x, y, theta, phi_1, ...): link i at world angle theta_i = theta - sum_{j<i} phi_j,
    its centre X_i(q) found by walking the chain from the head's centre; its velocity
    G_i qdot with G_i = dX_i/dq; drag of Eq. 2 in the world frame; balance G^T f + H^T m
    + Q_magnetic + Q_springs = 0 solved for qdot."""
    n = spec.n_links
    lengths = np.array(spec.lengths)
    c_n = spec.drag_ratio
    theta, phis = z[0], np.asarray(z[1:], dtype=float)
    angles = theta - np.concatenate([[0.0], np.cumsum(phis)])
    dangle = np.zeros((n, n + 2))  # d theta_i / d q
    dangle[:, 2] = 1.0
    for i in range(n):
        dangle[i, 3 : 3 + i] = -1.0
    tangents = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    normals = np.stack([-np.sin(angles), np.cos(angles)], axis=1)
    field = np.array(
        [gamma + spec.ellipticity * beta * np.cos(omega * t), beta * np.sin(omega * t), 0.0]
    )
    resistance = np.zeros((n + 2, n + 2))
    force = np.zeros(n + 2)
    for i in range(n):
        # X_i = (x, y) - l_1/2 t_1 - l_2 t_2 - ... - l_{i-1} t_{i-1} - l_i/2 t_i, dt_j = n_j
        # dtheta_j
        arms = [] if i == 0 else [lengths[0] / 2, *lengths[1:i], lengths[i] / 2]
        G = np.zeros((2, n + 2))
        G[0, 0] = G[1, 1] = 1.0
        for j, arm in enumerate(arms):
            G -= arm * np.outer(normals[j], dangle[j])
        drag = lengths[i] * (
            np.outer(tangents[i], tangents[i]) + c_n * np.outer(normals[i], normals[i])
        )
        resistance += G.T @ drag @ G
        resistance += c_n * lengths[i] ** 3 / 12 * np.outer(dangle[i], dangle[i])
        a = angles[i] + spec.magnetization_angle[i]
        moment = spec.magnetization[i] * np.array([np.cos(a), np.sin(a), 0.0])
        force += np.cross(moment, field)[2] * dangle[i]
    force[3:] -= np.array(spec.stiffness) * phis
    qdot = np.linalg.solve(resistance, force)
    return np.concatenate([qdot[2:], qdot[:2]])


def _joint_args(n):
    return (sym.t, sym.theta, *chain.chain_symbols(n).joints, sym.beta, sym.gamma, sym.omega)


@functools.cache
def _numeric_solve(spec):
    """The chain's (A, b) lambdified and solved with numpy; world velocities by A13."""
    A, b = chain.model_system(spec)
    args = _joint_args(spec.n_links)
    fA, fb = sp.lambdify(args, A, "numpy"), sp.lambdify(args, b, "numpy")
    v_t, v_n = sp.symbols("v_t v_n")
    fw = sp.lambdify((sym.theta, v_t, v_n), chain.world_velocities(v_t, v_n), "numpy")

    def rhs(t, z, beta, gamma, omega):
        p = (t, *z, beta, gamma, omega)
        u = np.linalg.solve(np.array(fA(*p), dtype=float), np.array(fb(*p), dtype=float).ravel())
        return np.concatenate([u[2:], fw(z[0], u[0], u[1])])

    return rhs


@functools.cache
def _closed_form(spec):
    return sp.lambdify(_joint_args(spec.n_links), chain.dimensionless_rhs(spec), "numpy")


def _random_points(n, count=20):
    for _ in range(count):
        z = np.concatenate([RNG.uniform(-np.pi, np.pi, 1), RNG.uniform(-2.5, 2.5, n - 1)])
        yield (
            RNG.uniform(0, 10),
            z,
            RNG.uniform(-10, 10),
            RNG.uniform(-2, 2),
            RNG.uniform(0.1, 20),
        )


@pytest.mark.parametrize("name", VARIANTS)
def test_numeric_solve_matches_independent_formulation(name):
    spec = VARIANTS[name]
    rhs = _numeric_solve(spec)
    for t, z, beta, gamma, omega in _random_points(spec.n_links):
        want = reference_rhs(spec, t, z, beta, gamma, omega)
        got = rhs(t, z, beta, gamma, omega)
        assert np.allclose(got, want, rtol=1e-10, atol=1e-10 * (1 + abs(beta))), (got, want)


@pytest.mark.parametrize("name", [k for k, s in VARIANTS.items() if s.n_links <= 3])
def test_closed_form_matches_independent_formulation(name):
    spec = VARIANTS[name]
    f = _closed_form(spec)
    for t, z, beta, gamma, omega in _random_points(spec.n_links):
        want = reference_rhs(spec, t, z, beta, gamma, omega)
        got = np.array(f(t, *z, beta, gamma, omega), dtype=float)
        assert np.allclose(got, want, rtol=1e-10, atol=1e-10 * (1 + abs(beta))), (got, want)


def _paper_units():
    """The dimensional symbols of mechanics.py at the dimensionless units (Section 2)."""
    return {
        sym.l: 1,
        sym.c_t: 1,
        sym.k: 1,
        sym.h: 1,
        sym.b: sym.beta,
        sym.c: sym.gamma,
        sym.Omega: sym.omega,
    }


def test_paper_system_equals_appendix_a():
    """A and b of the chain for the paper's model are those of A9 (mechanics.py), exactly."""
    A, b = chain.model_system(ModelSpec())
    A_paper, b_paper = (m.subs(_paper_units()) for m in mechanics.assembled_system())
    assert all(sp.trigsimp(e) == 0 for e in A - A_paper)
    assert all(sp.expand(e) == 0 for e in b - b_paper)


def test_paper_closed_form_equals_eq4_eq25():
    """thetadot, phidot (Eq. 4) and xdot, ydot (Eq. 25) of the chain equal nondim.py's, exactly."""
    got = chain.dimensionless_rhs(ModelSpec())
    assert all(sp.simplify(a - b) == 0 for a, b in zip(got, nondim.dimensionless_rhs()))


def test_symbolic_parameters_substitute_to_the_model():
    """The chain in symbolic model parameters (for the sensitivities) evaluated at a model's
    values is the model's system."""
    spec = VARIANTS["four_links_mixed"]
    s = chain.chain_symbols(spec.n_links)
    A, b = chain.assembled_system(spec.n_links)
    args = _joint_args(spec.n_links) + s.parameters()
    fA = sp.lambdify(args, A, "numpy")
    values = [float(v) for v in s.values(spec).values()]
    rhs = _numeric_solve(spec)
    fb = sp.lambdify(args, b, "numpy")
    for t, z, beta, gamma, omega in _random_points(spec.n_links, 5):
        p = (t, *z, beta, gamma, omega, *values)
        u = np.linalg.solve(np.array(fA(*p), float), np.array(fb(*p), float).ravel())
        assert np.allclose(u[2:], rhs(t, z, beta, gamma, omega)[:-2], rtol=1e-12, atol=1e-12)


def test_values_refuse_a_model_of_another_size():
    with pytest.raises(ValueError, match="3 links, the chain 2"):
        chain.chain_symbols(2).values(ModelSpec(lengths=[1, 1, 1]))


def _phidot_2(phi_2, rhs, t, z, beta, gamma, omega):
    return rhs(t, [z[0], z[1], phi_2], beta, gamma, omega)[2]


def test_rigid_limit_static():
    """Three equal links with k_2 -> infinity: on the slow manifold (phidot_2 = 0, phi_2 =
    O(1/k_2)) the velocities approach those of two links with a tail of length 2, at rate
    1/k_2 (two collinear unit links drag as one of length 2: l t t + c_n l n n adds, and
    c_n (2 (1/12 + 1/4)) = c_n 2^3 / 12)."""
    rigid = _numeric_solve(ModelSpec(lengths=[1, 2]))
    points = list(_random_points(2, 5))
    errors = []
    for k_2 in (1e2, 1e3, 1e4):
        three = _numeric_solve(ModelSpec(lengths=[1, 1, 1], stiffness=[1, k_2]))
        point = []
        for t, z, beta, gamma, omega in points:
            p2 = brentq(
                _phidot_2, -50 / k_2, 50 / k_2, args=(three, t, z, beta, gamma, omega), xtol=1e-15
            )
            got = three(t, [z[0], z[1], p2], beta, gamma, omega)
            want = rigid(t, z, beta, gamma, omega)
            point.append(np.max(np.abs(got[[0, 1, 3, 4]] - want)) / (1 + np.max(np.abs(want))))
        errors.append(max(point))
    assert errors[-1] < 1e-3
    ratios = np.array(errors[:-1]) / np.array(errors[1:])
    assert np.all((ratios > 5) & (ratios < 20)), (errors, ratios)

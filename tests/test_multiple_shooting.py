"""Multiple shooting and Floquet exponents in log form, against an independent scipy
multiple shooting (solve_ivp on the hand-typed equations of swimcore/dynamics/reference.py,
finite-difference segment Jacobians, a dense Newton) at a coarse K."""

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from swimcore import Params, find_orbit, wrap_angle
from swimcore.bifurcations.branches import continue_branch
from swimcore.dynamics import shooting
from swimcore.dynamics.floquet import LogMonodromy, multipliers
from swimcore.dynamics.reference import rhs as reference_rhs


def _scipy_segment(p, z, t0, t1):
    sol = solve_ivp(
        lambda t, y: reference_rhs(t, y, p.beta, p.gamma, p.omega)[:2],
        (t0, t1),
        z,
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
    )
    assert sol.success
    return sol.y[:, -1]


def _scipy_central_jacobian(p, z, t0, t1, h=1e-6):
    J = np.empty((2, 2))
    for j in range(2):
        e = np.zeros(2)
        e[j] = h
        J[:, j] = (_scipy_segment(p, z + e, t0, t1) - _scipy_segment(p, z - e, t0, t1)) / (2 * h)
    return J


def _scipy_trace_integral(p, z, t0, t1, h=1e-6):
    def f(t, y):
        d = 0.0
        for j in range(2):
            e = np.zeros(2)
            e[j] = h
            d += (
                reference_rhs(t, y[:2] + e, p.beta, p.gamma, p.omega)[j]
                - reference_rhs(t, y[:2] - e, p.beta, p.gamma, p.omega)[j]
            ) / (2 * h)
        return [*reference_rhs(t, y[:2], p.beta, p.gamma, p.omega)[:2], d]

    sol = solve_ivp(f, (t0, t1), [z[0], z[1], 0.0], method="DOP853", rtol=1e-12, atol=1e-12)
    assert sol.success
    return sol.y[2, -1]


def _scipy_multiple_shooting(p, nodes, center, iterations, h=1e-7):
    """Newton on the symmetric multiple-shooting conditions, uniform nodes, dense solve.
    Returns (nodes, segment Jacobians)."""
    K = len(nodes)
    t = np.linspace(0.0, p.period / 2, K + 1)
    z = np.array(nodes, float)
    for _ in range(iterations):
        ends = np.array([_scipy_segment(p, z[k], t[k], t[k + 1]) for k in range(K)])
        jac = np.empty((K, 2, 2))
        for k in range(K):
            for j in range(2):
                e = np.zeros(2)
                e[j] = h
                jac[k][:, j] = (_scipy_segment(p, z[k] + e, t[k], t[k + 1]) - ends[k]) / h
        target = np.vstack([z[1:], [2 * center - z[0, 0], -z[0, 1]]])
        r = (ends - target).ravel()
        J = np.zeros((2 * K, 2 * K))
        for k in range(K):
            J[2 * k : 2 * k + 2, 2 * k : 2 * k + 2] = jac[k]
            if k < K - 1:
                J[2 * k : 2 * k + 2, 2 * k + 2 : 2 * k + 4] = -np.eye(2)
        J[-2:, :2] += np.eye(2)
        z = z + np.linalg.solve(J, -r).reshape(K, 2)
    return z, jac


HARD = [Params(1.0, 0.5, 0.1), Params(1.0, 0.5, 0.05), Params(4.0, 0.1, 0.5)]


@pytest.mark.slow
@pytest.mark.parametrize("p", HARD, ids=lambda p: f"{p.beta:g}-{p.gamma:g}-{p.omega:g}")
def test_hard_backward_orbits_against_scipy_multiple_shooting(p):
    o = find_orbit(p, "backward")  # no guess
    assert o.converged, o.message
    assert o.segments > 1  # single shooting cannot hold it
    assert o.log_spectral_radius > 25  # spectral radius > 1e10
    # scipy on 8 uniform segments, from swimcore's orbit at those times moved by 1e-4
    K = 8
    sol = o.shooting
    start = shooting.sample_nodes(p, sol.nodes, "symmetric", sol.mesh, shooting.Mesh.uniform(K))
    z, _ = _scipy_multiple_shooting(p, start + 1e-4, math.pi, iterations=3)
    assert abs(wrap_angle(z[0, 0], math.pi) - o.z0[0]) < 1e-7 and abs(z[0, 1] - o.z0[1]) < 1e-7
    # log multipliers: the product of scipy's segment Jacobians, normalised, with log det
    # M_half = int tr J dt along scipy's segments (tr J by central differences)
    t = np.linspace(0.0, p.period / 2, K + 1)
    jac = [_scipy_central_jacobian(p, z[k], t[k], t[k + 1]) for k in range(K)]
    log_det = sum(_scipy_trace_integral(p, z[k], t[k], t[k + 1]) for k in range(K))
    ref = multipliers(LogMonodromy.product(jac, log_det).squared())
    np.testing.assert_allclose(o.log_multipliers, ref.log_moduli, rtol=1e-6)


def test_log_multipliers_where_the_multipliers_overflow():
    """omega = 0.05: spectral radius ~ e^100, det M ~ e^-1214, below the smallest float.
    The logs are finite (the small one from Liouville's det M = exp(int tr J dt), checked
    against scipy above); the multipliers, one of which underflows, are null in JSON."""
    o = find_orbit(Params(1.0, 0.5, 0.05), "backward")
    assert o.converged
    d = o.to_dict()
    assert d["log_spectral_radius"] == pytest.approx(o.log_multipliers[0])
    assert d["log_multipliers"][0] > 90 and d["log_multipliers"][1] < -1100
    assert d["multipliers"] is None and math.isnan(o.multipliers[1].real)
    assert d["spectral_radius"] == pytest.approx(math.exp(d["log_spectral_radius"]))
    assert not o.stable
    json.dumps(d, allow_nan=False)  # valid JSON: no NaN or Infinity
    # accurate to 1e-8 relative: the same at a hundred times tighter tolerances
    tight = find_orbit(Params(1.0, 0.5, 0.05), "backward", rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(tight.log_multipliers, o.log_multipliers, rtol=1e-8)


def test_floquet_log_form_matches_eigenvalues_of_mild_matrices():
    rng = np.random.default_rng(3)
    for _ in range(200):
        mats = rng.normal(size=(rng.integers(1, 6), 2, 2))
        M = np.eye(2)
        for A in mats:
            M = A @ M
        if abs(np.linalg.det(M)) < 1e-8:
            continue
        # a positive determinant, as for a flow (Liouville)
        if np.linalg.det(M) < 0:
            mats[0][0] *= -1
            M = np.eye(2)
            for A in mats:
                M = A @ M
        lm = LogMonodromy.product(mats, math.log(np.linalg.det(M)))
        got = multipliers(lm)
        ref = np.linalg.eigvals(M)
        ref = ref[np.argsort(-np.abs(ref))]
        np.testing.assert_allclose(got.log_moduli, np.log(np.abs(ref)), atol=1e-9)
        np.testing.assert_allclose(
            np.sort_complex(got.values), np.sort_complex(ref), rtol=1e-8, atol=1e-12
        )
        for sigma in (1.0, -1.0):
            expect = np.linalg.det(M - sigma * np.eye(2)) / (1 + np.linalg.norm(M))
            assert lm.scaled_det_shift(sigma) == pytest.approx(expect, rel=1e-8, abs=1e-12)


def test_block_solver_matches_dense_solve():
    rng = np.random.default_rng(7)
    for K in (1, 2, 3, 8, 40):
        for c in (1.0, -1.0):
            M = rng.normal(size=(K, 2, 2)) * np.exp(rng.uniform(-3, 3, size=(K, 1, 1)))
            b = rng.normal(size=2 * K)
            seg = shooting.Segments(None, M, None, 0, 0, 0, 0, 0)
            J = shooting.dense_jacobian(seg, "symmetric" if c > 0 else "periodic")
            d, ok = shooting.solve_cyclic(M, c, b)
            assert ok
            np.testing.assert_allclose(d, np.linalg.solve(J, b), rtol=1e-9, atol=1e-9)


def test_mild_orbit_stays_on_single_shooting():
    o = find_orbit(Params(10, 1, 10), "backward")
    assert o.converged and o.segments == 1


def test_continuation_to_small_omega_with_log_multipliers():
    """The backward orbit at beta 1, gamma 0.5 from omega = 2 down to 0.05: every point
    converged, the mesh refined as the spectral radius grows like exp(c / omega)."""
    b = continue_branch(Params(1.0, 0.5, 2.0), "omega", 0.05, "backward")
    assert b.stop_reason == "end of the parameter range reached"
    assert b.values[-1] == pytest.approx(0.05)
    assert b.segments[-1] > 4 and b.segments[0] == 1
    assert np.all(np.isfinite(b.log_multipliers))
    # log rho * omega roughly constant at small omega (exp(c / omega) growth)
    small = b.values < 0.2
    c = b.log_spectral_radius[small] * b.values[small]
    assert c.std() < 0.2 * c.mean()
    # the end point agrees with find_orbit there
    o = find_orbit(Params(1.0, 0.5, 0.05), "backward")
    assert b.log_spectral_radius[-1] == pytest.approx(o.log_spectral_radius, rel=1e-8)


def test_loose_integration_is_not_reported_as_converged():
    """rtol 1e-3 puts the noise floor above any useful residual: the orbit is not
    converged (and none of its values are reported), however Newton ended."""
    o = find_orbit(Params(4.0, 0.1, 0.5), "backward", rtol=1e-3)
    assert not o.converged and "too loose" in o.message
    d = o.to_dict()
    assert d["V"] is None and d["X"] is None and d["multipliers"] is None
    assert d["log_spectral_radius"] is None


def test_branch_json_round_trip_keeps_what_is_representable(tmp_path):
    from swimcore.bifurcations.branches import Branch

    b = continue_branch(Params(1.0, 0.5, 0.07), "omega", 0.05, "backward")
    assert np.isnan(b.multipliers[-1, 1])  # det M underflows there
    b.save(tmp_path / "b.json")
    c = Branch.load(tmp_path / "b.json")
    np.testing.assert_allclose(c.multipliers[-1, 0], b.multipliers[-1, 0])
    assert np.isnan(c.multipliers[-1, 1])
    np.testing.assert_array_equal(c.log_multipliers, b.log_multipliers)
    np.testing.assert_array_equal(c.segments, b.segments)

"""The compiled integrator against scipy's DOP853, and its failure reporting."""

import numpy as np
import pytest

from swimcore import Params, simulate
from swimcore.dynamics import reference as ref
from swimcore.dynamics.integrate import MAX_STEPS, run
from swimcore.dynamics.orbits import IntegrationError, flow_map
from tests.test_generated import _numpy_rhs


def test_reference_rhs_matches_the_4x4_solve():
    rng = np.random.default_rng(3)
    for _ in range(50):
        t, th, ph = rng.uniform(0, 5), rng.uniform(-3, 3), rng.uniform(-2, 2)
        b, g, w = rng.uniform(0, 5), rng.uniform(0, 2), rng.uniform(0.5, 10)
        np.testing.assert_allclose(
            ref.rhs(t, [th, ph], b, g, w),
            _numpy_rhs(t, th, ph, b, g, w)[:3],
            rtol=1e-12,
            atol=1e-13,
        )


@pytest.mark.parametrize(
    "p,z0",
    [
        ((1.1, 1.0, 2.5), (0.3, -0.2)),
        ((10.0, 1.0, 10.0), (2.0, 0.5)),
        ((0.5, 0.0, 1.0), (3.0, 0.1)),
    ],
)
def test_against_scipy_dop853(p, z0):
    params = Params(*p)
    t1 = 3 * params.period
    ts = np.linspace(0, t1, 31)
    sol = ref.flow(z0, t1, *p, rtol=1e-12, atol=1e-14, t_eval=ts)
    traj = simulate(params, z0, 3, samples_per_period=10, rtol=1e-12, atol=1e-14)
    assert traj.success
    np.testing.assert_allclose(traj.t, ts, rtol=0, atol=1e-14)
    np.testing.assert_allclose(traj.theta, sol.y[0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(traj.phi, sol.y[1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(traj.x, sol.y[2], rtol=0, atol=1e-9)


def test_failure_is_reported():
    p = Params(1.1, 1.0, 2.5)
    r = run(p, np.array([0.1, 0.0]), p.period, max_steps=5)
    assert r["status"] == MAX_STEPS and "maximum number of steps" in r["message"]
    with pytest.raises(IntegrationError):
        flow_map(p, (0.1, 0.0), p.period, max_steps=5)
    traj = simulate(p, (0.1, 0.0), 2, max_steps=5)
    assert not traj.success and np.isnan(traj.theta[-1])


def test_integrator_converges_at_fifth_order():
    """Fixed tolerance sweep: the error against a tight solution shrinks with rtol."""
    p = Params(1.1, 1.0, 2.5)
    tight = run(p, np.array([0.3, 0.1]), p.period, rtol=1e-13, atol=1e-15)["y"][:2]
    errs = [
        np.abs(run(p, np.array([0.3, 0.1]), p.period, rtol=r, atol=r * 1e-2)["y"][:2] - tight).max()
        for r in (1e-6, 1e-8, 1e-10)
    ]
    assert errs[0] > errs[1] > errs[2] and errs[2] < 1e-8


def test_dop853_tableau_and_generated_stages():
    """The tableau is Hairer's (scipy's copy) and generated/dop853.py implements it."""
    import scipy.integrate._ivp.dop853_coefficients as dc

    from derive.core import dop853_tableau as tab
    from generated import dop853 as gen

    n = tab.N_STAGES
    assert np.array_equal(tab.A, dc.A[:n, :n]) and np.array_equal(tab.B, dc.B)
    assert np.array_equal(tab.E3, dc.E3) and np.array_equal(tab.E5, dc.E5)
    assert np.array_equal(np.array(gen.C), dc.C[:n])
    rng = np.random.default_rng(0)
    K, y, out, h = rng.normal(size=(n + 1, 7)), rng.normal(size=7), np.empty(7), 0.37
    for s in range(1, n):
        gen.stage(s, y, h, K, out, 7)
        np.testing.assert_allclose(out, y + h * tab.A[s, :s] @ K[:s], rtol=1e-14, atol=1e-14)
    gen.solution(y, h, K, out, 7)
    np.testing.assert_allclose(out, y + h * tab.B @ K[:n], rtol=1e-14, atol=1e-14)
    scale = 1e-6 + 1e-4 * np.maximum(np.abs(y), np.abs(out))
    e5, e3 = (tab.E5 @ K) / scale, (tab.E3 @ K) / scale
    want = h * (e5 @ e5) / np.sqrt((e5 @ e5 + 0.01 * (e3 @ e3)) * 7)
    assert abs(gen.error_norm(K, h, y, out, 1e-4, 1e-6, 7) - want) < 1e-12 * want

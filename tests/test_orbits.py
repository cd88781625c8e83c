"""Stroboscopic map, shooting and Floquet stability."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from generated.asymptotic import small_amplitude_speed_forward
from swimcore import Params, find_orbit, flow_map, from_physical, stroboscopic_map
from swimcore.dynamics import reference as ref

FIG2A, FIG2B = Params(1.1, 1.0, 2.5), Params(10.0, 1.0, 10.0)
TIGHT = {"rtol": 1e-13, "atol": 1e-15}


def _scipy_means(params, z0, n=512):
    """(theta_mean, phi_mean, z(T/2), z(T)) of the orbit through z0, by scipy's DOP853 and
    the trapezoidal rule (spectrally accurate for a periodic integrand): independent of
    the shooting, which sets the means of a symmetric orbit to (c, 0) by construction."""
    ts = np.linspace(0.0, params.period, n + 1)  # n even: ts[n // 2] = T / 2
    y = ref.flow(z0, params.period, *params.as_tuple(), t_eval=ts).y[:2]
    return float(y[0, :-1].mean()), float(y[1, :-1].mean()), y[:, n // 2], y[:, -1]


def test_fig2a_forward_stable_backward_unstable():
    fwd, bwd = find_orbit(FIG2A, "forward"), find_orbit(FIG2A, "backward")
    assert fwd.converged and bwd.converged
    assert fwd.stable and not bwd.stable
    for o, c in ((fwd, 0.0), (bwd, math.pi)):
        th, ph, _, _ = _scipy_means(FIG2A, o.z0)
        assert abs(math.remainder(th - c, 2 * math.pi)) < 1e-7 and abs(ph) < 1e-7


def test_fig2b_both_stable():
    fwd, bwd = find_orbit(FIG2B, "forward"), find_orbit(FIG2B, "backward")
    assert fwd.converged and bwd.converged and fwd.stable and bwd.stable
    assert fwd.V > 0 > bwd.V


@pytest.mark.parametrize("params,z0", [(FIG2A, (0.4, -0.1)), (FIG2B, (3.5, 0.7))])
def test_monodromy_and_sensitivities_match_finite_differences(params, z0):
    z0 = np.array(z0)
    _F, M, S = stroboscopic_map(params, z0, **TIGHT)
    h = 1e-5
    for j in range(2):
        e = np.eye(2)[j] * h
        fd = (
            stroboscopic_map(params, z0 + e, **TIGHT)[0]
            - stroboscopic_map(params, z0 - e, **TIGHT)[0]
        ) / (2 * h)
        np.testing.assert_allclose(M[:, j], fd, rtol=1e-7, atol=1e-7 * np.abs(M).max())
    for j, name in enumerate(("beta", "gamma", "omega")):
        v = getattr(params, name)
        up = stroboscopic_map(params.replace(**{name: v + h}), z0, **TIGHT)[0]
        dn = stroboscopic_map(params.replace(**{name: v - h}), z0, **TIGHT)[0]
        np.testing.assert_allclose(
            S[:, j], (up - dn) / (2 * h), rtol=1e-7, atol=1e-7 * np.abs(S).max()
        )


def test_x_sensitivity_matches_finite_differences():
    z0, h = np.array([0.4, -0.1]), 1e-5
    m = flow_map(FIG2A, z0, FIG2A.period, **TIGHT)
    for j in range(2):
        e = np.eye(2)[j] * h
        fd = (
            flow_map(FIG2A, z0 + e, FIG2A.period, **TIGHT).x
            - flow_map(FIG2A, z0 - e, FIG2A.period, **TIGHT).x
        ) / (2 * h)
        assert abs(m.dx_dz[j] - fd) < 1e-7 * max(1.0, abs(fd))


@pytest.mark.parametrize(
    "params,branch",
    [(FIG2A, "forward"), (FIG2A, "backward"), (FIG2B, "forward"), (FIG2B, "backward")],
)
def test_orbit_matches_scipy_reference(params, branch):
    o = find_orbit(params, branch, rtol=1e-13, atol=1e-15, tol=1e-12)
    z, mult, V, info = ref.find_orbit(o.z0 + 1e-3, *params.as_tuple())
    assert info["ier"] == 1
    np.testing.assert_allclose(o.z0, z, rtol=0, atol=1e-8)
    mine = np.sort_complex(o.multipliers)
    theirs = np.sort_complex(mult)
    np.testing.assert_allclose(mine, theirs, rtol=0, atol=1e-8 * max(1, abs(theirs).max()))
    assert abs(o.V - V) < 1e-8


@pytest.mark.parametrize(
    "params,branch", [(FIG2A, "backward"), (FIG2B, "backward"), (FIG2B, "forward")]
)
def test_symmetric_monodromy_is_the_full_period_jacobian(params, branch):
    """Symmetric shooting computes M as M_half^2 (F = (S F_half)^2, dS = -I); here M is
    integrated over the whole period instead, and checked by finite differences of the
    full-period map (scipy), so that a wrong symmetry argument would show."""
    o = find_orbit(params, branch)
    full = flow_map(params, o.z0, params.period, **TIGHT).jacobian
    np.testing.assert_allclose(o.monodromy, full, rtol=1e-6, atol=1e-8 * np.abs(full).max())
    h = 1e-6
    fd = np.column_stack(
        [
            (
                ref.stroboscopic_map(o.z0 + e, *params.as_tuple())
                - ref.stroboscopic_map(o.z0 - e, *params.as_tuple())
            )
            / (2 * h)
            for e in np.eye(2) * h
        ]
    )
    np.testing.assert_allclose(o.monodromy, fd, rtol=1e-5, atol=1e-5 * np.abs(fd).max())


def test_periodic_method_finds_the_same_orbit():
    sym = find_orbit(FIG2A, "backward")
    per = find_orbit(FIG2A, "backward", guess=sym.z0 + 0.05, method="periodic")
    assert per.converged and np.allclose(per.z0, sym.z0, atol=1e-8)


def test_small_beta_forward_speed_matches_expansion():
    """V = 108 beta^2 omega^2 / (16 omega^4 + (15 gamma + 48)^2 omega^2 + 1296 gamma^2)
    + O(beta^4) (derive/paper/small_amplitude.py); the relative error falls as beta^2."""
    errs = []
    for beta in (0.04, 0.02):
        p = Params(beta, 0.5, 3.0)
        V = find_orbit(p, "forward", rtol=1e-13, atol=1e-16, tol=1e-13).V
        V2 = small_amplitude_speed_forward(*p.as_tuple())[0]
        errs.append(abs(V / V2 - 1))
    assert errs[0] < 1e-2
    assert 3.0 < errs[0] / errs[1] < 5.0


def test_non_convergence_is_reported_not_returned():
    o = find_orbit(FIG2A, "backward", guess=(2.0, 3.0), max_iter=1)
    assert not o.converged and "no convergence" in o.message
    o = find_orbit(FIG2A, "backward", guess=(2.0, 3.0), max_steps=3)
    assert not o.converged and "maximum number of steps" in o.message
    assert math.isnan(o.V) and not o.stable


@settings(max_examples=12, deadline=None)
@given(
    beta=st.floats(0.2, 5.0),
    gamma=st.floats(0.0, 1.0),
    omega=st.floats(1.0, 12.0),
    branch=st.sampled_from(["forward", "backward"]),
)
def test_symmetry_and_periodicity(beta, gamma, omega, branch):
    p = Params(beta, gamma, omega)
    o = find_orbit(p, branch)
    assert o.converged, o.message
    c = 0.0 if branch == "forward" else math.pi
    # Newton solved z(T/2) = S z(0) with swimcore's integrator; the half-period symmetry,
    # the periodicity and the means are checked here with scipy's instead
    th, ph, half, full = _scipy_means(p, o.z0)
    np.testing.assert_allclose(half, [2 * c - o.z0[0], -o.z0[1]], atol=1e-7)
    np.testing.assert_allclose(full, o.z0, atol=1e-7)
    assert abs(math.remainder(th - c, 2 * math.pi)) < 1e-6 and abs(ph) < 1e-6
    shifted = flow_map(p, o.z0 + np.array([2 * math.pi, 0.0]), p.period).z
    np.testing.assert_allclose(
        shifted, flow_map(p, o.z0, p.period).z + np.array([2 * math.pi, 0.0]), atol=1e-8
    )


def test_params_validation():
    for bad, name in (
        ({"beta": float("nan")}, "beta"),
        ({"gamma": "x"}, "gamma"),
        ({"omega": 0.0}, "omega"),
        ({"omega": -1.0}, "omega"),
        ({"omega": float("inf")}, "omega"),
    ):
        with pytest.raises(ValueError, match=name):
            Params(**{"beta": 1.0, "gamma": 1.0, "omega": 1.0, **bad})
    with pytest.raises(ValueError, match="branch"):
        find_orbit(FIG2A, "sideways")


def test_from_physical():
    p, s = from_physical(l=1e-5, c_t=1e-3, k=1e-12, h=1e-11, b=0.1, c=0.05, Omega=2.0)
    t_k = 1e-3 * 1e-15 / 1e-12
    assert math.isclose(s.time, t_k) and math.isclose(p.omega, 2.0 * t_k)
    assert math.isclose(p.beta, 1.0) and math.isclose(p.gamma, 0.5)
    assert math.isclose(s.speed, 1e-5 / t_k)
    with pytest.raises(ValueError, match="k"):
        from_physical(l=1e-5, c_t=1e-3, k=0, h=1e-11, b=0.1, c=0.05, Omega=2.0)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "swimcore", *args], capture_output=True, text=True)


def test_cli_json_and_errors():
    r = _cli(
        "orbit", "--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "backward", "--json"
    )
    assert r.returncode == 0
    d = json.loads(r.stdout)
    for key in (
        "z0",
        "theta_mean",
        "phi_mean",
        "V",
        "X",
        "multipliers",
        "spectral_radius",
        "stable",
        "converged",
    ):
        assert key in d
    assert d["stable"] and d["converged"]
    for bad in (["--omega", "-1"], ["--omega", "abc"]):
        r = _cli("orbit", "--beta", "1", "--gamma", "1", *bad, "--branch", "forward")
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and not r.stdout
    r = _cli("orbit", "--beta", "1", "--gamma", "1", "--omega", "1", "--branch", "sideways")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize(
    "params, branch, method",
    [
        (FIG2A, "forward", "symmetric"),
        (FIG2A, "backward", "symmetric"),
        (FIG2B, "backward", "symmetric"),
        (Params(10.0, 1.0, 0.3), "forward", "symmetric"),
        (Params(2.0, 1.0, 0.5), "backward", "symmetric"),
        (FIG2B, "backward", "periodic"),
    ],
)
def test_compiled_single_orbit_matches_the_python_path(params, branch, method):
    # find_orbit takes single shooting and its Floquet values from one compiled call
    # (shooting.single_orbit); against shooting.solve and orbit_from_shooting's Python
    # Floquet values (floquet.py) on the same result, and where multiple shooting takes
    # over (2, 1, 0.5 backward: 6 segments) against the same path from scratch
    from swimcore.dynamics import orbits, shooting

    c = orbits.CENTERS[branch]
    guess = find_orbit(params, branch).z0 + 0.01
    o = find_orbit(params, branch, guess=guess, method=method)
    res = shooting.solve(params, guess, method, c)
    assert o.converged and o.segments == res.mesh.K
    np.testing.assert_array_equal(o.shooting.nodes, res.nodes)
    py = orbits.orbit_from_shooting(params, branch, method, o.shooting)
    assert (o.stability, o.iterations, o.V, o.residual) == (
        py.stability,
        py.iterations,
        py.V,
        py.residual,
    )
    np.testing.assert_array_equal(o.z0, py.z0)
    np.testing.assert_allclose(o.log_multipliers, py.log_multipliers, rtol=1e-14)
    np.testing.assert_allclose(o.multipliers, py.multipliers, rtol=1e-14)
    np.testing.assert_allclose(o.monodromy, py.monodromy, rtol=1e-14)
    assert o.log_multipliers_error == pytest.approx(py.log_multipliers_error, rel=1e-12)


def test_compiled_floquet_values_match_floquet_py():
    # the compiled multipliers (shooting.kernel.floquet_values) against floquet.py's, real,
    # complex, underflowing and not representable, for M = M_half^2 and M itself
    from swimcore.dynamics.floquet import LogMonodromy, multipliers
    from swimcore.dynamics.shooting.kernel import floquet_values

    from .test_walk import _cases

    kinds = set()
    for jac, logdet in _cases():
        for symmetric in (True, False):
            lm = LogMonodromy.product(jac[None], logdet)
            lm = lm.squared() if symmetric else lm
            m = multipliers(lm)
            v = floquet_values(jac, logdet, symmetric)
            np.testing.assert_allclose(v[:2], m.log_moduli, rtol=1e-13, atol=0)
            # a double root (M = -I) is known to sqrt(eps) of it only, by either formula
            big = float(np.max(np.abs(np.nan_to_num(m.values))))
            np.testing.assert_allclose(
                [complex(v[2], v[3]), complex(v[4], v[5])], m.values, rtol=1e-13, atol=3e-8 * big
            )
            if math.isfinite(v[0]):
                np.testing.assert_allclose(
                    np.array(v[7:]).reshape(2, 2) * math.exp(v[6]), lm.matrix(), rtol=1e-13
                )
            kinds.add(
                "nan"
                if not math.isfinite(v[0])
                else "complex"
                if v[3] != 0
                else "underflow"
                if v[4] != v[4]
                else "real"
            )
    assert kinds >= {"real", "complex"}, kinds

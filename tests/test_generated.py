"""The generated numba code against the sympy expressions it came from, and the
right-hand side against an independent numpy solve of the 4x4 system (A9)."""

import functools
import importlib
import math
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp

from derive import __main__ as cli
from derive.__main__ import all_targets
from derive.core.compare import DEFAULT_RANGES

ROOT = Path(__file__).resolve().parents[1]
RNG = np.random.default_rng(1)
TARGETS = all_targets()  # the builders, cheap; each builds its functions when a test asks


def _point(args):
    vals = []
    for a in args:
        lo, hi = DEFAULT_RANGES.get(a, (-1.0, 1.0))
        vals.append(RNG.uniform(lo, hi))
    return vals


@pytest.mark.parametrize("mod", sorted(TARGETS))
def test_generated_functions_match_sympy(mod):
    """Every function of generated/<mod>.py at 5 random points against its sympy
    expression evaluated in 30-digit arithmetic."""
    functions = TARGETS[mod][2]()
    assert functions
    for fn in functions:
        compiled = getattr(importlib.import_module(f"generated.{mod}"), fn.name)
        reference = sp.lambdify(fn.args, list(fn.outputs), modules="mpmath")
        for _ in range(5):
            p = _point(fn.args)
            got = np.array(compiled(*p), dtype=float)
            with mpmath.workdps(30):
                want = np.array([complex(v).real for v in reference(*p)], dtype=float)
            assert got.shape == want.shape, fn.name
            np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12, err_msg=fn.name)


def _numpy_rhs(t, theta, phi, beta, gamma, omega):
    """Independent evaluation: A assembled numerically from Eq. 2 and the link kinematics
    (l = c_t = k = h = 1), solved with numpy, rotated by A2."""
    s, c = np.sin(phi), np.cos(phi)

    def resistance(tx, ty):
        tvec, nvec = np.array([tx, ty]), np.array([-ty, tx])
        R = np.zeros((3, 3))
        R[:2, :2] = np.outer(tvec, tvec) + 2 * np.outer(nvec, nvec)
        R[2, 2] = 2.0 / 12
        return R

    R1, R2 = resistance(1.0, 0.0), resistance(c, -s)
    T1 = np.eye(3)
    T2 = np.array([[1, 0, -0.5 * s], [0, 1, -0.5 - 0.5 * c], [0, 0, 1]])
    E2 = np.array([0.5 * s, 0.5 * c, -1.0])
    A = np.zeros((4, 4))
    A[:3, :3] = T1.T @ R1 @ T1 + T2.T @ R2 @ T2
    A[:3, 3] = T2.T @ R2 @ E2
    A[3, :3] = A[:3, 3]
    A[3, 3] = E2 @ R2 @ E2
    torque = beta * np.cos(theta) * np.sin(omega * t) - gamma * np.sin(theta)
    v_t, v_n, th_dot, ph_dot = np.linalg.solve(A, [0.0, 0.0, torque, -phi])
    ct, st = np.cos(theta), np.sin(theta)
    return th_dot, ph_dot, ct * v_t - st * v_n, st * v_t + ct * v_n


def test_rhs_matches_numpy_solve_of_A9():
    from generated.model import rhs

    for _ in range(200):
        t, theta, phi = RNG.uniform(0, 10), RNG.uniform(-np.pi, np.pi), RNG.uniform(-2.5, 2.5)
        beta, gamma, omega = RNG.uniform(0, 10), RNG.uniform(0, 2), RNG.uniform(0.1, 20)
        got = np.array(rhs(t, theta, phi, beta, gamma, omega))
        want = np.array(_numpy_rhs(t, theta, phi, beta, gamma, omega))
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def test_variational_matches_finite_differences():
    from generated.model import rhs
    from generated.variational import rhs_variational

    t, z, p = 0.7, np.array([2.5, 0.3]), np.array([1.1, 0.4, 2.5])
    out = np.array(rhs_variational(t, *z, *p))
    dz, dp = out[4:10].reshape(3, 2), out[10:19].reshape(3, 3)
    h = 1e-6
    for j in range(2):
        e = np.eye(2)[j] * h
        fd = (np.array(rhs(t, *(z + e), *p)) - np.array(rhs(t, *(z - e), *p)))[:3] / (2 * h)
        np.testing.assert_allclose(dz[:, j], fd, rtol=1e-7, atol=1e-8)
    for j in range(3):
        e = np.eye(3)[j] * h
        fd = (np.array(rhs(t, *z, *(p + e))) - np.array(rhs(t, *z, *(p - e))))[:3] / (2 * h)
        np.testing.assert_allclose(dp[:, j], fd, rtol=1e-7, atol=1e-8)


@pytest.mark.slow
def test_generated_files_are_fresh_and_self_contained(derived_files, monkeypatch):
    monkeypatch.setattr(cli, "render_all", lambda: derived_files)  # rendered once a session
    assert cli.main(["--check"]) == 0
    for path in (ROOT / "generated").glob("*.py"):
        text = path.read_text()
        assert text.startswith("# This file was generated") or "do not edit it by hand" in text
        assert "Source hash" in text
        imports = {line.split()[1] for line in text.splitlines() if line.startswith("import ")}
        assert imports <= {"math", "numba", "os"}, path
        assert "from " not in "".join(s for s in text.splitlines() if s.startswith("from "))


@pytest.mark.slow
def test_check_names_stale_files(derived_files, monkeypatch, capsys):
    target = ROOT / "generated" / "model.py"
    stale = {**derived_files, target: derived_files[target] + "# changed\n"}
    monkeypatch.setattr(cli, "render_all", lambda: stale)
    assert cli.main(["--check"]) == 1
    assert "generated/model.py" in capsys.readouterr().err


def test_cli_rejects_unknown_option():
    r = subprocess.run(
        [sys.executable, "-m", "derive", "--frobnicate"], cwd=ROOT, capture_output=True, text=True
    )
    assert r.returncode == 2 and "usage:" in r.stderr


# --- the asymptotic formulas at the hard inputs -------------------------------------------

HARD_BETAS = (1e-8, 1e-6, 1e-4, 1e-2, 1.0, 5.0)


@functools.cache
def _reference_speed(center):
    """f(beta, gamma, omega) -> (a1, b1, c1, d1, V, V_full) in 50-digit arithmetic, from the
    textbook quadratic formula (the form that cancels catastrophically in double precision)
    and Eq. 24, 27."""
    from derive.core.symbols import PARAMS
    from derive.paper import asymptotic as As
    from derive.paper.symbols import c1, d1, harmonic_unknowns

    _, a1, b1 = harmonic_unknowns(1)
    b1_of_a1, quad = As.symmetric_quadratic(center)
    c1e, d1e = As.phi_harmonic_coefficients(center)
    coeffs = sp.lambdify(PARAMS, list(quad), "mpmath")
    b1f = sp.lambdify((*PARAMS, a1), b1_of_a1, "mpmath")
    phif = sp.lambdify((*PARAMS, a1, b1), [c1e, d1e], "mpmath")
    args = (*PARAMS, a1, b1, c1, d1)
    Vf = sp.lambdify(args, [As.eq27_speed(center), As.mean_speed(center)], "mpmath")

    def f(*p):
        with mpmath.workdps(50):
            p = [mpmath.mpf(v) for v in p]
            A, B, C = coeffs(*p)
            s = 1 if B > 0 else -1
            a = (-B + s * mpmath.sqrt(B**2 - 4 * A * C)) / (2 * A)  # the small root
            b = b1f(*p, a)
            c, d = phif(*p, a, b)
            return [float(v) for v in [a, b, c, d, *Vf(*p, a, b, c, d)]]

    return f


@pytest.mark.parametrize("branch,center", [("backward", sp.pi), ("forward", sp.S.Zero)])
def test_asymptotic_speed_accurate_at_small_beta(branch, center):
    """Each output to 1e-12 relative down to beta = 1e-8 (Eq. 21 unrationalised is 1e-2
    off at beta = 1e-6 and has the wrong sign at 1e-8)."""
    fn = getattr(importlib.import_module("generated.asymptotic"), f"asymptotic_speed_{branch}")
    for beta in HARD_BETAS:
        for gamma in (0.0, 0.06, 1.0):
            for omega in (0.5, 2.0, 10.0, 100.0):
                got = np.array(fn(beta, gamma, omega))
                want = np.array(_reference_speed(center)(beta, gamma, omega))
                np.testing.assert_allclose(
                    got, want, rtol=1e-12, atol=0, err_msg=f"{branch} {beta} {gamma} {omega}"
                )


def test_eq20_and_eq15_report_their_radicands():
    """Outside the domain (beta 1, gamma 1, omega 5) the radicands are negative: the
    generated functions return them, so that swimcore can say there is no root there."""
    from generated.asymptotic import bifurcation_condition_eq20
    from generated.harmonic_balance import bifurcation_condition_eq15

    out = bifurcation_condition_eq20(1.0, 1.0, 5.0)
    assert out[4] == 450 + 64 * (25 - 45) and all(math.isnan(v) for v in out[:4])
    cond, disc = bifurcation_condition_eq15(1.0, 1.0, 5.0)
    assert disc < 0 and math.isnan(cond)
    cond, disc = bifurcation_condition_eq15(1.0, 0.01, 5.0)
    assert disc > 0 and math.isfinite(cond)

"""Periodic orbits of models of the family in N dimensions (swimcore/dynamics/nlink.py and
the flow of each model's package, derive/core/flow.py) against an independent
formulation: tests/test_chain.py's reference_rhs (the resistance matrix assembled with
numpy at each step, no sympy, no swimcore code) integrated with scipy's solve_ivp, its
periodic orbit found by Newton with a finite-difference monodromy; the rigid limit (a
stiff second joint makes one link of two); the paper's model through the N-dimensional
path against its own path; the CLI's --model.

The models use the per-user cache as any use does: a first run derives and compiles
each (seconds each), later runs load them."""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from swimcore.dynamics import nlink, orbits
from swimcore.dynamics.family import find_orbit
from swimcore.model import Model
from swimcore.model.params import Params
from tests.test_chain import reference_rhs

ROOT = Path(__file__).resolve().parents[1]
THREE_LINK = str(ROOT / "models" / "three_link.toml")
P = Params(5.0, 1.0, 10.0)
#: each variant of the issue in one of three models: three links (lengths and a stiffness
#: whose exact rationals give the closed form coefficients beyond 64 bits); a magnetised
#: tail twice as long with drag ratio 1.5 (symmetric); a tilted magnetisation in an
#: elliptic field (no symmetry: full-period shooting)
VARIANTS = {
    "three_links": dict(lengths=[1, 1.2, 0.9], stiffness=[1, 1.3]),
    "long_magnetised_tail_drag_1.5": dict(lengths=[1, 2], magnetization=[1, 1.4], drag_ratio=1.5),
    "tilted_elliptic": dict(magnetization_angle=[0.4, 0.0], ellipticity=0.5),
}
#: a model without the half-period symmetry, as plain as it comes: the head's magnetisation
#: tilted, the tail's along it (two tilts; a tilt of the head alone is the paper's swimmer
#: turned, which keeps the symmetry)
ASYMMETRIC = dict(magnetization=[1.0, 0.3], magnetization_angle=[0.3, 0.0])
#: where both orbits of a variant exist when not at P (the tilted magnetisation's backward
#: orbit is lost between beta = 3 and 5: Newton from its equilibrium finds the forward one)
AT = {"tilted_elliptic": Params(3.0, 1.0, 10.0)}
#: the long tail of VARIANTS cut in two equal links joined by a spring of stiffness k_2
RIGID = dict(lengths=[1, 1, 1], magnetization=[1, 0.7, 0.7], drag_ratio=1.5)


def _reference_flow(spec, params, z0):
    """(z(T), x(T)) of the independent formulation from z0, x = 0 at t = 0."""
    n = spec.n_links

    def f(t, y):
        return reference_rhs(spec, t, y[:n], *params.as_tuple())[: n + 1]

    sol = solve_ivp(
        f, (0.0, params.period), np.r_[z0, 0.0], method="DOP853", rtol=1e-12, atol=1e-12
    )
    assert sol.success
    return sol.y[:n, -1], sol.y[n, -1]


def _reference_orbit(spec, params, z, h=1e-6):
    """Newton on F(z) = z of the independent formulation (central finite differences for
    dF/dz) from z: (z0, V, multipliers' moduli, largest first)."""
    n = spec.n_links
    for _ in range(3):
        F, X = _reference_flow(spec, params, z)
        M = np.empty((n, n))
        for k in range(n):
            e = np.zeros(n)
            e[k] = h
            M[:, k] = (
                _reference_flow(spec, params, z + e)[0] - _reference_flow(spec, params, z - e)[0]
            ) / (2 * h)
        r = F - z
        if np.max(np.abs(r)) < 1e-11:
            break
        z = z - np.linalg.solve(M - np.eye(n), r)
    return z, X / params.period, np.sort(np.abs(np.linalg.eigvals(M)))[::-1]


def _angles_close(a, b, tol):
    d = np.asarray(a) - np.asarray(b)
    d[0] = (d[0] + math.pi) % (2 * math.pi) - math.pi
    return np.max(np.abs(d)) <= tol, d


@pytest.mark.parametrize(
    "name",
    # the scipy formulation of three links and of the tilted elliptic head take 5-30 s
    [
        pytest.param(n, marks=pytest.mark.slow) if n in ("three_links", "tilted_elliptic") else n
        for n in VARIANTS
    ],
)
@pytest.mark.parametrize("branch", ["backward", "forward"])
def test_orbit_matches_independent_formulation(name, branch):
    model, params = Model(**VARIANTS[name]), AT.get(name, P)
    o = find_orbit(params, branch, model=model)
    assert o.converged, o.message
    assert len(o.z0) == model.n_links and len(o.log_multipliers) == model.n_links
    assert o.method == ("symmetric" if model.has_symmetry else "periodic")
    z, V, moduli = _reference_orbit(model.spec, params, np.array(o.z0))
    close, d = _angles_close(o.z0, z, 1e-6)
    assert close, d
    assert abs(o.V - V) <= 1e-6, (o.V, V)
    assert np.max(np.abs(np.exp(o.log_multipliers) - moduli)) <= 1e-6, (o.log_multipliers, moduli)
    # the orbit's own error estimates bound what it is off by
    assert abs(o.V - V) <= max(10 * o.V_error, 1e-9)


def test_symmetric_orbit_has_the_half_period_symmetry():
    """z(T/2) = S z(0), S: theta -> 2 theta_c - theta, phi_j -> -phi_j, by the independent
    formulation integrated over half a period."""
    model = Model(lengths=[1, 1, 1])
    o = find_orbit(P, "backward", model=model)
    half = Params(P.beta, P.gamma, P.omega)
    sol = solve_ivp(
        lambda t, y: reference_rhs(model.spec, t, y, *half.as_tuple())[:3],
        (0.0, P.period / 2),
        o.z0,
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    want = -np.array(o.z0)
    want[0] += 2 * math.pi
    assert np.max(np.abs(sol.y[:, -1] - want)) < 1e-8


@pytest.mark.slow
def test_rigid_limit_at_rate_one_over_k2():
    """Three links with the second joint's stiffness k_2 -> infinity approach two links
    with the last two fused (V and the two slow multipliers), the difference ~ 1/k_2."""
    two = find_orbit(P, "backward", model=Model(**VARIANTS["long_magnetised_tail_drag_1.5"]))
    errors = []
    for k2 in (100.0, 1000.0):
        o = find_orbit(P, "backward", model=Model(**RIGID, stiffness=[1.0, k2]))
        assert o.converged, o.message
        errors.append(
            np.r_[o.V - two.V, np.exp(o.log_multipliers[:2]) - np.exp(two.log_multipliers)]
        )
        assert o.log_multipliers[2] < -50  # the stiff joint's mode relaxes fast
    ratio = np.abs(errors[0]) / np.abs(errors[1])
    assert np.all((ratio > 7) & (ratio < 13)), (errors, ratio)
    assert np.max(np.abs(errors[1])) < 1e-2


@pytest.mark.parametrize("branch", ["backward", "forward"])
def test_paper_model_through_the_n_dimensional_path(branch):
    """The paper's model shot by nlink (its package's flow, the closed form derived by
    derive/core/family.py) agrees with the paper's own path (generated/, orbits.py)."""
    want = orbits.find_orbit(P, branch)
    got = nlink.find_orbit(P, branch, model=Model())
    assert got.converged and want.converged
    assert np.max(np.abs(got.z0 - want.z0)) < 1e-10
    assert abs(got.V - want.V) < 1e-10
    assert np.max(np.abs(got.log_multipliers - want.log_multipliers)) < 1e-10
    assert got.stability == want.stability


def test_model_argument_forms_and_the_paper_path():
    """model= takes a Model, a ModelSpec or a file; the paper's model (however given) is
    the paper's path itself, bit for bit."""
    want = orbits.find_orbit(P, "backward")
    for model in (Model(), Model().spec, ROOT / "models" / "paper.toml"):
        got = find_orbit(P, "backward", model=model)
        assert type(got) is type(want) and np.array_equal(got.z0, want.z0)
        assert got.V == want.V
    three = find_orbit(P, "backward", model=THREE_LINK)
    assert isinstance(three, nlink.ChainOrbit) and three.model.n_links == 3


def test_errors_name_the_argument():
    model = Model(**VARIANTS["tilted_elliptic"])
    with pytest.raises(ValueError, match=r"^method 'symmetric' needs the half-period"):
        nlink.find_orbit(P, "backward", model=model, method="symmetric")
    with pytest.raises(ValueError, match=r"^guess must be 3 finite numbers"):
        find_orbit(P, "backward", guess=(3.0, 0.0), model=Model(lengths=[1, 1, 1]))
    with pytest.raises(ValueError, match=r"^model is not a model: model file nowhere.toml"):
        find_orbit(P, "backward", model="nowhere.toml")


def test_json_of_an_n_link_orbit():
    o = find_orbit(P, "backward", model=Model(lengths=[1, 1, 1]))
    d = json.loads(json.dumps(o.to_dict()))
    assert d["state_names"] == ["theta", "phi_1", "phi_2"] and d["n_links"] == 3
    assert len(d["z0"]) == 3 and len(d["log_multipliers"]) == 3 and len(d["z_mean"]) == 3
    assert d["model_hash"] == Model(lengths=[1, 1, 1]).content_hash
    # the equilibrium guard is the paper's model's: not computed for a chain (to_dict must
    # not raise "z0 must be 2 finite numbers" for an N > 2 orbit, nor the CLI exit 2)
    assert d["equilibrium_distance"] is None and d["unresolved"] is None


def test_stroboscopic_map_against_finite_differences():
    """dF/dz and dF/d(beta, gamma, omega) of the N-link map (swimcore.stroboscopic_map with
    model=) against central differences of its own F (omega moves the period too), and
    F itself against the independent formulation."""
    import swimcore

    model = swimcore.Model(lengths=[1, 1, 1])

    def F(params, z):
        return swimcore.stroboscopic_map(params, z, model=model)[0]

    z0 = np.array([3.0, 0.4, -0.2])
    F0, M, S = swimcore.stroboscopic_map(P, z0, model=model)
    assert np.max(np.abs(F0 - _reference_flow(model.spec, P, z0)[0])) < 1e-9
    h = 1e-6
    for k in range(3):
        e = np.eye(3)[k] * h
        assert np.allclose(M[:, k], (F(P, z0 + e) - F(P, z0 - e)) / (2 * h), atol=1e-7)
        p = np.array(P.as_tuple())
        plus, minus = Params(*(p + e)), Params(*(p - e))
        assert np.allclose(S[:, k], (F(plus, z0) - F(minus, z0)) / (2 * h), atol=1e-7)


def test_flow_map_log_det_is_liouville():
    """The flow's log det Phi (the integral of tr J beside the state) is log |det Phi| of
    its own monodromy; x(t1) and dx/dz0 against the independent formulation and central
    differences."""
    import swimcore

    model = swimcore.Model(lengths=[1, 1, 1])
    z0, t1 = np.array([3.0, 0.4, -0.2]), 0.3
    m = swimcore.flow_map(P, z0, t1, model=model)
    assert m.monodromy.shape == (3, 3)
    assert abs(m.log_det - math.log(abs(np.linalg.det(m.monodromy)))) < 1e-9
    sol = solve_ivp(
        lambda t, y: reference_rhs(model.spec, t, y[:3], *P.as_tuple())[:4],
        (0.0, t1),
        np.r_[z0, 0.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
    )
    assert abs(m.x - sol.y[3, -1]) < 1e-9
    h = 1e-6
    for k in range(3):
        e = np.eye(3)[k] * h
        fd = (
            swimcore.flow_map(P, z0 + e, t1, model=model).x
            - swimcore.flow_map(P, z0 - e, t1, model=model).x
        ) / (2 * h)
        assert abs(m.dx_dz[k] - fd) < 1e-7


def _cli(*argv):
    return subprocess.run(
        [sys.executable, "-m", "swimcore", *argv], capture_output=True, text=True, cwd=ROOT
    )


@pytest.mark.slow
def test_cli_orbit_with_a_three_link_model():
    argv = (
        "orbit",
        "--model",
        THREE_LINK,
        "--beta",
        "10",
        "--gamma",
        "1",
        "--omega",
        "10",
        "--branch",
        "backward",
    )
    r = _cli(*argv, "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    want = find_orbit(Params(10, 1, 10), "backward", model=THREE_LINK)
    assert d["z0"] == [float(v) for v in want.z0] and d["n_links"] == 3
    again = _cli(*argv, "--json")  # cached: derives nothing
    assert again.returncode == 0 and again.stdout == r.stdout and "deriving" not in again.stderr
    text = _cli(*argv)
    assert "z0 = (theta, phi_1, phi_2) = (" in text.stdout


@pytest.mark.parametrize(
    "argv",
    [
        ("reproduce", "--quick"),
    ],
)
def test_cli_commands_without_n_link_support_refuse_a_model(argv):
    r = _cli(*argv, "--model", THREE_LINK)
    assert r.returncode == 2 and r.stdout == ""
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "--model" in lines[0] and "paper's model only" in lines[0]


def test_cli_guess_of_two_values_for_three_links_is_refused():
    r = _cli(
        "orbit",
        "--model",
        THREE_LINK,
        "--beta",
        "1",
        "--gamma",
        "1",
        "--omega",
        "10",
        "--branch",
        "backward",
        "--guess",
        "3",
        "0",
    )
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
    assert "--guess" in r.stderr and "Traceback" not in r.stderr


def test_generated_code_with_integers_beyond_64_bits_compiles():
    """The code printer writes every integer as a float literal: numba cannot type an
    integer literal beyond 64 bits (a closed form's coefficients reach 10^48)."""
    import numba
    import sympy as sp

    from derive.core.codegen import NumbaPrinter

    x = sp.Symbol("x")
    big = sp.Integer(879641297968537180507452470281010497758217371648)
    text = NumbaPrinter().doprint(1 / (big * x - 3 * big))
    f = numba.njit(eval(f"lambda x: {text}"))
    assert f(4.0) == pytest.approx(1 / float(big))


@pytest.mark.slow
def test_simulate_a_model_against_the_independent_formulation():
    """swimcore.simulate(model=): the samples of z and the head's centre (x, y) against the
    numpy resistance matrix integrated by scipy, dense output at the same times; a step
    budget too small for the run is an honest failure with NaN samples after it."""
    from swimcore import simulate

    model = Model(**VARIANTS["tilted_elliptic"])
    params, z0 = Params(2.0, 0.5, 3.0), np.array([0.3, -0.2])
    traj = simulate(params, z0, 2, samples_per_period=8, model=model)
    assert traj.success and traj.z.shape == (17, 2)

    def f(t, y):
        return reference_rhs(model.spec, t, y[:2], *params.as_tuple())

    sol = solve_ivp(
        f,
        (0.0, traj.t[-1]),
        np.r_[z0, 0.0, 0.0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-12,
        t_eval=traj.t,
    )
    assert sol.success
    np.testing.assert_allclose(traj.z, sol.y[:2].T, atol=1e-8)
    np.testing.assert_allclose(np.c_[traj.x, traj.y], sol.y[2:].T, atol=1e-8)
    assert np.array_equal(traj.theta, traj.z[:, 0]) and np.array_equal(traj.phi, traj.z[:, 1])
    short = simulate(params, z0, 2, samples_per_period=8, model=model, max_steps=20)
    assert not short.success and "maximum number of steps" in short.message
    assert np.isnan(short.z[-1]).all()
    with pytest.raises(ValueError, match="z0 must be 2 finite numbers"):
        simulate(params, [0.3, np.nan], 2, model=model)

"""The optimiser: exact gradients against central differences, the field's
power against the power dissipated in the fluid, the constrained backward speed optimum
at beta = 1 against the atlas, the stability multiplier against re-optimising with
another margin, continuation between evaluations, and bad input."""

import json
import math
import time

import numpy as np
import pytest

import swimcore
from generated.model import rhs
from swimcore.bifurcations import optimize as O
from swimcore.bifurcations import problem
from swimcore.cli import main
from swimcore.dynamics import orbits, shooting
from swimcore.dynamics.power import field_torque
from swimcore.dynamics.sensitivity import orbit_derivatives

TIGHT = {"tol": 1e-12, "rtol": 1e-12, "atol": 1e-14}
BOX = {"over": ["gamma", "omega"], "bounds": [(0.005, 1.0), (0.7, 20.0)], "fixed": {"beta": 1.0}}


def _orbit(p, branch, guess=None):
    o = swimcore.find_orbit(swimcore.Params(*p), branch, guess=guess, **TIGHT)
    assert o.converged, o.message
    return o


def _objective(o, objective):
    d = orbit_derivatives(o, power=objective == "efficiency", rtol=1e-12, atol=1e-14)
    return O.objective_value(d, objective)


@pytest.mark.parametrize("objective", O.OBJECTIVES)
def test_gradients_match_central_differences(objective):
    """At ten random points of (beta, gamma, omega) in [0.5, 6] x [0.005, 1] x [0.7, 20],
    both branches, the exact gradient (implicit function theorem) agrees with central
    differences of the objective of orbits found at p +- h to 1e-6 of its largest entry."""
    rng = np.random.default_rng(20 + O.OBJECTIVES.index(objective))
    worst = 0.0
    for k in range(10):
        p = (rng.uniform(0.5, 6), rng.uniform(0.005, 1), rng.uniform(0.7, 20))
        branch = ("forward", "backward")[k % 2]
        o = _orbit(p, branch)
        _, g = _objective(o, objective)
        fd = np.empty(3)
        for j in range(3):
            h = 1e-4 * max(1.0, p[j])
            up, down = list(p), list(p)
            up[j] += h
            down[j] -= h
            fd[j] = (
                _objective(_orbit(up, branch, o.z0), objective)[0]
                - _objective(_orbit(down, branch, o.z0), objective)[0]
            ) / (2 * h)
        err = np.max(np.abs(g - fd)) / np.max(np.abs(fd))
        worst = max(worst, err)
        assert err < 1e-6, (objective, p, branch, g, fd)
    print(f"{objective}: worst relative gradient error {worst:.1e}")


def test_derivatives_agree_on_a_multiple_shooting_mesh():
    """The same orbit shot on three segments (node times moving with omega, x integrated
    between moving limits) has the derivatives of single shooting."""
    p = swimcore.Params(1.0, 0.1, 2.7)
    o = _orbit(p.as_tuple(), "backward")
    mesh = shooting.Mesh.uniform(3)
    nodes = shooting.sample_nodes(p, o.z0[None, :], "symmetric", shooting.SINGLE, mesh)
    res = shooting.solve(p, nodes, "symmetric", math.pi, mesh=mesh, auto=False, **TIGHT)
    o3 = orbits.orbit_from_shooting(p, "backward", "symmetric", res)
    assert o3.segments == 3
    d1 = orbit_derivatives(o, power=True, rtol=1e-12, atol=1e-14)
    d3 = orbit_derivatives(o3, power=True, rtol=1e-12, atol=1e-14)
    for a, b in ((d1.dz0_dp, d3.dz0_dp), (d1.dV_dp, d3.dV_dp), (d1.dpower_dp, d3.dpower_dp)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-8 * np.max(np.abs(a)))
    # the first node's derivative is the same as the integrator's own: the shooting
    # sensitivities of shooting.evaluate give the same IFT solution
    seg = shooting.evaluate(p, res.nodes, "symmetric", mesh, rtol=1e-12, atol=1e-14)
    J = shooting.dense_jacobian(seg, "symmetric")
    dn = np.linalg.solve(J, -seg.sensitivities.reshape(6, 3))
    np.testing.assert_allclose(dn[:2], d3.dz0_dp, atol=1e-9)


def test_torque_is_the_generated_one():
    """phidot = 3 (cos phi + 3) / (cos phi - 3) (2 phi - tau) in the generated right-hand
    side (Eq. 4), with tau = beta sin(omega t) cos theta - gamma sin theta."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        t, th, ph, b, g, w = rng.uniform(-3, 3, 6)
        c = math.cos(ph)
        tau = field_torque(t, th, b, g, abs(w))
        assert rhs(t, th, ph, b, g, abs(w))[1] == pytest.approx(
            3 * (c + 3) / (c - 3) * (2 * ph - tau), rel=1e-12, abs=1e-12
        )


@pytest.mark.parametrize(
    "p, branch", [((1.0, 0.1, 2.7), "backward"), ((3.0, 0.3, 10.0), "forward")]
)
def test_field_power_is_the_dissipated_power(p, branch):
    """The mean power the field puts in (Gauss-Legendre on the orbit, sensitivity.py)
    equals the mean power dissipated in the fluid, u^T A u with A the resistance matrix of
    A9 (derive/core/mechanics.py, c_t = l = 1) and u = (v_t, v_n, thetadot, phidot) on
    the orbit sampled uniformly over a period (the periodic trapezoid rule); pointwise
    u^T A u = tau thetadot - phi phidot (A u = b of A9)."""
    import sympy as sp

    from derive.core import mechanics, symbols

    A, _ = mechanics.assembled_system()
    A_num = sp.lambdify(symbols.phi, A.subs({symbols.l: 1, symbols.c_t: 1}), "numpy")
    o = _orbit(p, branch)
    params = o.params
    n = 4000
    tr = swimcore.simulate(params, o.z0, 1.0, samples_per_period=n, rtol=1e-12, atol=1e-14)
    dissipated, field, spring = [], [], []
    for t, th, ph in zip(tr.t[:-1], tr.theta[:-1], tr.phi[:-1]):
        thd, phd, xd, yd = rhs(t, th, ph, *params.as_tuple())
        vt, vn = math.cos(th) * xd + math.sin(th) * yd, -math.sin(th) * xd + math.cos(th) * yd
        u = np.array([vt, vn, thd, phd])
        dissipated.append(u @ np.asarray(A_num(ph), float) @ u)
        field.append(field_torque(t, th, *params.as_tuple()) * thd)
        spring.append(ph * phd)
    dissipated, field, spring = map(np.array, (dissipated, field, spring))
    np.testing.assert_allclose(dissipated, field - spring, rtol=1e-10, atol=1e-12)
    power = orbit_derivatives(o, power=True, rtol=1e-12, atol=1e-14).power
    assert power > 0
    assert abs(spring.mean()) < 1e-9 * power
    assert dissipated.mean() == pytest.approx(power, rel=1e-9)


def _atlas_best(n):
    """The largest |V| of a stable backward orbit at beta = 1 on an n x n atlas grid of
    gamma in [0.005, 1], omega in [0.7, 20] (the atlas needs two beta values: 1 and 2)."""
    ds = swimcore.atlas(
        list(np.linspace(0.005, 1.0, n)),
        beta=(1.0, 2.0),
        omega=(0.7, 20.0),
        grid=(2, n),
        workers=1,
        progress=False,
    )
    b = ds.sel(beta=1.0)
    ok = b.backward_converged.values & b.backward_stable.values
    return float(np.max(np.where(ok, np.abs(b.backward_V.values), -1.0)))


#: the atlas grid of the test, the issue's 100 x 100: 22 s with the compiled tile walk (one
#: worker, a loaded shared machine; 285 s before it)
ATLAS_GRID = 100


@pytest.mark.slow
def test_backward_speed_optimum_at_beta_1():
    """The constrained optimum is a converged orbit on the stability boundary (a
    pitchfork located there), at least as fast as every stable backward orbit of an
    atlas grid of the box, found within 30 s; unconstrained, the optimum sits at
    gamma = 1, where the orbit is unstable."""
    t0, c0 = time.perf_counter(), time.process_time()
    r = swimcore.optimize("speed", **BOX, branch="backward", stable=True)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    print(
        f"constrained optimum: |V| = {abs(r.V):.10g} at {r.params}, {r.orbits_solved} "
        f"orbits, {wall:.1f} s ({cpu:.1f} s CPU); {r.message}"
    )
    assert wall < 30
    assert r.converged and r.feasible and r.orbit.converged and r.orbit.stable
    assert r.active == ["stability"]
    assert r.orbit.log_spectral_radius == pytest.approx(-O.MARGIN, abs=1e-8)
    assert r.value == pytest.approx(abs(r.orbit.V), rel=1e-14)
    assert r.boundary["type"] == "pitchfork" and r.boundary["agrees"]
    assert r.boundary["located"] == pytest.approx(r.boundary["expected"], rel=1e-5)
    assert r.stability_multiplier > 0
    best = _atlas_best(ATLAS_GRID)
    print(f"best stable backward |V| on the {ATLAS_GRID} x {ATLAS_GRID} atlas: {best:.10g}")
    assert abs(r.V) >= best
    free = swimcore.optimize("speed", **BOX, branch="backward", stable=False)
    assert free.converged and "gamma upper bound" in free.active
    assert free.params["gamma"] == 1.0 and not free.orbit.stable
    assert abs(free.V) > abs(r.V)


def test_stability_multiplier_is_the_sensitivity_of_the_optimum():
    """lambda = d(optimum)/d(allowed log rho): the optimum with margin m +- delta
    changes by -+ lambda delta (a central difference of two re-optimisations)."""
    start = {"gamma": 0.117, "omega": 2.44}
    r = swimcore.optimize("speed", **BOX, stable=True, margin=1e-2, start=start)
    lo = swimcore.optimize("speed", **BOX, stable=True, margin=1e-2 - 2e-3, start=start)
    hi = swimcore.optimize("speed", **BOX, stable=True, margin=1e-2 + 2e-3, start=start)
    assert r.converged and lo.converged and hi.converged
    slope = (lo.value - hi.value) / 4e-3
    assert r.stability_multiplier == pytest.approx(slope, rel=1e-3)


def test_constraint_gradient_matches_richardson_differences():
    """The constraint's gradient (central differences of step FD_STEP in the unit box, at
    the default tolerances) against Richardson's extrapolation of central differences of
    steps 1e-4 and 2e-4 at tighter tolerances (fourth order)."""

    def problem(integ):
        return O._Problem(
            "speed",
            ["gamma", "omega"],
            np.array([0.005, 0.7]),
            np.array([1.0, 20.0]),
            {"beta": 1.0},
            "backward",
            True,
            O.MARGIN,
            integ,
        )

    prob = problem({"tol": None, "rtol": 1e-11, "atol": 1e-13})
    ref = problem(TIGHT)

    def central(x, e, h):
        return (ref.log_rho(x + h * e) - ref.log_rho(x - h * e)) / (2 * h)

    for x in ([0.1, 0.1], [0.11, 0.09], [0.5, 0.5]):
        x = np.array(x)
        g = prob.log_rho_gradient(x)
        rich = [(4 * central(x, e, 1e-4) - central(x, e, 2e-4)) / 3 for e in np.eye(2)]
        np.testing.assert_allclose(g, rich, rtol=0, atol=1e-6 * np.max(np.abs(rich)))


def test_orbits_are_continued_not_found_cold(monkeypatch):
    """One cold find_orbit in a whole run (the first orbit); every later one is continued
    from the nearest solved orbit."""
    calls = []
    # the problem's own module finds orbits (bifurcations/problem.py, where optimize's
    # problem classes live)
    monkeypatch.setattr(
        problem, "find_orbit", lambda *a, **k: calls.append(a) or orbits.find_orbit(*a, **k)
    )
    r = swimcore.optimize(
        "speed",
        over=["omega"],
        bounds=[(0.7, 20.0)],
        fixed={"beta": 1.0, "gamma": 0.05},
        stable=True,
    )
    assert r.converged and r.orbits_solved > 20
    assert len(calls) == 1


def test_along_beta_follows_the_optimum():
    """The traced optimum at each beta equals a fresh multi-start optimisation there, and
    the stability constraint is reported to turn inactive where gamma reaches its upper
    bound."""
    rs, changes = swimcore.optimize_along(
        "beta", [3.8, 4.9], "speed", **{k: v for k, v in BOX.items() if k != "fixed"}, stable=True
    )
    assert [r.converged for r in rs] == [True, True]
    assert "stability" in rs[0].active and rs[1].active == ["gamma upper bound"]
    assert changes == [{"between": [3.8, 4.9], "stability": "inactive"}]
    fresh = swimcore.optimize("speed", **{**BOX, "fixed": {"beta": 4.9}}, stable=True)
    assert rs[1].value == pytest.approx(fresh.value, rel=1e-8)


def test_infeasible_box_is_reported_as_such():
    """No stable backward orbit for gamma in [0.5, 1] at beta = 1: an honest infeasible
    result (not the unconstrained optimum), exit 1 on the command line."""
    r = swimcore.optimize(
        "speed",
        over=["gamma", "omega"],
        bounds=[(0.5, 1.0), (0.7, 20.0)],
        fixed={"beta": 1.0},
        stable=True,
        grid=3,
        starts=1,
    )
    assert not r.feasible and not r.converged and math.isnan(r.value)
    assert r.message.startswith("infeasible") and r.active == []
    assert r.orbit.log_spectral_radius > 0


def test_cli_json(capsys):
    """--json prints one object with exactly the keys of the issue; exit 0."""
    rc = main(
        [
            "optimize",
            "--objective",
            "speed",
            "--over",
            "omega",
            "--bounds",
            "0.7",
            "20",
            "--beta",
            "1",
            "--gamma",
            "0.05",
            "--branch",
            "backward",
            "--stable",
            "--json",
        ]
    )
    d = json.loads(capsys.readouterr().out)
    assert rc == 0
    assert list(d) == [
        "objective",
        "value",
        "params",
        "orbit",
        "active",
        "stability_multiplier",
        "orbits_solved",
        "starts",
        "message",
    ]
    assert set(d["params"]) == {"beta", "gamma", "omega"} and d["orbit"]["converged"]
    assert d["value"] == pytest.approx(abs(d["orbit"]["V"]))


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"bounds": [(1.0, 0.005), (0.7, 20.0)]}, "bounds of gamma"),
        ({"bounds": [(0.005, math.nan), (0.7, 20.0)]}, "bounds of gamma"),
        ({"bounds": [(0.005, 1.0), (0.7, math.inf)]}, "bounds of omega"),
        ({"bounds": [(0.005, 1.0), (-1.0, 20.0)]}, "bounds of omega must lie above 0"),
        ({"bounds": [(0.005, 1.0)]}, "bounds needs a (lo, hi) pair"),
        ({"over": ["gamma", "tail"]}, "over: unknown parameter 'tail'"),
        ({"over": ["gamma", "gamma"]}, "over names a parameter twice"),
        ({"objective": "power"}, "objective must be one of"),
        ({"fixed": {}}, "beta is required"),
        ({"fixed": {"beta": 1.0, "gamma": 0.1}}, "gamma is optimised"),
        ({"fixed": {"beta": math.nan}}, "beta must be a finite number"),
        ({"margin": -1.0}, "margin"),
        ({"branch": "sideways"}, "branch must be one of"),
        ({"grid": 1}, "grid"),
        ({"start": {"gamma": 0.1}}, "start must give a value of each of gamma, omega"),
        ({"start": {"gamma": 0.1, "omega": 30.0}}, "start of omega must lie in the bounds"),
    ],
)
def test_bad_input_is_one_line(kwargs, words):
    args = {"objective": "speed", **BOX, **kwargs}
    with pytest.raises(ValueError) as e:
        swimcore.optimize(**args)
    msg = str(e.value)
    assert words in msg and "\n" not in msg


@pytest.mark.parametrize(
    "argv, flag",
    [
        (["--bounds", "1", "0.005", "0.7", "20"], "--bounds of gamma"),
        (["--bounds", "0.005", "nan", "0.7", "20"], "--bounds of gamma"),
        (["--bounds", "0.005", "1", "0.7"], "--bounds needs"),
        (["--over", "gamma", "tail"], "--over"),
        (["--objective", "power"], "--objective"),
        (["--gamma", "0.1"], "--gamma is optimised"),
        (["--margin", "-1"], "--margin"),
        (["--points", "3"], "--points needs --along"),
        (["--along", "beta", "0.5", "6"], "--along beta"),
        (["--along", "tail", "0.5", "6"], "--along: unknown parameter"),
    ],
)
def test_cli_bad_input_exits_2_with_one_line(capsys, argv, flag):
    base = {
        "--objective": ["speed"],
        "--over": ["gamma", "omega"],
        "--bounds": ["0.005", "1", "0.7", "20"],
        "--beta": ["1"],
        "--branch": ["backward"],
    }
    for k in [a for a in argv if a.startswith("--")]:
        base.pop(k, None)
    try:
        rc = main(["optimize", *[x for k, v in base.items() for x in (k, *v)], *argv])
    except SystemExit as exc:  # argparse's own checks (choices)
        rc = exc.code
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert flag in err and "\n" not in err and "Traceback" not in err


def test_an_objective_below_its_accuracy_floor_is_not_a_converged_optimum():
    # beta = 0 must not give "converged", efficiency 5.06e-33 (V = 2.8e-35, rounding noise),
    # exit 0 (hostile test): V's own error estimate says it is not resolved
    r = swimcore.optimize(
        "efficiency",
        over=("gamma",),
        bounds=((0.005, 1.0),),
        fixed={"beta": 0.0, "omega": 1.0},
        branch="backward",
    )
    assert "V" in r.orbit.inaccurate and abs(r.orbit.V) < r.orbit.V_error
    assert not r.converged and "not resolved" in r.message


def test_grid_points_without_an_orbit_are_no_starts():
    """A grid point of the start grid without an orbit (omega ~ 1e59 in a box reaching
    1e300: the period underflows the integrator's step) must not stop the whole
    optimisation with that point's error.  Such points are skipped: the result is
    the optimum over the points that have orbits (its orbit re-found cold here), and a
    box where no grid point has one says so."""
    r = swimcore.optimize(
        "speed",
        over=["gamma", "omega"],
        bounds=[(0.005, 1.0), (0.7, 1e300)],
        fixed={"beta": 1.0},
        branch="backward",
        stable=True,
        grid=3,
        starts=1,
    )
    assert r.orbit.converged and r.feasible
    cold = swimcore.find_orbit(swimcore.Params(**r.params), "backward")
    assert cold.converged and pytest.approx(r.orbit.V, rel=1e-9) == cold.V
    with pytest.raises(shooting.IntegrationError, match="no grid point of the box"):
        swimcore.optimize(
            "speed",
            over=["gamma", "omega"],
            bounds=[(0.005, 1.0), (1e250, 1e300)],
            fixed={"beta": 1.0},
            branch="backward",
            grid=3,
            starts=1,
        )

"""Property-based fuzzing of the public API and the command line.

Any float (NaN, +-inf, negative, huge, tiny, -0.0), integer or odd type in any argument
gives either a valid result (converged, or flagged as not converged / failed), or a
one-line ValueError that names the argument, within a time bound: never a hang, a crash,
garbage or a wrong label.  Each call below is counted; with every test of this file run,
the count must reach 2,000.  Examples are derandomized, so CI runs the same calls every
time (and the time stays predictable: well under a minute on a 2-core machine).
"""

import contextlib
import inspect
import io
import math
import os
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swimcore import Params, find_orbit, flow_map, from_physical, simulate, stroboscopic_map
from swimcore.approximations import harmonic
from swimcore.bifurcations.branches import Branch, continue_branch, transition_numeric
from swimcore.bifurcations.curves import transition_curve
from swimcore.bifurcations.normal_form import pitchfork_coefficient
from swimcore.cli import build_parser, main
from swimcore.common.validate import branch_side
from swimcore.dynamics.orbits import IntegrationError
from swimcore.maps import manifolds
from swimcore.maps.basins import NOT_CONVERGED, OTHER, basins
from swimcore.numerics.continuation import continuation

from .limits import time_limit

#: per call; a hang (e.g. a NaN that disables a loop bound) fails the test instead
CALL_LIMIT_S = 20
STATS = {"calls": 0, "errors": 0, "flagged": 0, "seconds": 0.0, "tests": set()}
FUZZ = settings(
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.filter_too_much,
        HealthCheck.data_too_large,
    ],
)

WILD = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(
        [
            math.nan,
            math.inf,
            -math.inf,
            0.0,
            -0.0,
            -1.0,
            1e-300,
            5e-324,
            1e300,
            -1e300,
            1e-14,
            1e-3,
            1.0,
        ]
    ),
    st.integers(-(10**30), 10**30),
    st.sampled_from(
        [
            None,
            "1.0",
            "nan",
            True,
            1j,
            (1.0, 2.0),
            [],
            np.float64(math.nan),
            np.int64(-3),
            np.array([1.0, 2.0]),
        ]
    ),
)
NICE_BETA, NICE_GAMMA, NICE_OMEGA = (
    st.floats(0.05, 12.0),
    st.floats(0.0, 1.5),
    st.floats(0.5, 15.0),
)


def maybe(nice, p_wild=0.1, wild=WILD):
    """Mostly ``nice`` values (so that real computations run), ``wild`` ones with about
    the probability ``p_wild`` per argument."""
    n = max(2, round(1 / p_wild))
    return st.integers(0, n - 1).flatmap(lambda k: wild if k == 0 else nice)


BRANCH = maybe(
    st.sampled_from(["forward", "backward"]),
    0.15,
    st.one_of(WILD, st.sampled_from(["sideways", "Forward", "BACKWARD", ""])),
)


def call(fn, *args, names=(), flagged=(), **kwargs):
    """fn(*args, **kwargs) under a time limit: ("ok", result), ("error", message) for a
    ValueError that names one of the arguments, ("flagged", exc) for the documented
    failure exceptions ``flagged``; anything else fails the test."""
    STATS["calls"] += 1
    name = sys._getframe(1).f_code.co_name
    STATS["tests"].add(name)
    STATS.setdefault(name, [0, 0])[0] += 1
    t0 = time.perf_counter()
    try:
        with time_limit(CALL_LIMIT_S):
            return "ok", fn(*args, **kwargs)
    except ValueError as exc:
        STATS["errors"] += 1
        STATS[name][1] += 1
        msg = str(exc)
        assert msg and "\n" not in msg, repr(msg)
        assert "np.float64" not in msg and "np.int64" not in msg, msg
        try:
            params = list(inspect.signature(fn).parameters)
        except (TypeError, ValueError):
            params = []
        known = set(params) | set(names) | {"beta", "gamma", "omega", "params"}
        assert any(k in msg for k in known), f"{msg!r} names none of {sorted(known)}"
        return "error", msg
    except flagged as exc:
        STATS["flagged"] += 1
        return "flagged", exc
    finally:
        STATS["seconds"] += time.perf_counter() - t0


@pytest.fixture(scope="module", autouse=True)
def _warm():
    """Compile (or load) the numba code once, outside the per-call time limits."""
    p = Params(10.0, 1.0, 10.0)
    find_orbit(p, "backward")
    simulate(p, (0.1, 0.0), 1, samples_per_period=2)
    basins(p, grid=2, max_periods=2, progress=False)
    transition_curve(CURVE_P, "omega", "beta", 1.005, near=12.3, max_points=2)
    yield


def _check_params(p):
    assert isinstance(p, Params)
    assert all(math.isfinite(v) for v in p.as_tuple()) and p.omega > 0


# ------------------------------------------------------------------------ parameters


@settings(FUZZ, max_examples=400)
@given(beta=WILD, gamma=WILD, omega=WILD)
def test_params(beta, gamma, omega):
    kind, out = call(Params, beta, gamma, omega)
    if kind == "ok":
        _check_params(out)
        assert math.isfinite(out.period) or out.omega < 1e-300


@settings(FUZZ, max_examples=250)
@given(vals=st.lists(maybe(st.floats(1e-6, 1e3), 0.3), min_size=7, max_size=7))
def test_from_physical(vals):
    kind, out = call(from_physical, *vals)
    if kind == "ok":
        p, scales = out
        _check_params(p)
        assert scales.time > 0 and math.isfinite(scales.speed)


# ---------------------------------------------------------------- maps and orbits


@settings(FUZZ, max_examples=250)
@given(
    beta=maybe(NICE_BETA),
    gamma=maybe(NICE_GAMMA),
    omega=maybe(NICE_OMEGA),
    z0=maybe(st.tuples(maybe(st.floats(-7, 7)), maybe(st.floats(-3, 3)))),
    t1=maybe(st.floats(1e-3, 3.0)),
    rtol=maybe(st.floats(1e-12, 1e-4)),
    max_steps=maybe(st.integers(1, 3000)),
)
def test_flow_map(beta, gamma, omega, z0, t1, rtol, max_steps):
    kind, out = call(
        flow_map,
        (beta, gamma, omega),
        z0,
        t1,
        rtol=rtol,
        max_steps=max_steps,
        flagged=(IntegrationError,),
    )
    if kind == "ok":
        assert np.all(np.isfinite(out.z)) and np.all(np.isfinite(out.jacobian))
        assert out.steps <= max_steps


@settings(FUZZ, max_examples=150)
@given(
    beta=maybe(NICE_BETA),
    gamma=maybe(NICE_GAMMA),
    omega=maybe(NICE_OMEGA),
    z0=maybe(st.tuples(st.floats(-4, 4), st.floats(-2, 2))),
)
def test_stroboscopic_map(beta, gamma, omega, z0):
    kind, out = call(
        stroboscopic_map,
        {"beta": beta, "gamma": gamma, "omega": omega},
        z0,
        max_steps=5000,
        flagged=(IntegrationError,),
        names=("z0", "params", "beta", "gamma", "omega"),
    )
    if kind == "ok":
        F, M, S = out
        assert F.shape == (2,) and M.shape == (2, 2) and S.shape == (2, 3)
        assert np.all(np.isfinite(F)) and np.all(np.isfinite(M))


@settings(FUZZ, max_examples=200)
@given(
    beta=maybe(NICE_BETA),
    gamma=maybe(NICE_GAMMA),
    omega=maybe(NICE_OMEGA),
    branch=BRANCH,
    method=maybe(
        st.sampled_from(["symmetric", "periodic"]), 0.1, st.one_of(WILD, st.just("multiple"))
    ),
    guess=maybe(st.one_of(st.none(), st.tuples(st.floats(-7, 7), st.floats(-2, 2)))),
    tol=maybe(st.floats(1e-12, 1e-4)),
    rtol=maybe(st.floats(1e-12, 1e-6)),
    max_iter=maybe(st.integers(1, 6)),
)
def test_find_orbit(beta, gamma, omega, branch, method, guess, tol, rtol, max_iter):
    kind, o = call(
        find_orbit,
        (beta, gamma, omega),
        branch,
        guess=guess,
        method=method,
        tol=tol,
        rtol=rtol,
        atol=1e-13,
        max_iter=max_iter,
        homotopy_steps=2,
        max_steps=20_000,
    )
    if kind != "ok":
        return
    assert o.branch == branch and isinstance(o.converged, bool) and o.message
    if o.converged:
        assert o.residual < tol, (o.residual, tol)  # converged means converged
        assert np.all(np.isfinite(o.z0)) and math.isfinite(o.V) and math.isfinite(o.X)
        if o.stability == "marginal":  # |rho - 1| within the margin
            assert o.stable is None and abs(o.spectral_radius - 1) <= o.stability_margin
        elif math.isfinite(o.spectral_radius):
            assert o.stable == (o.spectral_radius < 1)
        assert branch_side(o.theta_mean) == branch  # the label is what was found
    else:
        assert not o.stable


@settings(FUZZ, max_examples=150)
@given(
    beta=maybe(NICE_BETA),
    gamma=maybe(NICE_GAMMA),
    omega=maybe(NICE_OMEGA),
    periods=maybe(st.floats(0.01, 3.0)),
    spp=maybe(st.integers(1, 50)),
    rtol=maybe(st.floats(1e-12, 1e-5)),
    max_steps=maybe(st.integers(1, 20_000)),
)
def test_simulate(beta, gamma, omega, periods, spp, rtol, max_steps):
    kind, tr = call(
        simulate,
        (beta, gamma, omega),
        (0.3, -0.1),
        periods,
        samples_per_period=spp,
        rtol=rtol,
        max_steps=max_steps,
    )
    if kind == "ok":
        assert tr.t.shape == tr.theta.shape == tr.x.shape and tr.t[0] == 0.0
        if tr.success:
            assert np.all(np.isfinite(tr.theta)) and np.all(np.isfinite(tr.x))
        else:
            assert tr.message and np.isnan(tr.theta[-1])


# ---------------------------------------------------------------- basins, branches


@settings(FUZZ, max_examples=60)
@given(
    beta=maybe(NICE_BETA),
    grid=maybe(st.integers(2, 3), 0.2),
    chunks=maybe(st.integers(1, 20), 0.2),
    max_periods=maybe(st.integers(1, 5)),
    capture=maybe(st.floats(1e-4, 0.5)),
    theta_range=maybe(st.just((-math.pi, math.pi)), 0.2, st.tuples(WILD, WILD)),
)
def test_basins(beta, grid, chunks, max_periods, capture, theta_range):
    kind, b = call(
        basins,
        (beta, 1.0, 10.0),
        grid=grid,
        chunks=chunks,
        max_periods=max_periods,
        capture=capture,
        theta_range=theta_range,
        progress=False,
    )
    if kind == "ok":
        valid = {NOT_CONVERGED, OTHER, *range(len(b.attractor_names))}
        assert set(np.unique(b.labels)) <= valid  # never uninitialised memory
        assert b.labels.shape == (b.phi.size, b.theta.size)
        assert abs(sum(b.fractions().values()) - 1.0) < 1e-12


@settings(FUZZ, max_examples=60)
@given(
    to=maybe(st.floats(0.55, 0.8)),
    step=maybe(st.floats(1e-3, 0.1)),
    step_min=maybe(st.floats(1e-8, 1e-4)),
    step_max=maybe(st.one_of(st.none(), st.floats(0.01, 0.2))),
    max_points=maybe(st.integers(2, 4)),
    vary=maybe(st.sampled_from(["beta", "gamma"])),
)
def test_continue_branch(to, step, step_min, step_max, max_points, vary):
    kind, br = call(
        continue_branch,
        Params(0.5, 0.1, 2.0),
        vary,
        to,
        "backward",
        step=step,
        step_min=step_min,
        step_max=step_max,
        max_points=max_points,
        flagged=(RuntimeError,),
    )
    if kind == "ok":
        assert 1 <= len(br) <= max_points and br.stop_reason
        lo, hi = sorted((getattr(Params(0.5, 0.1, 2.0), vary), to))
        assert np.all((br.values >= lo - 1e-9) & (br.values <= hi + 1e-9))
        assert np.all(np.isfinite(br.z0))


class _Line:
    """r(u, lam) = u - lam: the continuation driver on a problem with a known answer."""

    def residual(self, u, lam):
        return u - lam, np.eye(1), -np.ones(1), None


@settings(FUZZ, max_examples=200)
@given(
    lam_end=maybe(st.floats(-3, 3)),
    step=maybe(st.floats(1e-3, 1.0)),
    step_min=maybe(st.floats(1e-9, 1e-3)),
    step_max=maybe(st.floats(1e-2, 1.0)),
    max_points=maybe(st.integers(2, 50)),
    tol=maybe(st.floats(1e-12, 1e-6)),
)
def test_continuation_driver(lam_end, step, step_min, step_max, max_points, tol):
    kind, res = call(
        continuation,
        _Line(),
        [0.0],
        0.0,
        lam_end,
        step=step,
        step_min=step_min,
        step_max=step_max,
        max_points=max_points,
        tol=tol,
    )
    if kind == "ok":
        assert 1 <= len(res.points) <= max_points
        for pt in res.points:
            assert abs(pt.u[0] - pt.lam) < 1e3 * tol  # on the solution set
        if res.stop_reason.startswith("end of the parameter range reached"):
            assert abs(res.points[-1].lam - lam_end) < 1e-9


# --------------------------------------------------------------------- harmonic


@settings(FUZZ, max_examples=300)
@given(
    beta=maybe(NICE_BETA),
    gamma=maybe(st.floats(0.0, 0.3)),
    omega=maybe(NICE_OMEGA),
    vary=maybe(st.sampled_from(["beta", "gamma", "omega"])),
    near=maybe(st.floats(-5, 20)),
    which=st.sampled_from(["hb", "asymptotic"]),
)
def test_transitions(beta, gamma, omega, vary, near, which):
    fn = harmonic.transition_hb if which == "hb" else harmonic.transition_asymptotic
    kind, out = call(fn, (beta, gamma, omega), vary, near)
    if kind == "ok":
        value, ok = out[0], out[-1]
        assert isinstance(ok, (bool, np.bool_))
        if ok:  # a reported transition lies in the domain
            assert math.isfinite(value) and (vary != "omega" or value > 0)


@settings(FUZZ, max_examples=200)
@given(beta=maybe(NICE_BETA), gamma=maybe(NICE_GAMMA), omega=maybe(NICE_OMEGA), branch=BRANCH)
def test_asymptotic_speed(beta, gamma, omega, branch):
    kind, v = call(harmonic.asymptotic_speed, (beta, gamma, omega), branch)
    if kind == "ok":
        assert branch in ("forward", "backward") and isinstance(v, float)


# ------------------------------------------ curves, manifolds, normal forms

#: a point on the lower boundary of Fig. 3(a)'s stable region: the backward orbit's
#: pitchfork near omega = 12.36 at beta = 1, gamma = 0.06
CURVE_P = Params(1.0, 0.06, 12.3)
FIG2B = Params(10.0, 1.0, 10.0)


@pytest.fixture(scope="module")
def saddle():
    return next(
        o for o in manifolds.fixed_points(FIG2B, guesses=(16, 12)) if manifolds.is_saddle(o)
    )


@pytest.fixture(scope="module")
def pitchfork():
    found = transition_numeric(CURVE_P, "omega", 12.3, window=0.05)
    assert found is not None and found["type"] == "pitchfork"
    return found["special_point"]


#: WILD without its ordinary floats: a wild parameter of a curve is refused or fails
#: fast, where an ordinary one (omega = 0.125) starts a legitimate, slow search
EXTREME = st.one_of(
    st.sampled_from(
        [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e-300, 5e-324, 1e300, -1e300]
    ),
    st.sampled_from(
        [
            None,
            "1.0",
            "nan",
            True,
            1j,
            (1.0, 2.0),
            [],
            np.float64(math.nan),
            np.int64(-3),
            np.array([1.0, 2.0]),
        ]
    ),
)


@settings(FUZZ, max_examples=40)
@given(
    beta=maybe(st.floats(0.98, 1.0), 0.1, EXTREME),
    omega=maybe(st.floats(12.2, 12.5), 0.1, EXTREME),
    over=maybe(st.just("beta"), 0.1, st.one_of(WILD, st.sampled_from(["omega", "delta"]))),
    to=maybe(st.floats(1.005, 1.02), 0.1, EXTREME),
    near=maybe(st.one_of(st.none(), st.floats(12.2, 12.5)), 0.1, EXTREME),
    kind=maybe(st.just("pitchfork"), 0.1, st.one_of(WILD, st.sampled_from(["fold", "hopf"]))),
    step=maybe(st.floats(1e-3, 0.05)),
    max_points=maybe(st.integers(2, 3)),
    vary_range=maybe(st.one_of(st.none(), st.just((5.0, 20.0))), 0.15, st.tuples(WILD, WILD)),
    criticality=maybe(st.booleans()),
)
def test_transition_curve(
    beta, omega, over, to, near, kind, step, max_points, vary_range, criticality
):
    kind_, c = call(
        transition_curve,
        (beta, 0.06, omega),
        "omega",
        over,
        to,
        near=near,
        kind=kind,
        step=step,
        max_points=max_points,
        vary_range=vary_range,
        criticality=criticality,
        flagged=(RuntimeError,),
    )
    if kind_ != "ok":
        return
    assert isinstance(criticality, bool) and kind in ("pitchfork", "fold")  # never a guess
    x, y = c.arrays()
    assert 1 <= len(x) <= max_points and c.stop_reason
    assert np.all(np.isfinite(x)) and np.all(np.isfinite(y)) and np.all(y > 0)
    lo, hi = sorted((beta, to))
    assert np.all((x >= lo - 1e-9) & (x <= hi + 1e-9))
    if vary_range is not None:
        assert np.all((y >= vary_range[0]) & (y <= vary_range[1]))
    # a second method: the symmetric orbit at the first point has a multiplier on the
    # unit circle (the pitchfork of F, Section 3.1), within the continuation's accuracy
    o = find_orbit(c.fixed | {"beta": x[0], "omega": y[0]}, "backward")
    assert o.converged and abs(o.spectral_radius - 1) < 1e-4, o.spectral_radius


@settings(FUZZ, max_examples=30)
@given(
    beta=maybe(st.just(10.0), 0.1),
    which=st.sampled_from(["saddle"] * 8 + ["stable", "wild"]),
    spacing=maybe(st.floats(0.4, 2.0)),
    phi_range=maybe(st.just((-math.pi, math.pi)), 0.15, st.tuples(WILD, WILD)),
    phi_bound=maybe(st.floats(4.0, 8.0)),
    rtol=maybe(st.floats(1e-10, 1e-7)),
    wild=WILD,
)
def test_stable_manifold(saddle, beta, which, spacing, phi_range, phi_bound, rtol, wild):
    orbit = {"saddle": saddle, "stable": find_orbit(FIG2B, "forward"), "wild": wild}[which]
    kind, sides = call(
        manifolds.stable_manifold,
        (beta, 1.0, 10.0),
        orbit,
        spacing,
        phi_range=phi_range,
        phi_bound=phi_bound,
        rtol=rtol,
        atol=1e-12,
    )
    if kind != "ok":
        return
    assert which == "saddle" and beta == 10.0 and len(sides) == 2  # the orbit's own params
    for pts, stop in sides:
        assert pts.ndim == 2 and pts.shape[1] == 2 and np.all(np.isfinite(pts)) and stop
        assert np.all((pts[:, 1] >= phi_range[0]) & (pts[:, 1] <= phi_range[1]))
        if len(pts) > 1:  # a second method: F brings W^s towards the saddle
            z = pts[1]
            Fz = stroboscopic_map(FIG2B, z)[0]
            assert np.hypot(*(Fz - saddle.z0)) < np.hypot(*(z - saddle.z0))


SP_WILD = st.one_of(
    WILD,
    st.sampled_from(
        [
            {},
            {"z0": [math.nan, 0.0]},
            {"nodes": [1.0]},
            {"z0": [0.1, 0.2], "mesh": [0.0, 0.5]},
            {"z0": [0.1, 0.2], "mesh": [1.0, 0.0]},
            {"nodes": "ab"},
            {"nodes": [[1.0, 2.0], [3.0]]},
        ]
    ),
)


@settings(FUZZ, max_examples=80)
@given(
    omega=maybe(st.floats(-1e-3, 1e-3), 0.1),
    use=maybe(st.just(True), 0.2, SP_WILD),
    branch=maybe(st.just("backward"), 0.15, BRANCH),
    rtol=maybe(st.floats(1e-13, 1e-9)),
    atol=maybe(st.floats(1e-15, 1e-11)),
)
def test_pitchfork_coefficient(pitchfork, omega, use, branch, rtol, atol):
    sp = pitchfork if use is True else use
    if isinstance(omega, float) and math.isfinite(omega):
        omega = pitchfork["value"] + omega
    kind, nf = call(pitchfork_coefficient, (1.0, 0.06, omega), sp, branch, rtol=rtol, atol=atol)
    if kind != "ok":
        return
    assert sp is pitchfork  # every SP_WILD is refused
    assert set(nf) == {
        "criticality_coefficient",
        "criticality_coefficient_error",
        "normal_form_criticality",
    }
    c, err, verdict = (
        nf[k]
        for k in (
            "criticality_coefficient",
            "criticality_coefficient_error",
            "normal_form_criticality",
        )
    )
    if c is None:
        assert verdict.startswith("undetermined")
        return
    assert math.isfinite(err) and err >= 0
    assert verdict == (
        "undecided" if abs(c) <= 2 * err else "supercritical" if c > 0 else "subcritical"
    )


# -------------------------------------------------------------------- files, CLI


@settings(FUZZ, max_examples=150)
@given(
    data=st.binary(max_size=400),
    suffix=st.sampled_from([".json", ".npz"]),
    prefix=st.sampled_from([b"", b'{"points": [', b"PK\x03\x04", b'{"vary": "beta"}']),
)
def test_branch_load(tmp_path_factory, data, suffix, prefix):
    f = tmp_path_factory.getbasetemp() / f"fuzz{suffix}"
    f.write_bytes(prefix + data)
    kind, b = call(Branch.load, f, names=(f.name,))
    if kind == "ok":
        assert isinstance(b, Branch)


def _run_cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def _text(x):
    return x if isinstance(x, str) else repr(float(x)) if isinstance(x, float) else str(x)


CLI_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.floats(0.5, 3.0),
    st.sampled_from(["nan", "inf", "-inf", "-1", "0", "1e400", "abc", "", "1,5", "0x10"]),
)


@settings(FUZZ, max_examples=200)
@given(
    command=st.sampled_from(["orbit", "transition", "basins", "continue"]),
    a=CLI_VALUE,
    b=CLI_VALUE,
    c=CLI_VALUE,
    d=CLI_VALUE,
    grid=st.sampled_from(["2", "3", "0", "1", "-5", "2.5", "nan", "100000000", "abc", ""]),
    extra=st.sampled_from([[], ["--json"], ["--tol", "inf"], ["--tol", "-1"]]),
)
def test_cli(command, a, b, c, d, grid, extra):
    a, b, c, d = map(_text, (a, b, c, d))
    if command == "orbit":
        argv = [
            "orbit",
            "--beta",
            a,
            "--gamma",
            b,
            "--omega",
            c,
            "--branch",
            "forward",
            "--guess",
            d,
            "0.0",
            *extra,
        ]
    elif command == "transition":
        argv = [
            "transition",
            "--vary",
            "omega",
            "--beta",
            a,
            "--gamma",
            b,
            "--method",
            "asymptotic" if "json" in str(extra) else "hb",
            "--near",
            c,
        ]
    elif command == "basins":
        argv = ["basins", "--beta", a, "--gamma", "1", "--omega", "10", "--grid", grid]
    else:
        argv = [
            "continue",
            "--vary",
            "beta",
            "--from",
            a,
            "--to",
            b,
            "--gamma",
            "0.1",
            "--omega",
            "2",
            "--branch",
            "backward",
            "--max-points",
            "3",
            "--step-max",
            c,
        ]
    STATS["calls"] += 1
    STATS["tests"].add("test_cli")
    with time_limit(CALL_LIMIT_S):
        code, out, err = _run_cli(argv)
    assert code in (0, 1, 2), (argv, code, err)
    assert "Traceback" not in err
    if code == 2:
        assert len(err.strip().splitlines()) == 1 and not out, (argv, out, err)
        assert err.startswith(f"python -m swimcore {command}: "), err
        assert_names_own_flags(command, err)


#: cheap arguments of every command (the --model added after; a model equal to the
#: paper's runs for real, so each is a small computation)
MODEL_RUNS = {
    "orbit": ["--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "backward"],
    "continue": [
        *("--vary", "beta", "--from", "10", "--to", "10.05", "--gamma", "1", "--omega", "10"),
        *("--branch", "backward", "--max-points", "2"),
    ],
    "transition": [
        *("--vary", "omega", "--beta", "1", "--gamma", "0.06", "--near", "2"),
        *("--method", "asymptotic"),
    ],
    "curve": [
        *("--vary", "beta", "--over", "omega", "--from", "10", "--to", "10.1", "--near", "4"),
        *("--gamma", "1", "--max-points", "2"),
    ],
    "atlas": [
        *("--gamma", "1", "--beta", "9.9", "10", "--omega", "9.9", "10", "--grid", "2"),
        *("--workers", "1", "--out", "{tmp}/a.nc"),
    ],
    "basins": ["--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "2"],
    "hb": ["--beta", "1", "--gamma", "0.1", "--omega", "2", "--branch", "backward"],
    "optimize": [
        *("--objective", "speed", "--over", "omega", "--bounds", "2", "3", "--beta", "1"),
        *("--gamma", "0.1", "--branch", "backward", "--grid", "2", "--starts", "1"),
    ],
    "attractors": [
        *("--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "2", "--transient", "20"),
        *("--k-max", "2"),
    ],
    "reproduce": ["--quick", "--out", "{tmp}/rep", "--expect", "{tmp}/missing.json"],
}
#: a model file's numbers: in the range, at its ends, beyond them, not numbers
MODEL_NUMBER = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e-6, 1e6, 5e-7, 2e6, 1e-300, 1e300, -1.0, 0.5, 2.0]),
    st.integers(-(10**20), 10**20),
)
MODEL_KEYS = ("lengths", "stiffness", "magnetization", "magnetization_angle", "drag_ratio",
              "ellipticity")  # fmt: skip


def _toml_number(v):
    if isinstance(v, int):
        return str(v)
    return "nan" if math.isnan(v) else {math.inf: "inf", -math.inf: "-inf"}.get(v, repr(v))


#: the paper's model written other ways (omitted keys, integers, a name)
PAPER_WRITTEN = [
    "",
    "name = 'x'\n",
    "lengths = [1, 1]\n",
    "drag_ratio = 2\nellipticity = 0\n",
    "magnetization = [1.0, 0]\nstiffness = [1]\n",
]


@st.composite
def model_files(draw):
    """(kind, how to make it in a folder): a special file, a file with one key at any
    value, another TOML value, or the paper's model written another way."""
    kind = draw(st.sampled_from(["special", "number", "number", "number", "value", "paper"]))
    if kind == "special":
        return kind, draw(
            # not /dev/zero: in this process, a reader without a bound would take the
            # machine's memory (tests/test_model_input.py reads it in a bounded process)
            st.sampled_from(["fifo", "folder", "missing", "big", "binary", "3"])
        )
    if kind == "paper":
        return kind, draw(st.sampled_from(PAPER_WRITTEN))
    n = draw(st.integers(2, 4))
    key = draw(st.sampled_from(MODEL_KEYS))
    size = {"stiffness": n - 1, "drag_ratio": 0, "ellipticity": 0}.get(key, n)
    head = f"lengths = [{', '.join(['1.0'] * n)}]\n" if key != "lengths" else ""
    if kind == "value":
        value = draw(st.sampled_from(["true", '"1"', "[]", "{}", "[[1.0]]", "1979-05-27"]))
    else:
        value = _toml_number(draw(MODEL_NUMBER))
    if size == 0:
        return kind, f"{head}{key} = {value}\n"
    values = ["1.0"] * size if key != "magnetization" else ["1.0"] + ["0.0"] * (size - 1)
    values[draw(st.integers(0, size - 1))] = value
    return kind, f"{head}{key} = [{', '.join(values)}]\n"


def _make_model(folder, kind, what):
    path = folder / "m.toml"
    if kind != "special":
        path.write_text(what)
        return str(path)
    if what == "fifo":
        os.mkfifo(path)
    elif what == "folder":
        path.mkdir()
    elif what == "big":
        with open(path, "wb") as f:
            f.truncate(1 << 24)
    elif what == "binary":
        path.write_bytes(b"\xff\xfe\x00lengths")
    elif what == "3":
        return what
    return str(path)


class _NotDerived(RuntimeError):
    """The fuzz derives no model: a valid model other than the paper's stops here."""


@settings(FUZZ, max_examples=8)
@given(model=model_files())
@pytest.mark.parametrize("command", sorted(MODEL_RUNS))
def test_cli_model(tmp_path_factory, command, model):
    """Every command's --model with any model file: a run (the paper's model however
    written), or one line naming --model or the file (exit 2), within a time bound; a
    valid model other than the paper's reaches the model cache (exit 1 here: the fuzz
    derives nothing)."""
    from swimcore.model import cache

    tmp = tmp_path_factory.mktemp("model")

    def not_derived(*args, **kwargs):
        raise _NotDerived("not derived in the fuzz")

    path = _make_model(tmp, *model)
    argv = [command, *(a.format(tmp=tmp) for a in MODEL_RUNS[command]), "--model", path]
    STATS["calls"] += 1
    STATS["tests"].add("test_cli_model")
    with pytest.MonkeyPatch.context() as mp, time_limit(CALL_LIMIT_S * 3):
        mp.setenv(cache.ENV, str(tmp / "cache"))
        mp.setattr(cache, "_build", not_derived)
        code, out, err = _run_cli(argv)
    assert "Traceback" not in err, err
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and not out, (argv, out, err)
        assert lines[0].startswith(f"python -m swimcore {command}: "), err
        if model[0] != "paper":
            assert "--model" in lines[0] or "model file" in lines[0] or "--expect" in lines[0]
        assert_names_own_flags(command, err)
    elif code == 1:
        assert "not derived in the fuzz" in err or command in ("orbit", "attractors"), err
    else:
        assert code == 0 and model[0] == "paper", (argv, code, err)


def assert_names_own_flags(command, text):
    """``text`` names only options of ``command``, and none of them by its Python name
    ("give --from/--near" in a command without --near, "step_min must be ..."
    where only --step-max exists)."""
    import re

    flags = _OPTIONS[command]
    text = re.sub(r"unrecognized arguments: .*? \(see --help\)", "", text)  # the user's words
    named = set(re.findall(r"(?<![\w-])--[a-z][a-z-]*", text))
    assert named <= set(flags.values()) | {"--help"}, (text, named - set(flags.values()))
    for dest in flags:
        if "_" in dest:
            assert not re.search(rf"(?<![\w-]){dest}\b", text), (text, dest)


_OPTIONS = {
    name: {a.dest: a.option_strings[-1] for a in p._actions if a.option_strings}
    for a in build_parser()._actions
    if a.choices and isinstance(a.choices, dict)
    for name, p in a.choices.items()
}


# ------------------------------------------------------------------------- count

FUZZ_TESTS = {name for name in dir() if name.startswith("test_") and name != "test_call_count"}


def test_call_count():
    """With every fuzz test of this file run, at least 2,000 generated calls were made."""
    if STATS["tests"] != FUZZ_TESTS:
        pytest.skip(f"only {sorted(STATS['tests'])} of the fuzz tests ran")
    print(
        f"\nfuzz: {STATS['calls']} calls ({STATS['errors']} ValueErrors, "
        f"{STATS['flagged']} flagged failures) in {STATS['seconds']:.1f} s of calls"
    )
    for name in sorted(FUZZ_TESTS):
        if name in STATS:
            print(f"  {name}: {STATS[name][0]} calls, {STATS[name][1]} ValueErrors")
    assert STATS["calls"] >= 2000, STATS["calls"]

"""Every attractor (swimcore.attractors): Fig. 2's period-1 attractors with the
basin shares of Fig. 2(c), and every other type checked by a second method on maps that
have them (the paper's swimmer has only period-1 attractors in reach): a forced damped
pendulum (theta'' + b theta' + sin theta = A cos(w t), the same cylinder as the swimmer's
(theta, phi)) for period-k, tumbling and chaos, a skew rotation for quasi-periodicity."""

import itertools
import json
import math
import subprocess
import sys

import numba
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

import swimcore
from swimcore import Params, find_orbit
from swimcore.maps.attractors import StroboscopicMap, SwimmerMap, attractors, lyapunov_exponent
from swimcore.maps.basins import basins

FIG2A, FIG2B = Params(1.1, 1.0, 2.5), Params(10.0, 1.0, 10.0)

# ------------------------------------------------------------------ the pendulum
B, W = 0.5, 2.0 / 3.0  # Baker and Gollub's damping and drive frequency
T = 2 * math.pi / W
STEPS = 400  # RK4 steps per period: the map to ~1e-8 of the flow's


@numba.njit(cache=True)
def _accel(t, th, v, A):
    return -B * v - math.sin(th) + A * math.cos(W * t)


@numba.njit(cache=True)
def _period(th, v, A, J):
    """One period of RK4 on the state and on J' = [[0, 1], [-cos theta, -b]] J."""
    h = T / STEPS
    t = 0.0
    J[0, 0], J[0, 1], J[1, 0], J[1, 1] = 1.0, 0.0, 0.0, 1.0
    for _ in range(STEPS):
        a1 = _accel(t, th, v, A)
        a2 = _accel(t + h / 2, th + h / 2 * v, v + h / 2 * a1, A)
        a3 = _accel(t + h / 2, th + h / 2 * (v + h / 2 * a1), v + h / 2 * a2, A)
        a4 = _accel(t + h, th + h * (v + h / 2 * a2), v + h * a3, A)
        ths = (th, th + h / 2 * v, th + h / 2 * (v + h / 2 * a1), th + h * (v + h / 2 * a2))
        for col in range(2):
            p, q = J[0, col], J[1, col]
            l1 = (q, -math.cos(ths[0]) * p - B * q)
            l2 = (
                q + h / 2 * l1[1],
                -math.cos(ths[1]) * (p + h / 2 * l1[0]) - B * (q + h / 2 * l1[1]),
            )
            l3 = (
                q + h / 2 * l2[1],
                -math.cos(ths[2]) * (p + h / 2 * l2[0]) - B * (q + h / 2 * l2[1]),
            )
            l4 = (q + h * l3[1], -math.cos(ths[3]) * (p + h * l3[0]) - B * (q + h * l3[1]))
            J[0, col] = p + h / 6 * (l1[0] + 2 * l2[0] + 2 * l3[0] + l4[0])
            J[1, col] = q + h / 6 * (l1[1] + 2 * l2[1] + 2 * l3[1] + l4[1])
        th, v = (
            th + h / 6 * (v + 2 * (v + h / 2 * a1) + 2 * (v + h / 2 * a2) + (v + h * a3)),
            v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4),
        )
        t += h
    return th, v


@numba.njit(cache=True, parallel=True)
def _pendulum_paths(Z, n, A, out):
    for i in numba.prange(Z.shape[0]):
        J = np.empty((2, 2))
        th, v = Z[i, 0], Z[i, 1]
        out[0, i, 0], out[0, i, 1] = th, v
        for k in range(1, n + 1):
            th, v = _period(th, v, A, J)
            out[k, i, 0], out[k, i, 1] = th, v


class Pendulum(StroboscopicMap):
    def __init__(self, A):
        self.A = A

    def paths(self, Z, n):
        Z = np.ascontiguousarray(Z, dtype=float)
        out = np.empty((n + 1, Z.shape[0], 2))
        _pendulum_paths(Z, n, self.A, out)
        return out

    def linear(self, z):
        J = np.empty((2, 2))
        th, v = _period(z[0], z[1], self.A, J)
        return np.array([th, v]), J, -B * T  # Liouville: det = exp(-b T)


def _flow(A, z, periods=1):
    """The pendulum's F^periods by scipy (DOP853): the second method."""

    def f(t, y):
        n = y.size // 2
        return np.concatenate([y[n:], -B * y[n:] - np.sin(y[:n]) + A * np.cos(W * t)])

    y = np.array([z[0], z[1]], float) if np.size(z) == 2 else np.asarray(z, float)
    for _ in range(periods):
        y = solve_ivp(f, (0.0, T), y, method="DOP853", rtol=1e-11, atol=1e-12).y[:, -1]
    return y


@pytest.mark.parametrize("A,kind,k", [(1.07, "period-k", 2), (1.35, "tumbling", 1)])
def test_periodic_attractors_confirmed_by_scipy_newton(A, kind, k):
    """Period-2 and tumbling (theta advancing 2 pi per period) attractors of the pendulum:
    each point, winding and leading multiplier against fsolve on scipy's F^k (winding
    from its unwrapped theta, the multiplier from its finite-difference Jacobian), and
    the product of the multipliers against Liouville's exp(-b k T)."""
    r = attractors(fmap=Pendulum(A), grid=(6, 6))
    assert r.attractors and {a.type for a in r.attractors} == {kind}
    assert sum(a.count for a in r.attractors) == 36
    for a in r.attractors:
        assert a.k == k
        z = a.points[0]
        m = round(a.winding * k)

        def g(u):
            y = _flow(A, u, k)
            return [math.remainder(y[0] - u[0], 2 * math.pi), y[1] - u[1]]

        u = fsolve(g, z + 1e-4, xtol=1e-12)
        assert np.max(np.abs(np.array(g(u)))) < 1e-9
        assert abs(math.remainder(u[0] - z[0], 2 * math.pi)) < 1e-6 and abs(u[1] - z[1]) < 1e-6
        assert round((_flow(A, u, k)[0] - u[0]) / (2 * math.pi)) == m
        assert (m != 0) == (kind == "tumbling")
        h = 1e-6
        D = np.array(
            [(_flow(A, u + h * e, k) - _flow(A, u - h * e, k)) / (2 * h) for e in np.eye(2)]
        ).T
        lead = max(np.linalg.eigvals(D), key=abs)
        assert abs(a.multipliers[0] - lead) < 1e-4 * abs(lead)
        assert np.prod(a.multipliers).real == pytest.approx(math.exp(-B * k * T), rel=1e-6)


def _benettin(A, z, periods, d0=1e-8):
    """The largest Lyapunov exponent per period by two trajectories (scipy), the
    separation renormalised to d0 every period, and its standard error over 10 blocks."""
    z = np.asarray(z, float)
    w = z + np.array([d0, 0.0])
    logs = []
    for _ in range(periods):
        y = _flow(A, np.array([z[0], w[0], z[1], w[1]]))
        z, w = y[[0, 2]], y[[1, 3]]
        d = w - z
        g = math.hypot(*d)
        logs.append(math.log(g / d0))
        w = z + d * (d0 / g)
    logs = np.array(logs)
    return logs.mean(), logs.reshape(10, -1).mean(axis=1).std(ddof=1) / math.sqrt(10)


def test_chaotic_exponent_agrees_with_two_trajectory_scipy():
    """The chaotic pendulum (A = 1.5): one chaotic attractor; its exponent from the
    variational equations against a two-trajectory Benettin estimate with solve_ivp."""
    r = attractors(fmap=Pendulum(1.5), grid=(3, 3), record=200, lyapunov_periods=1000)
    assert [a.type for a in r.attractors] == ["chaotic"] and r.attractors[0].count == 9
    a = r.attractors[0]
    ref, ref_err = _benettin(1.5, a.points[-1], 100)
    assert a.exponent > 0.5 and ref > 0.5
    assert abs(a.exponent - ref) < 3 * math.hypot(a.exponent_error, ref_err)


@pytest.mark.parametrize("params,branch", [(FIG2B, "forward"), (FIG2B, "backward")])
def test_swimmer_exponent_clearly_negative(params, branch):
    """On the swimmer, near a stable orbit: the exponent from the variational equations,
    a two-trajectory estimate with solve_ivp on the generated right-hand side, and the
    orbit's log spectral radius (symmetric shooting) are one number."""
    from generated.model import rhs

    o = find_orbit(params, branch)
    z0 = o.z0 + 1e-3
    lam, _err, _ = lyapunov_exponent(SwimmerMap(params), z0, periods=20, blocks=4)

    def f(t, y):
        a = rhs(t, y[0], y[1], *params.as_tuple())
        b = rhs(t, y[2], y[3], *params.as_tuple())
        return [a[0], a[1], b[0], b[1]]

    z, w, logs = z0.copy(), z0 + np.array([1e-7, 0.0]), []
    for _ in range(20):
        y = solve_ivp(
            f, (0.0, params.period), np.r_[z, w], method="DOP853", rtol=1e-11, atol=1e-13
        ).y[:, -1]
        z, d = y[:2], y[2:] - y[:2]
        logs.append(math.log(np.hypot(*d) / 1e-7))
        w = z + d * (1e-7 / np.hypot(*d))
    ref = np.mean(logs[8:])
    assert lam < -1 and abs(lam - o.log_spectral_radius) < 0.02
    assert abs(ref - o.log_spectral_radius) < 1e-3


class SkewRotation(StroboscopicMap):
    """theta -> theta + 2 pi rho (rho the golden mean), phi -> phi / 2 + sin(theta) / 10:
    every orbit tends to an invariant circle on which theta rotates by rho: quasi-periodic,
    winding rho and largest exponent 0, exactly."""

    RHO = (math.sqrt(5) - 1) / 2

    def paths(self, Z, n):
        out = np.empty((n + 1, *np.shape(Z)))
        out[0] = Z
        for k in range(n):
            th, ph = out[k, :, 0], out[k, :, 1]
            out[k + 1, :, 0] = th + 2 * math.pi * self.RHO
            out[k + 1, :, 1] = ph / 2 + np.sin(th) / 10
        return out

    def linear(self, z):
        J = np.array([[1.0, 0.0], [math.cos(z[0]) / 10, 0.5]])
        return self.paths(np.asarray(z, float)[None], 1)[1, 0], J, math.log(0.5)


def test_quasi_periodic_on_a_known_map():
    r = attractors(fmap=SkewRotation(), grid=(5, 5), transient=40)
    assert [a.type for a in r.attractors] == ["quasi-periodic"] and r.attractors[0].count == 25
    a = r.attractors[0]
    assert abs(a.winding - SkewRotation.RHO) < 1e-12 and abs(a.exponent) < 0.005
    assert r.to_dict()["attractors"][0]["winding"] == a.winding


def test_period_above_the_bound_is_not_classified_and_said():
    """The pendulum's period-4 tumbling attractor (A = 1.47) with k_max = 2: not
    classified, and the coverage says why (the reason names the bound)."""
    r = attractors(
        fmap=Pendulum(1.47), grid=(2, 2), k_max=2, transient=40, record=40, lyapunov_periods=200
    )
    d = r.to_dict()
    assert d["attractors"] == [] and d["coverage"]["not_classified_share"] == 1.0
    assert any("period <= 2" in why for why in d["coverage"]["not_classified"])


# ------------------------------------------------------------------ the swimmer, Fig. 2


def test_fig2_period1_attractors_with_fig2c_basin_shares():
    """Fig. 2(b) (the parameters of Fig. 2(c)): the stable forward and backward orbits,
    symmetric, at find_orbit's z0 and multipliers (symmetric shooting), with basins.basins'
    shares on the same grid; Fig. 2(a): the forward orbit alone attracts everything."""
    n = 16
    r = attractors(FIG2B, grid=(n, n))
    b = basins(FIG2B, n, progress=False).fractions()
    assert {a.branch for a in r.attractors} == {"forward", "backward"}
    for a in r.attractors:
        o = find_orbit(FIG2B, a.branch)
        assert a.type == "period-1" and a.symmetric and a.k == 1 and a.winding == 0
        assert abs(math.remainder(a.points[0, 0] - o.z0[0], 2 * math.pi)) < 1e-8
        assert abs(a.points[0, 1] - o.z0[1]) < 1e-8
        assert np.allclose(
            np.sort_complex(a.multipliers), np.sort_complex(o.multipliers), rtol=1e-6, atol=1e-10
        )
        assert a.count / n**2 == b[a.branch]
    assert r.coverage["not_classified_share"] == 0 and r.to_dict()["summary"].startswith(
        "only period-1"
    )
    ra = attractors(FIG2A, grid=(6, 6))
    assert [(a.type, a.branch, a.count) for a in ra.attractors] == [("period-1", "forward", 36)]
    assert not find_orbit(FIG2A, "backward").stable


def test_bad_input_is_one_line():
    for kwargs, word in (
        ({"grid": (1, 4)}, "grid"),
        ({"k_max": 0}, "k_max"),
        ({"tol": -1}, "tol"),
        ({"transient": 2.5}, "transient"),
        ({"theta_range": (1, 0)}, "theta_range"),
        ({"speed": 1}, "speed"),
    ):
        with pytest.raises(ValueError, match=word) as e:
            attractors(FIG2A, **kwargs)
        assert "\n" not in str(e.value)
    with pytest.raises(ValueError, match="one of them"):
        attractors(FIG2A, fmap=Pendulum(1.0))
    with pytest.raises(ValueError, match="fmap"):
        attractors(fmap="pendulum")


def test_cli_json_and_usage_errors(capsys):
    from swimcore.cli import main

    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "swimcore",
            "attractors",
            "--beta",
            "1.1",
            "--gamma",
            "1",
            "--omega",
            "2.5",
            "--grid",
            "4",
            "4",
            "--json",
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert [(a["type"], a["branch"], a["basin_share"]) for a in d["attractors"]] == [
        ("period-1", "forward", 1.0)
    ]
    assert d["coverage"]["grid"] == [4, 4] and d["coverage"]["k_max"] == 8
    for bad, flag in (
        (("--grid", "1", "4"), "--grid"),
        (("--k-max", "0"), "--k-max"),
        (("--tol", "0"), "--tol"),
        (("--omega", "-1"), "--omega"),
    ):
        args = {"--beta": "1.1", "--gamma": "1", "--omega": "2.5", bad[0]: bad[1:]}
        argv = ["attractors"] + [w for k, v in args.items() for w in [k, *np.atleast_1d(v)]]
        assert main(argv) == 2
        out, err = capsys.readouterr()
        assert out == "" and len(err.splitlines()) == 1 and flag in err


# ------------------------------------------------------------------ over parameters


@pytest.mark.slow
def test_attractor_atlas_local_pool_and_dask_agree_with_single_points(tmp_path):
    from distributed import Client, LocalCluster

    kw = dict(
        gamma=1.0,
        beta=(1.1, 10.0),
        omega=(2.5, 10.0),
        grid=(2, 2),
        tile=(1, 2),
        basin_grid=(4, 4),
        progress=False,
    )
    local = swimcore.attractor_atlas(workers=2, **kw)
    with (
        LocalCluster(
            n_workers=1, threads_per_worker=1, processes=True, dashboard_address=":0"
        ) as cluster,
        Client(cluster) as client,
    ):
        dask = swimcore.attractor_atlas(scheduler=client, out=tmp_path / "a.nc", **kw)
    for (jb, beta), (io, omega) in itertools.product(
        enumerate(local.beta.values), enumerate(local.omega.values)
    ):
        r = attractors(Params(beta, 1.0, omega), grid=(4, 4))
        shares = {a.branch: a.count / 16 for a in r.attractors}
        for ds in (local, dask):
            assert int(ds.n_period_1[jb, io]) == int(ds.n_attractors[jb, io]) == len(r.attractors)
            assert float(ds.share_forward[jb, io]) == shares.get("forward", 0.0)
            assert float(ds.share_backward[jb, io]) == shares.get("backward", 0.0)
            assert float(ds.share_not_classified[jb, io]) == 0.0
    assert local.attrs["types_found"] == "period-1" == dask.attrs["types_found"]


class SlowNode(StroboscopicMap):
    """theta -> theta / 2, phi -> 0.99 phi: one attractor, (0, 0), multipliers 1/2 and
    0.99, approached too slowly to recur within a short transient."""

    def paths(self, Z, n):
        out = np.empty((n + 1, *np.shape(Z)))
        out[0] = Z
        for k in range(n):
            out[k + 1] = out[k] * np.array([0.5, 0.99])
        return out

    def linear(self, z):
        J = np.diag([0.5, 0.99])
        return np.asarray(z, float) @ J, J, math.log(0.5 * 0.99)


def test_a_slowly_reached_orbit_is_one_attractor():
    """Trajectories that have not settled after the transient fall into several groups
    (their clouds do not overlap), each contracting to the same orbit: one attractor with
    every initial condition, not one attractor listed per group."""
    r = attractors(fmap=SlowNode(), grid=(4, 4), transient=40, record=100, lyapunov_periods=200)
    assert len(r.attractors) == 1 and r.attractors[0].count == 16
    a = r.attractors[0]
    assert a.type == "period-1" and np.allclose(a.points, 0, atol=1e-12)
    assert np.allclose(sorted(np.abs(a.multipliers)), [0.5, 0.99], rtol=1e-12)


class SlowDrift(StroboscopicMap):
    """theta -> theta - 0.003 sin(theta), phi -> phi / 2: one attractor, (0, 0) with
    multipliers 0.997 and 1/2, approached too slowly for the transient; Newton from far
    off finds the unstable orbit theta = pi."""

    def paths(self, Z, n):
        out = np.empty((n + 1, *np.shape(Z)))
        out[0] = Z
        for k in range(n):
            out[k + 1, :, 0] = out[k, :, 0] - 0.003 * np.sin(out[k, :, 0])
            out[k + 1, :, 1] = out[k, :, 1] / 2
        return out

    def linear(self, z):
        J = np.diag([1 - 0.003 * math.cos(z[0]), 0.5])
        return self.paths(np.asarray(z, float)[None], 1)[1, 0], J, math.log(J[0, 0] / 2)


def test_a_slow_transient_is_not_quasi_periodic():
    """The largest exponent of a slow transient (log 0.997) lies within the zero band:
    it is not quasi-periodic; it is the period-1 attractor where Newton confirms
    the orbit it approaches, and otherwise not classified, saying it still drifts."""
    r = attractors(
        fmap=SlowDrift(), grid=(7, 3), theta_range=(-3, 3), record=200, lyapunov_periods=200
    )
    assert [a.type for a in r.attractors] == ["period-1"]
    a = r.attractors[0]
    assert np.allclose(a.points, 0, atol=1e-9)
    assert np.allclose(sorted(np.abs(a.multipliers)), [0.5, 0.997], rtol=1e-9)
    left = r.coverage["not_classified"]
    assert list(left) == [next(w for w in left if "still drifting" in w)]
    assert a.count / 21 + left[next(iter(left))] == pytest.approx(1.0)


def test_newton_on_f_k_at_a_shorter_orbit_reports_its_own_period():
    """Newton on F^2 from two points near a fixed point converges to it twice over: a
    period-1 attractor with the multipliers of F (not period-k, k = 2, with their
    squares)."""
    from swimcore.maps.attractors import _confirm, search_settings

    a = _confirm(SlowNode(), 2, 0, np.array([[0.1, 0.1], [0.05, 0.099]]), search_settings(), {})
    assert (a.type, a.k) == ("period-1", 1) and a.points.shape == (1, 2)
    assert np.allclose(sorted(np.abs(a.multipliers)), [0.5, 0.99], rtol=1e-12)


def test_a_recurrence_tol_below_rounding_finds_no_spurious_period():
    # tol = 1e-15 must not report the backward fixed point as "period-5" and "period-6"
    # attractors (its points equal to 1e-15), splitting its basin share (hostile test)
    r = swimcore.attractors(swimcore.Params(10.0, 1.0, 10.0), grid=(3, 3), tol=1e-15)
    d = r.to_dict()
    assert {a["type"] for a in d["attractors"]} == {"period-1"}
    branches = [a["branch"] for a in d["attractors"]]
    assert len(branches) == len(set(branches))
    for a in d["attractors"]:
        o = swimcore.find_orbit(swimcore.Params(10.0, 1.0, 10.0), a["branch"])
        assert np.allclose(np.cos(a["points"][0][0] - o.z0[0]), 1.0, atol=1e-12)


@pytest.mark.slow
def test_atlas_command_attractors(tmp_path):
    """python -m swimcore atlas --attractors N: the attractor atlas, each point's shares
    those of swimcore.attractors there on the N x N grid (the direct call); usage errors
    (exit 2, one line) name the flags."""
    out = tmp_path / "a.nc"
    cmd = [
        sys.executable,
        "-m",
        "swimcore",
        "atlas",
        "--gamma",
        "1",
        "--beta",
        "10",
        "11",
        "--omega",
        "10",
        "11",
        "--grid",
        "2",
        "2",
        "--attractors",
        "4",
        "--out",
        str(out),
    ]
    r = subprocess.run([*cmd, "--json"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["kind"] == "attractors" and d["types_found"] == "period-1"
    import xarray as xr

    with xr.open_dataset(out) as ds:
        for b, w in itertools.product((10.0, 11.0), (10.0, 11.0)):
            sh = {
                a.branch: a.count / 16
                for a in attractors(Params(b, 1.0, w), grid=(4, 4)).attractors
            }
            for branch in ("forward", "backward"):
                assert float(ds[f"share_{branch}"].sel(beta=b, omega=w)) == pytest.approx(
                    sh.get(branch, 0.0), abs=1e-12
                )
    for extra, flag in (
        (["--attractors", "1"], "--attractors"),
        (["--attractors", "4", "--basins", "4"], "--basins"),
    ):
        r = subprocess.run(
            cmd[:6] + extra + ["--out", str(tmp_path / "b.nc")],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert r.returncode == 2 and r.stdout == ""
        assert len(r.stderr.strip().splitlines()) == 1 and flag in r.stderr

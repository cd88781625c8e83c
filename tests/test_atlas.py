"""The stability atlas (swimcore/maps/atlas.py): local processes against a real dask
LocalCluster, a worker killed mid-run, an interrupted run resumed, agreement with
find_orbit and with the continued pitchfork curve, the NetCDF form, the basin shares."""

import contextlib
import gc
import importlib
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np
import pytest

xr = pytest.importorskip("xarray")
distributed = pytest.importorskip("distributed")

from swimcore import find_orbit  # noqa: E402
from swimcore.maps.atlas import atlas, basin_atlas  # noqa: E402
from swimcore.maps.grid import NOT_ATTEMPTED  # noqa: E402
from swimcore.model.params import Params  # noqa: E402

A = importlib.import_module("swimcore.maps.atlas")  # the module (swimcore.atlas is the function)
T = importlib.import_module("swimcore.maps.tiles")  # one tile's computation
ROOT = Path(__file__).resolve().parents[1]
#: a small window around the paper's Fig. 3(a) (gamma = 0.1): the backward orbit turns
#: stable through the pitchfork as beta grows
SMALL = dict(gamma=0.1, beta=(0.6, 2.2), omega=(2.0, 12.0), grid=(10, 8), tile=(5, 4))


def _same(a, b, atol=1e-8):
    """Every data variable equal (NaN where NaN) to atol."""
    assert set(a.data_vars) == set(b.data_vars)
    for name in a.data_vars:
        x, y = a[name].values, b[name].values
        if x.dtype.kind == "f":
            assert np.array_equal(np.isnan(x), np.isnan(y)), name
            np.testing.assert_allclose(
                x[~np.isnan(x)], y[~np.isnan(y)], rtol=0, atol=atol, err_msg=name
            )
        else:
            np.testing.assert_array_equal(x, y, err_msg=name)


@pytest.fixture(scope="module")
def reference():
    """The small atlas in this process (workers=0): what every other run must give."""
    return atlas(**SMALL, workers=0, progress=False)


@pytest.fixture(scope="module")
def reference22():
    """The same with 2 x 2 tiles (20 of them): the runs that are interrupted."""
    return atlas(**dict(SMALL, tile=(2, 2)), workers=0, progress=False)


@pytest.fixture(scope="module")
def cluster():
    from distributed import Client, LocalCluster

    with (
        LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=40,
        ) as c,
        Client(c) as client,
    ):
        yield c, client


def test_dataset_form(reference, tmp_path):
    ds = reference
    assert ds.beta.size == 10 and ds.omega.size == 8 and "gamma" not in ds.dims
    for b in ("forward", "backward"):
        for k in (
            "converged",
            "stable",
            "log_spectral_radius",
            "V",
            "X",
            "theta_amplitude",
            "phi_amplitude",
            "status",
        ):
            assert ds[f"{b}_{k}"].dims == ("beta", "omega")
        assert ds[f"{b}_converged"].values.all()  # nothing hard in this window
    assert ds.forward_stable.values.all()  # the forward orbit always is
    assert ds.backward_stable.values.any() and not ds.backward_stable.values.all()
    # stable <=> log spectral radius < 0; asymmetric orbits forced exactly where the
    # backward orbit is stable (subcritical pitchfork: two saddles beside a stable node)
    np.testing.assert_array_equal(
        ds.backward_stable.values, ds.backward_log_spectral_radius.values < 0
    )
    np.testing.assert_array_equal(ds.asymmetric_exist.values == 1, ds.backward_stable.values)
    for key in (
        "software_version",
        "setting_tol",
        "setting_rtol",
        "setting_atol",
        "asymmetric_detection",
        "gammas",
        "fingerprint",
    ):
        assert key in ds.attrs
    out = tmp_path / "a.nc"
    ds.to_netcdf(out, engine="scipy")
    back = xr.open_dataset(out, engine="scipy")
    assert back.forward_converged.dtype == bool
    _same(ds, back, atol=0)
    back.close()


@pytest.mark.slow
def test_local_processes_and_local_cluster_agree(reference, cluster, tmp_path):
    _, _client = cluster
    t0 = time.perf_counter()
    local = atlas(**SMALL, workers=2, progress=False)
    t1 = time.perf_counter()
    remote = atlas(
        **SMALL, scheduler=cluster[0].scheduler_address, progress=False, out=tmp_path / "remote.nc"
    )
    t2 = time.perf_counter()
    print(f"local pool {t1 - t0:.1f} s, LocalCluster {t2 - t1:.1f} s")
    _same(reference, local)
    _same(reference, remote)
    assert remote.attrs["run_on"] == "dask.distributed"
    assert (tmp_path / "remote.nc").exists() and not (tmp_path / "remote.nc.tiles").exists()


def test_dying_worker_loses_nothing(reference22, cluster, tmp_path):
    _c, client = cluster
    spec = dict(SMALL, tile=(2, 2))  # 20 tiles
    ref = reference22
    tiles = tmp_path / "tiles"
    result = {}

    def run():
        result["ds"] = atlas(
            **spec, scheduler=client, progress=False, checkpoint=tiles, keep_tiles=True
        )

    th = threading.Thread(target=run)
    th.start()
    # kill a worker while it holds a tile: poll for that moment (the scheduler's view can
    # be empty between two tiles, and a tile of the compiled walk takes milliseconds, so
    # the first busy worker is taken, before or after the first tile is written)
    deadline = time.time() + 60
    busy, done_at_kill = [], 0
    while time.time() < deadline:
        busy = [w for w, keys in client.processing().items() if keys]
        done_at_kill = len(list(tiles.glob("*.npz")))
        if busy or done_at_kill == 20:
            break
        time.sleep(0.002)
    assert busy and done_at_kill < 20, (busy, done_at_kill)
    os.kill(client.run(os.getpid, workers=[busy[0]])[busy[0]], signal.SIGKILL)
    th.join(120)
    assert not th.is_alive()
    ds = result["ds"]
    for b in ("forward", "backward"):
        assert not (ds[f"{b}_status"].values == NOT_ATTEMPTED).any()
    assert len(list(tiles.glob("*.npz"))) == 20
    _same(ref, ds)


@pytest.mark.slow
def test_dying_local_process_loses_nothing(reference22, tmp_path):
    psutil = pytest.importorskip("psutil")
    spec = dict(SMALL, tile=(2, 2))
    tiles = tmp_path / "tiles"
    result = {}

    def run():
        result["ds"] = atlas(**spec, workers=2, progress=False, checkpoint=tiles, keep_tiles=True)

    th = threading.Thread(target=run)
    th.start()
    deadline = time.time() + 60
    while not list(tiles.glob("*.npz")) and time.time() < deadline:
        time.sleep(0.005)
    workers = [
        p
        for p in psutil.Process().children(recursive=True)
        if "spawn_main" in " ".join(p.cmdline())
    ]
    assert workers and len(list(tiles.glob("*.npz"))) < 20
    workers[0].kill()
    th.join(120)
    assert not th.is_alive()
    assert len(list(tiles.glob("*.npz"))) == 20
    _same(reference22, result["ds"])


def test_interrupted_run_resumes(reference22, tmp_path):
    out = tmp_path / "atlas.nc"
    tiles = Path(str(out) + ".tiles")
    cmd = [
        sys.executable,
        "-m",
        "swimcore",
        "atlas",
        "--gamma",
        "0.1",
        "--beta",
        "0.6",
        "2.2",
        "--omega",
        "2",
        "12",
        "--grid",
        "10",
        "8",
        "--tile",
        "2",
        "2",
        "--workers",
        "1",
        "--out",
        str(out),
        "--json",
    ]
    # in a session of its own: killed, nothing it started outlives it (a worker process or
    # multiprocessing's resource tracker did, orphaned, before --workers 1 ran in-process)
    proc = subprocess.Popen(
        cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True
    )
    deadline = time.time() + 90
    while len(list(tiles.glob("*.npz"))) < 3 and time.time() < deadline and proc.poll() is None:
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)  # the hardest interruption
    proc.wait(30)
    assert _group(proc.pid) == []
    done = len(list(tiles.glob("*.npz")))
    assert 3 <= done < 20 and not out.exists()
    ds = atlas(**dict(SMALL, tile=(2, 2)), workers=0, progress=False, out=out, resume=True)
    assert ds.attrs["tiles_reused"] == done and ds.attrs["tiles"] == 20
    _same(reference22, ds)
    assert out.exists() and not tiles.exists()
    # a checkpoint of another grid is refused, not mixed in
    from swimcore.maps.atlas import Checkpoint

    Checkpoint(tiles, {"key": "a", "spec": {}}, resume=False)
    with pytest.raises(ValueError, match="another grid"):
        atlas(**SMALL, workers=0, progress=False, out=out, resume=True)


def _group(pgid):
    """The live processes of process group ``pgid``."""
    psutil = pytest.importorskip("psutil")
    out = []
    for p in psutil.process_iter(["pid", "status"]):
        try:
            if os.getpgid(p.pid) == pgid and p.info["status"] != psutil.STATUS_ZOMBIE:
                out.append(p.pid)
        except (ProcessLookupError, psutil.Error):
            pass
    return out


@pytest.mark.slow
def test_only_worker_dying_gives_up_and_resumes(reference22, tmp_path, monkeypatch):
    # a dask run whose only worker dies gives up (to be resumed), not wait silently forever
    from distributed import Client, LocalCluster

    monkeypatch.setattr(importlib.import_module("swimcore.maps.runner"), "NO_WORKER_TIMEOUT_S", 4.0)
    spec = dict(SMALL, tile=(2, 2))
    tiles = tmp_path / "tiles"
    result = {}
    with (
        LocalCluster(n_workers=0, processes=True, dashboard_address=":0", silence_logs=40) as c,
        Client(c) as client,
    ):
        env = dict(
            os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])
        )
        worker = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "distributed.cli.dask_worker",
                c.scheduler_address,
                "--no-nanny",
                "--nthreads",
                "1",
            ],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        try:
            client.wait_for_workers(1, timeout=60)

            def run():
                with warnings.catch_warnings(record=True) as seen:
                    warnings.simplefilter("always")
                    try:
                        atlas(**spec, scheduler=client, progress=False, checkpoint=tiles)
                    except RuntimeError as exc:
                        result["error"] = (str(exc), time.monotonic())
                result["warnings"] = [(str(w.message), w.category) for w in seen]

            th = threading.Thread(target=run)
            th.start()
            deadline = time.time() + 120
            while not list(tiles.glob("*.npz")) and time.time() < deadline:
                time.sleep(0.01)
            os.killpg(worker.pid, signal.SIGKILL)
            killed = time.monotonic()
            th.join(120)
            assert not th.is_alive()
        finally:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(worker.pid, signal.SIGKILL)
            worker.wait(30)
    gc.collect()  # the client's leftovers finalized here, not inside a later ast.parse
    message, when = result["error"]
    assert "no worker for 4 s" in message and "resume" in message
    assert 4.0 <= when - killed < 30
    assert [m for m, cat in result["warnings"] if cat is RuntimeWarning and "no worker" in m], (
        result["warnings"]
    )
    done = len(list(tiles.glob("*.npz")))
    assert 1 <= done < 20
    ds = atlas(**spec, workers=0, progress=False, checkpoint=tiles, resume=True)
    assert ds.attrs["tiles_reused"] == done
    _same(reference22, ds)


def test_floquet_signs_match_the_determinant():
    """Sign of the leading multiplier and sign det(I - M), from the log form, against
    det(I - M) in 50-digit arithmetic for multipliers far beyond the float range (the
    atlas crashed on int(np.sign(nan)) where a stable orbit's multipliers underflow)."""
    from types import SimpleNamespace

    import mpmath

    from swimcore.dynamics.floquet import LogMonodromy, multipliers
    from swimcore.maps.tiles import floquet_signs

    rng = np.random.default_rng(4)
    checked = {"under": 0, "over": 0, "complex": 0, "negative": 0}
    for _ in range(400):
        P = rng.normal(size=(2, 2))
        s = float(rng.choice([-2000.0, -800.0, -3.0, 0.0, 3.0, 800.0, 2000.0]))
        s += float(rng.normal())
        det_p = float(np.linalg.det(P))
        if det_p <= 0:  # det M = e^(int tr J) > 0: a flow's monodromy
            P[0] *= -1
            det_p = -det_p
        nrm = float(np.linalg.norm(P))
        P, s = P / nrm, s + math.log(nrm)
        L = 2 * s + math.log(det_p / nrm**2)
        mu = multipliers(LogMonodromy(P, s, L))
        orbit = SimpleNamespace(multipliers=mu.values, log_multipliers=mu.log_moduli)
        sign, index = floquet_signs(orbit)
        with mpmath.workdps(50):
            M = mpmath.matrix(P.tolist()) * mpmath.exp(s)
            det = mpmath.det(mpmath.eye(2) - M)
            ev = sorted(mpmath.eig(M)[0], key=lambda z: -abs(z))
        assert index == (1 if det > 0 else -1), (P, s)
        lead = ev[0]
        if abs(mpmath.im(lead)) > 1e-9 * abs(lead):
            assert sign == 0
            checked["complex"] += 1
        elif math.isnan(mu.values[0].real):
            assert sign == 0 and abs(lead) < mpmath.mpf("1e-300")
            checked["under"] += 1
        else:
            assert sign == (1 if mpmath.re(lead) > 0 else -1)
            checked["negative"] += sign < 0
            checked["over"] += math.isinf(mu.values[0].real)
    assert min(checked.values()) >= 5, checked


def test_nonrepresentable_multipliers_do_not_stop_a_tile(monkeypatch):
    # atlas --gamma 0.1 --beta 0.5 6 --omega 1e-4 1e-3 must not end with "cannot convert
    # float NaN to integer" where a converged stable orbit's multipliers underflow
    import dataclasses

    real = T.find_orbit

    def underflowing(p, branch, **kw):
        o = real(p, branch, **kw)
        if branch == "forward" and o.converged:  # as at omega = 1e-3: logs -1458, -81963
            return dataclasses.replace(
                o,
                multipliers=np.full(2, complex(np.nan)),
                log_multipliers=np.array([-1457.6, -81962.8]),
            )
        return o

    monkeypatch.setattr(T, "find_orbit", underflowing)
    settings = dataclasses.asdict(T.Settings())
    # the Python loop of the tile, whose find_orbit is patched (the compiled walk's own
    # underflowing multipliers: tests/test_walk.py)
    out = T.orbit_tile(
        (1.0, np.array([9.9, 10.0]), np.array([9.9, 10.0]), settings), compiled=False
    )
    assert out["forward_converged"].all() and out["backward_converged"].all()
    assert (out["forward_fixed_point_index"] == 1).all()  # both |mu| < 1
    assert (out["forward_leading_multiplier_sign"] == 0).all()  # not determined
    # the backward orbit as before; asymmetric orbits forced as the index says (Fig. 2(b))
    ref = atlas(1.0, beta=(9.9, 10.0), omega=(9.9, 10.0), grid=(2, 2), workers=0, progress=False)
    np.testing.assert_array_equal(
        out["backward_fixed_point_index"], ref.backward_fixed_point_index.values
    )
    np.testing.assert_array_equal(out["asymmetric_exist"], ref.asymmetric_exist.values)


def test_agrees_with_find_orbit(reference):
    rng = np.random.default_rng(9)
    ds = reference
    for _ in range(6):
        jb, io = rng.integers(ds.beta.size), rng.integers(ds.omega.size)
        p = Params(float(ds.beta[jb]), 0.1, float(ds.omega[io]))
        for b in ("forward", "backward"):
            o = find_orbit(p, b)
            assert o.converged
            assert bool(ds[f"{b}_stable"][jb, io]) == o.stable
            assert abs(float(ds[f"{b}_V"][jb, io]) - o.V) < 1e-7
            assert (
                abs(float(ds[f"{b}_log_spectral_radius"][jb, io]) - math.log(o.spectral_radius))
                < 1e-6
            )


def test_agrees_with_the_continued_pitchfork_curve(reference):
    from swimcore.maps.atlas_plot import pitchfork_curves

    ds = reference
    curves = pitchfork_curves(ds, 0.1, points=6)
    assert curves
    w, lam = curves[0]
    assert w[0] <= ds.omega[0] + 1e-9 and w[-1] >= ds.omega[-1] - 1e-9
    cell = float(ds.beta[1] - ds.beta[0])
    curve = np.interp(ds.omega.values, w, lam)
    B = ds.beta.values[:, None]
    above = curve[None, :] < B
    wrong = above != ds.backward_stable.values
    # no point on the wrong side of the curve by more than one grid cell
    assert not (wrong & (np.abs(B - curve[None, :]) > cell)).any()


def test_several_gammas_and_the_cli(tmp_path):
    from swimcore.cli import main

    out, png = tmp_path / "g.nc", tmp_path / "g.png"
    rc = main(
        [
            "atlas",
            "--gamma",
            "0.06",
            "0.1",
            "--beta",
            "0.8",
            "1.8",
            "--omega",
            "2",
            "10",
            "--grid",
            "4",
            "3",
            "--log",
            "omega",
            "--workers",
            "0",
            "--out",
            str(out),
            "--plot",
            str(png),
            "--json",
        ]
    )
    assert rc == 0 and png.stat().st_size > 10_000
    ds = xr.open_dataset(out, engine="scipy")
    assert ds.forward_V.dims == ("gamma", "beta", "omega")
    np.testing.assert_allclose(ds.gamma, [0.06, 0.1])
    np.testing.assert_allclose(ds.omega, np.geomspace(2, 10, 3))
    assert ds.attrs["log_axes"] == "omega"
    ds.close()
    assert main(["atlas", "--gamma", "0.1", "--out", str(tmp_path / "x.txt")]) == 2


def test_asymmetric_orbits_where_the_index_says(tmp_path):
    # Fig. 2(b): beta = 10, gamma = 1, omega = 10, both symmetric orbits stable
    ds = atlas(1.0, beta=(9.9, 10.0), omega=(9.9, 10.0), grid=(2, 2), workers=0, progress=False)
    assert (ds.asymmetric_exist.values == 1).all()
    o = find_orbit(
        Params(10, 1, 10),
        "backward",
        guess=(4.681326216270253, 0.683683925661161),
        method="periodic",
    )
    assert o.converged and abs(o.theta_mean - math.pi) > 0.5
    assert o.spectral_radius > 1  # a saddle: index -1
    # beta = 0.5, omega = 5, gamma = 0.1: the backward orbit a saddle, nothing forced
    ds = atlas(0.1, beta=(0.5, 0.55), omega=(5.0, 5.5), grid=(2, 2), workers=0, progress=False)
    assert (ds.asymmetric_exist.values == 0).all()
    assert (ds.backward_fixed_point_index.values == -1).all()


def test_basin_shares_match_basins(tmp_path):
    from swimcore.maps.basins import basins

    ds = basin_atlas(
        1.0,
        beta=(10.0, 10.5),
        omega=(10.0, 10.5),
        grid=(2, 2),
        basin_grid=6,
        workers=0,
        progress=False,
        out=tmp_path / "b.nc",
    )
    b = basins(
        Params(10.0, 1.0, 10.0),
        grid=6,
        theta_range=(-math.pi, math.pi - 2 * math.pi / 6),
        progress=False,
    )
    fr = b.fractions()
    assert ds.share_forward.values[0, 0] == pytest.approx(fr["forward"])
    assert ds.share_backward.values[0, 0] == pytest.approx(fr["backward"])
    total = (ds.share_forward + ds.share_backward + ds.share_other + ds.share_not_converged).values
    np.testing.assert_allclose(total, 1.0)
    back = xr.open_dataset(tmp_path / "b.nc", engine="scipy")
    _same(ds, back, atol=0)
    back.close()
    json.dumps({k: str(v) for k, v in ds.attrs.items()})


#: the longest an interrupted atlas may take to stop (a tile in flight is abandoned)
STOP_S = 5.0


@pytest.mark.slow
@pytest.mark.parametrize(
    "workers,group",
    [("2", True), ("2", False), ("1", False)],
    ids=["pool-ctrl-c", "pool-kill-int", "in-process"],
)
def test_ctrl_c_stops_the_atlas_within_seconds(tmp_path, workers, group):
    """SIGINT (Ctrl-C: the terminal's whole process group; kill -INT: the main process
    only) once tiles are being finished: exit 130 within STOP_S, one line, no process of
    the run left, the finished tiles kept for --resume."""
    out = tmp_path / "atlas.nc"
    tiles = Path(str(out) + ".tiles")
    cmd = [
        *(sys.executable, "-m", "swimcore", "atlas", "--gamma", "0.1"),
        *("--beta", "0.6", "6", "--omega", "2", "20", "--grid", "40", "--tile", "2", "2"),
        *("--workers", workers, "--out", str(out), "--json"),
    ]
    proc = subprocess.Popen(
        cmd,
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        deadline = time.time() + 240
        while not list(tiles.glob("*.npz")) and time.time() < deadline and proc.poll() is None:
            time.sleep(0.05)
        assert proc.poll() is None and list(tiles.glob("*.npz")), proc.stderr.read()[-2000:]
        t0 = time.monotonic()
        if group:
            os.killpg(proc.pid, signal.SIGINT)
        else:
            proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        stopped = time.monotonic() - t0
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err[-2000:]
    assert stopped < STOP_S, f"stopped {stopped:.1f} s after SIGINT"
    assert err.strip().splitlines()[-1] == "python -m swimcore atlas: interrupted", err[-2000:]
    time.sleep(0.5)
    assert _group(proc.pid) == []
    assert list(tiles.glob("*.npz")) and not out.exists()

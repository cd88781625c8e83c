"""Every input checked, every output honest: one test (or more) per kind of bad input or
dishonest output, each of which fails without its check."""

import json
import math
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from swimcore import Params, find_orbit, flow_map, from_physical, simulate, stroboscopic_map
from swimcore.approximations import harmonic
from swimcore.bifurcations.asymmetric import switch_branches
from swimcore.bifurcations.branches import Branch, continue_branch, transition_numeric
from swimcore.common import outputs
from swimcore.maps.basins import NOT_CONVERGED, OTHER, basins
from swimcore.numerics.continuation import continuation
from swimcore.paper import reproduce

from .limits import time_limit

ROOT = Path(__file__).resolve().parents[1]
P = Params(10.0, 1.0, 10.0)
NAN, INF = math.nan, math.inf


def one_line_error(match, fn, *args, **kwargs):
    with time_limit(30), pytest.raises(ValueError, match=match) as info:
        fn(*args, **kwargs)
    text = str(info.value)
    assert "\n" not in text and "np.float64" not in text and "np.int64" not in text, text
    return text


def cli(*args, cwd=None, timeout=120):
    return subprocess.run(
        [sys.executable, "-m", "swimcore", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=cwd or ROOT,
    )


def assert_usage_error(r, match=None):
    """exit 2, one line on stderr, no traceback, nothing on stdout."""
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert not r.stdout
    if match:
        assert match in lines[0], lines[0]


# ----------------------------------------------------------------- the reported hang


def test_nan_step_bound_does_not_hang():
    # a nan, infinite, zero or negative step bound is refused: with h = min(nan, ...) = nan
    # every corrector fails and h *= 0.5 stays nan, a loop at 100 % CPU
    for name in ("step_max", "step", "step_min"):
        for bad in (NAN, INF, 0.0, -0.1):
            text = one_line_error(
                name, continue_branch, P.replace(beta=1.0), "beta", 2.0, "backward", **{name: bad}
            )
            assert text.startswith(name), text


def test_continuation_driver_validates_its_loop_bounds():
    class Line:  # r(u, lam) = u - lam: the diagonal
        def residual(self, u, lam):
            return u - lam, np.eye(1), -np.ones(1), None

    prob = Line()
    one_line_error("step_max", continuation, prob, [0.0], 0.0, 1.0, step_max=NAN)
    one_line_error("max_points", continuation, prob, [0.0], 0.0, 1.0, max_points=0)
    one_line_error("lam_end", continuation, prob, [0.0], 0.0, NAN)
    one_line_error("step_min", continuation, prob, [0.0], 0.0, 1.0, step_min=1e-300)
    one_line_error("tol", continuation, prob, [0.0], 0.0, 1.0, tol=-1.0)
    with time_limit(10):
        res = continuation(prob, [0.0], 0.0, 1.0, step_max=0.3)
    assert res.stop_reason == "end of the parameter range reached"
    assert abs(res.points[-1].lam - 1.0) < 1e-12


@pytest.mark.slow
def test_cli_step_and_point_bounds():
    base = [
        "continue",
        "--vary",
        "beta",
        "--from",
        "0.5",
        "--to",
        "2",
        "--gamma",
        "0.1",
        "--omega",
        "2",
        "--branch",
        "backward",
    ]
    # the command names its own flags, not the Python argument
    for extra, name in (
        (["--step-max", "nan"], "--step-max"),
        (["--step-max", "0"], "--step-max"),
        (["--step-max", "-1"], "--step-max"),
        (["--max-points", "0"], "--max-points"),
        (["--max-points", "1"], "--max-points"),
    ):
        assert_usage_error(cli(*base, *extra, timeout=60), name)


# ------------------------------------------------- wrong answers reported as fine


def test_infinite_newton_tolerance_is_refused():
    # tol=inf must not pass the starting guess (pi, 0) off as a converged, stable orbit
    for bad in (INF, NAN, 0.0, -1e-10, 1.0):
        one_line_error("^tol", find_orbit, P, "backward", tol=bad)
    o = find_orbit(P, "backward", tol=1e-3)
    assert o.converged and o.residual < 1e-3
    assert np.linalg.norm(stroboscopic_map(P, o.z0)[0] - o.z0) < 1e-2  # an orbit, roughly
    tight = find_orbit(P, "backward")
    assert tight.residual < 1e-10
    assert np.linalg.norm(stroboscopic_map(P, tight.z0)[0] - tight.z0) < 1e-8


@pytest.mark.slow
@pytest.mark.parametrize("method", ["asymptotic", "hb"])
def test_transition_at_gamma0_reports_no_bifurcation(method):
    # at gamma = 0 no "pitchfork of the backward orbit at omega = -0.0000000000" converges
    fn = harmonic.transition_asymptotic if method == "asymptotic" else harmonic.transition_hb
    out = fn(Params(1.0, 0.0, 10.0), "omega", 12.0)
    assert out[-1] is False
    r = cli(
        "transition",
        "--vary",
        "omega",
        "--beta",
        "1",
        "--gamma",
        "0",
        "--method",
        method,
        "--near",
        "12",
    )
    assert r.returncode == 1 and not r.stdout, (r.stdout, r.stderr)
    assert "no pitchfork" in r.stderr and ("domain" in r.stderr or "converge" in r.stderr)
    assert len(r.stderr.strip().splitlines()) == 1
    r = cli(
        "transition",
        "--vary",
        "omega",
        "--beta",
        "1",
        "--gamma",
        "0",
        "--method",
        method,
        "--near",
        "12",
        "--json",
    )
    assert r.returncode == 1 and json.loads(r.stdout)["converged"] is False
    assert json.loads(r.stdout)["type"] is None


@pytest.mark.slow
def test_numeric_transition_not_found_prints_its_json():
    # under --json the object is printed, as hb and asymptotic do: not exit 1 with no stdout
    r = cli(
        "transition",
        "--vary",
        "gamma",
        "--beta",
        "6",
        "--omega",
        "0.5",
        "--method",
        "numeric",
        "--near",
        "1e-12",
        "--json",
    )
    d = json.loads(r.stdout)
    assert r.returncode == 1 and d["type"] is None and d["value"] is None
    assert d["converged"] is False and len(r.stderr.strip().splitlines()) == 1


def test_transition_still_found_where_it_exists():
    lam, ok = harmonic.transition_asymptotic(Params(1.0, 0.06, 12.0), "omega", 12.0)
    assert ok and lam > 0


@pytest.mark.slow
def test_nan_range_end_is_refused():
    # a nan or empty range is refused, not run as "from 0.5 to 0.5: 2 points (end of ...)"
    for bad in (NAN, INF, -INF):
        one_line_error("^to ", continue_branch, Params(0.5, 0.1, 2.0), "beta", bad, "backward")
    one_line_error("^to ", continue_branch, Params(0.5, 0.1, 2.0), "beta", 0.5, "backward")
    one_line_error("^to ", continue_branch, Params(1.0, 0.1, 2.0), "omega", -1.0, "backward")
    base = ["continue", "--vary", "beta", "--gamma", "0.1", "--omega", "2", "--branch", "backward"]
    assert_usage_error(cli(*base, "--from", "0.5", "--to", "nan"), "--to")
    assert_usage_error(cli(*base, "--from", "0.5", "--to", "inf"), "--to")
    assert_usage_error(cli(*base, "--from", "nan", "--to", "2"), "--from")


def test_flow_map_end_time_must_be_positive():
    # t1 = -1 or nan is refused, not answered with z0 unchanged as if it were the flow
    for bad in (-1.0, 0.0, NAN, INF):
        one_line_error("^t1", flow_map, P, (0.1, 0.2), bad)
    one_line_error("^z0", flow_map, P, (NAN, 0.2), 1.0)
    one_line_error("^z0", flow_map, P, (0.1, 0.2, 0.3), 1.0)
    assert not np.allclose(flow_map(P, (0.1, 0.2), 1.0).z, (0.1, 0.2))


def test_basins_chunks_and_labels():
    # chunks=0 is refused: it would compute nothing and return np.empty memory as labels
    one_line_error("^chunks", basins, P, grid=4, chunks=0, progress=False)
    one_line_error("^grid", basins, P, grid=10**6, progress=False)
    one_line_error("^grid", basins, P, grid=1, progress=False)
    one_line_error("^theta_range", basins, P, grid=4, theta_range=(1.0, 1.0), progress=False)
    one_line_error("^phi_range", basins, P, grid=4, phi_range=(0.0, NAN), progress=False)
    one_line_error("^max_periods", basins, P, grid=4, max_periods=0, progress=False)
    one_line_error("^capture", basins, P, grid=4, capture=NAN, progress=False)
    b = basins(P, grid=3, chunks=100, max_periods=50, progress=False)
    valid = {NOT_CONVERGED, OTHER, *range(len(b.attractor_names))}
    assert set(np.unique(b.labels)) <= valid
    assert abs(sum(b.fractions().values()) - 1.0) < 1e-12


@pytest.mark.slow
def test_periodic_method_label_matches_the_orbit_found():
    # --branch forward --method periodic --guess <backward orbit> must not say "forward orbit"
    bwd = find_orbit(P, "backward")
    o = find_orbit(P, "forward", guess=bwd.z0, method="periodic")
    assert not o.converged and not o.stable and "backward side" in o.message
    ok = find_orbit(P, "backward", guess=bwd.z0 + np.array([0.05, 0.0]), method="periodic")
    assert ok.converged and ok.branch == "backward"
    # the label is checked against the mean of the full-period map, computed here anew
    m = flow_map(P, ok.z0, P.period)
    assert abs(math.remainder(m.mean_theta - math.pi, 2 * math.pi)) < 1e-6
    z0 = " ".join(str(v) for v in bwd.z0)
    r = cli(
        "orbit",
        "--beta",
        "10",
        "--gamma",
        "1",
        "--omega",
        "10",
        "--branch",
        "forward",
        "--method",
        "periodic",
        "--guess",
        *z0.split(),
        "--json",
    )
    assert r.returncode == 1 and json.loads(r.stdout)["converged"] is False


def test_unknown_speed_branch_is_refused():
    # asymptotic_speed(p, "sideways") is refused, not answered with the forward speed
    one_line_error("^branch", harmonic.asymptotic_speed, P, "sideways")
    assert harmonic.asymptotic_speed(P, "forward") != harmonic.asymptotic_speed(P, "backward")


# ------------------------------------------------------- tracebacks for user error


def _fast(r, seconds, t0):
    assert time.perf_counter() - t0 < seconds, "the check came after the computation"
    return r


@pytest.mark.slow
@pytest.mark.parametrize("command", ["continue", "basins", "reproduce"])
def test_output_paths_checked_before_computing(command, tmp_path):
    # continue/basins/reproduce check --out first, not compute everything, then raise a traceback
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    args = {
        "continue": [
            "continue",
            "--vary",
            "beta",
            "--from",
            "0.5",
            "--to",
            "2",
            "--gamma",
            "0.1",
            "--omega",
            "2",
            "--branch",
            "backward",
        ],
        "basins": ["basins", "--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "256"],
        "reproduce": ["reproduce"],
    }[command]
    name = {"continue": "b.json", "basins": "b.png", "reproduce": "rep"}[command]
    bad = [tmp_path / "missing" / name, Path("/proc") / name]
    if command == "reproduce":
        bad[0] = a_file / name  # below a file: no folder can be made
        bad.append(a_file)  # a file where a folder is meant
    else:
        bad.append(tmp_path)  # a folder where a file is meant
    for out in bad:
        t0 = time.perf_counter()
        assert_usage_error(_fast(cli(*args, "--out", out), 15, t0), "--out")


@pytest.mark.slow
def test_output_suffix_is_what_gets_written(tmp_path):
    # basins --out bpic must not say "wrote bpic" and write bpic.png
    assert_usage_error(
        cli(
            "basins",
            "--beta",
            "10",
            "--gamma",
            "1",
            "--omega",
            "10",
            "--grid",
            "4",
            "--out",
            tmp_path / "bpic",
        ),
        "must end in",
    )
    assert_usage_error(
        cli(
            "continue",
            "--vary",
            "beta",
            "--from",
            "0.5",
            "--to",
            "2",
            "--gamma",
            "0.1",
            "--omega",
            "2",
            "--branch",
            "backward",
            "--out",
            tmp_path / "b.txt",
        ),
        "must end in",
    )
    r = cli(
        "basins",
        "--beta",
        "10",
        "--gamma",
        "1",
        "--omega",
        "10",
        "--grid",
        "4",
        "--out",
        tmp_path / "b.pdf",
    )
    assert r.returncode == 0 and f"wrote {tmp_path / 'b.pdf'}" in r.stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.pdf"]  # no temporary left
    assert (tmp_path / "b.pdf").read_bytes().startswith(b"%PDF")
    r = cli(
        "basins",
        "--beta",
        "10",
        "--gamma",
        "1",
        "--omega",
        "10",
        "--grid",
        "4",
        "--out",
        tmp_path / "b.png",
    )
    from PIL import Image

    about = json.loads(Image.open(tmp_path / "b.png").info["Title"])  # self-describing
    assert about["grid"] == [4, 4] and about["beta"] == 10 and "fractions" in about


@pytest.mark.slow
def test_continue_out_is_written_atomically(tmp_path):
    out = tmp_path / "b.json"
    r = cli(
        "continue",
        "--vary",
        "beta",
        "--from",
        "0.5",
        "--to",
        "0.7",
        "--gamma",
        "0.1",
        "--omega",
        "2",
        "--branch",
        "backward",
        "--out",
        out,
    )
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["b.json"]
    b = Branch.load(out)
    assert b.vary == "beta" and abs(b.values[-1] - 0.7) < 1e-9


def _branch(n=3):
    return Branch(
        "beta",
        {"gamma": 0.1, "omega": 2.0},
        "backward",
        "symmetric",
        np.linspace(0.5, 0.7, n),
        np.zeros((n, 2)),
        np.full(n, math.pi),
        np.zeros(n),
        np.full((n, 2), 0.5 + 0j),
        np.full(n, 0.5),
        np.ones(n, bool),
        np.full(n, -0.1),
        np.full(n, -0.3),
        [],
        "end of the parameter range reached",
    )


@pytest.mark.parametrize("suffix", [".json", ".npz"])
def test_branch_load_corrupt_files(tmp_path, suffix):
    # a bad file gives one line, not a raw JSONDecodeError / BadZipFile / KeyError traceback
    good = tmp_path / f"good{suffix}"
    _branch().save(good)
    b = Branch.load(good)
    assert len(b) == 3 and b.label == "backward"
    data = good.read_bytes()
    cases = {"truncated": data[: len(data) // 2], "empty": b"", "garbage": b"\x00\xffnot a branch"}
    if suffix == ".json":
        d = json.loads(data)
        cases["no points"] = json.dumps({k: v for k, v in d.items() if k != "points"}).encode()
        cases["a list"] = b"[1, 2, 3]"
        d["points"][0]["z0"] = "x"
        cases["bad value"] = json.dumps(d).encode()
    for what, content in cases.items():
        f = tmp_path / f"{what.replace(' ', '_')}{suffix}"
        f.write_bytes(content)
        one_line_error(str(f.name), Branch.load, f)
    one_line_error("no such branch file", Branch.load, tmp_path / f"missing{suffix}")
    one_line_error("unknown branch file type", Branch.load, tmp_path / "x.txt")


def test_huge_grid_is_refused_before_allocating():
    # --grid 1000000 is refused up front, not allocated until the process dies
    t0 = time.perf_counter()
    r = cli("basins", "--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "1000000")
    assert_usage_error(_fast(r, 15, t0), "grid")


def test_derive_outside_a_source_checkout(tmp_path):
    # python -m derive from a non-editable install must not read README.md in site-packages
    site = tmp_path / "site"
    for pkg in ("derive", "generated"):
        shutil.copytree(ROOT / pkg, site / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    r = subprocess.run(
        [sys.executable, "-m", "derive", "--check"],
        cwd=site,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and not r.stdout
    assert "source checkout" in r.stderr and len(r.stderr.strip().splitlines()) == 1


@pytest.mark.slow
def test_unwritable_numba_cache_switches_caching_off():
    # import swimcore must not raise "cannot cache function 'rhs': no locator available"
    pytest.importorskip("numba.core.caching")
    from numba.core import config

    if not hasattr(config, "CACHE_LOCATOR_CLASSES"):
        pytest.skip("this numba cannot be told to use only NUMBA_CACHE_DIR")
    env = {
        **os.environ,
        "NUMBA_CACHE_LOCATOR_CLASSES": "UserProvidedCacheLocator",
        "NUMBA_CACHE_DIR": "/proc/swimmer-no-cache",
    }
    code = (
        "import swimcore; t = swimcore.simulate(swimcore.Params(1, 1, 1), (0.1, 0), 1, "
        "samples_per_period=2); print(t.success)"
    )
    r = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, timeout=300, cwd=ROOT
    )
    assert r.returncode == 0 and r.stdout.strip() == "True", r.stderr[-2000:]
    assert r.stderr.count("UncachedWarning") == 1, r.stderr[-2000:]
    assert "Traceback" not in r.stderr


# --------------------------------------------------------------- outputs that lie


def test_atomic_folder_keeps_the_previous_output_when_interrupted(tmp_path):
    out = tmp_path / "rep"
    with outputs.atomic_folder(out) as tmp:
        (tmp / "fig.png").write_text("old")
        outputs.write_manifest(tmp, {"mode": "quick"})
    before = {p.name: p.read_text() for p in out.iterdir()}
    with pytest.raises(KeyboardInterrupt), outputs.atomic_folder(out) as tmp:
        (tmp / "fig.png").write_text("new, half written")
        raise KeyboardInterrupt
    assert {p.name: p.read_text() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rep"]  # no temporary left
    assert outputs.read_manifest(out)["complete"] is True
    (out / "fig.png").write_text("tampered")
    with pytest.raises(ValueError, match="differs from the hash"):
        outputs.read_manifest(out)


def _fake_figures(out, cfg, data):
    for name in reproduce.FIGURES:
        for ext in ("png", "pdf"):
            (out / f"{name}.{ext}").write_text(f"{name} {data['mode']}")


def test_reproduce_interrupted_leaves_previous_run(tmp_path, monkeypatch):
    # an interrupted reproduce --out D over an earlier run must not leave old and new files mixed
    monkeypatch.setattr(reproduce, "fig2", _fake_figures)
    for name in reproduce.STEP_NAMES[1:]:  # all but fig2
        monkeypatch.setattr(reproduce, name, lambda out, cfg, data: None)
    monkeypatch.setattr(
        reproduce,
        "claims",
        lambda data: [{"id": "c1", "claim": "one", "verdict": "supported", "evidence": "e"}],
    )
    monkeypatch.setattr(reproduce, "_report", lambda *a: "# report\n")
    out = tmp_path / "D"
    reproduce.reproduce(out, quick=True, progress=False)
    m = outputs.read_manifest(out)
    assert m["complete"] and m["mode"] == "quick" and m["verdicts"] == {"c1": "supported"}
    assert set(m["files"]) >= {"report.md", "verdicts.json", "data.json", "fig2a.png"}
    assert "rtol" in json.dumps(m["tolerances"]) and "fig4" in m["parameters"]
    before = {p.name: p.read_bytes() for p in out.iterdir()}

    def interrupted(out, cfg, data):
        (out / "fig3a.png").write_text("new")
        raise KeyboardInterrupt

    monkeypatch.setattr(reproduce, "fig3", interrupted)
    with pytest.raises(KeyboardInterrupt):
        reproduce.reproduce(out, quick=False, progress=False)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["D"]
    # check() against exact, partial, empty and missing expectations
    exp = tmp_path / "exp.json"
    exp.write_text('{"c1": "supported"}')
    assert reproduce.check(out, exp) == []
    exp.write_text('{"c1": "not supported"}')
    assert reproduce.check(out, exp) == ["claim c1: supported here, not supported in the full run"]
    exp.write_text('{"c1": "supported", "c2": "supported"}')
    assert any("c2" in p and "not checked" in p for p in reproduce.check(out, exp))
    (out / "fig2a.png").unlink()
    assert any("fig2a.png" in p for p in reproduce.check(out, exp))


def test_expect_file_inside_out_is_read_before_the_run(tmp_path, monkeypatch):
    """reproduce --out D --expect D/verdicts.json: the run replaces D, so the expectation
    must be what the file said before it (else the check compares the run with itself)."""
    monkeypatch.setattr(reproduce, "fig2", _fake_figures)
    for name in reproduce.STEP_NAMES[1:]:  # all but fig2
        monkeypatch.setattr(reproduce, name, lambda out, cfg, data: None)
    monkeypatch.setattr(reproduce, "_report", lambda *a: "# report\n")
    verdict = {"v": "not supported"}
    monkeypatch.setattr(
        reproduce,
        "claims",
        lambda data: [{"id": "c1", "claim": "one", "verdict": verdict["v"], "evidence": "e"}],
    )
    out = tmp_path / "D"
    reproduce.reproduce(out, quick=True, progress=False)
    want = reproduce.expectations(out / "verdicts.json")
    verdict["v"] = "supported"
    reproduce.reproduce(out, quick=True, progress=False)
    assert reproduce.check(out, want) == ["claim c1: supported here, not supported in the full run"]
    assert reproduce.check(out, out / "verdicts.json") == []  # read after: vacuous


@pytest.mark.parametrize(
    "content,match",
    [
        (None, "no such file"),
        ("", "empty"),
        ("  \n", "empty"),
        ("{}", "non-empty"),
        ("[1]", "non-empty"),
        ("{not json", "not JSON"),
        ('{"a": "maybe"}', "verdict"),
    ],
)
@pytest.mark.slow
def test_expect_file_must_be_a_full_verdict_set(tmp_path, content, match):
    # --expect fails on an empty or partial file, and on a missing one without a traceback
    f = tmp_path / "v.json"
    if content is not None:
        f.write_text(content)
    one_line_error(match, reproduce.expectations, f)
    t0 = time.perf_counter()
    r = _fast(cli("reproduce", "--quick", "--out", tmp_path / "o", "--expect", f), 15, t0)
    assert_usage_error(r, "--expect")
    assert not (tmp_path / "o").exists()


def test_partial_expectation_fails(tmp_path):
    """A verdict set missing a claim of the run is a problem, not a pass."""
    out = tmp_path / "o"
    with outputs.atomic_folder(out) as tmp:
        _fake_figures(tmp, {}, {"mode": "quick"})
        (tmp / "report.md").write_text("r")
        (tmp / "verdicts.json").write_text('{"a": "supported", "b": "supported"}')
        outputs.write_manifest(tmp, {})
    exp = tmp_path / "v.json"
    exp.write_text('{"a": "supported"}')
    problems = reproduce.check(out, exp)
    assert problems == [f"claim b: no expected verdict in {exp} (it must list every claim)"]
    assert reproduce.check(out, ROOT / "results" / "verdicts.json")  # other claims: problems


def test_committed_verdicts_are_a_full_set():
    want = reproduce.expectations(ROOT / "results" / "verdicts.json")
    assert len(want) >= 7


# ------------------------------------------------------------------ validation gaps


def test_tolerances_and_counts():
    one_line_error("^rtol", find_orbit, P, "backward", rtol=0.0)  # not a ZeroDivisionError
    one_line_error("^rtol", find_orbit, P, "backward", rtol=-1e-10)
    one_line_error("^atol", find_orbit, P, "backward", atol=NAN)
    one_line_error("^max_iter", find_orbit, P, "backward", max_iter=0)
    one_line_error("^max_steps", find_orbit, P, "backward", max_steps=2.5)
    one_line_error("^guess", find_orbit, P, "backward", guess=(1.0, NAN))
    one_line_error("^guess", find_orbit, P, "backward", guess="pi")
    one_line_error("^method", find_orbit, P, "backward", method="multiple")
    one_line_error("^branch", find_orbit, P, None)
    one_line_error("^periods", simulate, P, (0.1, 0.0), INF)  # not an OverflowError
    one_line_error("^periods", simulate, P, (0.1, 0.0), -1)
    one_line_error("^samples_per_period", simulate, P, (0.1, 0.0), 1, samples_per_period=0)
    one_line_error("samples_per_period", simulate, P, (0.1, 0.0), 1e5, samples_per_period=10**5)
    one_line_error("^near", transition_numeric, P, "beta", NAN)
    one_line_error("^near", transition_numeric, P, "beta", 0.0)
    one_line_error("^vary", transition_numeric, P, "delta", 1.0)
    one_line_error("^vary", harmonic.transition_hb, P, "delta", 1.0)
    one_line_error("special_point", switch_branches, _branch(), {"type": "fold"})


def test_params_accepted_alike_and_shown_plainly():
    # find_orbit accepts the tuple that stroboscopic_map accepts (and a dict)
    assert find_orbit((10.0, 1.0, 10.0), "backward").converged
    assert find_orbit({"beta": 10.0, "gamma": 1.0, "omega": 10.0}, "backward").converged
    np.testing.assert_allclose(
        stroboscopic_map((10.0, 1.0, 10.0), (3.0, 0.1))[0], stroboscopic_map(P, (3.0, 0.1))[0]
    )
    one_line_error("params", find_orbit, (1.0, 2.0), "backward")
    one_line_error("keys", find_orbit, {"beta": 1.0}, "backward")
    # a numpy scalar is shown as a plain number, not as "got np.float64(nan)"
    text = one_line_error("^beta", Params, np.float64(NAN), 1.0, 1.0)
    assert text == "beta must be a finite number, got nan"
    assert (
        one_line_error("^omega", Params, 1.0, 1.0, np.float64(-2.0))
        == "omega must be a positive finite number, got -2.0"
    )
    one_line_error("^gamma", Params, 1.0, True, 1.0)
    one_line_error("^gamma", Params, 1.0, "1.0", 1.0)
    one_line_error("^gamma", Params, 1.0, 1j, 1.0)
    one_line_error("unknown parameter", P.replace, delta=1.0)
    one_line_error(
        "^Omega", from_physical, l=1e-5, c_t=1e-3, k=1e-12, h=1e-11, b=0.1, c=0.05, Omega=NAN
    )
    one_line_error(
        "time scale", from_physical, l=1e-200, c_t=1e-200, k=1e200, h=1.0, b=0.1, c=0.05, Omega=1.0
    )


@pytest.mark.slow
def test_cli_never_prints_a_traceback():
    cases = [
        [
            "orbit",
            "--beta",
            "1",
            "--gamma",
            "1",
            "--omega",
            "1",
            "--branch",
            "forward",
            "--tol",
            "inf",
        ],
        [
            "orbit",
            "--beta",
            "1",
            "--gamma",
            "1",
            "--omega",
            "1",
            "--branch",
            "forward",
            "--guess",
            "nan",
            "0",
        ],
        ["orbit", "--beta", "1e400", "--gamma", "1", "--omega", "1", "--branch", "forward"],
        [
            "transition",
            "--vary",
            "omega",
            "--beta",
            "1",
            "--gamma",
            "0.06",
            "--method",
            "hb",
            "--near",
            "-3",
        ],
        [
            "transition",
            "--vary",
            "beta",
            "--beta",
            "1",
            "--gamma",
            "0.06",
            "--omega",
            "2",
            "--method",
            "hb",
            "--near",
            "1",
        ],
        ["basins", "--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "1"],
        ["basins", "--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "2.5"],
    ]
    for args in cases:
        assert_usage_error(cli(*args))


def test_design_citations_name_sections_of_docs_design():
    """The code cites docs/design.md by section; every cited section exists (the notes
    live in the project, not in a DESIGN.md outside it)."""
    import re

    design = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")
    sections = set(re.findall(r"^## (.+)$", design, flags=re.M))
    assert {"Conventions", "Symmetry", "Interfaces", "Validation and outputs"} <= sections
    cited = set()
    for f in [*ROOT.glob("swimcore/**/*.py"), *ROOT.glob("derive/**/*.py")]:
        text = " ".join(f.read_text(encoding="utf-8").split())
        for name in re.findall(r"docs/design\.md, '([^']+)'", text):
            cited.add(name)
            assert name in sections, f"{f.name} cites docs/design.md, '{name}': no such section"
    assert cited


def test_harmonic_balance_orbit_arguments():
    from swimcore.approximations.hbnum import harmonic_balance_orbit

    one_line_error("^n_harmonics", harmonic_balance_orbit, P, 0)
    one_line_error("^n_harmonics", harmonic_balance_orbit, P, 10**9)
    one_line_error("^n_harmonics", harmonic_balance_orbit, P, NAN)
    one_line_error("^branch", harmonic_balance_orbit, P, 2, branch="sideways")
    one_line_error("^model", harmonic_balance_orbit, P, 2, model="eq5")
    one_line_error("^tol", harmonic_balance_orbit, P, 2, tol=INF)
    one_line_error("^guess", harmonic_balance_orbit, P, 2, guess=[1.0, 2.0])
    sol = harmonic_balance_orbit(Params(1.0, 0.06, 12.0), 3)
    assert sol.converged


def test_speed_optimum_arguments():
    from swimcore.bifurcations.speed import optimum

    one_line_error("^quantity", optimum, _branch(), "W")
    one_line_error("^sign", optimum, _branch(), "V", sign=2)
    one_line_error("^xatol", optimum, _branch(), "V", xatol=NAN)
    one_line_error("^rtol", optimum, _branch(), "V", rtol=0.0)
    one_line_error("^branch_result", optimum, None, "V")


@pytest.mark.slow
@pytest.mark.parametrize("omega", [5e-324, 1e-320, 1e-310])
def test_an_omega_whose_period_overflows_is_refused(omega):
    # omega = 5e-324 is refused, not "converged (0 iterations)", V = 0 and T = inf with rc 0
    one_line_error("^omega is too small", Params, 1.0, 0.1, omega)
    assert_usage_error(
        cli("orbit", "--beta", "1", "--gamma", "0.1", "--omega", omega, "--branch", "backward"),
        "--omega is too small",
    )
    assert math.isfinite(Params(1.0, 0.1, 1e-300).period)

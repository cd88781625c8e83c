"""Every message in the terms of whoever reads
it (a command names its own flags, a function its Python arguments, from the one
validation layer), honest results for roots at the edge of the domain, the subcommand
named in argparse's errors, --version, --expect's one line, claims listed by id.  Each
test notes the wrong message or result it catches."""

import contextlib
import io
import json
import pickle
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from swimcore import Params, find_orbit, simulate, wrap_angle
from swimcore.approximations import harmonic
from swimcore.bifurcations.branches import continue_branch, transition_numeric
from swimcore.bifurcations.curves import transition_curve
from swimcore.cli import QUICK_TIME, build_parser, main
from swimcore.common import validate
from swimcore.maps.basins import basins
from swimcore.paper import reproduce

from .test_fuzz import assert_names_own_flags

ROOT = Path(__file__).resolve().parents[1]


def run(argv):
    """main(argv) in-process: (exit code, stdout, stderr)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


CONTINUE = [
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
CURVE = [
    "curve",
    "--vary",
    "omega",
    "--over",
    "beta",
    "--from",
    "1",
    "--to",
    "1.02",
    "--near",
    "12.3",
    "--gamma",
    "0.06",
]
TRANSITION = ["transition", "--vary", "omega", "--beta", "1", "--gamma", "0.06"]
ORBIT = ["orbit", "--beta", "1", "--gamma", "1", "--omega", "1", "--branch", "forward"]
BASINS = ["basins", "--beta", "10", "--gamma", "1", "--omega", "10"]

#: usage errors of every subcommand: (argv, a word the message must contain); not, in the
#: wrong terms: "step_min must be ...", "to must differ", "vary_range[0] must be",
#: "near = 12.0 must lie in vary_range", "give --from/--near" (transition has no --from,
#: continue no --near), "python -m swimcore: error: unrecognized arguments" (no command)
USAGE = [
    ([*ORBIT, "--tol", "1e-10", "3"], "unrecognized arguments: 3"),
    ([*ORBIT, "--guess", "1", "2", "3"], "--guess takes the 2 values (theta, phi)"),
    ([*ORBIT, "--guess", "1"], "--guess takes the 2 values (theta, phi)"),
    ([*ORBIT, "--tol", "1"], "--tol"),
    ([*ORBIT, "--guess", "nan", "0"], "--guess"),
    ([*CONTINUE, "--step-max", "1e-20"], "--step-max"),
    ([*CONTINUE, "--step-max", "1e7"], "--step-max"),
    ([*CONTINUE, "--beta", "1"], "--from"),
    ([*CONTINUE[:6], "0.5", *CONTINUE[7:]], "--to"),
    ([*CONTINUE, "--max-points", "1"], "--max-points"),
    ([*CONTINUE, "extra"], "unrecognized arguments: extra"),
    (
        [
            "continue",
            "--vary",
            "omega",
            "--from",
            "-1",
            "--to",
            "2",
            "--beta",
            "1",
            "--gamma",
            "0.1",
            "--branch",
            "backward",
        ],
        "--from",
    ),
    ([*CURVE[:8], "1", *CURVE[9:]], "--to"),
    ([*CURVE, "--vary-range", "1", "5"], "--vary-range"),
    ([*CURVE, "--vary-range", "nan", "5"], "--vary-range"),
    ([*CURVE, "--omega", "12"], "--near"),
    ([*CURVE, "--beta", "1"], "--from"),
    ([*CURVE[:4], "omega", *CURVE[5:]], "--over"),
    ([*CURVE, "--max-points", "1"], "--max-points"),
    ([*TRANSITION, "--method", "hb", "--near", "12", "--omega", "3"], "--near"),
    ([*TRANSITION, "--method", "numeric", "--near", "1e300"], "--near"),
    ([*TRANSITION, "--method", "numeric", "--near", "1e-9"], "--near"),
    ([*TRANSITION, "--method", "hb", "--near", "nan"], "--near"),
    ([*BASINS, "--grid", "1"], "--grid"),
    ([*BASINS, "--grid", "4", "4", "4"], "--grid must be one integer N (N x N) or two"),
    (["reproduce", "--quick", "--bogus"], "unrecognized arguments: --bogus"),
    (["atlas", "--gamma", "0.1", "--out", "a.nc", "--bogus"], "unrecognized arguments"),
]


@pytest.mark.parametrize("argv,word", USAGE, ids=[" ".join(a[:1] + a[-2:]) for a, _ in USAGE])
def test_usage_errors_name_the_commands_own_flags(argv, word):
    code, out, err = run(argv)
    assert code == 2 and not out, (code, out, err)
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith(f"python -m swimcore {argv[0]}: error: "), err
    assert word in err, err
    assert_names_own_flags(argv[0], err)


def test_leftover_words_in_a_subprocess():
    # not "python -m swimcore: error: unrecognized arguments: 3" (the subcommand lost)
    r = subprocess.run(
        [sys.executable, "-m", "swimcore", *ORBIT, "--tol", "1e-10", "3"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )
    assert r.returncode == 2 and not r.stdout
    assert r.stderr.startswith("python -m swimcore orbit: error: unrecognized arguments: 3")


def _raised(fn, *args, **kwargs):
    """The ExceptionInfo of fn(*args, **kwargs), which must raise ValueError."""
    with pytest.raises(ValueError) as info:
        fn(*args, **kwargs)
    return info


def test_one_check_two_namings():
    """The same check names the Python argument from the API and the flag from the CLI
    (the CLI must not print the API's names, "step_min must be <= step_max")."""
    p = Params(0.5, 0.1, 2.0)
    api = str(_raised(continue_branch, p, "beta", 2.0, "backward", step_max=1e-20).value)
    assert api == "step_max must be >= step_min = 1e-06, got 1e-20"
    cli = run([*CONTINUE, "--step-max", "1e-20"])[2]
    assert cli.strip().endswith("--step-max must be >= the built-in step_min = 1e-06, got 1e-20")
    api = str(
        _raised(
            transition_curve,
            Params(1.0, 0.06, 12.3),
            "omega",
            "beta",
            1.02,
            near=12.3,
            vary_range=(1, 5),
        ).value
    )
    assert api == "near must lie in vary_range [1.0, 5.0], got 12.3"
    cli = run([*CURVE, "--vary-range", "1", "5"])[2]
    assert cli.strip().endswith("--near must lie in --vary-range [1.0, 5.0], got 12.3")
    for fn, args in (
        (continue_branch, (p, "beta", 0.5, "backward")),
        (transition_curve, (p, "omega", "beta", 0.5)),
    ):
        text = str(_raised(fn, *args).value)
        assert text.startswith("to must differ from the start beta = 0.5"), text


def test_argument_error_survives_pickling():
    # errors cross process boundaries (atlas workers): the argument must survive
    exc = validate.ArgumentError(
        "near", "must lie in vary_range [1.0, 5.0], got 12.0", ("vary_range",)
    )
    back = pickle.loads(pickle.dumps(exc))
    assert isinstance(back, ValueError) and str(back) == str(exc)
    assert (
        back.render({"near": "--near", "vary_range": "--vary-range"}.get)
        == "--near must lie in --vary-range [1.0, 5.0], got 12.0"
    )


def test_huge_range_keeps_the_default_step_valid():
    # continue --to 1e20 must not say "step_min must be at least 1e-12 times the largest
    # step" (the default step_max span / 20 = 5e18; the user gave no step option)
    code, out, err = run([*CONTINUE[:6], "1e20", *CONTINUE[7:], "--max-points", "3"])
    assert code == 0, err
    assert "3 points (maximum number of points (3) reached)" in out


@pytest.mark.parametrize("method", ["hb", "asymptotic"])
def test_root_at_the_domain_edge_is_not_reported_as_not_converged(method):
    """At gamma = 0 the first-harmonic conditions have their only root at omega = 0
    (Newton converges there: |r| ~ 4e-13); that is no bifurcation, and not a failure
    to converge (not "did not converge (|r| = 4.35e-13)" from hb, nor from near = 0.5
    a "converged" pitchfork at omega = 1.2e-7).  Second method: the closed form Eq. 15
    has no root in the domain either, and at gamma = 0.06 all three agree on a root."""
    fn = harmonic.transition_hb if method == "hb" else harmonic.transition_asymptotic
    for near in (12.0, 3.0, 0.5):
        sol = fn(Params(1.0, 0.0, near), "omega", near)
        assert sol.status == "no_root_in_domain" and not sol.converged, (near, sol.message)
        assert "converged" in sol.message and "did not converge" not in sol.message
        assert "omega = 0" in sol.message
        assert harmonic.transition_eq15(Params(1.0, 0.0, near), "omega", near).status != "converged"
    code, _out, err = run([*TRANSITION[:6], "0", "--method", method, "--near", "12"])
    assert code == 1 and "no pitchfork" in err and "did not converge" not in err
    at = Params(1.0, 0.06, 12.0)
    lam = fn(at, "omega", 12.0).value
    assert abs(lam - harmonic.transition_eq15(at, "omega", 12.0).value) < (
        1e-6 if method == "hb" else 0.05 * lam
    )


def test_transition_window_names_near():
    # transition_numeric(near=1e300) names near, not "step_max must be ..." (no such argument)
    text = str(_raised(transition_numeric, Params(10, 1, 10), "beta", 1e300).value)
    assert text.startswith("near must give a search range"), text
    # a tiny range is searched with a step floor relative to it (gamma_c ~ 1e-5 near
    # gamma -> 0): the first step is capped by the range, not refused naming
    # step; there is no transition near beta = 1e-9, 1e-300 (the orbit's stability is the
    # same at both ends of the range)
    for near in (1e-9, 1e-300):
        assert transition_numeric(Params(10, 1, 10), "beta", near) is None
        ends = [find_orbit(Params(near * f, 1, 10), "backward") for f in (0.7, 1.3)]
        assert all(o.converged for o in ends) and ends[0].stable == ends[1].stable
    # near = 1e-320 (its range's step floor a subnormal) states the least |near| that the
    # relative floor allows, not the absolute rule "1e-05 to 1e+07 wide (omega >= 1e-3)",
    # which is not the one applied; for gamma too, and the same for window
    for near, window in ((1e-320, 0.3), (-1e-318, 0.3), (5e-303, 0.1)):
        text = str(
            _raised(transition_numeric, Params(6, 0.1, 0.5), "gamma", near, window=window).value
        )
        least = float(text.split("at least ")[1].split()[0])
        assert text.startswith("near must be at least") and "omega" not in text, text
        assert least == pytest.approx(sys.float_info.min / 1e-5 / (2 * window), rel=0.05)
        assert least > abs(near)
    assert "omega" not in str(_raised(transition_numeric, Params(10, 1, 10), "gamma", 1e300).value)


def test_version():
    # --version is an option, not "unrecognized arguments: --version"
    want = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    code, out, err = run(["--version"])
    assert code == 0 and out.strip() == f"python -m swimcore {want}", (out, err)


def _fake_reproduce(monkeypatch, verdict):
    def figures(out, cfg, data):
        for name in reproduce.FIGURES:
            for ext in ("png", "pdf"):
                (out / f"{name}.{ext}").write_text(name)

    monkeypatch.setattr(reproduce, "fig2", figures)
    for name in reproduce.STEP_NAMES[1:]:  # all but fig2
        monkeypatch.setattr(reproduce, name, lambda out, cfg, data: None)
    monkeypatch.setattr(reproduce, "_report", lambda *a: "# report\n")
    # one sentence of the paper tested twice, under two ids
    monkeypatch.setattr(
        reproduce,
        "claims",
        lambda data: [
            {
                "id": "fig2a_stability",
                "claim": "the orbit is stable",
                "verdict": verdict,
                "evidence": "a",
            },
            {
                "id": "fig2b_stability",
                "claim": "the orbit is stable",
                "verdict": "supported",
                "evidence": "b",
            },
        ],
    )


def test_console_lists_claims_by_id_and_expect_says_it_matched(tmp_path, monkeypatch):
    # each claim is listed by its id, not as two identical lines "supported: the orbit is
    # stable [...]", and a matching --expect prints that it matched
    _fake_reproduce(monkeypatch, "supported")
    out = tmp_path / "run"
    code, text, err = run(["reproduce", "--quick", "--out", out])
    assert code == 0, err
    lines = [ln for ln in text.splitlines() if "the orbit is stable" in ln]
    assert len(lines) == 2 and "fig2a_stability:" in lines[0] and "fig2b_stability:" in lines[1]
    expect = tmp_path / "verdicts.json"
    expect.write_text(json.dumps(json.loads((out / "verdicts.json").read_text())))
    code, text, err = run(["reproduce", "--quick", "--out", out, "--expect", expect])
    assert code == 0 and "check:" not in err, err
    checks = [ln for ln in text.splitlines() if ln.startswith("check:")]
    assert checks == [f"check: the 2 verdicts match {expect}, and every file its manifest"]
    _fake_reproduce(monkeypatch, "not supported")
    code, text, err = run(["reproduce", "--quick", "--out", out, "--expect", expect])
    assert code == 1 and "check: claim fig2a_stability" in err
    assert not [ln for ln in text.splitlines() if ln.startswith("check:")]


def test_quick_time_agrees_with_readme():
    # --help and README state the same time for --quick, not two different ones
    help_text = " ".join(build_parser().commands["reproduce"].format_help().split())
    assert QUICK_TIME in help_text
    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    assert f"`--quick`: {QUICK_TIME}" in readme


def test_basin_label_axes():
    """labels[i, j] belongs to (theta[j], phi[i]): checked by following the trajectory
    from one cell (a second method: simulate) on a grid whose axes differ."""
    p = Params(10.0, 1.0, 10.0)
    b = basins(p, grid=5, theta_range=(-3.0, 3.0), phi_range=(-0.5, 0.5), progress=False)
    assert b.labels.shape == (b.phi.size, b.theta.size)
    checked = 0
    for i, j in [
        (i, j)
        for i in range(5)
        for j in range(5)
        if b.labels[i, j] >= 0 and b.labels[i, j] != b.labels[j, i]
    ][:2]:
        tr = simulate(p, (b.theta[j], b.phi[i]), 200, samples_per_period=1)
        end = np.array([tr.theta[-1], tr.phi[-1]])
        dist = [np.hypot(wrap_angle(end[0] - z[0]), end[1] - z[1]) for z in b.attractors]
        assert int(np.argmin(dist)) == b.labels[i, j], (i, j, dist)
        checked += 1
    assert checked


def test_readme_states_the_suite_time_and_the_basin_axes():
    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    assert re.search(r"the default tier[^.]*?about \d+ minutes on a 2-core machine", readme)
    assert re.search(r"The whole suite[^.]*?about \d+ minutes", readme)
    assert "`labels[i, j]` is the label of (θ, φ) = (`theta[j]`, `phi[i]`)" in readme


@pytest.mark.parametrize("delay", [0.3, 0.8, 1.5])
def test_ctrl_c_while_the_cli_loads_is_one_line(delay):
    """Ctrl-C at any moment of `python -m swimcore`, while it imports the library too:
    exit 130 and one line, never a traceback, within the first second too (runpy
    importing the package, scipy and numba loading), where Python itself would print a
    KeyboardInterrupt traceback and exit 1.  A run that finished before the signal arrived
    is fine too, and so is one the signal ended before Python installed its handler (-SIGINT: the
    shell's 130 too, and nothing printed).  Not covered: a signal within Python's own
    start-up (its `site` import, the first ~0.1 s), where Python itself prints the
    traceback before any of our code runs."""
    import os
    import signal
    import time

    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "swimcore",
            "orbit",
            "--beta",
            "1",
            "--gamma",
            "0.1",
            "--omega",
            "1",
            "--branch",
            "backward",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    time.sleep(delay)
    proc.send_signal(signal.SIGINT)
    _out, err = proc.communicate(timeout=60)
    assert "Traceback" not in err, err
    assert proc.returncode in (0, 130, -signal.SIGINT), (proc.returncode, err)
    if proc.returncode == 130:
        assert err.strip().endswith("interrupted") and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize(
    "argv",
    [
        [
            "orbit",
            "--beta",
            "1",
            "--gamma",
            "0.1",
            "--omega",
            "1",
            "--branch",
            "backward",
            "--json",
        ],
        [
            "continue",
            "--beta",
            "1",
            "--gamma",
            "0.1",
            "--vary",
            "omega",
            "--from",
            "1",
            "--to",
            "2",
            "--branch",
            "forward",
        ],
    ],
)
def test_a_closed_reader_is_exit_141_and_silent(argv):
    """`python -m swimcore ... | true`: stdout's reader is gone before the command writes.
    Not "error: [Errno 32] Broken pipe", exit 2, as if the user had typed something
    wrong, but the shell's 128 + SIGPIPE and nothing on stderr (not even Python's
    'Exception ignored' at exit)."""
    import os

    proc = subprocess.Popen(
        [sys.executable, "-m", "swimcore", *argv],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    proc.stdout.close()  # the reader goes away before anything is written
    err = proc.stderr.read().decode()
    proc.wait(timeout=60)
    assert err == "", err
    assert proc.returncode == 141

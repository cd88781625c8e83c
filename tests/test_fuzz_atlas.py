"""Fuzzing of atlas, basin_atlas and the atlas command, by the rules of
test_fuzz.py: any value of an argument (NaN, +-inf, negative, zero, huge, a wrong type)
gives a valid result or a one-line ValueError that names that argument (the command
line: exit 2 and one line naming the flag), quickly.

One argument at a time is wild, the others are valid, so that an error must name the
argument that was made wild.  The tiles are computed by a stub that fills them with
NaN (the checks come before any computation; what a tile computes is test_atlas.py's),
and the bounds on the grid are lowered so that an accepted size stays small.
"""

import contextlib
import importlib
import io
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from swimcore.cli import main

from .limits import time_limit

A = importlib.import_module("swimcore.maps.atlas")  # the module (swimcore.atlas is the function)
CALL_LIMIT_S = 10
FUZZ = settings(
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.function_scoped_fixture,
        HealthCheck.filter_too_much,
    ],
)
WILD = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(
        [math.nan, math.inf, -math.inf, 0.0, -0.0, -1.0, 1e-300, 1e300, 0.5, 1.0, 2.0, 2.5]
    ),
    st.integers(-(10**30), 10**30),
    st.sampled_from(
        [
            None,
            "",
            "1.0",
            "nan",
            "x.nc",
            True,
            False,
            1j,
            b"2",
            [],
            {},
            np.float64(math.nan),
            np.int64(-3),
            np.array([1.0, 2.0]),
            object(),
        ]
    ),
)
PAIR = st.one_of(WILD, st.tuples(WILD, WILD), st.lists(WILD, max_size=3))
VALID = dict(gamma=1.0, beta=(9.9, 10.0), omega=(9.9, 10.0), grid=(2, 3), workers=1, progress=False)


def _stub(task):
    """A tile of NaN (not converged, not attempted), shaped as orbit_tile's/basin_tile's."""
    _, betas, omegas, s = task
    shape = (len(betas), len(omegas))
    spec = (
        A.BASIN_VARS
        if "basin_grid" in s
        else {
            **{f"{b}_{k}": dt for b in A.BRANCHES for k, dt in A.ORBIT_VARS.items()},
            "asymmetric_exist": np.int8,
        }
    )
    out = {
        k: np.full(shape, np.nan) if dt is float else np.zeros(shape, dt) for k, dt in spec.items()
    }
    out["stats"] = {"seconds": 0.0}
    return out


@pytest.fixture(scope="module")
def stubbed():
    mp = pytest.MonkeyPatch()
    for kind in A.TILE_FUNCTIONS:
        mp.setitem(A.TILE_FUNCTIONS, kind, _stub)
    # any accepted number of workers runs in this process (the stub cannot be pickled)
    mp.setattr(
        importlib.import_module("swimcore.maps.runner"),
        "_run_local",
        lambda fn, tasks, todo, on_result, *a: [on_result(n, fn(tasks[n][1])) for n in todo],
    )
    grid = importlib.import_module("swimcore.maps.grid")
    mp.setattr(grid, "MAX_POINTS", 2_000)
    mp.setattr(grid, "MAX_TILES", 200)
    yield
    mp.undo()


@pytest.fixture(scope="module")
def where(tmp_path_factory):
    """A folder to write in, also the current one (relative names such as "x.nc" and
    "nan" are valid outputs)."""
    d = tmp_path_factory.mktemp("fuzz_atlas")
    (d / "dir.nc").mkdir()
    (d / "dir.png").mkdir()
    (d / "theirs").mkdir()
    (d / "theirs" / "file.txt").write_text("not ours")
    mp = pytest.MonkeyPatch()
    mp.chdir(d)
    yield d
    mp.undo()


def call(fn, argument, **kwargs):
    """fn(**kwargs) under a time limit: "ok" with a Dataset, or "error" for a one-line
    ValueError naming ``argument``; anything else fails the test."""
    try:
        with time_limit(CALL_LIMIT_S):
            ds = fn(**kwargs)
    except ValueError as exc:
        msg = str(exc)
        assert msg and "\n" not in msg, repr(msg)
        assert "np.float64" not in msg and "np.int64" not in msg, msg
        assert msg.startswith(argument), f"{msg!r} does not name {argument}"
        return "error", msg
    assert ds.attrs["tiles"] >= 1
    return "ok", ds


def _paths(where):
    return st.sampled_from(
        [
            where / "a.nc",
            where / "dir.nc",
            where / "missing" / "a.nc",
            where / "a.txt",
            where / "theirs",
            where / "dir.png",
            where / "p.png",
            where / "p.svg",
            where / "p.jpg",
            str(where),
        ]
    )


ORBIT_ARGS = [
    "gamma",
    "beta",
    "omega",
    "grid",
    "log",
    "tile",
    "workers",
    "resume",
    "progress",
    "keep_tiles",
    "scheduler",
    "out",
    "plot",
    "checkpoint",
    "tol",
    "rtol",
    "atol",
    "max_iter",
    "max_guesses",
    "cold_starts",
    "cold_fraction",
    "amplitude_samples",
    "amplitude_rtol",
]
BASIN_ARGS = [
    "basin_grid",
    "max_periods",
    "capture",
    "rtol",
    "gamma",
    "grid",
    "tile",
    "workers",
    "out",
    "checkpoint",
]


def _wild(argument, where):
    if argument in ("beta", "omega", "grid", "tile"):
        return PAIR
    if argument in ("out", "plot", "checkpoint"):
        return st.one_of(WILD, _paths(where))
    if argument == "log":
        return st.one_of(
            WILD,
            st.sampled_from(
                ["beta", "omega", "x", ("beta", "x"), ["omega", "omega"], ("beta", None)]
            ),
        )
    if argument == "scheduler":  # no address that would try to connect
        return WILD.filter(lambda v: not isinstance(v, str) or not v.strip())
    if argument == "gamma":
        return st.one_of(WILD, st.lists(WILD, max_size=3))
    return WILD


@pytest.mark.parametrize("argument", ORBIT_ARGS)
def test_atlas_arguments(stubbed, where, argument):
    @settings(FUZZ, max_examples=30)
    @given(value=_wild(argument, where))
    def run(value):
        kind, out = call(A.atlas, argument, **{**VALID, argument: value})
        if kind == "ok":
            assert out.forward_converged.shape[-2:] == out.beta.shape + out.omega.shape

    run()


@pytest.mark.parametrize("argument", BASIN_ARGS)
def test_basin_atlas_arguments(stubbed, where, argument):
    @settings(FUZZ, max_examples=30)
    @given(value=_wild(argument, where))
    def run(value):
        kind, out = call(A.basin_atlas, argument, **{**VALID, argument: value})
        if kind == "ok":
            assert out.share_forward.shape[-2:] == out.beta.shape + out.omega.shape

    run()


def test_unknown_setting_is_named(stubbed, where):
    kind, msg = call(A.atlas, "nonsense", **VALID, nonsense=1)
    assert kind == "error" and "rtol" in msg  # and the settings listed


CLI_VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from(
        [
            "nan",
            "inf",
            "-inf",
            "-1",
            "0",
            "1",
            "2",
            "3",
            "1e400",
            "abc",
            "",
            "2.5",
            "0x10",
            "100000000",
        ]
    ),
)
FLAGS = {
    "--gamma": 1,
    "--beta": 2,
    "--omega": 2,
    "--grid": 2,
    "--tile": 2,
    "--workers": 1,
    "--basins": 1,
    "--out": 1,
    "--plot": 1,
    "--log": 1,
}
BASE = {
    "--gamma": ["1"],
    "--beta": ["9.9", "10"],
    "--omega": ["9.9", "10"],
    "--grid": ["2", "3"],
    "--workers": ["1"],
}


@pytest.mark.parametrize(
    "flag",
    # the grid's examples compute atlases of up to the largest grid: about 15 s
    [pytest.param(f, marks=pytest.mark.slow) if f == "--grid" else f for f in sorted(FLAGS)],
)
def test_cli(stubbed, where, flag):
    @settings(FUZZ, max_examples=25)
    @given(
        values=st.lists(CLI_VALUE, min_size=FLAGS[flag], max_size=FLAGS[flag]), path=_paths(where)
    )
    def run(values, path):
        opts = {**BASE, "--out": [str(where / "c.nc")]}
        if flag in ("--out", "--plot"):
            values = [str(path)]
        opts[flag] = [v if isinstance(v, str) else repr(v) for v in values]
        argv = ["atlas", "--json"] + [w for k, v in opts.items() for w in (k, *v)]
        out, err = io.StringIO(), io.StringIO()
        with (
            time_limit(CALL_LIMIT_S),
            contextlib.redirect_stdout(out),
            contextlib.redirect_stderr(err),
        ):
            try:
                code = main(argv)
            except SystemExit as exc:
                code = exc.code
        err = err.getvalue()
        assert code in (0, 2), (argv, code, err)
        assert "Traceback" not in err
        if code == 2:
            assert len(err.strip().splitlines()) == 1 and not out.getvalue(), (argv, err)
            assert flag in err or "invalid" in err, (argv, err)  # argparse: "invalid int"

    run()

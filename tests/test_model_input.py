"""The model-file surface at its edges: every key's range (spec.RANGE) checked when a model
is read, only bounded regular files read, names any text a file can hold, and the model
cache's location and damaged entries (swimcore/model/spec.py, cache.py)."""

import contextlib
import io
import json
import math
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from swimcore.cli import main
from swimcore.model import Model, cache
from swimcore.model.spec import MAX_FILE_BYTES, RANGE, ModelSpec

from .limits import time_limit

ROOT = Path(__file__).resolve().parents[1]
LO, HI = RANGE
THREE = dict(lengths=[1.0, 1.0, 1.0])


def cli(*argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def _with(key, index, value, base=THREE):
    """The keys of ``base`` with ``key[index]`` (``index`` None: the key itself) = value."""
    keys = {k: list(v) for k, v in base.items()}
    if index is None:
        keys[key] = value
        return keys
    n = len(keys["lengths"])
    size = {"stiffness": n - 1}.get(key, n)
    current = keys.get(key) or list(
        {
            "lengths": [1.0] * n,
            "stiffness": [1.0] * (n - 1),
            "magnetization": [1.0] + [0.0] * (n - 1),
            "magnetization_angle": [0.0] * n,
        }[key]
    )
    assert len(current) == size
    current[index] = value
    keys[key] = current
    return keys


#: (key, index, value) beyond the range, for every key that holds a number
OUTSIDE = [
    *[("lengths", 1, v) for v in (1e300, 1e-300, HI * 10, LO / 10, 5e-324)],
    *[("lengths", 2, v) for v in (1e300, LO / 10)],
    *[("stiffness", 1, v) for v in (1e300, 1e-300, HI * 10, LO / 10)],
    *[("magnetization", 0, v) for v in (1e300, -1e300, HI * 10, LO / 10, -LO / 10)],
    *[("magnetization", 2, v) for v in (1e300, 1e-300, -(HI * 10))],
    *[("magnetization_angle", 1, v) for v in (1e300, -1e300, HI * 10)],
    *[("drag_ratio", None, v) for v in (1e300, 1e-300, HI * 10, LO / 10)],
    *[("ellipticity", None, v) for v in (1e300, -1e300, HI * 10, -(HI * 10))],
]
#: (key, index, value) at the range's ends, accepted
INSIDE = [
    ("lengths", 1, LO),
    ("lengths", 2, HI),
    ("stiffness", 1, LO),
    ("stiffness", 1, HI),
    ("magnetization", 1, HI),
    ("magnetization", 2, -LO),
    ("magnetization", 0, 0.0),  # with the tail's magnetised (below)
    ("magnetization_angle", 0, -HI),
    ("drag_ratio", None, LO),
    ("drag_ratio", None, HI),
    ("ellipticity", None, -HI),
]


def _name(key, index):
    return key if index is None else f"{key}[{index}]"


@pytest.mark.parametrize("key,index,value", OUTSIDE, ids=[f"{k}[{i}]={v:g}" for k, i, v in OUTSIDE])
def test_a_number_beyond_the_range_is_one_line_naming_the_key_and_the_range(key, index, value):
    keys = _with(key, index, value)
    if key == "magnetization" and index == 0:
        keys["magnetization"][1] = 1.0  # not all 0 whatever the head's
    with pytest.raises(ValueError) as info:
        ModelSpec(**keys)
    text = str(info.value)
    assert "\n" not in text and text.startswith(_name(key, index) + " must be"), text
    assert f"{HI:g}" in text, text
    with pytest.raises(ValueError, match=r"^model: |must be"):
        Model(**keys)


@pytest.mark.parametrize("key,index,value", INSIDE, ids=[f"{k}[{i}]={v:g}" for k, i, v in INSIDE])
def test_the_range_ends_are_accepted(key, index, value):
    keys = _with(key, index, value)
    if key == "magnetization" and index == 0:
        keys["magnetization"][1] = 1.0
    spec = ModelSpec(**keys)
    got = getattr(spec, key)
    assert (got if index is None else got[index]) == value


@pytest.mark.parametrize("value", [1e300, 1e-300])
def test_an_extreme_file_is_refused_when_read_not_by_lapack(tmp_path, value):
    """lengths = [1, 1e300] ended in 'SVD did not converge' (LAPACK's lines on stdout, a
    raw LinAlgError from Python): now refused on reading, before anything is derived."""
    path = tmp_path / "extreme.toml"
    path.write_text(f"lengths = [1.0, {value!r}]\n")
    with pytest.raises(ValueError, match=re.escape(f"model file {path}: lengths[1] must be a")):
        Model(path)
    code, out, err = cli(
        "orbit", "--model", path, "--beta", "10", "--gamma", "1", "--omega", "10", "--branch",
        "backward",
    )  # fmt: skip
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, (code, out, err)
    assert "lengths[1]" in err and "SVD" not in err


@pytest.mark.parametrize("name,value", [("lengths[1]", HI), ("lengths[1]", LO), ("drag_ratio", LO)])
def test_an_orbit_at_the_range_ends_is_found_or_not_converged_never_an_exception(name, value):
    """At the range's ends the explicit integrator runs out of steps or its step size
    underflows (a time scale HI^3 times the head's): the orbit says it did not converge,
    with nothing known of its stability, and its JSON holds no NaN."""
    from swimcore import Params, find_orbit

    o = find_orbit(Params(10, 1, 10), "backward", model=Model().with_values({name: value}))
    text = json.dumps(o.to_dict(), allow_nan=False)
    if not o.converged:
        assert o.stability is None and o.stable is None
        assert json.loads(text)["stable"] is None


def test_a_fifo_is_refused_at_once(tmp_path):
    fifo = tmp_path / "model.toml"
    os.mkfifo(fifo)
    with time_limit(5), pytest.raises(ValueError, match=f"model file {fifo}: not a regular file"):
        ModelSpec.from_file(fifo)


#: run in a process of bounded memory: a reader without a bound fills it from /dev/zero
#: (and fails there) instead of taking the machine's memory
_DEVICES = """
import contextlib, io, json, sys
from swimcore.cli import main
from swimcore.model import Model
out = {}
for device in ("/dev/zero", "/dev/null", "/dev/urandom"):
    try:
        Model(device)
        out[device] = "read"
    except ValueError as exc:
        out[device] = str(exc)
for argv in json.loads(sys.argv[1]):
    err = io.StringIO()
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
        try:
            code = main(argv + ["--model", "/dev/zero"])
        except SystemExit as exc:
            code = exc.code
    out[argv[0]] = [code, err.getvalue()]
print(json.dumps(out))
"""
#: cheap arguments of commands (the --model added after)
COMMANDS = {
    "orbit": ["--beta", "10", "--gamma", "1", "--omega", "10", "--branch", "backward"],
    "basins": ["--beta", "10", "--gamma", "1", "--omega", "10", "--grid", "2"],
    "transition": ["--vary", "beta", "--near", "4", "--gamma", "1", "--omega", "10",
                   "--method", "numeric"],
    "reproduce": ["--quick", "--out", "{tmp}/rep"],
}  # fmt: skip


def _memory_bound():
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (6 << 30, 6 << 30))


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_a_device_is_refused_by_the_api_and_every_command(tmp_path):
    """/dev/zero was read without bound (a model file of endless zeros)."""
    argv = [[c, *(str(a).format(tmp=tmp_path) for a in v)] for c, v in COMMANDS.items()]
    r = subprocess.run(
        [sys.executable, "-c", _DEVICES, json.dumps(argv)],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=ROOT,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        preexec_fn=_memory_bound,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    got = json.loads(r.stdout)
    for device in ("/dev/zero", "/dev/null", "/dev/urandom"):
        assert (
            got[device] == f"model file {device}: not a regular file (a model file is a TOML file)"
        )
    for command in COMMANDS:
        code, err = got[command]
        assert code == 2 and "not a regular file" in err, (command, code, err)
        assert len(err.strip().splitlines()) == 1


def test_a_file_beyond_the_size_bound_is_refused_unread(tmp_path):
    path = tmp_path / "big.toml"
    with open(path, "wb") as f:
        f.truncate(MAX_FILE_BYTES + 1)  # sparse: nothing to write, nothing read
    with time_limit(5), pytest.raises(ValueError, match=f"model file {path}: .*bytes"):
        ModelSpec.from_file(path)
    (tmp_path / "small.toml").write_text("# a comment\n" * 10)
    assert ModelSpec.from_file(tmp_path / "small.toml").lengths == (1.0, 1.0)


@pytest.mark.parametrize("value", [3, 0, True, 2.5, b"model.toml", ["m.toml"]])
def test_a_model_that_is_no_path_is_refused_and_no_descriptor_touched(tmp_path, value):
    """Model(3) read and closed file descriptor 3."""
    path = tmp_path / "f"
    path.write_text("")
    fd = os.open(path, os.O_RDONLY)
    try:
        with pytest.raises(ValueError, match="must be a path"):
            Model(fd if value == 3 else value)
        os.fstat(fd)  # still open
    finally:
        os.close(fd)


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_command_refuses_a_fifo_as_its_model_at_once(tmp_path, command):
    """A FIFO as a model file hung (opened for reading, waiting for a writer)."""
    path = tmp_path / "m.toml"
    os.mkfifo(path)
    argv = [str(a).format(tmp=tmp_path) for a in COMMANDS[command]]
    with time_limit(10):
        code, out, err = cli(command, *argv, "--model", path)
    assert code == 2 and out == "" and "not a regular file" in err, (code, out, err)
    assert len(err.strip().splitlines()) == 1


NAMES = ["swimmer \U0001f41f", "tab\there", 'quote " and \\ backslash', "line\nbreak", "\x7f\x00",
         "é ü 中文", "\u2028 separator"]  # fmt: skip


@pytest.mark.parametrize("name", NAMES)
def test_to_toml_writes_any_name_as_a_valid_file(tmp_path, name):
    """An emoji became a surrogate pair (json.dumps), which TOML refuses."""
    spec = ModelSpec(name=name, lengths=[1.0, 0.5, 2.0], drag_ratio=1.5)
    text = spec.to_toml()
    assert tomllib.loads(text)["name"] == name
    path = tmp_path / "m.toml"
    path.write_text(text, encoding="utf-8")
    assert ModelSpec.from_file(path) == spec


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(name=st.text(min_size=1, max_size=12).filter(str.strip))
def test_to_toml_round_trips_every_name(name):
    spec = ModelSpec(name=name)
    assert ModelSpec.from_dict(tomllib.loads(spec.to_toml())) == spec


def test_a_name_no_file_can_hold_is_refused():
    with pytest.raises(ValueError, match=r"^name must be text a file can hold"):
        ModelSpec(name="lone \ud800 surrogate")


#: a model file's values, any of them, within the range and beyond it
VALUE = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, LO, HI, LO / 2, HI * 2, 1e-300, 1e300, 5e-324, -1.0]),
    st.integers(-(10**20), 10**20),
    st.sampled_from([True, "1", [1.0], {}, None]),
)


def _toml(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else repr(value).replace("inf", "inf")
    if value is None:
        return '"none"'
    if isinstance(value, (list, dict, str)):
        return json.dumps(value) if not isinstance(value, dict) else "{}"
    return repr(value)


@settings(max_examples=120, deadline=None, derandomize=True, database=None)
@given(
    n=st.integers(2, 4),
    key=st.sampled_from(
        [
            "lengths",
            "stiffness",
            "magnetization",
            "magnetization_angle",
            "drag_ratio",
            "ellipticity",
        ]
    ),
    index=st.integers(0, 3),
    value=VALUE,
)
def test_fuzz_every_key_every_extreme(tmp_path_factory, n, key, index, value):
    """Any value in any key of a model file: a model whose every number lies in the range
    (spec.RANGE; magnetisations 0 or in it in size), or one line naming the file and the
    key, never another exception."""
    size = {"stiffness": n - 1, "drag_ratio": 1, "ellipticity": 1}.get(key, n)
    index = index % size
    lines = [f"lengths = [{', '.join(['1.0'] * n)}]"] if key != "lengths" else []
    if key in ("drag_ratio", "ellipticity"):
        lines.append(f"{key} = {_toml(value)}")
    else:
        values = ["1.0"] * size if key != "magnetization" else ["1.0"] + ["0.5"] * (size - 1)
        values[index] = _toml(value)
        lines.append(f"{key} = [{', '.join(values)}]")
    path = tmp_path_factory.mktemp("fuzz") / "m.toml"
    path.write_text("\n".join(lines) + "\n")
    try:
        spec = ModelSpec.from_file(path)
    except ValueError as exc:
        text = str(exc)
        assert "\n" not in text and text.startswith(f"model file {path}: "), text
        return
    for k in ("lengths", "stiffness", "drag_ratio"):
        for v in np.atleast_1d(getattr(spec, k)):
            assert LO <= v <= HI
    for v in (*spec.magnetization, *spec.magnetization_angle, spec.ellipticity):
        assert math.isfinite(v) and abs(v) <= HI
    assert all(m == 0 or abs(m) >= LO for m in spec.magnetization)


# ------------------------------------------------------------------------- the cache


def test_the_cache_follows_xdg_cache_home(tmp_path, monkeypatch):
    monkeypatch.delenv(cache.ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert cache.cache_root() == tmp_path / "xdg" / "swimmer" / "models"
    assert cache.entry(ModelSpec(drag_ratio=1.5)).is_relative_to(tmp_path / "xdg")
    monkeypatch.setenv("XDG_CACHE_HOME", "relative/path")  # invalid by the specification
    assert cache.cache_root() == Path.home() / ".cache" / "swimmer" / "models"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert cache.cache_root() == Path.home() / ".cache" / "swimmer" / "models"
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setenv(cache.ENV, str(tmp_path / "own"))
    assert cache.cache_root() == tmp_path / "own"


MANIFESTS = [
    '{"files": ["__init__.py", "model.py", "variational.py", "sensitivities.py", "flow.py"]}',
    "[]",
    '{"files": null}',
    '{"files": {"__init__.py": 1, "model.py": 2, "variational.py": 3, "sensitivities.py": 4,'
    ' "flow.py": 5}}',
    '"text"',
    "",
    "\xff",
]


@pytest.mark.parametrize("text", MANIFESTS)
def test_a_damaged_manifest_is_named_not_a_traceback(tmp_path, text):
    files = {f"{m}.py": "" for m in cache.MODULES} | {"__init__.py": "N = 1\n"}
    cache.write_package(files, tmp_path)
    (tmp_path / cache.MANIFEST).write_text(text, encoding="latin-1")
    why = cache.damage(tmp_path)
    assert isinstance(why, str) and "manifest" in why


#: what a subprocess runs: the model's rhs at one point, printed
_USE = (
    "import sys; from swimcore.model import Model; "
    "m = Model(**__import__('json').loads(sys.argv[1])); "
    "print(repr(m.rhs(0.3, 0.2, -0.4, 2.0, 0.5, 3.0)))"
)


def _use(keys, folder):
    env = {**os.environ, "PYTHONPATH": str(ROOT), cache.ENV: str(folder)}
    r = subprocess.run(
        [sys.executable, "-c", _USE, json.dumps(keys)],
        env=env,
        text=True,
        capture_output=True,
        timeout=600,
    )
    return r.stdout, r.stderr, r.returncode


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A cache holding one model's package, derived and compiled by a first process."""
    folder = tmp_path_factory.mktemp("cache")
    keys = {"drag_ratio": 1.25}
    out, err, rc = _use(keys, folder)
    assert rc == 0 and "deriving model" in err, err[-3000:]
    return folder, keys, out


@pytest.mark.slow
@pytest.mark.parametrize(
    "damage",
    ["truncate .nbi", "truncate .nbc", "garbage .nbi", "garbage .nbc"],
)
def test_damaged_compiled_code_is_compiled_again_in_one_line(built, damage, monkeypatch):
    """A truncated or foreign numba index (.nbi) or code file (.nbc) in an entry's
    __pycache__ gave a traceback: now one line says so and compiles it again."""
    folder, keys, first = built
    monkeypatch.setenv(cache.ENV, str(folder))
    pycache = cache.entry(ModelSpec(**keys)) / "__pycache__"
    how, suffix = damage.split()
    targets = sorted(pycache.glob(f"*{suffix}"))
    assert targets, sorted(p.name for p in pycache.iterdir())
    for f in targets:
        data = f.read_bytes()
        f.write_bytes(data[: len(data) // 2] if how == "truncate" else b"\x00garbage" * 8)
    out, err, rc = _use(keys, folder)
    assert rc == 0 and out == first, err[-3000:]
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "compiled code" in lines[0] and "compiling it again" in lines[0]
    assert "Traceback" not in err
    out, err, rc = _use(keys, folder)  # healed: silent
    assert rc == 0 and out == first and err == ""

"""The generated packages of the model family (derive/core/family.py, python -m derive --model)
against the independent numpy formulation of tests/test_chain.py, their variational outputs
against central finite differences, swimcore.model.Model and its per-user cache (derive once,
a second process waits, a damaged entry is rebuilt), and bad model files refused before
anything is derived.

The numerical checks run the generated functions' Python source (``py_func``: the text
numba compiles) so that each variant costs a derivation and no compilation; the compiled
code is checked against it for both solves."""

import fcntl
import functools
import itertools
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from derive import __main__ as cli
from derive.core import family
from swimcore.model import Model, cache
from swimcore.model import model as model_module
from swimcore.model.spec import ModelSpec
from tests.test_chain import VARIANTS, reference_rhs

ROOT = Path(__file__).resolve().parents[1]
RNG = np.random.default_rng(1919)
_names = itertools.count()

#: variant -> solve (None: the model's default); three links and the paper's model are the
#: committed packages of models/*.toml
CASES = {
    "paper": None,
    "three_links": None,
    "magnetised_tail": None,
    "long_tail": None,
    "drag_ratio_1.5": None,
    "tilted": None,
    "elliptic": None,
    "four_links_mixed": None,  # N = 4: the kernel solve by default
    "tilted_kernel": "kernel",
    "three_links_kernel": "kernel",
}
COMMITTED = {"paper": "paper", "three_links": "three_link"}


def _spec(case):
    return VARIANTS[case.removesuffix("_kernel")]


@functools.cache
def _package(case, tmp_root):
    """The case's package imported (the committed one where there is one)."""
    if case in COMMITTED:
        folder = ROOT / "models" / "generated" / COMMITTED[case]
    else:
        folder = Path(tmp_root) / case
        cache.write_package(family.package(_spec(case), CASES[case]), folder)
    return cache.import_package(folder, f"_family_test_{next(_names)}")


@pytest.fixture(scope="module")
def packages(tmp_path_factory):
    root = str(tmp_path_factory.mktemp("packages"))
    return lambda case: _package(case, root)


def _python(package, name):
    return cache.function(package, name).py_func


def _points(n, count=20):
    for _ in range(count):
        z = np.concatenate([RNG.uniform(-np.pi, np.pi, 1), RNG.uniform(-2.5, 2.5, n - 1)])
        yield (
            RNG.uniform(0, 10),
            z,
            RNG.uniform(-10, 10),
            RNG.uniform(-2, 2),
            RNG.uniform(0.1, 20),
        )


@pytest.mark.parametrize("case", CASES)
def test_rhs_matches_independent_formulation(packages, case):
    spec, pkg = _spec(case), packages(case)
    assert (CASES[case] or family.default_solve(spec.n_links)) == pkg.SOLVE
    rhs = _python(pkg, "rhs")
    for t, z, beta, gamma, omega in _points(spec.n_links):
        want = reference_rhs(spec, t, z, beta, gamma, omega)
        got = np.array(rhs(t, *z, beta, gamma, omega))
        assert np.allclose(got, want, rtol=1e-10, atol=1e-10 * (1 + abs(beta))), (got, want)


def _central(f, x, h):
    """Central differences of f (a vector function) at x, one column per entry of x."""
    cols = []
    for k in range(len(x)):
        xp, xm = np.array(x, float), np.array(x, float)
        xp[k] += h
        xm[k] -= h
        cols.append((np.asarray(f(xp)) - np.asarray(f(xm))) / (2 * h))
    return np.array(cols).T


@pytest.mark.parametrize("case", CASES)
def test_variational_matches_finite_differences(packages, case):
    """d(zdot, xdot)/dz and /d(beta, gamma, omega) of rhs_variational against central
    differences of the generated rhs; its f is rhs's; rhs_monodromy's outputs are
    rhs_variational's to the last bit (both integration levels take the same steps)."""
    n, pkg = _spec(case).n_links, packages(case)
    rhs, var, mono = (_python(pkg, f) for f in ("rhs", "rhs_variational", "rhs_monodromy"))
    for t, z, beta, gamma, omega in _points(n, 8):
        v = np.array(var(t, *z, beta, gamma, omega))
        f, dz, dp = v[: n + 2], v[n + 2 : n + 2 + (n + 1) * n], v[n + 2 + (n + 1) * n :]
        assert len(dp) == (n + 1) * 3
        assert np.allclose(f, rhs(t, *z, beta, gamma, omega), rtol=1e-12, atol=1e-12)
        fd_z = _central(lambda x: rhs(t, *x, beta, gamma, omega)[: n + 1], z, 1e-6)
        fd_p = _central(lambda p: rhs(t, *z, *p)[: n + 1], [beta, gamma, omega], 1e-6)
        scale = 1 + np.max(np.abs(f))
        assert np.allclose(dz.reshape(n + 1, n), fd_z, rtol=1e-6, atol=1e-6 * scale)
        assert np.allclose(dp.reshape(n + 1, 3), fd_p, rtol=1e-6, atol=1e-6 * scale)
        m = np.array(mono(t, *z, beta, gamma, omega))
        assert np.array_equal(m[:n], f[:n])
        assert np.array_equal(m[n:].reshape(n, n), dz.reshape(n + 1, n)[:n])


def _with(spec, name, value):
    """The model with one parameter (as MODEL_PARAMETER_NAMES names it) set to value."""
    keys = spec.as_dict()
    if "[" in name:
        key, index = name.rstrip("]").split("[")
        keys[key] = list(keys[key])
        keys[key][int(index)] = value
    else:
        keys[name] = value
    return ModelSpec(**keys)


def _value(spec, name):
    if "[" in name:
        key, index = name.rstrip("]").split("[")
        return getattr(spec, key)[int(index)]
    return getattr(spec, name)


@pytest.mark.parametrize("case", ["paper", "three_links", "tilted", "elliptic", "four_links_mixed"])
def test_model_sensitivities_match_finite_differences(packages, case):
    """d(zdot, xdot)/d(every model parameter) against central differences of the
    independent formulation in that parameter."""
    spec, pkg = _spec(case), packages(case)
    n = spec.n_links
    names = pkg.MODEL_PARAMETER_NAMES
    sens = _python(pkg, "rhs_model_sensitivities")
    h = 1e-6
    for t, z, beta, gamma, omega in _points(n, 4):
        got = np.array(sens(t, *z, beta, gamma, omega)).reshape(n + 1, len(names))
        for k, name in enumerate(names):
            v = _value(spec, name)
            up, down = (
                reference_rhs(_with(spec, name, v + s), t, z, beta, gamma, omega) for s in (h, -h)
            )
            want = (up - down)[: n + 1] / (2 * h)
            assert np.allclose(got[:, k], want, rtol=1e-6, atol=1e-6 * (1 + abs(beta))), (
                name,
                got[:, k],
                want,
            )


@pytest.mark.parametrize("case", ["paper", "tilted_kernel"])
def test_compiled_equals_python_source(packages, case):
    """The compiled functions are the Python source's (closed form and kernel solve)."""
    n, pkg = _spec(case).n_links, packages(case)
    for t, z, beta, gamma, omega in _points(n, 3):
        for name in ("rhs", "rhs_variational"):
            fn = cache.function(pkg, name)
            got, want = fn(t, *z, beta, gamma, omega), fn.py_func(t, *z, beta, gamma, omega)
            assert np.allclose(got, want, rtol=1e-13, atol=1e-13 * (1 + abs(beta)))


def test_generic_paper_package_equals_generated(packages):
    """models/generated/paper (the generic pipeline) and generated/ (the paper's own
    derivation, derive/core/nondim.py) give the same rhs and variational outputs."""
    import generated.model
    import generated.variational

    pkg = packages("paper")
    pairs = [
        (generated.model.rhs, "rhs"),
        (generated.variational.rhs_variational, "rhs_variational"),
        (generated.variational.rhs_monodromy, "rhs_monodromy"),
    ]
    for t, z, beta, gamma, omega in _points(2, 10):
        for paper, name in pairs:
            want = np.array(paper.py_func(t, *z, beta, gamma, omega))
            got = np.array(_python(pkg, name)(t, *z, beta, gamma, omega))
            assert np.allclose(got, want, rtol=1e-12, atol=1e-12 * (1 + abs(beta)))


@pytest.mark.parametrize("case", ["paper", "three_links", "four_links_mixed"])
def test_metadata(packages, case):
    spec, pkg = _spec(case), packages(case)
    model = Model(spec)
    assert pkg.N_LINKS == model.n_links == spec.n_links
    assert (
        pkg.STATE_NAMES
        == model.state_names
        == tuple(str(s) for s in family.state_symbols(spec.n_links))
    )
    assert model.model_parameter_names == pkg.MODEL_PARAMETER_NAMES
    assert model.parameter_names == pkg.PARAMETER_NAMES
    assert spec.has_symmetry == pkg.HAS_SYMMETRY
    assert spec.content_hash() == pkg.CONTENT_HASH
    assert ModelSpec(**pkg.MODEL) == spec.replace(name="model")
    for name in model.model_parameter_names:  # every name is a key of the model file
        assert _with(spec, name, _value(spec, name)) == spec


# --- Model and the cache ------------------------------------------------------------------


def test_paper_model_uses_generated():
    import generated.model
    import generated.variational

    for model in (Model(), Model(ROOT / "models" / "paper.toml"), Model(lengths=[1, 1])):
        assert model.is_paper and model.solve == "closed form"
        assert model.rhs is generated.model.rhs
        assert model.rhs_variational is generated.variational.rhs_variational
        assert model.rhs_monodromy is generated.variational.rhs_monodromy
    assert not Model(lengths=[1, 1, 1]).is_paper


def test_model_arguments():
    assert Model(ROOT / "models" / "three_link.toml") == Model(lengths=[1.0, 1.0, 1.0])
    assert Model(Model(drag_ratio=1.5)).spec.drag_ratio == 1.5
    with pytest.raises(ValueError, match="not both"):
        Model(ROOT / "models" / "paper.toml", drag_ratio=1.5)
    with pytest.raises(ValueError, match="unknown model key 'lenghts'"):
        Model(lenghts=[1, 1])


def test_import_model_loads_no_sympy():
    code = (
        "import sys; from swimcore.model import Model; m = Model(); m.rhs; "
        "print([k for k in ('sympy', 'derive') if k in sys.modules])"
    )
    r = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert r.returncode == 0 and r.stdout.strip() == "[]", r.stderr[-2000:]


#: what a subprocess runs: the model's rhs at one point, printed
_USE = (
    "import sys; from swimcore.model import Model; "
    "m = Model(**__import__('json').loads(sys.argv[1])); "
    "print(repr(m.rhs(0.3, 0.2, -0.4, 2.0, 0.5, 3.0)))"
)


def _use(keys, cache_dir, wait=True):
    env = {**os.environ, "PYTHONPATH": str(ROOT), cache.ENV: str(cache_dir)}
    p = subprocess.Popen(
        [sys.executable, "-c", _USE, json.dumps(keys)],
        env=env,
        text=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    )
    return (*p.communicate(timeout=600), p.returncode) if wait else p


KEYS = {"drag_ratio": 1.5}


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A cache holding the package of KEYS, built by a first process."""
    folder = tmp_path_factory.mktemp("cache")
    out, err, rc = _use(KEYS, folder)
    assert rc == 0, err[-3000:]
    assert err.count("deriving model") == 1 and "done in" in err
    return folder, out


def _reference_line(keys):
    return repr(tuple(reference_rhs(ModelSpec(**keys), 0.3, [0.2, -0.4], 2.0, 0.5, 3.0)))


@pytest.mark.slow
def test_first_use_derives_second_does_not(built):
    folder, first = built
    assert np.allclose(eval(first), eval(_reference_line(KEYS)), rtol=1e-12)
    out, err, rc = _use(KEYS, folder)
    assert rc == 0 and out == first and err == ""
    assert len(list(folder.iterdir())) == 1  # one model, nothing else


@pytest.mark.slow
def test_derive_model_without_out_uses_the_cache(built, tmp_path):
    """python -m derive --model FILE fills (here: finds) the cache swimcore uses."""
    folder, _ = built
    path = tmp_path / "m.toml"
    path.write_text(ModelSpec(**KEYS).to_toml())
    r = subprocess.run(
        [sys.executable, "-m", "derive", "--model", str(path)],
        text=True,
        capture_output=True,
        timeout=600,
        env={**os.environ, "PYTHONPATH": str(ROOT), cache.ENV: str(folder)},
    )
    assert r.returncode == 0 and r.stderr == "", r.stderr[-2000:]
    assert "its package is" in r.stdout and str(folder) in r.stdout


def test_unwritable_cache_is_one_clear_error(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("")
    monkeypatch.setenv(cache.ENV, str(tmp_path / "file"))
    with pytest.raises(OSError, match=f"cannot be written.*set {cache.ENV}"):
        _ = Model(drag_ratio=1.25).rhs


@pytest.mark.slow
def test_damaged_entry_is_rebuilt(built, monkeypatch):
    folder, first = built
    monkeypatch.setenv(cache.ENV, str(folder))
    entry = cache.entry(ModelSpec(**KEYS))
    assert cache.damage(entry) is None
    good = (entry / "model.py").read_text()
    (entry / "model.py").write_text(good[: len(good) // 2])
    assert cache.damage(entry) == "model.py does not match its manifest"
    out, err, rc = _use(KEYS, folder)
    assert rc == 0 and out == first
    assert "damaged (model.py does not match its manifest)" in err and "done in" in err
    assert cache.damage(entry) is None and (entry / "model.py").read_text() == good


def test_damage_names_what_is_wrong(tmp_path):
    files = {
        "__init__.py": "N = 1\n",
        "model.py": "",
        "variational.py": "",
        "sensitivities.py": "",
        "flow.py": "",
    }
    cache.write_package(files, tmp_path)
    assert cache.damage(tmp_path) is None
    (tmp_path / "variational.py").unlink()
    assert cache.damage(tmp_path) == "variational.py is missing"
    (tmp_path / cache.MANIFEST).write_text("{not json")
    assert "manifest cannot be read" in cache.damage(tmp_path)
    (tmp_path / cache.MANIFEST).unlink()
    assert cache.damage(tmp_path) == "it has no manifest"


@pytest.mark.slow
def test_concurrent_second_process_waits(tmp_path, monkeypatch):
    """A second process asking for a model the first is deriving waits for it and derives
    nothing itself (it is started once the first holds the entry's lock exclusively)."""
    keys = {"ellipticity": 0.5}
    monkeypatch.setenv(cache.ENV, str(tmp_path))
    entry = cache.entry(ModelSpec(**keys))
    lock = entry.with_name(entry.name + ".lock")
    first = _use(keys, tmp_path, wait=False)
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and first.poll() is None:
        if lock.exists():
            with open(lock, "rb") as f:
                try:
                    fcntl.flock(f, fcntl.LOCK_SH | fcntl.LOCK_NB)
                    fcntl.flock(f, fcntl.LOCK_UN)
                except BlockingIOError:
                    break  # the first process is deriving
        time.sleep(0.05)
    assert first.poll() is None, "the first process ended before it was seen deriving"
    out2, err2, rc2 = _use(keys, tmp_path)
    out1, err1 = first.communicate(timeout=600)
    assert first.returncode == 0 and rc2 == 0, err1[-2000:] + err2[-2000:]
    assert "deriving model" in err1 and "deriving" not in err2.replace("deriving it into", "")
    assert "waiting for another process deriving it" in err2 and "waited" in err2
    assert out1 == out2
    assert np.allclose(eval(out1), eval(_reference_line(keys)), rtol=1e-12)


# --- python -m derive --model ---------------------------------------------------------------

BAD = {
    "unknown key": ("lengths = [1.0, 1.0]\nstifness = [2.0]\n", "stifness"),
    "wrong length": ("lengths = [1.0, 1.0, 1.0]\nstiffness = [1.0]\n", "stiffness"),
    "one link": ("lengths = [1.0]\n", "lengths"),
    "non-positive length": ("lengths = [1.0, -1.0]\n", "lengths[1]"),
    "zero stiffness": ("stiffness = [1.0, 0.0]\n", "stiffness[1]"),
    "not finite": ("ellipticity = nan\n", "ellipticity"),
    "nothing magnetised": ("magnetization = [0.0, 0.0]\n", "magnetization"),
    "negative drag ratio": ("drag_ratio = -1.0\n", "drag_ratio"),
    "too many links": (f"lengths = [{', '.join(['1.0'] * 12)}]\n", "at most 8"),
    "not TOML": ("lengths = [1.0, \n", "not TOML"),
}


@pytest.mark.parametrize(
    "case",
    # each case is a process importing sympy (~3 s): one in the default tier
    [c if c == "unknown key" else pytest.param(c, marks=pytest.mark.slow) for c in BAD],
)
def test_bad_model_file_one_line_exit_2_before_deriving(tmp_path, case):
    text, named = BAD[case]
    path = tmp_path / "bad.toml"
    path.write_text(text)
    out = tmp_path / "out"
    code = (
        "import sys; from derive.__main__ import main; rc = main(sys.argv[1:]); "
        "print('sympy' in sys.modules); sys.exit(rc)"
    )
    r = subprocess.run(
        [sys.executable, "-c", code, "--model", str(path), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
    )
    assert r.returncode == 2
    assert r.stdout.strip() == "False"  # nothing derived, sympy not loaded
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("python -m derive: error: model file")
    assert named in lines[0] and "Traceback" not in r.stderr
    assert not out.exists()


def test_model_out_writes_a_package_that_imports_and_checks(tmp_path, capsys):
    out = tmp_path / "pkg"
    model = str(ROOT / "models" / "paper.toml")
    assert cli.main(["--model", model, "--out", str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == sorted(cli.PACKAGE_FILES)
    pkg = cache.import_package(out, f"_family_test_{next(_names)}")
    assert pkg.N_LINKS == 2 and pkg.SOLVE == "closed form"
    # the committed package of models/paper.toml is what --model emits, byte for byte
    for name in cli.PACKAGE_FILES:
        committed = ROOT / "models" / "generated" / "paper" / name
        assert (out / name).read_text() == committed.read_text()
    assert cli.main(["--model", model, "--out", str(out), "--check"]) == 0
    (out / "model.py").write_text("# changed\n")
    capsys.readouterr()
    assert cli.main(["--model", model, "--out", str(out), "--check"]) == 1
    err = capsys.readouterr().err
    assert "stale:" in err and "model.py" in err and "--model FILE --out DIR" in err
    assert cli.main(["--model", model, "--out", str(out)]) == 0  # rewritten
    assert cli.main(["--model", model, "--out", str(out), "--check"]) == 0


def test_model_out_refuses_a_foreign_folder(tmp_path, capsys):
    (tmp_path / "notes.txt").write_text("mine")
    assert cli.main(["--model", str(ROOT / "models" / "paper.toml"), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "--out" in err and "notes.txt" in err and len(err.strip().splitlines()) == 1
    assert (tmp_path / "notes.txt").read_text() == "mine"


@pytest.mark.parametrize(
    "argv, flag",
    [(["--out", "x"], "--out needs --model"), (["--solve", "kernel"], "--solve needs --model")],
)
def test_model_options_need_model(argv, flag, capsys):
    assert cli.main(argv) == 2
    assert flag in capsys.readouterr().err


def test_every_committed_model_has_its_package():
    """--check covers models/*.toml: each has a package in models/generated/<name>/ that
    render_all regenerates (compared there byte for byte)."""
    for path in sorted((ROOT / "models").glob("*.toml")):
        folder = ROOT / "models" / "generated" / path.stem
        assert sorted(p.name for p in folder.glob("*.py")) == sorted(cli.PACKAGE_FILES)
        init = (folder / "__init__.py").read_text()
        assert ModelSpec.from_file(path).content_hash() in init


def test_state_and_parameter_names_rules():
    for n in range(2, 9):
        assert model_module.state_names(n) == tuple(str(s) for s in family.state_symbols(n))
        assert model_module.model_parameter_names(n) == family.model_parameter_names(n)
    assert len(family.model_parameter_names(4)) == 4 * 4 - 1

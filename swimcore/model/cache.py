"""Generated packages of the family's models, derived and compiled on first use into a
per-user cache, never into the installed package (which may be read-only).

An entry is ``<root>/<model content sha256>/<derive/core sha256, 16 digits>/``: the
package that ``python -m derive --model`` emits (derive/core/family.py) plus a
``manifest.json`` with the sha256 of each of its files, written last; the parametric
package of N links (family.parametric_package: the model parameters as run-time
arguments, one package for every model of N links) is ``<root>/parametric-<N>/...``.
``<root>`` is $SWIMMER_MODEL_CACHE, else $XDG_CACHE_HOME/swimmer/models, else
~/.cache/swimmer/models.  Keying on derive/core's sources too
means a changed derivation derives again, and two checkouts of different versions do not
take turns overwriting one entry.

Concurrency: one lock file per entry (fcntl.flock).  Readers hold it shared while they
check and import an entry; the one process that derives holds it exclusively, builds the
package in a temporary folder beside the entry, renames it into place (atomic) and
compiles it before letting go, so a second process asking for the same model waits and
then imports what the first one built.  An entry whose files do not match its manifest
(or without one) is damaged: it is derived again.  numba's compiled code of an entry
(its __pycache__: .nbi indexes, .nbc code, Python's .pyc) is checked by loading it: where
that fails, __pycache__ is removed and compiled again, saying so in one line; where it
fails again, the error is one line naming the entry to remove.

Deriving needs derive/ (sympy): it is imported inside ``_build`` only, so that using a
cached model, or the paper's, loads no sympy.
"""

import contextlib
import fcntl
import hashlib
import importlib
import importlib.util
import json
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from .spec import ModelSpec

ENV = "SWIMMER_MODEL_CACHE"
MANIFEST = "manifest.json"
#: the modules of a model's package (derive/core/family.py) and what they define
MODULES = {
    "model": ("rhs",),
    "variational": ("rhs_monodromy", "rhs_variational"),
    "sensitivities": ("rhs_model_sensitivities",),
    "flow": ("integrate_level",),
}


def cache_root() -> Path:
    """$SWIMMER_MODEL_CACHE, else $XDG_CACHE_HOME/swimmer/models, else
    ~/.cache/swimmer/models (the XDG base directory specification: a relative
    XDG_CACHE_HOME is invalid and ignored)."""
    env = os.environ.get(ENV)
    if env:
        return Path(env).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
    return base / "swimmer" / "models"


def _derive_version() -> str:
    """sha256 of derive/core's sources (derive/core/provenance.py, which loads no sympy)."""
    from derive.core.provenance import source_hash  # deriving's inputs: imported when used

    return source_hash("core")


def _key(spec: ModelSpec, parametric: bool) -> str:
    return f"parametric-{spec.n_links}" if parametric else spec.content_hash()


def entry(spec: ModelSpec, parametric: bool = False) -> Path:
    """The folder of a model's package in the cache (``parametric``: of the parametric
    package of its number of links)."""
    return cache_root() / _key(spec, parametric) / _derive_version()[:16]


def _digest(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def damage(folder: Path) -> str | None:
    """Why ``folder`` is not a complete package (None when it is one)."""
    try:
        files = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))["files"]
    except FileNotFoundError:
        return "it has no manifest"
    except (OSError, ValueError, KeyError, TypeError) as exc:
        return f"its manifest cannot be read ({exc})"
    if not isinstance(files, dict) or not all(
        isinstance(k, str) and isinstance(v, str) and "/" not in k for k, v in files.items()
    ):
        return "its manifest is not a table of file names and digests"
    for name in [f"{m}.py" for m in MODULES] + ["__init__.py"]:
        if name not in files:
            return f"its manifest lacks {name}"
    for name, digest in files.items():
        path = folder / name
        if not path.is_file():
            return f"{name} is missing"
        if _digest(path) != digest:
            return f"{name} does not match its manifest"
    return None


def write_package(files: Mapping[str, str], folder: Path) -> None:
    """Write a package's files ({name: text}) into ``folder``, then the manifest."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        (folder / name).write_text(text, encoding="utf-8")
    manifest = {"files": {name: _digest(folder / name) for name in files}}
    (folder / MANIFEST).write_text(
        json.dumps(manifest, indent=1, sort_keys=True) + "\n", encoding="utf-8"
    )


def import_package(folder: Path, name: str) -> ModuleType:
    """The package in ``folder`` imported as ``name`` with its modules loaded: a namespace
    of its functions and metadata (its ``__init__``'s constants)."""
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            name, folder / "__init__.py", submodule_search_locations=[str(folder)]
        )
        if spec is None or spec.loader is None:  # never for a .py file; for the type checker
            raise ImportError(f"{folder / '__init__.py'} has no module loader")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        try:
            spec.loader.exec_module(module)
        except BaseException:
            del sys.modules[name]
            raise
    package = sys.modules[name]
    for sub in MODULES:
        importlib.import_module(f"{name}.{sub}")
    return package


def function(package: ModuleType, name: str) -> Callable[..., Any]:
    """A generated function of a package by name."""
    for sub, names in MODULES.items():
        if name in names:
            return getattr(getattr(package, sub), name)
    raise KeyError(name)


def compile_package(package: ModuleType) -> None:
    """Compile (or load from numba's cache) what every use needs: the flow, one
    specialisation for every level, with the right-hand sides inlined (each of them
    compiles on its own only when first called from Python: rhs_variational alone takes
    a third of the flow's time)."""
    flow = package.flow
    q = np.ones(flow.P)
    flow.integrate_level(
        np.zeros(flow.N_MODEL), 0.0, 0.01, 1.0, 0.5, 2.0, flow.FULL, flow.N_VAR, 1e-6, 1e-8, 100, q
    )


def _module_name(folder: Path) -> str:
    return f"swimmer_model_{folder.parent.name[:16]}_{folder.name}"


@contextlib.contextmanager
def _locked(path: Path, shared: bool, waiting: str) -> Iterator[None]:
    """flock on ``path``; when another process holds it, prints ``waiting`` and how long."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        f = open(path, "a+b")  # noqa: SIM115 (held open for the lock, closed below)
    except OSError as exc:
        raise OSError(
            f"the model cache {cache_root()} cannot be written "
            f"({exc.strerror or exc}); set {ENV} to a writable folder"
        ) from None
    with f:
        mode = fcntl.LOCK_SH if shared else fcntl.LOCK_EX
        try:
            fcntl.flock(f, mode | fcntl.LOCK_NB)
        except BlockingIOError:
            t0 = time.perf_counter()
            print(f"swimcore: {waiting} ...", end="", file=sys.stderr, flush=True)
            fcntl.flock(f, mode)
            print(f" waited {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)


#: the packages of the committed model files (models/<name>.toml), in a source checkout
COMMITTED = Path(__file__).resolve().parents[2] / "models" / "generated"


def _constant(init_text: str, name: str) -> str | None:
    """The string constant ``name = '...'`` of a generated package's __init__, or None."""
    prefix = f"{name} = '"
    for line in init_text.splitlines():
        if line.startswith(prefix) and line.endswith("'"):
            return line[len(prefix) : -1]
    return None


def committed(spec: ModelSpec) -> Path | None:
    """The folder of the committed package of model ``spec`` (models/generated/<name>/):
    one emitted from the same model by the same derive/core sources (``python -m derive
    --check`` keeps them current), with all its modules; None where there is none (an
    installed wheel has no models/)."""
    if not COMMITTED.is_dir():
        return None
    content, source = spec.content_hash(), ""
    for init in sorted(COMMITTED.glob("*/__init__.py")):
        try:
            text = init.read_text(encoding="utf-8")
        except OSError:
            continue
        if _constant(text, "CONTENT_HASH") != content:
            continue
        source = source or _derive_version()
        modules = all((init.parent / f"{m}.py").is_file() for m in MODULES)
        if _constant(text, "SOURCE_HASH") == source and modules:
            return init.parent
    return None


def load(spec: ModelSpec, label: str, parametric: bool = False) -> ModuleType:
    """The package of model ``spec``: the committed one where it is current (``committed``),
    else from the cache, derived and compiled first where the cache has none (or a damaged
    one); ``label`` names the model in what is printed; ``parametric``: the parametric
    package of its number of links."""
    if not parametric and (folder := committed(spec)) is not None:
        return import_package(folder, f"swimmer_model_committed_{folder.name}")
    folder = entry(spec, parametric)
    if parametric:
        label = f"{spec.n_links}-link parametric package (for {label})"
    lock = folder.with_name(folder.name + ".lock")
    waiting = f"model {label}: waiting for another process deriving it into {folder}"
    with _locked(lock, shared=True, waiting=waiting):
        if damage(folder) is None:
            package, failure = _loaded(folder)
            if package is not None:
                return package
    with _locked(lock, shared=False, waiting=waiting):
        why = damage(folder)
        if why is not None:
            _build(spec, label, folder, why if folder.exists() else None, parametric)
            return import_package(folder, _module_name(folder))
        package, failure = _loaded(folder)
        if package is not None:
            return package
        print(
            f"swimcore: the compiled code of model {label} in {folder / '__pycache__'} is "
            f"damaged ({failure}): compiling it again ...",
            end="",
            file=sys.stderr,
            flush=True,
        )
        t0 = time.perf_counter()
        shutil.rmtree(folder / "__pycache__", ignore_errors=True)
        package, failure = _loaded(folder)
        if package is None:
            print(" failed", file=sys.stderr, flush=True)
            raise OSError(
                f"the cached package of model {label} cannot be loaded ({failure}); "
                f"remove {folder} and run again"
            )
        print(f" done in {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)
        return package


def _loaded(folder: Path) -> tuple[ModuleType | None, str | None]:
    """(package, None) where the entry imports and its flow runs from numba's cache (or
    compiles), else (None, why): a truncated or foreign .nbi/.nbc or .pyc raises from
    pickle, marshal or numba itself, whatever its type."""
    name = _module_name(folder)
    try:
        package = import_package(folder, name)
        compile_package(package)
        return package, None
    except Exception as exc:  # any damage, whatever its type: the caller says which
        for key in [k for k in sys.modules if k == name or k.startswith(name + ".")]:
            del sys.modules[key]
        return None, f"{type(exc).__name__}: {' '.join(str(exc).split())[:200]}"


def _build(
    spec: ModelSpec, label: str, folder: Path, damaged: str | None, parametric: bool
) -> None:
    """Derive the model's package into a temporary folder, rename it into place, compile."""
    from derive.core import family  # sympy: only to derive

    t0 = time.perf_counter()
    solve = "kernel" if parametric else family.default_solve(spec.n_links)
    what = (
        f"the cached package of model {label} in {folder} is damaged ({damaged}): deriving it again"
        if damaged
        else f"deriving model {label} ({spec.n_links} links, {solve}) into {folder}"
    )
    print(f"swimcore: {what} and compiling it ...", end="", file=sys.stderr, flush=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{folder.name}.", dir=folder.parent))
    try:
        write_package(
            family.parametric_package(spec.n_links) if parametric else family.package(spec), tmp
        )
        if folder.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{folder.name}.old.", dir=folder.parent))
            os.rename(folder, old / "entry")
            shutil.rmtree(old)
        os.rename(tmp, folder)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        print(" failed", file=sys.stderr, flush=True)
        raise
    compile_package(import_package(folder, _module_name(folder)))
    print(f" done in {time.perf_counter() - t0:.1f} s", file=sys.stderr, flush=True)

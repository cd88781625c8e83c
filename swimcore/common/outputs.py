"""Output folders a command may write (docs/design.md, 'Validation and outputs').

A command that writes a folder replaces it whole (``reproduce`` swaps a new one in) or
clears its own files in it (the atlas's tiles).  It may do so only where the folder is
missing, empty, or an earlier output of the same command: one whose marker file
(reproduce's manifest.json, the atlas checkpoint's atlas.json) says so and that holds
nothing the marker does not account for.  Anything else is refused with a one-line
``ValueError`` before anything is computed, and the user's files are left alone.  The
current folder and the folders above it are never written as outputs (a swap would take
the working directory away).

Every file and folder is written atomically: a file under a temporary name beside it, renamed
onto it (``atomic_file``); a folder built beside its target and swapped in whole, with its
``manifest.json`` (settings, version, the sha256 and size of every file) written last.
"""

import contextlib
import hashlib
import json
import math
import numbers
import os
import shutil
import tempfile
import time
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

from . import validate

#: a file or folder name as the API takes it
PathLike = str | os.PathLike[str]


def output_folder(
    name: str, path: PathLike, command: str, foreign: Callable[[Path], str | None]
) -> Path:
    """``path`` as a Path when ``command`` may write the folder there (else ValueError).

    ``foreign(folder)`` says why an existing folder that is not empty is not an earlier
    output of ``command`` (None when it is one).  The checks of
    ``validate.output_folder`` come first (not a file; a writable ancestor)."""
    p = validate.output_folder(name, path)
    if p.is_symlink():
        raise ValueError(f"{name} {path} is a symbolic link; name the folder itself")
    if not p.exists():
        return p
    if any(p.iterdir()):
        why = foreign(p)
        if why is not None:
            raise ValueError(
                f"{name} {path} is not empty and is not an earlier output of "
                f"{command} ({why}); its files are left alone: name a new or "
                "empty folder"
            )
    real, cwd = p.resolve(), Path.cwd().resolve()
    if real == cwd or real in cwd.parents:
        where = "the current folder" if real == cwd else "a folder that holds the current one"
        raise ValueError(
            f"{name} {path} is {where}, which an output never replaces; name another folder"
        )
    return p


def files(folder: PathLike) -> list[str]:
    """The relative names (a/b.txt) of everything in ``folder`` that is not a folder
    (links to folders included, not followed), sorted."""
    folder = Path(folder)
    out = []
    for root, dirs, names in os.walk(folder):
        rel = Path(root).relative_to(folder)
        out += [(rel / n).as_posix() for n in names]
        out += [(rel / d).as_posix() for d in dirs if os.path.islink(os.path.join(root, d))]
    return sorted(out)


def unlisted(folder: PathLike, listed: Callable[[str], bool]) -> str | None:
    """Why ``folder`` holds more than ``listed(name)`` accepts (None when it does not):
    the first few names it does not accept."""
    extra = [f for f in files(folder) if not listed(f)]
    if not extra:
        return None
    more = f" and {len(extra) - 3} more" if len(extra) > 3 else ""
    return f"it holds {', '.join(extra[:3])}{more}"


def umask() -> int:
    """The process's umask (read without changing it for longer than the call)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_file(path: PathLike) -> Iterator[Path]:
    """Yields a temporary path beside ``path`` (same suffix); renamed onto ``path`` when the
    block completes, removed when it fails."""
    p = Path(path)
    fd, tmp = tempfile.mkstemp(
        dir=p.parent if str(p.parent) else ".", prefix=f".{p.name}.", suffix=f".part{p.suffix}"
    )
    os.close(fd)
    os.chmod(tmp, 0o666 & ~umask())  # mkstemp makes 0600; a file gets the umask's mode
    try:
        yield Path(tmp)
        os.replace(tmp, p)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


#: the field of a JSON output that says why its nulls are null (``dumps``)
NULLS = "nulls"
_WHY = {"nan": "not a number (not computed, or undefined)", "inf": "+inf (overflows)"}


def finite_json(obj: Any) -> Any:
    """``obj`` with every NaN and infinity (Python's, numpy's) made None, and, where there
    was one and ``obj`` is a dict, its field ``nulls``: {where: why} for each, ``where`` a
    path such as ``points[3].V`` (JSON has no NaN or Infinity: json.loads of other
    languages refuses them)."""
    why = {}

    def walk(x: Any, where: str) -> Any:
        if isinstance(x, dict):
            return {k: walk(v, f"{where}.{k}" if where else str(k)) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [walk(v, f"{where}[{i}]") for i, v in enumerate(x)]
        if hasattr(x, "tolist") and not isinstance(x, (str, bytes)):
            return walk(x.tolist(), where)  # numpy arrays and scalars
        if isinstance(x, float) or (isinstance(x, numbers.Real) and not isinstance(x, int)):
            v = float(x)
            if not math.isfinite(v):
                why[where] = (
                    _WHY["nan"] if math.isnan(v) else (_WHY["inf"] if v > 0 else "-inf (overflows)")
                )
                return None
            return v
        return x

    out = walk(obj, "")
    if why and isinstance(out, dict):
        out[NULLS] = {**out.get(NULLS, {}), **why}
    return out


def dumps(obj: Any, **kwargs: Any) -> str:
    """json.dumps of ``finite_json(obj)``: never a NaN or Infinity (allow_nan=False)."""
    return json.dumps(finite_json(obj), allow_nan=False, **kwargs)


def sha256(path: PathLike) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def version() -> str:
    try:
        from importlib.metadata import version as _v

        return _v("swimmer")
    except Exception:
        return "unknown"


MANIFEST = "manifest.json"


def write_manifest(folder: PathLike, description: Mapping[str, Any]) -> dict[str, Any]:
    """manifest.json in ``folder``: ``description`` (parameters, tolerances, ...), the
    version, the sha256 and size of every other file, and ``"complete": true``."""
    folder = Path(folder)
    files = {}
    for f in sorted(folder.rglob("*")):
        if f.is_file() and f.name != MANIFEST:
            files[f.relative_to(folder).as_posix()] = {
                "sha256": sha256(f),
                "bytes": f.stat().st_size,
            }
    manifest = {
        "complete": True,
        "version": version(),
        "written": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        **description,
        "files": files,
    }
    (folder / MANIFEST).write_text(dumps(manifest, indent=1, sort_keys=True, default=float) + "\n")
    return manifest


def read_manifest(folder: PathLike) -> dict[str, Any]:
    """The manifest of a complete output folder; ValueError when it is missing, not
    complete, or a file differs from its recorded hash."""
    folder = Path(folder)
    path = folder / MANIFEST
    try:
        m = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{folder} has no {MANIFEST}: not a complete output") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path} cannot be read: {exc}") from None
    if not isinstance(m, dict) or m.get("complete") is not True:
        raise ValueError(f"{path} does not mark a complete output")
    for name, info in m.get("files", {}).items():
        f = folder / name
        if not f.is_file():
            raise ValueError(f"{f} is listed in {MANIFEST} but missing")
        if sha256(f) != info.get("sha256"):
            raise ValueError(f"{f} differs from the hash in {MANIFEST}")
    return m


@contextlib.contextmanager
def atomic_folder(path: PathLike) -> Iterator[Path]:
    """Yields a fresh temporary folder beside ``path``; when the block completes, it
    replaces ``path`` (the previous output is moved aside, then removed).  When the block
    fails or is interrupted, the temporary folder is removed and ``path`` is untouched."""
    p = Path(path).absolute()
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=p.parent, prefix=f".{p.name}.part-"))
    os.chmod(tmp, 0o777 & ~umask())  # mkdtemp makes 0700; a folder gets the umask's mode
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if p.exists():
        old = Path(tempfile.mkdtemp(dir=p.parent, prefix=f".{p.name}.old-"))
        os.rmdir(old)
        os.rename(p, old)
    os.rename(tmp, p)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)

"""numba's on-disk cache where it can be written, no cache (and one warning) where not.

``@numba.njit(cache=True)`` raises at decoration time ("cannot cache function ...: no
locator available") when neither NUMBA_CACHE_DIR, nor a __pycache__ beside the source,
nor the user's cache folder can be written; ``import swimcore`` would then fail.  Here the
dispatcher's ``enable_caching`` is wrapped: where numba finds no writable location, the
function is compiled without a cache, and one warning says so (docs/design.md, 'numba
cache').  Everything still runs; each process compiles again.
"""

import hashlib
import os
import warnings
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    # the locators a stamp is combined with (track_dependencies) take (py_func, py_file)
    # and keep _py_file, as this one does
    from numba.core.caching import UserProvidedCacheLocator as _Locator
else:
    _Locator = object

_state = {"installed": False, "warned": False, "tracking": False}


class UncachedWarning(UserWarning):
    """No writable numba cache location: compiled code is not cached."""


def allow_uncached() -> None:
    if _state["installed"]:
        return
    from numba.core import config
    from numba.core.dispatcher import Dispatcher

    original = Dispatcher.enable_caching

    def enable_caching(self: Any) -> None:
        try:
            original(self)
        except RuntimeError as exc:
            if "no locator available" not in str(exc):
                raise
            if not _state["warned"]:
                _state["warned"] = True
                # numba.core.config sets its settings at import (from the environment,
                # into its globals), which its annotations do not show
                where = (
                    f"NUMBA_CACHE_DIR={config.CACHE_DIR}"  # type: ignore[attr-defined]
                    if config.CACHE_DIR  # type: ignore[attr-defined]
                    else "__pycache__ beside the sources or the user cache folder"
                )
                warnings.warn(
                    f"swimcore: no writable numba cache location ({where}); "
                    "compiled code is not cached, so every run compiles again",
                    UncachedWarning,
                    stacklevel=2,
                )

    Dispatcher.enable_caching = enable_caching  # type: ignore[method-assign]  # on purpose
    _state["installed"] = True


# ------------------------------------------------------------- stamps with dependencies
#
# numba stamps a function's cache with the hash of its own source file only, but a
# compiled function carries the compiled code of every function it calls, also those
# from other files (inlined or linked into its cache entry): when only the callee's file
# changes, the caller's cache would stay valid and run the old callee (numba's docs,
# 'Cache invalidation'; numba's issue tracker, #1833).  Here a cached function's stamp
# also holds the hashes of the source files of the compiled functions its module can call (every
# dispatcher among the module's globals, or an attribute of a module of the same package
# among them, as ``integrate.integrate_level``), transitively: the module-level names
# are where numba resolves a callee, so a callee from another file is reached through them.


def _dispatchers(namespace: dict[str, Any]) -> Iterator[Any]:
    """The numba dispatchers among the values of a module namespace and of the modules of
    its own top-level package in it."""
    from types import ModuleType

    from numba.core.dispatcher import Dispatcher

    package = str(namespace.get("__name__", "")).partition(".")[0]
    for value in list(namespace.values()):
        if isinstance(value, Dispatcher):
            yield value
        elif (
            isinstance(value, ModuleType)
            and value.__dict__ is not namespace
            and value.__name__.partition(".")[0] == package
        ):
            for attr in list(vars(value).values()):
                if isinstance(attr, Dispatcher):
                    yield attr


def _dependency_files(namespace: dict[str, Any], seen: set[int] | None = None) -> set[str]:
    """The source files of the dispatchers reachable from a module namespace (through the
    namespaces of their own modules).  Memoised per namespace and size: a module still
    being imported grows, and is looked at again."""
    key = (id(namespace), len(namespace))
    if key in _reach:
        return _reach[key]
    seen = set() if seen is None else seen
    seen.add(id(namespace))
    files = set()
    for d in _dispatchers(namespace):
        files.add(d.py_func.__code__.co_filename)
        if id(d.py_func.__globals__) not in seen:
            files |= _dependency_files(d.py_func.__globals__, seen)
    _reach[key] = files
    return files


_reach: dict[tuple[int, int], set[str]] = {}


def _file_hash(path: str) -> str:
    st = os.stat(path)
    key = (path, st.st_mtime_ns, st.st_size)
    if key not in _hashes:
        with open(path, "rb") as f:
            _hashes[key] = hashlib.sha256(f.read()).hexdigest()
    return _hashes[key]


_hashes: dict[tuple[str, int, int], str] = {}


def _relative(path: str, folder: str) -> str:
    if (path, folder) not in _relatives:
        _relatives[path, folder] = os.path.relpath(path, folder)
    return _relatives[path, folder]


_relatives: dict[tuple[str, str], str] = {}


class _DependencyStamp(_Locator):
    """A numba cache locator's stamp extended by its function's dependencies' hashes."""

    def __init__(self, py_func: Callable[..., Any], py_file: str) -> None:
        super().__init__(py_func, py_file)
        self._py_func = py_func

    def get_source_stamp(self) -> Any:
        own = super().get_source_stamp()
        files = _dependency_files(self._py_func.__globals__) - {self._py_file}
        here = os.path.dirname(self._py_file)  # relative: a moved checkout stays valid
        return (
            own
            if not files
            else (own, tuple(sorted((_relative(f, here), _file_hash(f)) for f in files)))
        )


def track_dependencies() -> None:
    """Make numba's source-file cache locators stamp a function's cache with its
    dependencies too (above), so that a change to a callee's file recompiles its callers.
    Installed before any function of swimcore is decorated (``swimcore/__init__``)."""
    if _state["tracking"]:
        return
    from numba.core import caching

    mixin = caching._SourceFileBackedLocatorMixin
    known: list[Any] = caching.CacheImpl._locator_classes  # classes of several bases
    locators: list[Any] = [
        type(cls.__name__, (_DependencyStamp, cls), {})
        if cls.get_source_stamp is mixin.get_source_stamp
        else cls
        for cls in known
    ]
    caching.CacheImpl._locator_classes = locators
    _state["tracking"] = True

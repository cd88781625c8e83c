"""numba's on-disk cache where it can be written, no cache (and one warning) where not.

``@numba.njit(cache=True)`` raises at decoration time ("cannot cache function ...: no
locator available") when neither NUMBA_CACHE_DIR, nor a __pycache__ beside the source,
nor the user's cache folder can be written; ``import swimcore`` would then fail.  Here the
dispatcher's ``enable_caching`` is wrapped: where numba finds no writable location, the
function is compiled without a cache, and one warning says so (docs/design.md, 'numba
cache').  Everything still runs; each process compiles again.
"""
import warnings

_state = {"installed": False, "warned": False}


class UncachedWarning(UserWarning):
    """No writable numba cache location: compiled code is not cached."""


def allow_uncached():
    if _state["installed"]:
        return
    from numba.core import config
    from numba.core.dispatcher import Dispatcher
    original = Dispatcher.enable_caching

    def enable_caching(self):
        try:
            original(self)
        except RuntimeError as exc:
            if "no locator available" not in str(exc):
                raise
            if not _state["warned"]:
                _state["warned"] = True
                where = (f"NUMBA_CACHE_DIR={config.CACHE_DIR}" if config.CACHE_DIR
                         else "__pycache__ beside the sources or the user cache folder")
                warnings.warn(f"swimcore: no writable numba cache location ({where}); "
                              "compiled code is not cached, so every run compiles again",
                              UncachedWarning, stacklevel=2)

    Dispatcher.enable_caching = enable_caching
    _state["installed"] = True

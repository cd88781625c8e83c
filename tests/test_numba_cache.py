"""numba's cache and the files a compiled function depends on (swimcore.common.numba_cache):
a cached caller is compiled again when only the file of a function it calls changes
(directly, through another cached function, or as a module's attribute), as the maps'
walk calls the shooting kernel and the kernel the integrator."""

import hashlib
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

FILES = {
    "__init__.py": "",
    "c.py": "import numba\n\n@numba.njit(cache=True)\ndef g3():\n    return 1\n",
    "b.py": (
        "import numba\nfrom .c import g3\n\n@numba.njit(cache=True)\ndef g2():\n    return g3()\n"
    ),
    "a.py": (
        "import numba\nfrom .b import g2\nfrom . import c\n\n@numba.njit(cache=True)\n"
        "def f():\n    return g2()\n\n@numba.njit(cache=True)\ndef h():\n"
        "    return c.g3()\n"
    ),
}


def _run(tmp_path, debug=False):
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(tmp_path), str(ROOT)]),
        "NUMBA_CACHE_DIR": str(tmp_path / "cache"),
    }
    env.pop("NUMBA_CACHE_LOCATOR_CLASSES", None)
    if debug:
        env["NUMBA_DEBUG_CACHE"] = "1"
    r = subprocess.run(
        [
            sys.executable,
            "-c",
            "import swimcore\nfrom pkg.a import f, h\nprint('values', f(), h())",
        ],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr[-2000:]
    return r.stdout


@pytest.mark.slow
def test_a_callee_changed_in_its_own_file_recompiles_its_callers(tmp_path):
    pkg = tmp_path / "pkg"
    pkg.mkdir()
    for name, text in FILES.items():
        (pkg / name).write_text(text)
    assert "values 1 1" in _run(tmp_path)
    # the same size, and possibly the same mtime: the stamp is the content's hash
    (pkg / "c.py").write_text(FILES["c.py"].replace("return 1", "return 7"))
    assert "values 7 7" in _run(tmp_path)  # 1 1 would be the stale callers
    out = _run(tmp_path, debug=True)  # and the cache is still used
    assert "values 7 7" in out
    assert "data loaded" in out and "data saved" not in out, out


def test_the_walk_is_stamped_with_the_kernel_and_the_integrator():
    from swimcore.maps import walk

    stamp = walk.walk._cache._cache_file._source_stamp
    deps = dict(stamp[1])
    here = ROOT / "swimcore" / "maps"
    for path in (
        "swimcore/dynamics/shooting/kernel.py",
        "swimcore/dynamics/integrate.py",
        "generated/model.py",
    ):
        rel = os.path.relpath(ROOT / path, here)
        assert deps[rel] == hashlib.sha256((ROOT / path).read_bytes()).hexdigest()

"""The layout's contracts (docs/design.md, 'Layers'): import-linter's contracts in
pyproject.toml hold, and they fail when a module imports upwards; `import swimcore` loads
no plotting, symbolic or distributed library; no module is long without a reason."""

import ast
import io
import shutil
import subprocess
import sys
import tokenize
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT = shutil.which("lint-imports")
pytestmark = pytest.mark.skipif(LINT is None, reason="import-linter is not installed")

#: a module above this many statements says in its docstring why it reads best whole.
#: Statements (logical lines), not text lines: `ruff format` spreads one call over as many
#: lines as it has arguments. 310 statements are about 500 text lines in the hand-wrapped
#: style, whose modules above 150 lines hold a median 0.62 statements a line.
LONG_MODULE = 310


def _statements(text):
    """The number of logical lines (tokenize's NEWLINE tokens) of a module's source."""
    tokens = tokenize.generate_tokens(io.StringIO(text).readline)
    return sum(t.type == tokenize.NEWLINE for t in tokens)


def _lint(tree):
    """lint-imports run on the checkout at ``tree`` (its pyproject.toml, its sources)."""
    env = {"PYTHONPATH": str(tree), "PATH": str(Path(sys.executable).parent) + ":/usr/bin:/bin"}
    return subprocess.run(
        [LINT, "--no-cache"], cwd=tree, env=env, capture_output=True, text=True, timeout=120
    )


def test_contracts_hold():
    r = _lint(ROOT)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-2000:]
    assert "broken" not in r.stdout.lower().replace("0 broken", "")


@pytest.mark.parametrize(
    "module, upward",
    [
        ("swimcore/dynamics/orbits.py", "from ..maps import basins"),
        ("swimcore/maps/basins.py", "from ..paper import claims"),
        ("swimcore/common/validate.py", "from ..dynamics import orbits"),
        ("derive/core/mechanics.py", "from ..paper import printed"),
    ],
)
def test_an_upward_import_breaks_a_contract(tmp_path, module, upward):
    """A copy of the sources with one upward import added (inside a function, where a
    cycle hides most easily): lint-imports must fail and name the offending import."""
    for part in ("swimcore", "derive", "generated"):
        shutil.copytree(
            ROOT / part,
            tmp_path / part,
            ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"),
        )
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    path = tmp_path / module
    path.write_text(path.read_text() + f"\n\ndef _upward():\n    {upward}\n")
    r = _lint(tmp_path)
    assert r.returncode != 0
    importer = module.removesuffix(".py").replace("/", ".")
    assert importer in r.stdout, r.stdout[-3000:]


def test_import_swimcore_is_light():
    """`import swimcore` pulls in no matplotlib, sympy, xarray or dask (they load with the
    features that need them)."""
    code = (
        "import sys, swimcore; heavy = [m for m in ('matplotlib', 'sympy', 'xarray', "
        "'dask', 'distributed') if m in sys.modules]; print(','.join(heavy))"
    )
    r = subprocess.run(
        [sys.executable, "-c", code],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        env={**__import__("os").environ, "PYTHONPATH": str(ROOT)},
    )
    assert r.returncode == 0, r.stderr[-2000:]
    assert r.stdout.strip() == ""


def test_long_modules_say_why():
    """No module of the library or the derivation above LONG_MODULE statements unless its
    docstring says why it is one concept that reads best whole ('reads best whole')."""
    long = []
    for f in [*ROOT.glob("swimcore/**/*.py"), *ROOT.glob("derive/**/*.py")]:
        text = f.read_text(encoding="utf-8")
        if (n := _statements(text)) > LONG_MODULE:
            doc = ast.get_docstring(ast.parse(text)) or ""
            if "reads best whole" not in " ".join(doc.split()):
                long.append(f"{f.relative_to(ROOT)} ({n} statements)")
    assert not long, f"modules above {LONG_MODULE} statements without their reason: " + ", ".join(
        long
    )

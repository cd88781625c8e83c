"""The test tiers (tests/conftest.py, pyproject.toml's markers) on a sample suite: the
default run deselects what is marked slow, --full and -m run it, a marker that is not
registered fails the run."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = """
import pytest

def test_quick():
    pass

@pytest.mark.slow
def test_expensive():
    pass
"""


@pytest.fixture
def suite(tmp_path):
    """A copy of the project's pytest configuration and conftest with a sample test file."""
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    (tmp_path / "tests").mkdir()
    shutil.copy(ROOT / "tests" / "conftest.py", tmp_path / "tests" / "conftest.py")
    (tmp_path / "tests" / "test_sample.py").write_text(SAMPLE)
    return tmp_path


def _pytest(suite, *args):
    r = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args],
        cwd=suite,
        capture_output=True,
        text=True,
        timeout=120,
    )
    return r.returncode, r.stdout.strip().splitlines()[-1]


def test_default_tier_deselects_the_slow_tier(suite):
    rc, last = _pytest(suite)
    assert rc == 0 and "1 passed, 1 deselected" in last, last
    rc, last = _pytest(suite, "--full")
    assert rc == 0 and "2 passed" in last and "deselected" not in last, last
    rc, last = _pytest(suite, "-m", "slow")
    assert rc == 0 and "1 passed, 1 deselected" in last, last


def test_an_unregistered_marker_fails_the_run(suite):
    (suite / "tests" / "test_typo.py").write_text(
        "import pytest\n\n@pytest.mark.slwo\ndef test_typo():\n    pass\n"
    )
    rc, _ = _pytest(suite)
    assert rc != 0

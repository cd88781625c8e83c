"""Every command and Python example in README.md, run as written.

The README's code blocks (indented four spaces) are either shell commands (each line a
command) or Python examples.  Each command runs in a copy of the checkout (so that its
outputs land there, not in the working tree), with that copy first on the path; each
must exit 0.  Three kinds of command are not run as such, each for a stated reason:

- ``pip install ...`` (before ``&&``): the suite runs in the installed environment, and
  reinstalling from the copy would point the editable install at it; the install line
  must be one of the two that CI runs, and the rest of the line is run;
- ``python -m pytest`` (with or without ``--full``): this test is part of it;
- a benchmark script with options runs with ``--help`` (its full run is a timing of
  minutes; ``--help`` shows that it imports and parses); one without options runs in full.

Every inline ``python ...`` in the prose must also appear in a code block, so that no
command escapes this test.
"""

import itertools
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text(encoding="utf-8")
INSTALLS = {"pip install -e .", 'pip install -e ".[test]"'}
TIMEOUT_S = 900


def code_blocks(text):
    """Indented code blocks: runs of lines indented four spaces after a blank line."""
    blocks, cur, prev_blank = [], [], True
    for line in text.splitlines():
        if line.startswith("    ") and (cur or prev_blank):
            cur.append(line[4:])
        else:
            if cur:
                blocks.append(cur)
                cur = []
        prev_blank = not line.strip()
    if cur:
        blocks.append(cur)
    return blocks


def _is_shell(block):
    return all(line.startswith(("python ", "pip ")) for line in block if line.strip())


BLOCKS = code_blocks(README)
COMMANDS = [line for b in BLOCKS if _is_shell(b) for line in b if line.strip()]
EXAMPLES = ["\n".join(b) + "\n" for b in BLOCKS if not _is_shell(b)]


def test_readme_has_commands_and_examples():
    assert len(COMMANDS) >= 15 and EXAMPLES
    for cmd in COMMANDS:  # the synopsis forms that fail when pasted
        bare = re.sub(r'"[^"]*"', "", cmd)  # quoted words are literal
        assert not re.search(r"\[|\]|\w\|\w|\.\.\.|<\w+>", bare), cmd


def test_inline_commands_are_in_code_blocks():
    inline = set(re.findall(r"`(python [^`]+)`", README))
    missing = sorted(c for c in inline if c not in COMMANDS)
    assert not missing, f"inline commands that no code block runs: {missing}"


@pytest.fixture(scope="module")
def checkout(tmp_path_factory):
    """A copy of the checkout (tracked and untracked, not ignored files), with numba's
    cache files (mtimes kept, so that the cache stays warm)."""
    dest = tmp_path_factory.mktemp("readme") / "swimmer"
    try:
        listed = subprocess.run(
            ["git", "ls-files", "-co", "--exclude-standard", "-z"],
            cwd=ROOT,
            capture_output=True,
            check=True,
        ).stdout
        files = [f for f in listed.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        files = [
            str(p.relative_to(ROOT))
            for p in ROOT.rglob("*")
            if p.is_file() and not {".git", "__pycache__", ".hypothesis"} & set(p.parts)
        ]
    files += [str(p.relative_to(ROOT)) for p in ROOT.glob("*/__pycache__/*.nb[ic]")]
    for f in files:
        src = ROOT / f
        if src.is_file():
            (dest / f).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / f)
    return dest


def _run(args, cwd):
    env = {**os.environ, "PYTHONPATH": str(cwd)}
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=TIMEOUT_S)


def _runnable(command):
    """The part of a README command line that this test runs (None: nothing to run)."""
    parts = [p.strip() for p in command.split("&&")]
    run = []
    for part in parts:
        if part.startswith("pip "):
            assert part in INSTALLS, f"unexpected install line {part!r}"
            continue
        if part.split()[:3] == ["python", "-m", "pytest"]:
            continue
        run.append(part)
    if not run:
        return None
    assert len(run) == 1, command
    args = shlex.split(run[0])
    if args[0] == "python":
        args[0] = sys.executable
    if (
        len(args) == 2
        and args[1].startswith("benchmarks/")
        and "argparse" in (ROOT / args[1]).read_text()
    ):
        args.append("--help")
    return args


@pytest.mark.slow
@pytest.mark.parametrize("command", COMMANDS)
def test_readme_command(command, checkout):
    args = _runnable(command)
    if args is None:
        pytest.skip(f"{command!r}: install / the test suite itself (see the module docstring)")
    r = _run(args, checkout)
    assert r.returncode == 0, (
        f"{command}\nexit {r.returncode}\nstdout: {r.stdout[-2000:]}\nstderr: {r.stderr[-3000:]}"
    )
    assert "Traceback" not in r.stderr
    outs = [a for flag, a in itertools.pairwise(args) if flag in ("--out", "--plot")]
    for out in outs:
        assert (checkout / out).exists(), f"{command}: {out} was not written"
    if "--json" in args:
        import json

        json.loads(r.stdout)  # one JSON object, nothing else


@pytest.mark.slow
@pytest.mark.parametrize("example", EXAMPLES)
def test_readme_python_example(example, checkout, tmp_path):
    script = tmp_path / "example.py"
    script.write_text(example)
    r = _run([sys.executable, str(script)], checkout)
    assert r.returncode == 0, f"{example}\nstderr: {r.stderr[-3000:]}"

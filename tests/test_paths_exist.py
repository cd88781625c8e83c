"""Every path that README.md, CONTRIBUTING.md, docs/*.md or a Python file of the checkout
names exists, so that a reader who follows one finds the file.

A path from the checkout's root (``swimcore/dynamics/orbits.py``) must exist as written; a
path within a package (``shooting/kernel.py``, ``maps/gamma0.py``) must be the end of an
existing file's path.  A placeholder segment is written ``<name>`` (``models/<name>.toml``)
and a glob ``*`` or ``**``: such a path must match at least one file."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SUFFIXES = r"(?:py|md|toml|json|nc|png)"
# the start of a path: not within a longer word, path or placeholder
START = r"(?<![\w/.<>*-])"
#: the checkout's top-level folders, and the output folders that commands make at run time
ROOTED = re.compile(
    START + r"(?:swimcore|derive|generated|docs|tests|benchmarks|models|results|reproduction|out)"
    r"/[\w/.<>*-]*\." + SUFFIXES + r"\b"
)
PARTIAL = re.compile(START + r"[\w.<>*-]+(?:/[\w.<>*-]+)+\." + SUFFIXES + r"\b")

#: paths that are named but need not exist in a checkout, each with its reason
ALLOWED_PREFIXES = {
    # `python -m swimcore reproduce` writes its figures and report here (README, .gitignore)
    "reproduction/": "the reproduction's default output folder, made at run time",
    # the folder that README's and CONTRIBUTING's example commands pass to --out
    "out/": "an example --out folder, made at run time",
}
#: paths within a folder that a command or a test names at run time (not in the checkout)
ALLOWED_PARTIAL = {
    "a.nc.tiles/atlas.json": "the checkpoint of an atlas written to a.nc, made at run time",
    "D/verdicts.json": "the verdicts of a reproduction into a folder D the user names",
}


FOLDERS = ("swimcore", "derive", "generated", "models", "tests", "benchmarks", "docs", "results")


def scanned_files():
    yield from (ROOT / name for name in ("README.md", "CONTRIBUTING.md"))
    yield from sorted((ROOT / "docs").glob("*.md"))
    for top in FOLDERS[:-1]:
        yield from sorted(p for p in (ROOT / top).rglob("*.py") if "__pycache__" not in p.parts)


def _exists(path):
    """Whether a path from the root names a file: itself, or one its placeholders match."""
    pattern = re.sub(r"<[^<>/]*>", "*", path)
    if "*" not in pattern:
        return (ROOT / pattern).exists()
    return next(ROOT.glob(pattern), None) is not None


def _ends_a_path(path, files):
    """Whether a path within a package is the end of one of the files' paths."""
    parts = re.split(r"<[^<>/]*>|\*+", path)
    pattern = re.compile(r"(?:^|/)" + "[^/]*".join(map(re.escape, parts)) + "$")
    return any(pattern.search(f) for f in files)


def missing_paths(texts):
    """'name:line: path' for each path named in texts ((name, text) pairs) that does not
    exist."""
    files = [
        p.relative_to(ROOT).as_posix()
        for top in FOLDERS
        for p in (ROOT / top).rglob("*")
        if p.is_file() and "__pycache__" not in p.parts
    ]
    missing = []
    for name, text in texts:
        for n, line in enumerate(text.splitlines(), 1):
            rooted = set()
            for m in ROOTED.finditer(line):
                rooted.add(m.start())
                if not (m.group(0).startswith(tuple(ALLOWED_PREFIXES)) or _exists(m.group(0))):
                    missing.append(f"{name}:{n}: {m.group(0)}")
            for m in PARTIAL.finditer(line):
                path = m.group(0)
                if m.start() in rooted or path in ALLOWED_PARTIAL or _ends_a_path(path, files):
                    continue
                missing.append(f"{name}:{n}: {path}")
    return missing


def test_every_named_path_exists():
    texts = [
        (p.relative_to(ROOT).as_posix(), p.read_text(encoding="utf-8")) for p in scanned_files()
    ]
    missing = missing_paths(texts)
    assert not missing, "named but not in the checkout:\n" + "\n".join(missing)


def test_the_check_reports_what_is_missing():
    """A moved module, a placeholder that matches nothing and a wrong path within a
    package are reported; a placeholder, a glob, an output folder and a path within a
    package that ends an existing one are not."""
    good = ["swimcore/common/validate.py", "models/<name>.toml", "swimcore/**/*.py"]
    good += ["reproduction/fig2a.png", "shooting/kernel.py", "D/verdicts.json"]
    # written in pieces, or this file would name them (and fail the test above)
    bad = ["swimcore/" + "validate.py", "benchmarks/" + "<name>.toml", "shooting/" + "kernels.py"]
    text = "".join(f"see `{p}`, or ({p})\n" for p in good + bad)
    found = [line.split(": ", 1)[1] for line in missing_paths([("probe", text)])]
    assert found == [p for p in bad for _ in range(2)], found

"""The figures of docs/derivation.md: each one the text shows exists, is drawn by
`python -m derive` (derive/paper/figures.py) and is recorded in docs/figures/manifest.json
with the hash of what made it, so that a figure whose code or data changed is seen as stale;
the numerics behind them (docs/figures/numeric.json) carry the hash of the swimcore-side
script that wrote them (docs/figures/numeric_data.py)."""

import ast
import hashlib
import json
import re
import shutil
from pathlib import Path

from derive.paper import figures as F

ROOT = Path(__file__).resolve().parents[1]
FOLDER = ROOT / "docs" / "figures"
DOC = (ROOT / "docs" / "derivation.md").read_text(encoding="utf-8")
MANIFEST = json.loads((FOLDER / F.MANIFEST).read_text())


def _sha(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_every_figure_shown_exists_and_is_recorded():
    shown = re.findall(r"!\[[^\]]*\]\(figures/(\w+)\.png\)", DOC)
    assert len(shown) >= 5 and len(set(shown)) == len(shown)
    assert set(shown) == set(F.FIGURES) == set(MANIFEST)
    for name in shown:
        assert _sha(FOLDER / f"{name}.png") == MANIFEST[name]["image"], name


def test_no_figure_is_stale():
    for name in F.FIGURES:
        assert F.made_by(name, FOLDER) == MANIFEST[name]["made_by"], name


def test_the_numerics_are_those_of_the_script():
    data = json.loads((FOLDER / F.DATA).read_text())
    assert data["made_by"] == _sha(FOLDER / "numeric_data.py")


def test_a_changed_data_file_makes_the_numeric_figures_stale(tmp_path):
    folder = tmp_path / "figures"
    shutil.copytree(FOLDER, folder)
    data = json.loads((folder / F.DATA).read_text())
    data["transition"]["beta_c"][0] *= 1.01
    (folder / F.DATA).write_text(json.dumps(data))
    for name, (_, numeric) in F.FIGURES.items():
        assert (F.made_by(name, folder) != MANIFEST[name]["made_by"]) == numeric, name
    redrawn = F.render(folder)
    assert (
        json.loads(redrawn[folder / F.MANIFEST])["transition"]["image"]
        != MANIFEST["transition"]["image"]
    )


def test_derive_draws_without_swimcore():
    tree = ast.parse((ROOT / "derive" / "paper" / "figures.py").read_text())
    names = [
        n.module if isinstance(n, ast.ImportFrom) else a.name
        for n in ast.walk(tree)
        if isinstance(n, ast.Import | ast.ImportFrom)
        for a in (n.names if isinstance(n, ast.Import) else [n])
    ]
    assert not any((m or "").startswith("swimcore") for m in names)

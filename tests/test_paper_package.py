"""The paper's model goes through the family's pipeline: generated/model.py and
generated/variational.py are its package's (``python -m derive --model models/paper.toml``),
and what they are rendered from equals the teaching derivation (derive/core/mechanics.py,
nondim.py: A10-A13, Eq. 4 and Eq. 25) symbolically, so that the two cannot drift."""

import pytest
import sympy as sp

from derive import __main__ as cli
from derive.core import nondim
from derive.core.symbols import PARAMS, phi, theta
from derive.paper.targets import STATE_ARGS
from swimcore.model.spec import ModelSpec

ROOT = cli.ROOT


@pytest.mark.parametrize("name", sorted(cli.PAPER_MODULES))
def test_generated_modules_are_the_paper_packages(name, tmp_path):
    """Byte for byte what `--model models/paper.toml --out DIR` writes, and what the
    committed models/generated/paper holds."""
    assert cli.main(["--model", str(cli.PAPER_MODEL), "--out", str(tmp_path)]) == 0
    emitted = (tmp_path / f"{name}.py").read_text(encoding="utf-8")
    assert (ROOT / "generated" / f"{name}.py").read_text(encoding="utf-8") == emitted
    assert (ROOT / "models" / "generated" / "paper" / f"{name}.py").read_text(
        encoding="utf-8"
    ) == emitted


def _derivation():
    """(f, d(f[:3])/d(theta, phi), d(f[:3])/d(beta, gamma, omega)) of the teaching
    derivation: Eq. 4 and Eq. 25 from A12 and A13 (derive/core/nondim.py)."""
    f = nondim.dimensionless_rhs()
    rows = sp.Matrix(f[:3])
    return f, rows.jacobian([theta, phi]), rows.jacobian(list(PARAMS))


def _equal(a, b):
    return sp.simplify(sp.expand_trig(a - b)) == 0


def test_emitted_equations_are_the_derivations():
    """rhs, rhs_monodromy and rhs_variational of generated/ (the family's N = 2 closed form)
    against Eq. 4, Eq. 25 and their Jacobians: rhs_variational's every output minus the
    derivation's simplifies to 0, and rhs and rhs_monodromy are its outputs in their layouts."""
    f, dz, dp = _derivation()
    targets = cli.all_targets()
    (rhs,) = targets["model"][2]()
    mono, var = targets["variational"][2]()
    assert rhs.args == mono.args == var.args == STATE_ARGS  # (t, theta, phi, beta, gamma, omega)
    want = tuple(f) + tuple(dz) + tuple(dp)
    assert len(var.outputs) == len(want)
    for k, (got, expected) in enumerate(zip(var.outputs, want)):
        assert _equal(got, expected), k
    assert rhs.outputs == var.outputs[:4]
    assert mono.outputs == var.outputs[:2] + var.outputs[4:8]  # zdot, d zdot / dz


def test_paper_model_file_must_be_the_papers(tmp_path, monkeypatch):
    """generated/ holds the code swimcore runs for the paper's model: a models/paper.toml
    that says another model is refused, naming the file."""
    other = tmp_path / "paper.toml"
    other.write_text('name = "paper"\ndrag_ratio = 1.5\n')
    monkeypatch.setattr(cli, "PAPER_MODEL", other)
    with pytest.raises(SystemExit, match="not the paper's model"):
        cli.paper_spec()
    monkeypatch.setattr(cli, "PAPER_MODEL", ROOT / "models" / "paper.toml")
    assert cli.paper_spec().content_hash() == ModelSpec().content_hash()

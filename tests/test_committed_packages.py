"""A committed model file's package under models/generated/ is what swimcore runs: no
derivation on an empty model cache while its model and derive/core's sources match."""

from pathlib import Path

import numpy as np

import swimcore
from swimcore.model import cache
from swimcore.model.spec import ModelSpec

ROOT = Path(__file__).resolve().parents[1]
THREE_LINK = ROOT / "models" / "three_link.toml"


def test_committed_package_found_only_for_its_model_and_sources(monkeypatch):
    spec = ModelSpec.from_file(THREE_LINK)
    assert cache.committed(spec) == ROOT / "models" / "generated" / "three_link"
    other = ModelSpec.from_file(THREE_LINK).replace(drag_ratio=1.5)
    assert cache.committed(other) is None
    monkeypatch.setattr(cache, "_derive_version", lambda: "0" * 64)  # derive/core changed
    assert cache.committed(spec) is None


def test_committed_model_runs_without_deriving(tmp_path, monkeypatch, capsys):
    """An empty cache stays empty, nothing says 'deriving', and the orbit is the one the
    package's own flow gives (a fixed point of its stroboscopic map)."""
    monkeypatch.setenv(cache.ENV, str(tmp_path / "models"))
    model = swimcore.Model(THREE_LINK)
    p = swimcore.Params(10, 1, 10)
    orbit = swimcore.find_orbit(p, "backward", model=model)
    assert orbit.converged
    assert "deriving" not in capsys.readouterr().err
    assert not (tmp_path / "models").exists()
    z1 = swimcore.stroboscopic_map(p, orbit.z0, model=model)[0]
    assert np.allclose(z1, orbit.z0, atol=1e-9)
